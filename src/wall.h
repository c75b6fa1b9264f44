/* wall.h: the wall clock (wall.c). Part of the library whose umbrella is dustgas.h. */
#ifndef DG_WALL_H
#define DG_WALL_H

/* Seconds on a monotonic clock from an arbitrary origin (wall.c): differences of two calls
 * time a run (progress reports, the wall_s columns). */
double dg_wall_seconds(void);
#endif
