/* version.h: the program version (version.c, written by the Makefile). Part of the library
 * whose umbrella is dustgas.h. */
#ifndef DG_VERSION_H
#define DG_VERSION_H

/* The program version: the commit (`git describe --always`), "-dirty" when the sources
 * (src/, Makefile) differ from it, and "sources N", a checksum of the sources (Makefile). */
extern const char dg_version[];
#endif
