/* records.h: for tests that run engines in-process (test_disk, test_dsmc_disk,
 * test_sticking): a scene written from INI text and loaded, an engine run (its require, then
 * its run), and the record's scalars and cells looked up by name (NaN when missing, which
 * fails any check of a value). */
#ifndef DG_TEST_RECORDS_H
#define DG_TEST_RECORDS_H
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "engine.h"

/* Write `text` to dir/name.ini and load it with the overrides (a NULL-ended list). */
static inline int load_scene(struct dg_scene *s, const char *dir, const char *name,
                             const char *text, ...) {
  char path[256], *ov[16];
  snprintf(path, sizeof path, "%s/%s.ini", dir, name);
  FILE *f = fopen(path, "w");
  if (!f) return dg_error_set(DG_EFAIL, "cannot write %s", path);
  fputs(text, f);
  fclose(f);
  va_list ap;
  va_start(ap, text);
  int n = 0;
  for (char *o; n < 16 && (o = va_arg(ap, char *));) ov[n++] = o;
  va_end(ap);
  return dg_scene_load(s, path, n, ov);
}

/* Engine `name` on s into r (initialised here): its require, then its run; the first status. */
static inline int run_engine(const char *name, const struct dg_scene *s, struct dg_record *r) {
  const struct dg_engine *e = dg_engine_find(name);
  dg_record_init(r, name, s);
  int st = e->require(s);
  return st ? st : e->run(s, r, NULL);
}

static inline double record_scalar(const struct dg_record *r, const char *name) {
  for (int i = 0; i < r->nscalar; i++)
    if (!strcmp(r->scalar[i].name, name)) return r->scalar[i].v;
  return NAN;
}

/* A cell of the record's first table. */
static inline double record_cell(const struct dg_record *r, long row, const char *name) {
  const struct dg_record_table *t = r->ntable ? &r->table[0] : NULL;
  for (int c = 0; t && c < t->ncol; c++)
    if (!strcmp(t->col[c].name, name) && row < t->nrow) return t->cell[row * t->ncol + c];
  return NAN;
}
#endif
