/* record.c: the result record of an engine (record.h) and its two writers, the TSV contract
 * and the HDF5 file of the whole record. */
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
  for (int t = 0; t < r->ntable; t++) free(r->table[t].col), free(r->table[t].cell);
  for (int m = 0; m < r->nmatrix; m++) free(r->matrix[m].v);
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

void dg_record_table(struct dg_record *r, const char *name) {
  if (r->failed) return;
  if (r->ntable == DG_RECORD_TABLES) {
    r->failed = 1; /* an engine's schema has more tables than a record holds */
    return;
  }
  struct dg_record_table *t = &r->table[r->ntable++];
  memset(t, 0, sizeof *t);
  snprintf(t->name, sizeof t->name, "%s", name);
}

/* The table columns and rows go to (NULL: none begun, or the record failed). */
static struct dg_record_table *newest(struct dg_record *r) {
  return r->failed || !r->ntable ? NULL : &r->table[r->ntable - 1];
}

void dg_record_column(struct dg_record *r, const char *name, const char *format, int species) {
  struct dg_record_table *t = newest(r);
  if (!t) return;
  struct dg_record_column *p = realloc(t->col, (size_t)(t->ncol + 1) * sizeof *p);
  if (!p) {
    r->failed = 1;
    return;
  }
  t->col = p;
  struct dg_record_column *c = &t->col[t->ncol++];
  memset(c, 0, sizeof *c);
  snprintf(c->name, sizeof c->name, "%s", name);
  c->format = format;
  c->species = species;
}

void dg_record_column_is(struct dg_record *r, const char *units, unsigned flags) {
  struct dg_record_table *t = newest(r);
  if (t && t->ncol) t->col[t->ncol - 1].units = units, t->col[t->ncol - 1].flags = flags;
}

void dg_record_row(struct dg_record *r, const double *v) {
  struct dg_record_table *t = newest(r);
  if (!t || !t->ncol) return;
  if (t->nrow == t->row_cap) {
    long cap = t->row_cap ? 2 * t->row_cap : 64;
    double *p = realloc(t->cell, (size_t)cap * t->ncol * sizeof *p);
    if (!p) {
      r->failed = 1;
      return;
    }
    t->cell = p, t->row_cap = cap;
  }
  memcpy(t->cell + (size_t)t->nrow++ * t->ncol, v, (size_t)t->ncol * sizeof *v);
}

const struct dg_record_table *dg_record_find(const struct dg_record *r, const char *name) {
  for (int t = 0; t < r->ntable; t++)
    if (!name || !strcmp(r->table[t].name, name)) return &r->table[t];
  return NULL;
}

double *dg_record_matrix(struct dg_record *r, const char *path, const char *units, int rank,
                         const long *dim, const char *const *axis) {
  if (r->failed) return NULL;
  if (r->nmatrix == DG_RECORD_MATRICES || rank < 1 || rank > 3) return r->failed = 1, NULL;
  struct dg_record_matrix *m = &r->matrix[r->nmatrix];
  memset(m, 0, sizeof *m);
  size_t n = 1;
  for (int d = 0; d < rank; d++) n *= (size_t)dim[d], m->dim[d] = dim[d];
  if (!(m->v = calloc(n ? n : 1, sizeof *m->v))) return r->failed = 1, NULL;
  snprintf(m->path, sizeof m->path, "%s", path);
  m->units = units, m->rank = rank;
  for (int d = 0; axis && d < rank; d++) m->axis[d] = axis[d];
  r->nmatrix++;
  return m->v;
}

int dg_record_write(FILE *f, const struct dg_record *r, const char *table) {
  if (r->failed) return dg_error_set(DG_EFAIL, "%s: out of memory for the results", r->command);
  dg_tsv_preamble(f, r->command, r->scene);
  for (int i = 0; i < r->nscalar; i++) {
    const struct dg_record_scalar *x = &r->scalar[i];
    if (x->is_text) dg_tsv_scalar_str(f, x->name, x->text);
    else dg_tsv_scalar(f, x->name, x->v);
  }
  const struct dg_record_table *t = dg_record_find(r, table);
  if (t && t->ncol) {
    for (int c = 0; c < t->ncol; c++) fprintf(f, "%s%s", c ? "\t" : "", t->col[c].name);
    fputc('\n', f);
  }
  for (long i = 0; t && i < t->nrow; i++)
    for (int c = 0; c < t->ncol; c++) {
      if (c) fputc('\t', f);
      fprintf(f, t->col[c].format, t->cell[(size_t)i * t->ncol + c]);
      if (c == t->ncol - 1) fputc('\n', f);
    }
  return fflush(f) || ferror(f) ? dg_error_set(DG_EFAIL, "%s: cannot write the table",
                                               r->command)
                                : DG_OK;
}

