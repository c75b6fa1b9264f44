/* sweep_collect.c: the point files of a work folder gathered into one table, TSV and HDF5
 * (sweep.h). */
#include "sweep.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "record.h"
#include "sweep_priv.h"
#include "version.h"

/* ---- collection ------------------------------------------------------------------------- */
struct point_scalars {
  int n;
  char **name, **value;
  int status;
  /* row = all: the table, split into fields: col[0..ncol), cell[r * ncol + c] for nrow rows,
   * pointing into the copies text[0..nrow] (header first) */
  int ncol;
  long nrow;
  char **col, **cell, **text;
};

static void ps_free(struct point_scalars *p) {
  for (int i = 0; i < p->n; i++) free(p->name[i]), free(p->value[i]);
  free(p->name), free(p->value);
  if (p->text)
    for (long r = 0; r <= p->nrow; r++) free(p->text[r]);
  free(p->text), free(p->col), free(p->cell);
  memset(p, 0, sizeof *p);
}

/* Split s in place at tabs into at most max fields; the number of fields. */
static int split_tabs(char *s, char **field, int max) {
  int n = 0;
  for (char *t = s;; t++) {
    if (n < max) field[n] = t;
    n++;
    if (!(t = strchr(t, '\t'))) break;
    *t = 0;
  }
  return n;
}

/* row = all: copy the header and rows of a point's table into p, split into fields. */
static int ps_add_table(struct point_scalars *p, const struct dg_record_text *t) {
  int nf = 1;
  for (const char *c = t->header; *c; c++) nf += *c == '\t';
  p->text = calloc((size_t)t->nrow + 1, sizeof *p->text);
  p->col = malloc((size_t)nf * sizeof *p->col);
  p->cell = malloc((size_t)(t->nrow * nf + 1) * sizeof *p->cell);
  if (!p->text || !p->col || !p->cell) return -1;
  p->ncol = nf;
  for (long r = 0; r <= t->nrow; r++) {
    if (!(p->text[r] = xstrdup(r ? t->row[r - 1] : t->header))) return -1;
    p->nrow = r; /* ps_free frees text[0..nrow] */
    if (split_tabs(p->text[r], r ? p->cell + (r - 1) * nf : p->col, nf) != nf) return -1;
  }
  return 0;
}

static int ps_add(struct point_scalars *p, const char *name, const char *value) {
  char **nn = realloc(p->name, (size_t)(p->n + 1) * sizeof *nn);
  if (nn) p->name = nn;
  char **nv = realloc(p->value, (size_t)(p->n + 1) * sizeof *nv);
  if (nv) p->value = nv;
  if (!nn || !nv) return -1;
  p->name[p->n] = xstrdup(name);
  p->value[p->n] = xstrdup(value);
  p->n++;
  return 0;
}

/* The columns of one table row as scalars "<prefix><column>". */
static void ps_add_row(struct point_scalars *p, const char *prefix, const char *header,
                       const char *row) {
  char *h0 = xstrdup(header), *r0 = xstrdup(row), *hs = NULL, *rs = NULL;
  char *h = h0 ? strtok_r(h0, "\t", &hs) : NULL, *v = r0 ? strtok_r(r0, "\t", &rs) : NULL;
  for (; h && v; h = strtok_r(NULL, "\t", &hs), v = strtok_r(NULL, "\t", &rs)) {
    char name[256];
    snprintf(name, sizeof name, "%s%s", prefix, h);
    if (ps_add(p, name, v)) break;
  }
  free(h0), free(r0);
}

/* A point file's lines line[0..end) hold the record: the first table, then each further
 * table of the job table after its "# table = NAME" line (dg_sweep_run_point). Parse the
 * record up to the second table's line into t, then (table > 0) put that table's header and
 * rows in t in place of the first's. -1 if the lines are not such a record. */
static int parse_tables(char **line, long end, const struct dg_jobs *j, int table,
                        struct dg_record_text *t) {
  long at[DG_SWEEP_TABLES + 1], i = 0;
  char mark[DG_SWEEP_TABLE_NAME + 16];
  at[0] = -1;
  for (int n = 1; n < j->ntable; n++, i++) { /* the line of each further table, in order */
    snprintf(mark, sizeof mark, "# table = %s", j->tables[n]);
    for (; i < end && strcmp(line[i], mark); i++) {}
    if (i == end) return -1;
    at[n] = i;
  }
  int nt = j->ntable > 1 ? j->ntable : 1;
  at[nt] = end;
  if (dg_record_parse(line, nt > 1 ? at[1] : end, t) != DG_OK) return -1;
  if (!table) return 0;
  long a = at[table] + 1, b = at[table + 1];
  for (long r = a; r < b; r++)
    if (line[r][0] == '#') return dg_record_text_free(t), -1;
  t->header = a < b ? line[a] : NULL;
  t->row = line + a + 1, t->nrow = b - a - 1 > 0 ? b - a - 1 : 0;
  t->first = t->nrow ? t->row[0] : NULL, t->last = t->nrow ? t->row[t->nrow - 1] : NULL;
  return 0;
}

