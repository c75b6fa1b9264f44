/* test_manifest.c: sweep manifests (sweep_manifest.c, sweep_jobs.c, sweep_collect.c):
 * expansion counts and values, run ids (checked against a hash computed here), the job table,
 * point-file completeness, collection, and every manifest rejection rule once, each with the
 * file:line: key it must name. */
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "check.h"
#include "sweep.h"

static char dir[64], path[128];

static void write_file(const char *p, const char *text) {
  FILE *f = fopen(p, "w");
  fputs(text, f);
  fclose(f);
}

static int load_text(struct dg_manifest *m, const char *text) {
  write_file(path, text);
  int st = dg_manifest_load(m, path);
  if (!st) {
    st = dg_manifest_validate(m);
    if (st) dg_manifest_free(m);
  }
  return st;
}

static const char *GOOD = "; a test manifest\n"
                          "[sweep]\nengine = estimate\nbatch = 7\n"
                          "[disk]\n"
                          "T_g_K = 50:400:8        ; linear\n"
                          "n_g_m3 = 1e10..1e16:7   ; logarithmic\n"
                          "sigma_m = 1e-6, 5e-6\n"
                          "dust_to_gas = 1e-3\n"
                          "[collisions]\nepsilon = 0.5\n";

/* FNV-1a 64 over each string followed by a 0xff byte, written out here. */
static unsigned long long fnv_str(unsigned long long h, const char *s) {
  const unsigned long long P = 1099511628211ULL;
  while (*s) h = (h ^ (unsigned char)*s++) * P;
  return (h ^ 0xffu) * P;
}

static void test_expansion(void) {
  struct dg_manifest m;
  int st = load_text(&m, GOOD);
  CHECK(st == 0, "good manifest loads", "%s", st ? dg_error_message() : "ok");
  if (st) return;
  CHECK(m.nkeys == 5 && m.npoints == 8 * 7 * 2, "points = 8 x 7 x 2", "nkeys %d points %ld",
        m.nkeys, m.npoints);
  CHECK(!strcmp(m.engine, "estimate") && m.batch == 7 && !strcmp(m.name, "m"),
        "engine, batch, name", "engine %s batch %d name %s", m.engine, m.batch, m.name);
  const struct dg_sweep_key *T = &m.keys[0], *n = &m.keys[1];
  CHECK(T->n == 8 && !strcmp(T->value[0], "50") && !strcmp(T->value[1], "100") &&
            !strcmp(T->value[7], "400"),
        "linear range 50:400:8", "%s %s ... %s", T->value[0], T->value[1], T->value[7]);
  CHECK(n->n == 7 && !strcmp(n->value[0], "10000000000") && !strcmp(n->value[3], "1e+13") &&
            !strcmp(n->value[6], "1e+16"),
        "log range 1e10..1e16:7", "%s %s %s", n->value[0], n->value[3], n->value[6]);
  /* last key fastest: point 1 changes epsilon? (one value) -> sigma_m */
  int ch[5];
  dg_manifest_choice(&m, 1, ch);
  CHECK(ch[0] == 0 && ch[1] == 0 && ch[2] == 1, "the last swept key varies fastest",
        "%d %d %d", ch[0], ch[1], ch[2]);
  dg_manifest_choice(&m, m.npoints - 1, ch);
  CHECK(ch[0] == 7 && ch[1] == 6 && ch[2] == 1, "last point is the last value of each",
        "%d %d %d", ch[0], ch[1], ch[2]);

  /* run id of point 0: engine, then the sorted key=value strings */
  const char *kv[] = {"collisions.epsilon=0.5", "disk.T_g_K=50", "disk.dust_to_gas=1e-3",
                      "disk.n_g_m3=10000000000", "disk.sigma_m=1e-6"};
  unsigned long long h = fnv_str(14695981039346656037ULL, "estimate");
  for (int i = 0; i < 5; i++) h = fnv_str(h, kv[i]);
  char want[17], id[17];
  snprintf(want, sizeof want, "%016llx", h);
  dg_manifest_run_id(&m, 0, id);
  CHECK(!strcmp(id, want), "run id = FNV-1a of engine and sorted key=value", "got %s want %s",
        id, want);
  dg_manifest_free(&m);

  /* the same points written in another order have the same ids */
  struct dg_manifest r;
  st = load_text(&r, "[collisions]\nepsilon = 0.5\n[disk]\nsigma_m = 1e-6,5e-6\n"
                     "dust_to_gas = 1e-3\nn_g_m3 = 1e10..1e16:7\nT_g_K = 50:400:8\n"
                     "[sweep]\nbatch = 7\nengine = estimate\n");
  int found = 0;
  for (long p = 0; !st && p < r.npoints; p++) {
    dg_manifest_run_id(&r, p, id);
    found += !strcmp(id, want);
  }
  CHECK(st == 0 && found == 1, "run ids do not depend on the order of lines",
        "status %d, id %s found %d times", st, want, found);
  if (!st) dg_manifest_free(&r);
}

