/* test_engine.c: the engine table, the result record (written, then read back exactly), and
 * the scene's report of which key failed (what sweep validation blames a manifest line by).
 * Exact comparisons only: a record must read back as the very text it was written as. */
#include <hdf5.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "check.h"
#include "commands.h"
#include "engine.h"

static void test_table(void) {
  int found = 1;
  for (const struct dg_engine *e = dg_engines; e->name; e++)
    found &= dg_engine_find(e->name) == e && e->require && e->run && e->sections;
  CHECK(found && !dg_engine_find("estimat") && !dg_engine_find(""),
        "every engine is found by its name, and no other name",
        "names '%s'", dg_engine_names(" "));
  CHECK(!strcmp(dg_engine_names("|"), "estimate|steady|evolve|dsmc"), "the engine names",
        "'%s'", dg_engine_names("|"));
}

/* Read the lines of f (newlines removed) into line[], at most 64. */
static long read_lines(FILE *f, char line[][256]) {
  long n = 0;
  rewind(f);
  while (n < 64 && fgets(line[n], 256, f)) line[n][strcspn(line[n], "\n")] = 0, n++;
  return n;
}

static void test_record(void) {
  struct dg_scene s;
  memset(&s, 0, sizeof s);
  strcpy(s.path, "x.ini");
  struct dg_record r;
  dg_record_init(&r, "steady", &s);
  const double v[] = {0.1, 1e300, NAN, -2.5e-310};
  dg_record_num(&r, "a", v[0]);
  dg_record_num(&r, "big_K", v[1]);
  dg_record_num(&r, "none", v[2]);
  dg_record_text(&r, "word", "exact");
  dg_record_num(&r, "tiny_s", v[3]);
  dg_record_table(&r, "first");
  dg_record_column(&r, "k", "%.17g", 0);
  dg_record_column(&r, "T_k_err", "%.3g", 3);
  dg_record_row(&r, (double[]){1, 0.123456});
  dg_record_row(&r, (double[]){2, NAN});
  dg_record_row(&r, (double[]){3, 1e-7});
  dg_record_table(&r, "second"); /* not written: the writer takes the first */
  dg_record_column(&r, "x", "%.17g", 0);
  dg_record_row(&r, (double[]){9});
  FILE *f = tmpfile();
  int st = dg_record_write(f, &r, NULL);
  char line[64][256], *lp[64];
  long n = read_lines(f, line);
  fclose(f);
  int preamble = !strcmp(line[0], "# program = dustgas") && !strcmp(line[3], "# scene = x.ini") &&
                 !strcmp(line[4], "# overrides = none");
  char copy[64][256];
  memcpy(copy, line, sizeof copy); /* dg_record_parse splits the lines in place */
  for (long i = 0; i < n; i++) lp[i] = line[i];
  struct dg_record_text t;
  int pt = dg_record_parse(lp, n, &t);
  int ok = !st && !pt && t.nscalar == 5 && !strcmp(t.name[3], "word") &&
           !strcmp(t.value[3], "exact") && !strcmp(t.value[2], "nan");
  for (int i = 0; ok && i < 5; i++) {
    if (i == 3) continue;
    char want[64];
    snprintf(want, sizeof want, "%.17g", v[i == 4 ? 3 : i]);
    ok = !strcmp(t.value[i], want) && (isnan(v[i == 4 ? 3 : i]) ||
                                       strtod(t.value[i], NULL) == v[i == 4 ? 3 : i]);
  }
  CHECK(ok, "record scalars read back as written, numbers to the last bit",
        "write %d parse %d, %d scalars, a = %s", st, pt, t.nscalar, t.nscalar ? t.value[0] : "");
  CHECK(!pt && !strcmp(t.header, "k\tT_k_err") && !strcmp(t.first, "1\t0.123") &&
            !strcmp(t.last, "3\t1e-07") && preamble && n == 5 + 5 + 1 + 3,
        "record table: header, first and last rows in their formats",
        "header '%s' first '%s' last '%s', %ld lines", pt ? "" : t.header,
        pt ? "" : t.first, pt ? "" : t.last, n);
  if (!pt) dg_record_text_free(&t);
  /* not a record: no preamble, or a scalar after the table */
  char b_line[] = "# b = 1", late[] = "# late = 1", *bad1[] = {b_line};
  int b1 = dg_record_parse(bad1, 1, &t);
  for (long i = 0; i < n; i++) lp[i] = copy[i];
  lp[n] = late;
  int b2 = dg_record_parse(lp, n + 1, &t);
  int b0 = dg_record_parse(lp, 0, &t);
  CHECK(b1 == DG_EINPUT && b2 == DG_EINPUT && b0 == DG_OK && t.nscalar == 0 && !t.header,
        "not a record: refused; no lines: the empty record of a failed run", "%d %d %d", b1,
        b2, b0);
  dg_record_free(&r);
}

