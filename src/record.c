/* record.c: the result record of an engine (engine.h) and its two writers, the TSV contract
 * and HDF5 root attributes. */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "record.h"

void dg_record_init(struct dg_record *r, const char *command, const struct dg_scene *s) {
  memset(r, 0, sizeof *r);
  r->command = command;
  r->scene = s;
}

void dg_record_free(struct dg_record *r) {
  free(r->scalar);
  free(r->col);
  free(r->cell);
  dg_record_init(r, r->command, r->scene);
}

static struct dg_record_scalar *scalar_new(struct dg_record *r, const char *name) {
  if (r->failed) return NULL;
  if (r->nscalar == r->scalar_cap) {
    int cap = r->scalar_cap ? 2 * r->scalar_cap : 32;
    struct dg_record_scalar *p = realloc(r->scalar, (size_t)cap * sizeof *p);
    if (!p) return r->failed = 1, NULL;
    r->scalar = p, r->scalar_cap = cap;
  }
  struct dg_record_scalar *x = &r->scalar[r->nscalar++];
  memset(x, 0, sizeof *x);
  snprintf(x->name, sizeof x->name, "%s", name);
  return x;
}

void dg_record_num(struct dg_record *r, const char *name, double v) {
  struct dg_record_scalar *x = scalar_new(r, name);
  if (x) x->v = v;
}

void dg_record_text(struct dg_record *r, const char *name, const char *text) {
  struct dg_record_scalar *x = scalar_new(r, name);
  if (x) x->is_text = 1, snprintf(x->text, sizeof x->text, "%s", text);
}

void dg_record_note(struct dg_record *r, const char *fmt, ...) {
  size_t n = strlen(r->note), cap = sizeof r->note;
  if (n && n + 2 < cap) memcpy(r->note + n, "; ", 3), n += 2;
  if (n + 1 >= cap) return;
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(r->note + n, cap - n, fmt, ap);
  va_end(ap);
}

void dg_record_column(struct dg_record *r, const char *name, const char *format, int species) {
  if (r->failed) return;
  struct dg_record_column *p = realloc(r->col, (size_t)(r->ncol + 1) * sizeof *p);
  if (!p) {
    r->failed = 1;
    return;
  }
  r->col = p;
  struct dg_record_column *c = &r->col[r->ncol++];
  snprintf(c->name, sizeof c->name, "%s", name);
  c->format = format;
  c->species = species;
}

void dg_record_row(struct dg_record *r, const double *v) {
  if (r->failed || !r->ncol) return;
  if (r->nrow == r->row_cap) {
    long cap = r->row_cap ? 2 * r->row_cap : 64;
    double *p = realloc(r->cell, (size_t)cap * r->ncol * sizeof *p);
    if (!p) {
      r->failed = 1;
      return;
    }
    r->cell = p, r->row_cap = cap;
  }
  memcpy(r->cell + (size_t)r->nrow++ * r->ncol, v, (size_t)r->ncol * sizeof *v);
}

int dg_record_write(FILE *f, const struct dg_record *r) {
  if (r->failed) return dg_error_set(DG_EFAIL, "%s: out of memory for the results", r->command);
  dg_tsv_preamble(f, r->command, r->scene);
  for (int i = 0; i < r->nscalar; i++) {
    const struct dg_record_scalar *x = &r->scalar[i];
    if (x->is_text) dg_tsv_scalar_str(f, x->name, x->text);
    else dg_tsv_scalar(f, x->name, x->v);
  }
  if (r->ncol) {
    for (int c = 0; c < r->ncol; c++) fprintf(f, "%s%s", c ? "\t" : "", r->col[c].name);
    fputc('\n', f);
  }
  for (long i = 0; i < r->nrow; i++)
    for (int c = 0; c < r->ncol; c++) {
      if (c) fputc('\t', f);
      fprintf(f, r->col[c].format, r->cell[(size_t)i * r->ncol + c]);
      if (c == r->ncol - 1) fputc('\n', f);
    }
  return fflush(f) || ferror(f) ? dg_error_set(DG_EFAIL, "%s: cannot write the table",
                                               r->command)
                                : DG_OK;
}

int dg_record_h5_attrs(struct dg_h5 *h, const struct dg_record *r) {
  int st = DG_OK;
  for (int i = 0; i < r->nscalar && !st; i++) {
    const struct dg_record_scalar *x = &r->scalar[i];
    st = x->is_text ? dg_h5_attr_string(h, x->name, x->text) : dg_h5_attr_double(h, x->name, x->v);
  }
  return st;
}

