/* sweep_jobs.c: a manifest expanded into its work folder (base.ini, the immutable job table
 * jobs.tsv), the job table read back, and one point run into its point file (sweep.h). */
#include "sweep.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "engine.h"
#include "sweep_priv.h"

/* ---- expansion -------------------------------------------------------------------------- */
static int mkdir_p(const char *dir) {
  char tmp[DG_PATH_MAX + 64];
  if (strlen(dir) >= sizeof tmp) return errno = ENAMETOOLONG, -1;
  memcpy(tmp, dir, strlen(dir) + 1);
  for (char *p = tmp + 1; *p; p++)
    if (*p == '/') {
      *p = 0;
      if (mkdir(tmp, 0777) && errno != EEXIST) return -1;
      *p = '/';
    }
  return mkdir(tmp, 0777) && errno != EEXIST ? -1 : 0;
}

/* The layout of jobs.tsv: raised when its header changes, so that an older job table is
 * written again (its run ids, and so the finished points, stay). */
#define JOBS_LAYOUT 2

/* The manifest hash recorded in an existing jobs.tsv, or ""; *layout its layout (1 when the
 * file names none) */
static void jobs_hash(const char *path, char hash[17], int *layout) {
  hash[0] = 0, *layout = 1;
  FILE *f = fopen(path, "r");
  if (!f) return;
  char line[512];
  while (fgets(line, sizeof line, f) && line[0] == '#')
    if (sscanf(line, "# jobs_layout = %d", layout) != 1 &&
        sscanf(line, "# manifest_hash = %16s", hash) == 1)
      break;
  fclose(f);
}

/* A scene resolves mixture.list relative to the scene file; base.ini lives in the work
 * folder, so a relative list path of the manifest is made absolute from the manifest's
 * folder. (The run id keeps the value as written.) */
static const char *resolved(const struct dg_manifest *m, const char *key, const char *v,
                            char *buf, size_t n) {
  if (strcmp(key, "mixture.list") || v[0] == '/' || !v[0]) return v;
  char mdir[DG_PATH_MAX];
  snprintf(mdir, sizeof mdir, "%s", m->path);
  char *slash = strrchr(mdir, '/');
  if (slash) *slash = 0;
  else strcpy(mdir, ".");
  char *abs = realpath(mdir, NULL);
  if (!abs) return v;
  snprintf(buf, n, "%s/%s", abs, v);
  free(abs);
  return buf;
}