/* A point file: the engine's record (dg_record_write, and the further tables of the job
 * table), then the trailer of dg_sweep_run_point. Its scalars and, with row = first or last,
 * that row of the record's table number `table` of the job table as first_<col> /
 * last_<col>; the status from the trailer. -1 if it cannot be read. */
static int ps_read(struct point_scalars *p, const char *path, const struct dg_jobs *j,
                   int table) {
  const char *row = j->row[0] ? j->row : "none";
  memset(p, 0, sizeof *p);
  FILE *f = fopen(path, "r");
  if (!f) return -1;
  char **line = NULL, *buf = NULL;
  size_t cap = 0;
  long n = 0, ncap = 0;
  ssize_t len;
  int st = 0;
  while ((len = getline(&buf, &cap, f)) >= 0) {
    if (len && buf[len - 1] == '\n') buf[len - 1] = 0;
    if (n == ncap) {
      ncap = ncap ? 2 * ncap : 256;
      char **nl = realloc(line, (size_t)ncap * sizeof *nl);
      if (!nl) { st = -1; break; }
      line = nl;
    }
    if (!(line[n++] = xstrdup(buf))) { st = -1; break; }
  }
  free(buf);
  fclose(f);
  /* the trailer: [point_message,] point_status, point_done */
  long end = n;
  if (!st && end > 0) end--; /* point_done, checked by dg_sweep_point_done */
  if (!st && end > 0 && sscanf(line[end - 1], "# point_status = %d", &p->status) == 1) end--;
  else st = -1;
  if (!st && end > 0 && !strncmp(line[end - 1], "# point_message = ", 18)) end--;
  struct dg_record_text t;
  if (!st && (end == 0 ? dg_record_parse(line, 0, &t) : parse_tables(line, end, j, table, &t)) == 0) {
    for (int i = 0; i < t.nscalar && !st; i++) st = ps_add(p, t.name[i], t.value[i]);
    if (!st && t.first && !strcmp(row, "first")) ps_add_row(p, "first_", t.header, t.first);
    if (!st && t.last && !strcmp(row, "last")) ps_add_row(p, "last_", t.header, t.last);
    if (!st && t.header && !strcmp(row, "all")) st = ps_add_table(p, &t);
    dg_record_text_free(&t);
  } else {
    st = -1;
  }
  for (long i = 0; i < n; i++) free(line[i]);
  free(line);
  if (st) ps_free(p);
  return st;
}

/* A column of text values: numbers (nan and inf allowed) become doubles. */
static int all_numeric(long n, char *const *v, double *out) {
  for (long i = 0; i < n; i++) {
    char *end;
    out[i] = strtod(v[i], &end);
    if (end == v[i] || *end) return 0;
  }
  return 1;
}

/* HDF5 table: /columns/<name> one dataset per column (double where every value is a number,
 * else fixed-length text), attributes program, version, name, engine, manifest,
 * manifest_hash, base_scene (the single-valued keys, a line each). Written
 * to path.tmp.PID and renamed. */
static int write_h5(const char *path, const struct dg_jobs *j, long nrow, int ncol,
                    char **names, char **cells /* [r * ncol + c] */) {
  struct dg_h5 *h;
  int st = dg_h5_open_bare(&h, path);
  if (st) return st;
  if (!st) st = dg_h5_attr_string(h, "name", j->name);
  if (!st) st = dg_h5_attr_string(h, "engine", j->engine);
  if (!st) st = dg_h5_attr_string(h, "manifest", j->manifest);
  if (!st) st = dg_h5_attr_string(h, "manifest_hash", j->hash);
  /* the single-valued keys, one "section.key = value" line each */
  size_t nb = 1;
  for (int b = 0; b < j->nbase; b++) nb += strlen(j->base[b]) + 1;
  char *base = malloc(nb);
  if (!st && !base) st = dg_error_set(DG_EFAIL, "out of memory");
  if (!st) {
    base[0] = 0;
    for (int b = 0; b < j->nbase; b++) strcat(strcat(base, j->base[b]), "\n");
    st = dg_h5_attr_string(h, "base_scene", base);
  }
  free(base);
  double *d = malloc((size_t)(nrow ? nrow : 1) * sizeof *d);
  char **col = malloc((size_t)(nrow ? nrow : 1) * sizeof *col);
  if (!st && (!d || !col)) st = dg_error_set(DG_EFAIL, "out of memory");
  for (int c = 0; c < ncol && !st; c++) {
    char name[512];
    snprintf(name, sizeof name, "columns/%s", names[c]);
    for (long r = 0; r < nrow; r++) col[r] = cells[r * ncol + c];
    st = all_numeric(nrow, col, d) ? dg_h5_column_double(h, name, nrow, d)
                                   : dg_h5_column_string(h, name, nrow, col);
  }
  free(d);
  free(col);
  int st2 = dg_h5_close(h, st == DG_OK);
  return st ? st : st2;
}