static void test_scene_failure(void) {
  char path[] = "/tmp/dg_test_engine_XXXXXX";
  int fd = mkstemp(path);
  const char text[] = "[mixture]\nkmax = 3\n[gas]\nT_g = 1\n[collisions]\nepsilon = 0.5\n";
  if (write(fd, text, sizeof text - 1) != (ssize_t)(sizeof text - 1)) return;
  close(fd);
  static struct dg_scene s;
  int st = dg_scene_load(&s, path, 0, NULL);
  const char *reason = NULL, *key;
  int a = dg_scene_set(&s, "gas.T_g", "-1");
  key = dg_scene_failed_key(&reason);
  CHECK(!st && a == DG_EINPUT && key && !strcmp(key, "gas.T_g") && strstr(reason, "range") &&
            !strncmp(dg_error_message(), "command line: gas.T_g: ", 23),
        "a bad value: the setter names the key and the reason", "%s | %s",
        dg_error_message(), key ? reason : "(no key)");
  int b = dg_scene_set(&s, "gas.nope", "1");
  key = dg_scene_failed_key(&reason);
  CHECK(b == DG_EINPUT && key && !strcmp(key, "gas.nope") && !strcmp(reason, "unknown key"),
        "an unknown key: named", "%s", dg_error_message());
  int c = dg_scene_require(&s, "dsmc.N1");
  key = dg_scene_failed_key(&reason);
  CHECK(c == DG_EINPUT && key && !strcmp(key, "dsmc.N1") && strstr(reason, "required"),
        "a required key: named", "%s", dg_error_message());
  dg_error_set(DG_EFAIL, "dsmc.N1: another kind of failure");
  CHECK(dg_scene_failed_key(NULL) == NULL, "an error that is not a scene's names no key",
        "%s", dg_error_message());
  char *ov[] = {"dsmc.t_end=2", "dsmc.transient=3"};
  int d = dg_scene_load(&s, path, 2, ov);
  key = dg_scene_failed_key(&reason);
  CHECK(d == DG_EINPUT && key && !strcmp(key, "dsmc.transient"),
        "a rule of several keys: the key it is about", "%s", dg_error_message());
  unlink(path);
}

/* A scene from text (a temporary file, removed). */
static int scene_text(struct dg_scene *s, const char *text) {
  char path[] = "/tmp/dg_test_engine_XXXXXX";
  int fd = mkstemp(path);
  ssize_t n = (ssize_t)strlen(text);
  int st = fd >= 0 && write(fd, text, (size_t)n) == n ? DG_OK : DG_EFAIL;
  if (fd >= 0) close(fd);
  if (!st) st = dg_scene_load(s, path, 0, NULL);
  unlink(path);
  return st;
}

/* engine.row_all says whether a sweep can collect every row: true only if no column of the
 * engine's first table or of the tables a sweep can name (engine.tables, each of which the
 * whole record has) is named as one of its scalars. Each engine once on a small disk scene
 * (the record with the most columns: SI units, sticking per bin; estimate: one grain size). */
static const char bins[] = "[mixture]\ndistribution = size_power\nsigma_min_m = 1e-8\n"
                           "sigma_max_m = 1e-6\nbins = 3\n[disk]\nT_g_K = 100\n"
                           "n_g_m3 = 1e14\n[collisions]\nepsilon = 0.5\n[evolve]\n"
                           "t_end = 1e3\nsamples = 3\n[dsmc]\nN1 = 300\nt_end = 1e5\n"
                           "samples = 3\nthreads = 1\n";
static const char one[] = "[disk]\nT_g_K = 100\nn_g_m3 = 1e14\nsigma_m = 1e-6\n"
                          "[collisions]\nepsilon = 0.5\n";