int dg_sweep_expand(const struct dg_manifest *m, const char *dir) {
  char rbuf[2 * DG_PATH_MAX];
  char path[DG_PATH_MAX + 64], hash[17], have[17];
  snprintf(hash, sizeof hash, "%016llx", m->hash);
  snprintf(path, sizeof path, "%s/points", dir);
  if (mkdir_p(path))
    return dg_error_set(DG_EFAIL, "%s: cannot create: %s", path, strerror(errno));

  struct dg_atomic a;
  snprintf(path, sizeof path, "%s/base.ini", dir);
  if (dg_atomic_open(&a, path)) return DG_EFAIL;
  fprintf(a.f, "; written by dustgas sweep from %s: the keys with one value\n", m->path);
  const char *last = "";
  size_t lastlen = 0;
  for (int i = 0; i < m->nkeys; i++) {
    if (m->keys[i].n != 1) continue;
    const char *k = m->keys[i].key, *d = strchr(k, '.');
    if (strlen(last) == 0 || lastlen != (size_t)(d - k) || strncmp(last, k, lastlen)) {
      fprintf(a.f, "[%.*s]\n", (int)(d - k), k);
      last = k;
      lastlen = (size_t)(d - k);
    }
    fprintf(a.f, "%s = %s\n", d + 1, resolved(m, k, m->keys[i].value[0], rbuf, sizeof rbuf));
  }
  if (dg_atomic_commit(&a)) return DG_EFAIL;

  snprintf(path, sizeof path, "%s/jobs.tsv", dir);
  int layout;
  jobs_hash(path, have, &layout);
  if (!strcmp(have, hash) && layout == JOBS_LAYOUT) return DG_OK; /* the job table is immutable */
  if (!strcmp(have, hash))
    fprintf(stderr, "dustgas sweep: %s: a job table of an older layout: written again (the "
            "run ids and finished points stay)\n", path);
  else if (have[0])
    fprintf(stderr, "dustgas sweep: %s changed: new job table %s (finished points with the "
            "same run id are kept)\n", m->path, path);
  if (dg_atomic_open(&a, path)) return DG_EFAIL;
  FILE *f = a.f;
  long nbatch = (m->npoints + m->batch - 1) / m->batch;
  dg_tsv_scalar_str(f, "program", "dustgas");
  dg_tsv_scalar_str(f, "version", dg_version);
  fprintf(f, "# jobs_layout = %d\n", JOBS_LAYOUT);
  dg_tsv_scalar_str(f, "manifest", m->path);
  dg_tsv_scalar_str(f, "manifest_hash", hash);
  dg_tsv_scalar_str(f, "name", m->name);
  dg_tsv_scalar_str(f, "engine", m->engine);
  dg_tsv_scalar_str(f, "row", m->row);
  if (m->table[0]) dg_tsv_scalar_str(f, "table", m->table);
  for (int i = 0; i < m->nkeys; i++)
    if (m->keys[i].n == 1) fprintf(f, "# base.%s = %s\n", m->keys[i].key, m->keys[i].value[0]);
  fprintf(f, "# points = %ld\n# batches = %ld\n# batch_size = %d\n", m->npoints, nbatch,
          m->batch);
  fprintf(f, "run_id\tindex\tbatch");
  for (int i = 0; i < m->nkeys; i++)
    if (m->keys[i].n > 1) fprintf(f, "\t%s", m->keys[i].key);
  fprintf(f, "\n");
  int *choice = malloc((size_t)m->nkeys * sizeof *choice);
  char (*ids)[17] = malloc((size_t)m->npoints * sizeof *ids);
  if (!choice || !ids) {
    free(choice), free(ids);
    dg_atomic_abort(&a);
    return dg_error_set(DG_EFAIL, "out of memory");
  }
  for (long p = 0; p < m->npoints; p++) {
    dg_manifest_choice(m, p, choice);
    if (dg_manifest_run_id(m, p, ids[p])) {
      free(choice), free(ids);
      dg_atomic_abort(&a);
      return DG_EFAIL;
    }
    fprintf(f, "%s\t%ld\t%ld", ids[p], p, p / m->batch);
    for (int i = 0; i < m->nkeys; i++)
      if (m->keys[i].n > 1)
        fprintf(f, "\t%s", resolved(m, m->keys[i].key, m->keys[i].value[choice[i]], rbuf, sizeof rbuf));
    fprintf(f, "\n");
  }
  free(choice);
  /* distinct points have distinct ids unless the 64-bit hash collides: check */
  qsort(ids, (size_t)m->npoints, sizeof *ids, (int (*)(const void *, const void *))strcmp);
  for (long p = 1; p < m->npoints; p++)
    if (!strcmp(ids[p], ids[p - 1])) {
      dg_error_set(DG_EFAIL, "%s: two points share run id %s", m->path, ids[p]);
      free(ids);
      dg_atomic_abort(&a);
      return DG_EFAIL;
    }
  free(ids);
  return dg_atomic_commit(&a) ? DG_EFAIL : DG_OK;
}

/* ---- the job table read back ------------------------------------------------------------ */
void dg_jobs_free(struct dg_jobs *j) {
  for (int b = 0; b < j->nbase; b++) free(j->base[b]);
  free(j->base);
  for (int a = 0; a < j->naxis; a++) free(j->axis[a]);
  free(j->axis);
  if (j->values)
    for (long i = 0; i < j->n * j->naxis; i++) free(j->values[i]);
  free(j->values);
  free(j->run_id);
  free(j->batch);
  memset(j, 0, sizeof *j);
}