static void test_job_table(void) {
  struct dg_manifest m;
  if (load_text(&m, GOOD)) return;
  char work[128], jobs[160];
  snprintf(work, sizeof work, "%s/work", dir);
  snprintf(jobs, sizeof jobs, "%s/jobs.tsv", work);
  int st = dg_sweep_expand(&m, work);
  CHECK(st == 0, "expand writes the job table", "%s", st ? dg_error_message() : "ok");
  struct stat s1, s2;
  stat(jobs, &s1);
  sleep(1); /* mtime resolution: a rewrite would show */
  dg_sweep_expand(&m, work);
  stat(jobs, &s2);
  CHECK(s1.st_ino == s2.st_ino && s1.st_mtime == s2.st_mtime,
        "the job table is not rewritten for the same manifest", "inode %lu -> %lu",
        (unsigned long)s1.st_ino, (unsigned long)s2.st_ino);
  struct dg_jobs j;
  st = dg_jobs_read(&j, work);
  CHECK(st == 0 && j.n == 112 && j.nbatch == 16 && j.naxis == 3 && j.batch[111] == 15 &&
            j.batch[7] == 1 && j.batch[6] == 0,
        "job table: 112 points in 16 batches of 7", "n %ld nbatch %d naxis %d", j.n, j.nbatch,
        j.naxis);
  char id[17];
  dg_manifest_run_id(&m, 42, id);
  CHECK(st == 0 && !strcmp(j.run_id[42], id) && !strcmp(j.values[42 * 3 + 2], "1e-6"),
        "job table row 42 has the run id and values", "%s vs %s", j.run_id[42], id);
  /* point files: complete only with the trailer */
  char pp[256];
  dg_sweep_point_path(pp, sizeof pp, work, j.run_id[0]);
  write_file(pp, "# b = 1\n# point_status = 0\n# point_done = ");
  int d0 = dg_sweep_point_done(pp, j.run_id[0]);
  char full[256];
  snprintf(full, sizeof full, "# program = dustgas\n# version = v\n# command = estimate\n"
           "# scene = s.ini\n# overrides = none\n# b = 1\n# point_status = 0\n"
           "# point_done = %s\n", j.run_id[0]);
  write_file(pp, full);
  int d1 = dg_sweep_point_done(pp, j.run_id[0]);
  int d2 = dg_sweep_point_done(pp, j.run_id[1]);
  CHECK(!d0 && d1 && !d2, "a point file is complete only with its own trailer", "%d %d %d", d0,
        d1, d2);
  /* collect refuses while points are missing, and names how many */
  char tsv[160];
  snprintf(tsv, sizeof tsv, "%s/t.tsv", dir);
  st = dg_sweep_collect(work, tsv, NULL);
  CHECK(st == DG_EFAIL && strstr(dg_error_message(), "111 of 112") && access(tsv, F_OK) != 0,
        "collect refuses unfinished sweeps and writes nothing", "%s", dg_error_message());
  /* a changed manifest gets a new job table */
  dg_manifest_free(&m);
  char changed[512];
  snprintf(changed, sizeof changed, "%s", GOOD);
  *strstr(changed, "50:400:8") = '6';
  if (!load_text(&m, changed)) {
    dg_sweep_expand(&m, work);
    struct dg_jobs j2;
    dg_jobs_read(&j2, work);
    CHECK(strcmp(j2.hash, j.hash) != 0 && j2.n == 112, "a changed manifest gets a new job table",
          "hash %s -> %s", j.hash, j2.hash);
    dg_jobs_free(&j2);
    dg_manifest_free(&m);
  }
  dg_jobs_free(&j);
}