static void test_row_all(void) {
  for (const struct dg_engine *e = dg_engines; e->name; e++) {
    static struct dg_scene s;
    int st = scene_text(&s, strcmp(e->name, "estimate") ? bins : one);
    struct dg_record r;
    dg_record_init(&r, e->name, &s);
    if (!st) st = e->require(&s);
    struct dg_engine_io whole = {NULL, NULL, 1};
    if (!st) st = e->run(&s, &r, &whole);
    int clash = 0, listed = 0, ncol = r.ntable ? r.table[0].ncol : 0;
    for (int t = 0; t < r.ntable; t++) {
      const struct dg_record_table *x = &r.table[t];
      if (t && !dg_engine_table(e, x->name)) continue;
      listed += t > 0;
      for (int c = 0; c < x->ncol; c++)
        for (int k = 0; k < r.nscalar; k++) clash |= !strcmp(x->col[c].name, r.scalar[k].name);
    }
    int want = 0; /* the words of e->tables */
    for (const char *p = e->tables; *p; p++) want += p[0] != ' ' && (p == e->tables || p[-1] == ' ');
    char label[192];
    snprintf(label, sizeof label, "%s: row_all = %d matches its record", e->name, e->row_all);
    CHECK(!st && ncol > 0 && clash == !e->row_all && listed == want, label,
          "run %d (%s), %d columns, clash %d, %d of the %d tables listed", st,
          st ? dg_error_message() : "ok", ncol, clash, listed, want);
    snprintf(label, sizeof label, "%s: its first table '%s' is in engine.first", e->name,
             r.ntable ? r.table[0].name : "");
    CHECK(r.ntable && dg_word_in(e->first, r.table[0].name), label, "engine.first = '%s'",
          e->first);
    dg_record_free(&r);
  }
}

/* The first line of `path` that starts with `prefix` (newline removed) into buf, or "". */
static const char *line_of(const char *path, const char *prefix, char *buf, size_t n) {
  FILE *f = fopen(path, "r");
  buf[0] = 0;
  while (f && fgets(buf, (int)n, f))
    if (!strncmp(buf, prefix, strlen(prefix))) break;
    else buf[0] = 0;
  if (f) fclose(f);
  buf[strcspn(buf, "\n")] = 0;
  return buf;
}

/* The dataset at `path` of file f as n doubles into v (ints converted), with a units
 * attribute; its rank and dims. 0 on success. */
static int h5_doubles(hid_t f, const char *path, double *v, size_t n, int *rank, hsize_t *dim) {
  hid_t d = H5Lexists(f, path, H5P_DEFAULT) > 0 ? H5Dopen2(f, path, H5P_DEFAULT) : -1;
  if (d < 0) return -1;
  hid_t sp = H5Dget_space(d);
  *rank = H5Sget_simple_extent_ndims(sp);
  int bad = *rank < 1 || *rank > 3 || H5Sget_simple_extent_dims(sp, dim, NULL) < 0;
  size_t m = 1;
  for (int j = 0; !bad && j < *rank; j++) m *= dim[j];
  bad |= m != n || H5Aexists(d, "units") <= 0;
  if (!bad) bad = H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v) < 0;
  H5Sclose(sp), H5Dclose(d);
  return bad;
}

static int same(double a, double b) { return a == b || (isnan(a) && isnan(b)); }

/* The HDF5 file of -o holds the whole record r: every column of every table at
 * <table>/<column> (ints as their values) and every matrix at its path, value for value and
 * each with its units; the layout attributes at the root. Returns the first path that does not
 * match ("" if all do) in bad. */
static void h5_holds(const char *path, const struct dg_record *r, char *bad, size_t nb) {
  hid_t f = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
  snprintf(bad, nb, "%s", f < 0 ? "(no file)" : H5Aexists(f, "layout_version") > 0 ? "" : "/layout_version");
  for (int t = 0; f >= 0 && !bad[0] && t < r->ntable; t++) {
    const struct dg_record_table *x = &r->table[t];
    double *v = malloc((x->nrow ? x->nrow : 1) * sizeof *v);
    for (int c = 0; v && !bad[0] && c < x->ncol; c++) {
      char p[160];
      int rank, ok;
      hsize_t dim[3];
      snprintf(p, sizeof p, "%s/%s", x->name, x->col[c].name);
      ok = !h5_doubles(f, p, v, (size_t)x->nrow, &rank, dim) && rank == 1;
      for (long i = 0; ok && i < x->nrow; i++) ok = same(v[i], x->cell[(size_t)i * x->ncol + c]);
      if (!ok) snprintf(bad, nb, "%s", p);
    }
    free(v);
  }
  for (int m = 0; f >= 0 && !bad[0] && m < r->nmatrix; m++) {
    const struct dg_record_matrix *x = &r->matrix[m];
    size_t n = 1;
    for (int j = 0; j < x->rank; j++) n *= (size_t)x->dim[j];
    double *v = malloc((n ? n : 1) * sizeof *v);
    int rank, ok;
    hsize_t dim[3];
    ok = v && !h5_doubles(f, x->path, v, n, &rank, dim) && rank == x->rank;
    for (size_t i = 0; ok && i < n; i++) ok = same(v[i], x->v[i]);
    if (!ok) snprintf(bad, nb, "%s", x->path);
    free(v);
  }
  if (f >= 0) H5Fclose(f);
}

