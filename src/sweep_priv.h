/* sweep_priv.h: what the three files of the sweep module share (sweep_manifest.c,
 * sweep_jobs.c, sweep_collect.c); not part of its interface (sweep.h). */
#ifndef DG_SWEEP_PRIV_H
#define DG_SWEEP_PRIV_H
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sweep.h"

/* A copy of s, NULL when out of memory. */
static inline char *xstrdup(const char *s) {
  char *d = malloc(strlen(s) + 1);
  if (d) strcpy(d, s);
  return d;
}

/* The space-separated names of a [sweep] table list into name[0..DG_SWEEP_TABLES); their
 * count. */
static inline int table_names(const char *list, char name[][DG_SWEEP_TABLE_NAME]) {
  int n = 0;
  for (const char *p = list; *p && n < DG_SWEEP_TABLES;) {
    size_t len = strcspn(p, " ");
    if (len) snprintf(name[n++], DG_SWEEP_TABLE_NAME, "%.*s", (int)len, p);
    p += len + (p[len] == ' ');
  }
  return n;
}
#endif