/* collect: fake point files with known scalars, then the table read back */
static void test_collect(void) {
  struct dg_manifest m;
  int lst = load_text(&m, "[sweep]\nengine = estimate\n[disk]\nsigma_m = 1e-7\nn_g_m3 = 1e14\n"
                          "T_g_K = 10:30:3\ndrag = paper, epstein_diffuse\n[collisions]\nepsilon = 0.5\n");
  CHECK(lst == 0, "collect fixture manifest loads", "%s", lst ? dg_error_message() : "ok");
  if (lst) return;
  char work[128], tsv[160], h5[160], pp[256], text[512];
  snprintf(work, sizeof work, "%s/collect", dir);
  snprintf(tsv, sizeof tsv, "%s/c.tsv", dir);
  snprintf(h5, sizeof h5, "%s/c.h5", dir);
  dg_sweep_expand(&m, work);
  struct dg_jobs j;
  dg_jobs_read(&j, work);
  for (long p = 0; p < j.n; p++) {
    dg_sweep_point_path(pp, sizeof pp, work, j.run_id[p]);
    snprintf(text, sizeof text, "# program = dustgas\n# version = v\n# command = estimate\n"
             "# scene = s.ini\n# overrides = none\n# b = %ld.5\n# word = w%ld\nk\tx\n1\t2\n"
             "# point_status = %d\n# point_done = %s\n", p, p, p == 4, j.run_id[p]);
    write_file(pp, text);
  }
  int st = dg_sweep_collect(work, tsv, h5);
  CHECK(st == 0, "collect writes the table", "%s", st ? dg_error_message() : "ok");
  FILE *f = fopen(tsv, "r");
  char line[512], want[256];
  int row = -1, good = 0, failed_line = 0;
  while (f && fgets(line, sizeof line, f)) {
    if (!strcmp(line, "# failed_points = 1\n")) failed_line = 1;
    if (line[0] == '#') continue;
    if (row < 0) {
      good += !strcmp(line, "run_id\tdisk.T_g_K\tdisk.drag\tb\tword\tpoint_status\n");
    } else {
      int ch[5];
      dg_manifest_choice(&m, row, ch);
      if (row == 4) snprintf(want, sizeof want, "%s\t%s\t%s\tnan\tnan\t1\n", j.run_id[row],
                             m.keys[2].value[ch[2]], m.keys[3].value[ch[3]]);
      else snprintf(want, sizeof want, "%s\t%s\t%s\t%d.5\tw%d\t0\n", j.run_id[row],
                    m.keys[2].value[ch[2]], m.keys[3].value[ch[3]], row, row);
      good += !strcmp(line, want);
    }
    row++;
  }
  if (f) fclose(f);
  CHECK(good == 7 && row == 6 && failed_line, "table rows: run id, swept values, scalars, status",
        "%d of 7 lines as expected, %d rows, failed line %d", good, row, failed_line);
  char cmd[512];
  snprintf(cmd, sizeof cmd, "h5dump -d /columns/b %s 2>/dev/null | grep -q '0.5, 1.5, 2.5, 3.5, nan, 5.5' && "
           "h5dump -d /columns/word %s 2>/dev/null | grep -q '\"w5\"'", h5, h5);
  CHECK(system(cmd) == 0, "HDF5 columns: numbers as doubles, words as text", "%s", h5);
  dg_jobs_free(&j);
  dg_manifest_free(&m);
}