/* The collected table's provenance: the sweep, its manifest, the single-valued keys as
 * written, the swept keys, the point counts. */
static void write_header(FILE *f, const struct dg_jobs *j, long failed) {
  dg_tsv_scalar_str(f, "program", "dustgas");
  dg_tsv_scalar_str(f, "version", dg_version);
  dg_tsv_scalar_str(f, "command", "sweep collect");
  dg_tsv_scalar_str(f, "name", j->name);
  dg_tsv_scalar_str(f, "engine", j->engine);
  dg_tsv_scalar_str(f, "manifest", j->manifest);
  dg_tsv_scalar_str(f, "manifest_hash", j->hash);
  for (int b = 0; b < j->nbase; b++) fprintf(f, "# base.%s\n", j->base[b]);
  fprintf(f, "# swept =");
  for (int x = 0; x < j->naxis; x++) fprintf(f, " %s", j->axis[x]);
  fprintf(f, "%s\n", j->naxis ? "" : " none");
  fprintf(f, "# points = %ld\n# failed_points = %ld\n", j->n, failed);
}

/* The collected table of table number `table` of the job table j of dir (0: the first, or
 * the engine's first without [sweep] table) at tsv and h5 (NULL: none). */
static int collect_table(const char *dir, const struct dg_jobs *jobs, int table,
                         const char *tsv, const char *h5) {
  const struct dg_jobs j = *jobs; /* a shallow copy, read only */
  int st = DG_OK;
  struct point_scalars *ps = calloc((size_t)(j.n ? j.n : 1), sizeof *ps);
  if (!ps) return dg_error_set(DG_EFAIL, "out of memory");
  long missing = 0, failed = 0, ref = -1;
  char path[DG_PATH_MAX + 64], first_missing[17] = "";
  for (long p = 0; p < j.n; p++) {
    dg_sweep_point_path(path, sizeof path, dir, j.run_id[p]);
    if (!dg_sweep_point_done(path, j.run_id[p]) || ps_read(&ps[p], path, &j, table)) {
      if (!missing++) snprintf(first_missing, sizeof first_missing, "%s", j.run_id[p]);
      continue;
    }
    if (ps[p].status) failed++;
    else if (ref < 0) ref = p;
  }
  if (missing) {
    st = dg_error_set(DG_EFAIL, "%s: %ld of %ld points not finished (first: %s); run the sweep "
                      "again", dir, missing, j.n, first_missing);
    goto done;
  }
  if (ref < 0) ref = 0;
  /* columns: run_id, the swept keys, the engine's scalars (from a point that succeeded),
   * with row = all the columns of its table, point_status */
  int all = !strcmp(j.row, "all");
  int nsc = j.n ? ps[ref].n : 0, ntc = all && j.n ? ps[ref].ncol : 0;
  int nfix = 1 + j.naxis + nsc, ncol = nfix + ntc + 1;
  long nrow = 0; /* rows of the collected table: a point's rows (row = all), or one */
  for (long p = 0; p < j.n; p++) nrow += ntc && !ps[p].status && ps[p].nrow ? ps[p].nrow : 1;
  char **names = malloc((size_t)ncol * sizeof *names);
  char **cells = malloc((size_t)(ncol * nrow + 1) * sizeof *cells);
  char (*status)[12] = malloc((size_t)(j.n + 1) * sizeof *status);
  int *map = malloc((size_t)(ntc + 1) * sizeof *map);
  if (!names || !cells || !status || !map) {
    free(names), free(cells), free(status), free(map);
    st = dg_error_set(DG_EFAIL, "out of memory");
    goto done;
  }
  int c = 0;
  names[c++] = "run_id";
  for (int a = 0; a < j.naxis; a++) names[c++] = j.axis[a];
  for (int s = 0; s < nsc; s++) names[c++] = ps[ref].name[s];
  for (int t = 0; t < ntc; t++) {
    for (int s = 0; s < nsc; s++)
      if (!strcmp(ps[ref].col[t], ps[ref].name[s])) {
        st = dg_error_set(DG_EFAIL, "%s: '%s' is both a scalar and a column of the table: "
                          "row = all cannot put both in one table", dir, ps[ref].name[s]);
        free(names), free(cells), free(status), free(map);
        goto done;
      }
    names[c++] = ps[ref].col[t];
  }
  names[c++] = "point_status";
  static char nan_text[] = "nan";
  char **row = cells;
  for (long p = 0; p < j.n; p++, row += ncol) {
    c = 0;
    row[c++] = j.run_id[p];
    for (int a = 0; a < j.naxis; a++) row[c++] = j.values[p * j.naxis + a];
    for (int s = 0; s < nsc; s++) {
      /* the same engine writes the same names in the same order: try that place first */
      const char *name = ps[ref].name[s];
      char *v = nan_text;
      if (s < ps[p].n && !strcmp(ps[p].name[s], name)) v = ps[p].value[s];
      else
        for (int q = 0; q < ps[p].n; q++)
          if (!strcmp(ps[p].name[q], name)) { v = ps[p].value[q]; break; }
      row[c++] = ps[p].status ? nan_text : v;
    }
    snprintf(status[p], sizeof status[p], "%d", ps[p].status);
    row[ncol - 1] = status[p];
    if (!ntc) continue;
    /* the table's columns by name (the same order but for another engine version) */
    for (int t = 0; t < ntc; t++) {
      map[t] = -1;
      for (int q = 0; q < ps[p].ncol && map[t] < 0; q++)
        if (!strcmp(ps[p].col[(t + q) % ps[p].ncol], ps[ref].col[t])) map[t] = (t + q) % ps[p].ncol;
    }
    long nr = !ps[p].status && ps[p].nrow ? ps[p].nrow : 1;
    for (long r = 0; r < nr; r++) {
      if (r) memcpy(row + ncol, row, (size_t)ncol * sizeof *row), row += ncol;
      for (int t = 0; t < ntc; t++)
        row[nfix + t] = ps[p].status || !ps[p].nrow || map[t] < 0
                            ? nan_text : ps[p].cell[r * ps[p].ncol + map[t]];
    }
  }

  struct dg_atomic a;
  if ((st = dg_atomic_open(&a, tsv))) goto free_table;
  write_header(a.f, &j, failed);
  if (all) fprintf(a.f, "# rows = %ld\n", nrow);
  for (c = 0; c < ncol; c++) fprintf(a.f, "%s%s", c ? "\t" : "", names[c]);
  fputc('\n', a.f);
  for (long r = 0; r < nrow; r++)
    for (c = 0; c < ncol; c++)
      fprintf(a.f, "%s%s", cells[r * ncol + c], c == ncol - 1 ? "\n" : "\t");
  if ((st = dg_atomic_commit(&a))) goto free_table;
  if (h5) st = write_h5(h5, &j, nrow, ncol, names, cells);
free_table:
  free(names), free(cells), free(status), free(map);
done:
  for (long p = 0; p < j.n; p++) ps_free(&ps[p]);
  free(ps);
  return st;
}