static int named(const char *const *names, const char *name) {
  for (; names && *names; names++)
    if (!strcmp(*names, name)) return 1;
  return 0;
}

/* The table, with the columns named in `ints` as ints and those named in `axes` as dimension
 * scales attached to every other column (NULL, NULL: all doubles, no scales). */
static int h5_table(struct dg_h5 *h, const struct dg_record *r, const char *group,
                    const char *const *ints, const char *const *axes) {
  double *v = malloc((r->nrow ? r->nrow : 1) * sizeof *v);
  int *iv = malloc((r->nrow ? r->nrow : 1) * sizeof *iv);
  int st = v && iv ? DG_OK : dg_error_set(DG_EFAIL, "out of memory");
  char name[160], scale[160];
  for (int c = 0; c < r->ncol && !st; c++) {
    snprintf(name, sizeof name, "%s/%s", group, r->col[c].name);
    for (long i = 0; i < r->nrow; i++) v[i] = r->cell[(size_t)i * r->ncol + c];
    if (named(ints, r->col[c].name)) {
      for (long i = 0; i < r->nrow; i++) iv[i] = (int)v[i];
      st = dg_h5_array_int(h, name, 1, (long[]){r->nrow}, iv, "1");
    } else {
      st = dg_h5_column_double(h, name, r->nrow, v);
    }
    if (!st && named(axes, r->col[c].name)) st = dg_h5_scale(h, name, r->col[c].name);
  }
  for (int c = 0; c < r->ncol && !st; c++) {
    if (named(axes, r->col[c].name)) continue;
    snprintf(name, sizeof name, "%s/%s", group, r->col[c].name);
    for (int a = 0; a < r->ncol && !st; a++)
      if (named(axes, r->col[a].name)) {
        snprintf(scale, sizeof scale, "%s/%s", group, r->col[a].name);
        st = dg_h5_attach(h, name, 0, scale);
      }
  }
  free(v), free(iv);
  return st;
}

int dg_record_h5_table(struct dg_h5 *h, const struct dg_record *r, const char *group) {
  return h5_table(h, r, group, NULL, NULL);
}

int dg_record_h5_table_axes(struct dg_h5 *h, const struct dg_record *r, const char *group,
                            const char *const *ints, const char *const *axes) {
  return h5_table(h, r, group, ints, axes);
}

/* ---- reading back ----------------------------------------------------------------------- */
void dg_record_text_free(struct dg_record_text *t) {
  free(t->name);
  free(t->value);
  memset(t, 0, sizeof *t);
}

/* The preamble dg_tsv_preamble writes: these names, in this order. */
static const char *const preamble[] = {"program", "version", "command", "scene", "overrides"};
#define NPREAMBLE (int)(sizeof preamble / sizeof preamble[0])

/* "# name = value" split in place; 0 if the line is not of that form. */
static int scalar_line(char *line, char **name, char **value) {
  if (strncmp(line, "# ", 2)) return 0;
  char *eq = strstr(line + 2, " = ");
  if (!eq) return 0;
  *eq = 0;
  *name = line + 2, *value = eq + 3;
  return 1;
}

int dg_record_parse(char **line, long n, struct dg_record_text *t) {
  memset(t, 0, sizeof *t);
  if (n == 0) return DG_OK; /* the empty record of a run that failed */
  long i = 0;
  char *name, *value;
  for (; i < NPREAMBLE; i++)
    if (i >= n || !scalar_line(line[i], &name, &value) || strcmp(name, preamble[i]))
      return dg_error_set(DG_EINPUT, "line %ld: not the preamble of a record", i + 1);
  t->name = malloc((size_t)n * sizeof *t->name);
  t->value = malloc((size_t)n * sizeof *t->value);
  if (!t->name || !t->value) {
    dg_record_text_free(t);
    return dg_error_set(DG_EFAIL, "out of memory");
  }
  for (; i < n && line[i][0] == '#'; i++) {
    if (!scalar_line(line[i], &name, &value)) {
      dg_record_text_free(t);
      return dg_error_set(DG_EINPUT, "line %ld: not a '# name = value' scalar", i + 1);
    }
    t->name[t->nscalar] = name, t->value[t->nscalar++] = value;
  }
  if (i < n) t->header = line[i++];
  if (i < n) t->first = line[i], t->last = line[n - 1], t->row = line + i, t->nrow = n - i;
  for (; i < n; i++)
    if (line[i][0] == '#') {
      dg_record_text_free(t);
      return dg_error_set(DG_EINPUT, "line %ld: a scalar after the table", i + 1);
    }
  return DG_OK;
}
