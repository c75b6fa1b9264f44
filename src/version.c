/* version.c: the build's version (version.h), compiled in by the Makefile (DG_VERSION). */
#include "version.h"

#ifndef DG_VERSION
#define DG_VERSION "unknown"
#endif
const char dg_version[] = DG_VERSION;