/* path with its suffix `ext` (".tsv") replaced by ".<table><ext>" (no such suffix: added) */
static void table_path(char *buf, size_t n, const char *path, const char *table, const char *ext) {
  size_t len = strlen(path), e = strlen(ext);
  if (len >= e && !strcmp(path + len - e, ext)) len -= e;
  snprintf(buf, n, "%.*s.%s%s", (int)len, path, table, ext);
}

int dg_sweep_collect(const char *dir, const char *tsv, const char *h5) {
  struct dg_jobs j;
  int st = dg_jobs_read(&j, dir);
  if (st) return st;
  /* the first table at tsv and h5, each further one at <tsv>.<table>.tsv and .h5 */
  char t2[DG_PATH_MAX + DG_SWEEP_TABLE_NAME + 8], h2[DG_PATH_MAX + DG_SWEEP_TABLE_NAME + 8];
  st = collect_table(dir, &j, 0, tsv, h5);
  for (int t = 1; t < j.ntable && !st; t++) {
    table_path(t2, sizeof t2, tsv, j.tables[t], ".tsv");
    if (h5) table_path(h2, sizeof h2, h5, j.tables[t], ".h5");
    st = collect_table(dir, &j, t, t2, h5 ? h2 : NULL);
  }
  dg_jobs_free(&j);
  return st;
}