/* Every engine is wired to its subcommand: a summary for dustgas --help, a command with help,
 * options and message prefixes, and the driver (dg_command_run, what main calls for an
 * engine's name) runs it on a scene: exit 0, the record on stdout (its command, the table
 * header of the engine's own run), and for a command with -o the file, an HDF5 file. */
static void test_commands(void) {
  for (const struct dg_engine *e = dg_engines; e->name; e++) {
    const struct dg_command *c = e->command;
    int hooks = e->summary && c && c->help && c->options && c->prefix && c->out_prefix;
    int has_o = 0; /* the command takes -o FILE */
    for (int k = 0; hooks && c->options[k]; k++) has_o |= !strncmp(c->options[k], "-o ", 3);
    char scene[] = "/tmp/dg_test_engine_XXXXXX", out[] = "/tmp/dg_test_engine_XXXXXX";
    char h5[64], stdout_path[80];
    int fd = mkstemp(scene), fo = mkstemp(out);
    const char *text = strcmp(e->name, "estimate") ? bins : one;
    ssize_t n = (ssize_t)strlen(text);
    int ok = fd >= 0 && fo >= 0 && write(fd, text, (size_t)n) == n;
    if (fd >= 0) close(fd);
    snprintf(h5, sizeof h5, "%s.h5", out);
    snprintf(stdout_path, sizeof stdout_path, "%s", out);
    /* stdout into the file `out` for the run */
    fflush(stdout);
    int saved = dup(1);
    if (ok) dup2(fo, 1);
    char *argv[] = {(char *)e->name, scene, "-o", h5, NULL};
    int st = ok && hooks ? dg_command_run(e, has_o ? 4 : 2, argv) : -1;
    fflush(stdout);
    dup2(saved, 1);
    close(saved);
    if (fo >= 0) close(fo);
    /* the engine's own run, for its table's header */
    static struct dg_scene s;
    struct dg_record r;
    int rs = dg_scene_load(&s, scene, 0, NULL);
    dg_record_init(&r, e->name, &s);
    if (!rs) rs = e->require(&s);
    struct dg_engine_io whole = {NULL, NULL, 1};
    if (!rs) rs = e->run(&s, &r, &whole);
    char want[1024] = "", got[1024], cmd[96], line[128], bad[160] = "";
    const struct dg_record_table *t = dg_record_find(&r, NULL);
    for (int k = 0; !rs && t && k < t->ncol; k++)
      snprintf(want + strlen(want), sizeof want - strlen(want), "%s%s", k ? "\t" : "", t->col[k].name);
    snprintf(cmd, sizeof cmd, "# command = %s", e->name);
    line_of(stdout_path, t && t->ncol ? t->col[0].name : "?", got, sizeof got);
    line_of(stdout_path, "# command", line, sizeof line);
    FILE *f = fopen(h5, "rb");
    char sig[8] = "";
    int is_h5 = f && fread(sig, 1, 8, f) == 8 && !memcmp(sig, "\211HDF\r\n\032\n", 8);
    if (f) fclose(f);
    if (is_h5 && !rs) h5_holds(h5, &r, bad, sizeof bad);
    char label[160];
    snprintf(label, sizeof label, "%s -o: the file holds the whole record (%d tables, %d matrices), "
             "value for value", e->name, r.ntable, r.nmatrix);
    CHECK(has_o && is_h5 && !rs && !bad[0] && r.ntable > 0, label, "first mismatch: %s", bad);
    snprintf(label, sizeof label, "%s: wired to its subcommand (dg_command_run)", e->name);
    CHECK(hooks && st == 0 && !rs && !strcmp(line, cmd) && !strcmp(got, want) && is_h5 == has_o,
          label, "hooks %d, exit %d, '%s', header '%.60s' (want '%.60s'), -o %d: HDF5 %d", hooks,
          st, line, got, want, has_o, is_h5);
    dg_record_free(&r);
    unlink(scene), unlink(out), unlink(h5);
  }
}

int main(void) {
  test_table();
  test_row_all();
  test_commands();
  test_record();
  test_scene_failure();
  CHECK_DONE();
}