/* ---- HDF5 ------------------------------------------------------------------------------- */
/* The version of the layout dg_record_h5 writes (docs/outputs.md): raised when it changes. */
#define DG_RECORD_LAYOUT 2

/* Table t as the group t->name: a dataset a column, then each axis a dimension scale (named
 * as its column) of the table's other columns. */
static int h5_table(struct dg_h5 *h, const struct dg_record_table *t) {
  double *v = malloc((t->nrow ? t->nrow : 1) * sizeof *v);
  int *iv = malloc((t->nrow ? t->nrow : 1) * sizeof *iv);
  int st = v && iv ? DG_OK : dg_error_set(DG_EFAIL, "out of memory");
  char name[2 * DG_RECORD_NAME + 2], scale[2 * DG_RECORD_NAME + 2];
  for (int c = 0; c < t->ncol && !st; c++) {
    const struct dg_record_column *col = &t->col[c];
    snprintf(name, sizeof name, "%s/%s", t->name, col->name);
    for (long i = 0; i < t->nrow; i++) v[i] = t->cell[(size_t)i * t->ncol + c];
    if (col->flags & DG_COLUMN_INT) {
      for (long i = 0; i < t->nrow; i++) iv[i] = (int)v[i];
      st = dg_h5_array_int(h, name, 1, (long[]){t->nrow}, iv, col->units ? col->units : "1");
    } else {
      st = dg_h5_array_double(h, name, 1, (long[]){t->nrow}, v, col->units);
    }
    if (!st && col->flags & DG_COLUMN_AXIS) st = dg_h5_scale(h, name, col->name);
  }
  for (int c = 0; c < t->ncol && !st; c++) {
    if (t->col[c].flags & DG_COLUMN_AXIS) continue;
    snprintf(name, sizeof name, "%s/%s", t->name, t->col[c].name);
    for (int a = 0; a < t->ncol && !st; a++)
      if (t->col[a].flags & DG_COLUMN_AXIS) {
        snprintf(scale, sizeof scale, "%s/%s", t->name, t->col[a].name);
        st = dg_h5_attach(h, name, 0, scale);
      }
  }
  free(v), free(iv);
  return st;
}

/* Matrix m as a dataset, each dimension with the axes of its table attached. */
static int h5_matrix(struct dg_h5 *h, const struct dg_record *r, const struct dg_record_matrix *m) {
  int st = dg_h5_array_double(h, m->path, m->rank, m->dim, m->v, m->units);
  char scale[2 * DG_RECORD_NAME + 2];
  for (int d = 0; d < m->rank && !st; d++) {
    const struct dg_record_table *t = m->axis[d] ? dg_record_find(r, m->axis[d]) : NULL;
    if (m->axis[d] && !t)
      return dg_error_set(DG_EFAIL, "%s: no table %s for the axes of %s", r->command,
                          m->axis[d], m->path);
    for (int a = 0; t && a < t->ncol && !st; a++)
      if (t->col[a].flags & DG_COLUMN_AXIS) {
        snprintf(scale, sizeof scale, "%s/%s", t->name, t->col[a].name);
        st = dg_h5_attach(h, m->path, d, scale);
      }
  }
  return st;
}

int dg_record_h5(const char *path, const struct dg_record *r) {
  if (r->failed) return dg_error_set(DG_EFAIL, "%s: out of memory for the results", r->command);
  struct dg_h5 *h;
  int st = dg_h5_open(&h, path, r->command, r->scene);
  if (st) return st;
  st = dg_h5_attr_string(h, "layout", "dustgas record");
  if (!st) st = dg_h5_attr_int(h, "layout_version", DG_RECORD_LAYOUT);
  for (int i = 0; i < r->nscalar && !st; i++) {
    const struct dg_record_scalar *x = &r->scalar[i];
    st = x->is_text ? dg_h5_attr_string(h, x->name, x->text) : dg_h5_attr_double(h, x->name, x->v);
  }
  for (int t = 0; t < r->ntable && !st; t++) st = h5_table(h, &r->table[t]);
  for (int m = 0; m < r->nmatrix && !st; m++) st = h5_matrix(h, r, &r->matrix[m]);
  int st2 = dg_h5_close(h, st == DG_OK);
  return st ? st : st2;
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