/* reject NAME, manifest text, the "file:line: key" the message must start with */
static void reject(const char *name, const char *text, int line, const char *key,
                   const char *why) {
  struct dg_manifest m;
  int st = load_text(&m, text);
  char want[256];
  if (line && !*key) snprintf(want, sizeof want, "%s:%d: ", path, line);
  else if (line) snprintf(want, sizeof want, "%s:%d: %s: ", path, line, key);
  else snprintf(want, sizeof want, "%s: %s: ", path, key);
  const char *msg = st ? dg_error_message() : "(accepted)";
  char label[128];
  snprintf(label, sizeof label, "rejects %s", name);
  CHECK(st == DG_EINPUT && !strncmp(msg, want, strlen(want)) && strstr(msg, why), label,
        "%s (want '%s...%s')", msg, want, why);
  if (!st) dg_manifest_free(&m);
}

#define HEAD "[sweep]\nengine = estimate\n[disk]\nT_g_K = 300\nn_g_m3 = 1e14\n"
static void test_rejections(void) {
  reject("an unknown key", HEAD "sigma_m = 1e-6\nsigma = 1e-6\n", 7, "disk.sigma", "unknown key");
  reject("an unknown section", HEAD "sigma_m = 1e-6\n[dusk]\nT = 1\n", 8, "dusk.T", "unknown section");
  reject("an unknown [sweep] key", "[sweep]\nengine = estimate\nbatches = 3\n", 3, "sweep.batches",
         "unknown key");
  reject("a missing engine", "[sweep]\nbatch = 3\n[disk]\nsigma_m = 1e-6\n", 1, "sweep.engine",
         "required");
  reject("an unknown engine", "[sweep]\nengine = estimator\n", 2, "sweep.engine", "not one of");
  reject("an empty value", HEAD "sigma_m =\n", 6, "disk.sigma_m", "empty value");
  reject("an empty list element", HEAD "sigma_m = 1e-6,,2e-6\n", 6, "disk.sigma_m",
         "empty element");
  reject("a bad number in a range", HEAD "sigma_m = 1e-6..2e-x:4\n", 6, "disk.sigma_m",
         "decimal numbers");
  reject("a range with zero points", HEAD "sigma_m = 1e-6..2e-6:0\n", 6, "disk.sigma_m",
         "zero points");
  reject("a fractional count", HEAD "sigma_m = 1e-6..2e-6:2.5\n", 6, "disk.sigma_m",
         "whole number");
  reject("a log range through zero", HEAD "sigma_m = 0..2e-6:3\n", 6, "disk.sigma_m",
         "positive ends");
  reject("a one-point range with two ends", HEAD "sigma_m = 1e-6:2e-6:1\n", 6, "disk.sigma_m",
         "FROM = TO");
  reject("a repeated value", HEAD "sigma_m = 1e-6, 1e-6\n", 6, "disk.sigma_m", "twice");
  reject("a key given twice", HEAD "sigma_m = 1e-6\nsigma_m = 2e-6\n", 7, "disk.sigma_m",
         "given twice");
  reject("a bad value for the scene", HEAD "sigma_m = 1e-6\n[collisions]\nepsilon = 0.5, 1.5\n",
         8, "collisions.epsilon", "outside its range");
  reject("a bad word for the scene", HEAD "sigma_m = 1e-6\ndrag = paper, stokes\n", 7,
         "disk.drag", "not one of");
  reject("a cross-key rule at some point",
         HEAD "sigma_m = 1e-6\nsigma_c_min_m = 1e-8, 1e-2\n[collisions]\nepsilon = 0.5\n", 7,
         "disk.sigma_c_min_m", "below disk.sigma_c_max_m");
  reject("a key the engine needs", HEAD "[collisions]\nepsilon = 0.5\n", 0, "disk.sigma_m",
         "required key missing");
  reject("a bad batch", "[sweep]\nengine = estimate\nbatch = 0\n", 3, "sweep.batch", "whole number");
  reject("a key outside any section", "engine = estimate\n", 1, "engine", "outside any section");
}

/* Inputs that crashed, hung or were misread: each must be refused with file:line: key, or load
 * as documented (docs/input.md). */