int dg_jobs_read(struct dg_jobs *j, const char *dir) {
  memset(j, 0, sizeof *j);
  char path[DG_PATH_MAX + 16];
  snprintf(path, sizeof path, "%s/jobs.tsv", dir);
  FILE *f = fopen(path, "r");
  if (!f) return dg_error_set(DG_EINPUT, "%s: cannot open: %s (run 'dustgas sweep expand' "
                              "first)", path, strerror(errno));
  static char line[1 << 16];
  long n = -1, cap = 0, row = 0;
  int header = 0, st = DG_OK, lineno = 0;
  while (fgets(line, sizeof line, f)) {
    lineno++;
    line[strcspn(line, "\n")] = 0;
    if (line[0] == '#') {
      sscanf(line, "# points = %ld", &n);
      sscanf(line, "# batches = %d", &j->nbatch);
      sscanf(line, "# name = %127s", j->name);
      sscanf(line, "# engine = %15s", j->engine);
      sscanf(line, "# row = %7s", j->row);
      if (!strncmp(line, "# table = ", 10)) {
        size_t n = strnlen(line + 10, sizeof j->table - 1);
        memcpy(j->table, line + 10, n), j->table[n] = 0;
        j->ntable = table_names(j->table, j->tables);
      }
      sscanf(line, "# manifest_hash = %16s", j->hash);
      if (!strncmp(line, "# manifest = ", 13)) { /* written from a path of < DG_PATH_MAX */
        size_t n = strnlen(line + 13, sizeof j->manifest - 1);
        memcpy(j->manifest, line + 13, n), j->manifest[n] = 0;
      }
      if (!strncmp(line, "# base.", 7)) {
        char **nb = realloc(j->base, (size_t)(j->nbase + 1) * sizeof *nb);
        if (!nb || !(nb[j->nbase] = xstrdup(line + 7))) {
          if (nb) j->base = nb;
          st = dg_error_set(DG_EFAIL, "out of memory");
          break;
        }
        j->base = nb, j->nbase++;
      }
      continue;
    }
    char *save = NULL, *tok;
    if (!header) {
      header = 1;
      int c = 0;
      for (tok = strtok_r(line, "\t", &save); tok; tok = strtok_r(NULL, "\t", &save), c++) {
        if (c < 3) continue;
        char **na = realloc(j->axis, (size_t)(j->naxis + 1) * sizeof *na);
        if (!na) { st = DG_EFAIL; break; }
        j->axis = na;
        j->axis[j->naxis++] = xstrdup(tok);
      }
      if (n < 0) { st = dg_error_set(DG_EFAIL, "%s: no '# points' line", path); break; }
      cap = n;
      j->run_id = malloc((size_t)(cap ? cap : 1) * sizeof *j->run_id);
      j->batch = malloc((size_t)(cap ? cap : 1) * sizeof *j->batch);
      j->values = calloc((size_t)(cap * j->naxis + 1), sizeof *j->values);
      if (!j->run_id || !j->batch || !j->values) { st = dg_error_set(DG_EFAIL, "out of memory"); break; }
      continue;
    }
    if (row >= cap) { st = dg_error_set(DG_EFAIL, "%s:%d: more rows than points", path, lineno); break; }
    int c = 0;
    for (tok = strtok_r(line, "\t", &save); tok; tok = strtok_r(NULL, "\t", &save), c++) {
      if (c == 0) snprintf(j->run_id[row], 17, "%s", tok);
      else if (c == 2) j->batch[row] = atoi(tok);
      else if (c >= 3 && c - 3 < j->naxis) j->values[row * j->naxis + c - 3] = xstrdup(tok);
    }
    if (c != 3 + j->naxis) { st = dg_error_set(DG_EFAIL, "%s:%d: %d columns, expected %d", path, lineno, c, 3 + j->naxis); break; }
    row++;
  }
  fclose(f);
  if (!st && row != n) st = dg_error_set(DG_EFAIL, "%s: %ld rows, expected %ld (truncated job table)", path, row, n);
  j->n = row;
  if (st) dg_jobs_free(j);
  return st;
}

void dg_sweep_point_path(char *buf, size_t n, const char *dir, const char *run_id) {
  snprintf(buf, n, "%s/points/%s.tsv", dir, run_id);
}

int dg_sweep_point_done(const char *path, const char *run_id) {
  FILE *f = fopen(path, "rb");
  if (!f) return 0;
  char want[64], tail[64];
  int n = snprintf(want, sizeof want, "# point_done = %s\n", run_id);
  int ok = 0;
  if (fseek(f, -n, SEEK_END) == 0 && fread(tail, 1, (size_t)n, f) == (size_t)n)
    ok = !memcmp(tail, want, (size_t)n);
  fclose(f);
  return ok;
}

