/* sweep_priv.h: what the three files of the sweep module share (sweep_manifest.c,
 * sweep_jobs.c, sweep_collect.c); not part of its interface (sweep.h). */
#ifndef DG_SWEEP_PRIV_H
#define DG_SWEEP_PRIV_H
#include <stdlib.h>
#include <string.h>

/* A copy of s, NULL when out of memory. */
static inline char *xstrdup(const char *s) {
  char *d = malloc(strlen(s) + 1);
  if (d) strcpy(d, s);
  return d;
}
#endif