static void test_hostile(void) {
  reject("more than 1e6 points (the limit, named)",
         "[sweep]\nengine = estimate\n[disk]\nT_g_K = 1:1000:1000\n"
         "n_g_m3 = 1e10..1e16:1000\nsigma_m = 1e-7, 1e-6\n", 6, "disk.sigma_m",
         "more than 1000000 points");
  reject("':' before '..' in a range", HEAD "sigma_m = 1:..2\n", 6, "disk.sigma_m",
         "is not a range");
  char big[600];
  snprintf(big, sizeof big, HEAD "sigma_m = 1:%0300d..5\n", 1);
  reject("':' and 300 digits before '..'", big, 6, "disk.sigma_m", "is not a range");
  reject("a hex number in a range", HEAD "sigma_m = 0x1..0x2:3\n", 6, "disk.sigma_m",
         "decimal numbers");
  reject("a range count beyond 1e6, as such", HEAD "sigma_m = 1e-6..2e-6:1e9\n", 6,
         "disk.sigma_m", "more than 1000000 points");
#define REST "sigma_m = 1e-6\n[collisions]\nepsilon = 0.5\n"
  /* values that mean the same number are one point, however written */
  reject("a number twice in two spellings",
         "[sweep]\nengine = estimate\n[disk]\nT_g_K = 100, 1e2, 100.0, 1.0e+2\nn_g_m3 = 1e14\n"
         "sigma_m = 1e-6\n[collisions]\nepsilon = 0.5\n", 4,
         "disk.T_g_K", "value '100' appears twice (as '1e2')");
  reject("0 and -0 (one number)", HEAD "sigma_m = 1e-6\n[collisions]\nepsilon = 0.5\n"
         "[material]\nA_s = 0, -0\n", 10, "material.A_s", "appears twice (as '-0')");
  /* zipped keys: a value may repeat in one key when the tuples differ; a tuple may not */
  struct dg_manifest z;
  int zst = load_text(&z, "[sweep]\nengine = estimate\nzip = disk.T_g_K, disk.n_g_m3\n"
                          "[disk]\nT_g_K = 100, 200, 100\nn_g_m3 = 1e10, 1e12, 1e14\n"
                          "sigma_m = 1e-6\n[collisions]\nepsilon = 0.5\n");
  CHECK(zst == 0 && z.npoints == 3, "zip: a repeated value in distinct tuples loads", "%s",
        zst ? dg_error_message() : "ok");
  if (!zst) dg_manifest_free(&z);
  reject("a zipped tuple twice", "[sweep]\nengine = estimate\nzip = disk.T_g_K, disk.n_g_m3\n"
         "[disk]\nT_g_K = 100, 200, 1e2\nn_g_m3 = 1e10, 1e12, 1e10\nsigma_m = 1e-6\n[collisions]\n"
         "epsilon = 0.5\n", 3, "sweep.zip",
         "values 1 and 3 of the zipped keys are the same point");
  reject("zip = a,, b", "[sweep]\nengine = estimate\nzip = disk.T_g_K,, disk.n_g_m3\n"
         "[disk]\nT_g_K = 100, 200\nn_g_m3 = 1e10, 1e12\n" REST, 3, "sweep.zip", "empty element");
  reject("zip = a, b,", "[sweep]\nengine = estimate\nzip = disk.T_g_K, disk.n_g_m3,\n"
         "[disk]\nT_g_K = 100, 200\nn_g_m3 = 1e10, 1e12\n" REST, 3, "sweep.zip", "empty element");
  /* an engine whose table repeats its scalars cannot give every row */
  reject("row = all with estimate, before any point", "[sweep]\nengine = estimate\nrow = all\n"
         "[disk]\nT_g_K = 100, 200\nn_g_m3 = 1e14\nsigma_m = 1e-6\n[collisions]\n"
         "epsilon = 0.5\n", 3, "sweep.row", "columns named as its scalars");
  static const char nul[] = HEAD "sigma_m = 1e-6\0junk\n";
  FILE *f = fopen(path, "wb");
  fwrite(nul, 1, sizeof nul - 1, f);
  fclose(f);
  struct dg_manifest m;
  char want[200];
  snprintf(want, sizeof want, "%s:6: column 15: control byte 0x00 (NUL)", path);
  int st = dg_manifest_load(&m, path);
  CHECK(st == DG_EINPUT && !strcmp(dg_error_message(), want), "rejects a NUL byte in a line",
        "%s", st ? dg_error_message() : "accepted");
  if (!st) dg_manifest_free(&m);
  reject("a control byte in a line", HEAD "sigma_m = 1e-6\033[2J\n", 6, "", "control byte");
  /* a long range: the duplicate check must not be quadratic (3e5 values: about 4.5e10
   * comparisons if it were); and a duplicate at the far end of a long list is found */
  write_file(path, HEAD "sigma_m = 1e-6\ndust_to_gas = 1:300000:300000\n");
  st = dg_manifest_load(&m, path);
  CHECK(st == 0 && m.npoints == 300000, "a 3e5-value range loads", "%s points %ld",
        st ? dg_error_message() : "ok", st ? 0L : m.npoints);
  if (!st) dg_manifest_free(&m);
  size_t cap = 2000000, n = 0;
  char *text = malloc(cap);
  n += snprintf(text + n, cap - n, HEAD "sigma_m = 1e-6\ndust_to_gas = ");
  for (int i = 1; i <= 100000; i++) n += snprintf(text + n, cap - n, "%d, ", i);
  snprintf(text + n, cap - n, "1\n");
  write_file(path, text);
  free(text);
  st = dg_manifest_load(&m, path);
  CHECK(st == DG_EINPUT && strstr(dg_error_message(), "'1' appears twice"),
        "a duplicate at the end of a 1e5-value list", "%s", st ? dg_error_message() : "accepted");
  if (!st) dg_manifest_free(&m);
  /* the lexer shared with scenes: a BOM, inline '#' comments, a '.' in the name */
  write_file(path, "\xef\xbb\xbf[sweep]\nengine = estimate   # the SI estimator\n[disk]\n"
                   "T_g_K = 300\nn_g_m3 = 1e14\nsigma_m = 1e-6, 2e-6 # two sizes\n"
                   "[collisions]\nepsilon = 0.5\n");
  st = dg_manifest_load(&m, path);
  CHECK(st == 0 && m.npoints == 2 && !strcmp(m.engine, "estimate"),
        "a BOM and inline # comments", "%s", st ? dg_error_message() : "ok");
  if (!st) dg_manifest_free(&m);
  char dotted[160];
  snprintf(dotted, sizeof dotted, "%s/paper-v1.2.ini", dir);
  write_file(dotted, HEAD "sigma_m = 1e-6\n[collisions]\nepsilon = 0.5\n");
  st = dg_manifest_load(&m, dotted);
  CHECK(st == 0 && !strcmp(m.name, "paper-v1.2"), "a manifest named paper-v1.2.ini", "%s",
        st ? dg_error_message() : m.name);
  if (!st) dg_manifest_free(&m);
  st = dg_manifest_load(&m, dir);
  CHECK(st == DG_EINPUT && strstr(dg_error_message(), "is a directory"),
        "a directory as manifest", "%s", st ? dg_error_message() : "accepted");
}

/* "a malformed line" has no key: its message is file:line: malformed line */
static void test_malformed(void) {
  struct dg_manifest m;
  int st = load_text(&m, "[sweep]\nengine = estimate\n[disk\n");
  char want[160];
  snprintf(want, sizeof want, "%s:3: malformed section header", path);
  CHECK(st == DG_EINPUT && !strcmp(dg_error_message(), want), "rejects a malformed section header",
        "%s", st ? dg_error_message() : "(accepted)");
  st = load_text(&m, "[sweep]\nengine estimate\n");
  snprintf(want, sizeof want, "%s:2: malformed line", path);
  CHECK(st == DG_EINPUT && !strncmp(dg_error_message(), want, strlen(want)),
        "rejects a line without '='", "%s", st ? dg_error_message() : "(accepted)");
}

int main(void) {
  snprintf(dir, sizeof dir, "/tmp/test_manifest.XXXXXX");
  if (!mkdtemp(dir)) return 1;
  snprintf(path, sizeof path, "%s/m.ini", dir);
  test_expansion();
  test_job_table();
  test_collect();
  test_rejections();
  test_malformed();
  test_hostile();
  char cmd[128];
  snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
  if (system(cmd)) return 1;
  CHECK_DONE();
}