/* ---- running a point -------------------------------------------------------------------- */
/* The record as a point file holds it: dg_record_write with the first table of j->table
 * (none given: the engine's first), then each further one after a line "# table = NAME", its
 * header and rows as dg_record_write writes them (a table the record lacks: the line alone). */
static int write_tables(FILE *f, const struct dg_record *rec, const struct dg_jobs *j) {
  int st = dg_record_write(f, rec, j->ntable ? j->tables[0] : NULL);
  for (int n = 1; n < j->ntable && !st; n++) {
    fprintf(f, "# table = %s\n", j->tables[n]);
    const struct dg_record_table *t = dg_record_find(rec, j->tables[n]);
    for (int c = 0; t && c < t->ncol; c++)
      fprintf(f, "%s%s", t->col[c].name, c == t->ncol - 1 ? "\n" : "\t");
    for (long i = 0; t && i < t->nrow; i++)
      for (int c = 0; c < t->ncol; c++) {
        fprintf(f, t->col[c].format, t->cell[(size_t)i * t->ncol + c]);
        fputc(c == t->ncol - 1 ? '\n' : '\t', f);
      }
  }
  if (!st && (fflush(f) || ferror(f)))
    st = dg_error_set(DG_EFAIL, "%s: cannot write the tables", rec->command);
  return st;
}

int dg_sweep_run_point(const struct dg_engine *e, const char *dir, const struct dg_jobs *j,
                       long p) {
  char base[DG_PATH_MAX + 16], final[DG_PATH_MAX + 64];
  snprintf(base, sizeof base, "%s/base.ini", dir);
  dg_sweep_point_path(final, sizeof final, dir, j->run_id[p]);
  char **ov = calloc((size_t)j->naxis + 1, sizeof *ov);
  struct dg_scene *s = malloc(sizeof *s);
  int st = !ov || !s ? dg_error_set(DG_EFAIL, "out of memory") : DG_OK;
  for (int a = 0; !st && a < j->naxis; a++) {
    const char *v = j->values[p * j->naxis + a];
    if (!(ov[a] = malloc(strlen(j->axis[a]) + strlen(v) + 2)))
      st = dg_error_set(DG_EFAIL, "out of memory");
    else sprintf(ov[a], "%s=%s", j->axis[a], v);
  }
  if (st) goto done;
  /* the engine's status and message go into the point file, which is complete or absent */
  struct dg_record rec;
  dg_record_init(&rec, e->name, s);
  int rc = dg_scene_load(s, base, j->naxis, ov);
  if (!rc) rc = e->require(s);
  struct dg_engine_io io = {NULL, NULL, j->table[0] != 0}; /* quiet; a table beyond the first */
  if (!rc) rc = e->run(s, &rec, &io);
  char msg[512];
  snprintf(msg, sizeof msg, "%s", rc ? dg_error_message() : rec.note);
  /* temporary name and rename, without the fsync of dg_atomic_commit: a point file lost in
   * a crash lacks its trailer and is run again, and thousands of fsyncs would triple the
   * time of a sweep of quick points */
  char tmp[DG_PATH_MAX + 96];
  snprintf(tmp, sizeof tmp, "%s.tmp.%ld", final, (long)getpid());
  FILE *f = fopen(tmp, "w");
  if (!f) st = dg_error_set(DG_EFAIL, "%s: cannot write: %s", tmp, strerror(errno));
  else {
    /* an I/O error shows at the close; an incomplete record fails the point */
    if (rec.nscalar && write_tables(f, &rec, j) && !rc)
      rc = DG_EFAIL, snprintf(msg, sizeof msg, "%s", dg_error_message());
    if (msg[0]) fprintf(f, "# point_message = %s\n", msg);
    fprintf(f, "# point_status = %d\n# point_done = %s\n", rc, j->run_id[p]);
    if (ferror(f) | fclose(f)) st = dg_error_set(DG_EFAIL, "%s: write failed", tmp);
    if (!st && rename(tmp, final)) st = dg_error_set(DG_EFAIL, "%s: %s", final, strerror(errno));
    if (st) remove(tmp);
  }
  dg_record_free(&rec);
  if (msg[0]) fprintf(stderr, "dustgas %s: %s\n", e->name, msg);
done:
  if (ov)
    for (int a = 0; a < j->naxis; a++) free(ov[a]);
  free(ov);
  free(s);
  return st;
}
