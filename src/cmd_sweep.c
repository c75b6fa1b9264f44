/* cmd_sweep.c: `dustgas sweep`, the manifest machinery behind `make sweep` (sweep.h).
 *
 *   dustgas sweep check MANIFEST            validate only; print points and batches
 *   dustgas sweep expand MANIFEST [-d DIR]  validate, write DIR/base.ini and DIR/jobs.tsv
 *   dustgas sweep run DIR BATCH...          run the unfinished points of these batches
 *   dustgas sweep todo DIR                  print the batches that have unfinished points
 *   dustgas sweep collect DIR -o TSV [--h5 H5]  gather the points into one table
 *   dustgas sweep all MANIFEST [-d DIR] [-o TSV] [--h5 H5]  all of it, serially
 *
 * A point runs in this process: its engine from the engine table (engine.h) fills a record,
 * which is written with a trailer "# point_status = S" and "# point_done = <id>" to
 * DIR/points/<id>.tsv under a temporary name and renamed (dg_sweep_run_point). So a batch of
 * many points costs one process start, and a point file is either complete or absent (or, if
 * something outside truncates it, lacks the trailer and is redone). A point whose engine
 * fails is recorded with its status and not retried; the table shows it. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "commands.h"
#include "engine.h"
#include "sweep.h"

static void usage(FILE *f) {
  fprintf(f,
          "usage: dustgas sweep check MANIFEST\n"
          "       dustgas sweep expand MANIFEST [-d DIR]\n"
          "       dustgas sweep run DIR BATCH [BATCH ...]\n"
          "       dustgas sweep todo DIR\n"
          "       dustgas sweep collect DIR -o TABLE.tsv [--h5 TABLE.h5]\n"
          "       dustgas sweep all MANIFEST [-d DIR] [-o TABLE.tsv] [--h5 TABLE.h5]\n\n"
          "A manifest is an INI file: [sweep] engine = %s,\n"
          "batch = points per job (64), row = none|first|last (a row\n"
          "of the engine's table to add to the summary table) | all (every row: a long\n"
          "table), zip = KEY, KEY... (keys that vary together), table = NAME[, NAME...]\n"
          "(the engine's tables to collect, default its first: dsmc's time series\n"
          "temperature, a2; each further one into TABLE.NAME.tsv); and scene sections whose\n"
          "values may be lists (a, b, c), linear ranges FROM:TO:COUNT, logarithmic\n"
          "ranges FROM..TO:COUNT or one quoted value (\"1-10,20\"). The points are the\n"
          "Cartesian product, the last key fastest, each with a stable run id (a hash of\n"
          "its keys and values). DIR defaults to sweeps/work/<name>.\n"
          "make sweep drives this through sweeps/run.sh with GNU Parallel.\n",
          dg_engine_names("|"));
}

static int fail(int st) {
  fprintf(stderr, "dustgas sweep: %s\n", dg_error_message());
  return st;
}

static int load(struct dg_manifest *m, const char *path) {
  int st = dg_manifest_load(m, path);
  if (st) return fail(st);
  if ((st = dg_manifest_validate(m))) {
    dg_manifest_free(m);
    return fail(st);
  }
  return DG_OK;
}

/* The table paths, checked before anything runs (dg_output_check). */
static int check_outputs(const char *o, const char *h5) {
  if ((o && dg_output_check(o)) || (h5 && dg_output_check(h5))) return fail(DG_EINPUT);
  return DG_OK;
}

static void default_dir(char *dir, size_t n, const struct dg_manifest *m, const char *given) {
  if (given) snprintf(dir, n, "%s", given);
  else snprintf(dir, n, "sweeps/work/%s", m->name);
}

static int run_batches(const char *dir, int nb, char **batches, int all) {
  struct dg_jobs j;
  int st = dg_jobs_read(&j, dir);
  if (st) return fail(st);
  const struct dg_engine *e = dg_engine_find(j.engine);
  if (!e) {
    dg_jobs_free(&j);
    dg_error_set(DG_EINPUT, "%s/jobs.tsv: unknown engine '%s'", dir, j.engine);
    return fail(DG_EINPUT);
  }
  char *want = calloc((size_t)j.nbatch + 1, 1);
  if (!want) { dg_jobs_free(&j); return fail(dg_error_set(DG_EFAIL, "out of memory")); }
  for (int i = 0; i < nb; i++) {
    char *end;
    long b = strtol(batches[i], &end, 10);
    if (end == batches[i] || *end || b < 0 || b >= j.nbatch) {
      free(want);
      dg_jobs_free(&j);
      if (j.nbatch > 0)
        dg_error_set(DG_EINPUT, "batch '%s' is not in 0..%d", batches[i], j.nbatch - 1);
      else dg_error_set(DG_EINPUT, "batch '%s': %s/jobs.tsv has no batches", batches[i], dir);
      return fail(DG_EINPUT);
    }
    want[b] = 1;
  }
  char path[DG_PATH_MAX + 64];
  for (long p = 0; p < j.n && !st; p++) {
    if (!all && !want[j.batch[p]]) continue;
    dg_sweep_point_path(path, sizeof path, dir, j.run_id[p]);
    if (dg_sweep_point_done(path, j.run_id[p])) continue;
    st = dg_sweep_run_point(e, dir, &j, p);
  }
  free(want);
  dg_jobs_free(&j);
  return st ? fail(st) : 0;
}

static int todo(const char *dir) {
  struct dg_jobs j;
  int st = dg_jobs_read(&j, dir);
  if (st) return fail(st);
  char path[DG_PATH_MAX + 64];
  int last = -1;
  for (long p = 0; p < j.n; p++) {
    if (j.batch[p] == last) continue;
    dg_sweep_point_path(path, sizeof path, dir, j.run_id[p]);
    if (!dg_sweep_point_done(path, j.run_id[p])) printf("%d\n", last = j.batch[p]);
  }
  dg_jobs_free(&j);
  return 0;
}

/* Options after the positional arguments, of those the verb honours (`allowed`, a subset
 * of "dho": -d DIR, -o TSV, --h5 H5), each once. */
static int options(int argc, char **argv, int first, const char *allowed, const char **d,
                   const char **o, const char **h5) {
  for (int i = first; i < argc; i++) {
    int c = !strcmp(argv[i], "-d") ? 'd' : !strcmp(argv[i], "-o") ? 'o'
            : !strcmp(argv[i], "--h5") ? 'h' : 0;
    const char **slot = c == 'd' ? d : c == 'o' ? o : c == 'h' ? h5 : NULL;
    if (!c || !strchr(allowed, c) || i + 1 >= argc || *slot) {
      fprintf(stderr, "dustgas sweep %s: unexpected '%s'%s (try dustgas sweep --help)\n",
              argv[1], argv[i], c && strchr(allowed, c) ? (*slot ? " twice" : " without a value")
                                                         : "");
      return DG_EINPUT;
    }
    *slot = argv[++i];
  }
  return DG_OK;
}

int dg_cmd_sweep(int argc, char **argv) {
  if (argc >= 2 && (!strcmp(argv[1], "--help") || !strcmp(argv[1], "-h"))) {
    usage(stdout);
    return 0;
  }
  if (argc < 3) {
    usage(stderr);
    return DG_EINPUT;
  }
  const char *verb = argv[1], *d = NULL, *o = NULL, *h5 = NULL;
  struct dg_manifest m;
  char dir[DG_PATH_MAX];
  int st;
  if (!strcmp(verb, "check") || !strcmp(verb, "expand") || !strcmp(verb, "all")) {
    const char *allowed = !strcmp(verb, "check") ? "" : !strcmp(verb, "expand") ? "d" : "doh";
    if ((st = options(argc, argv, 3, allowed, &d, &o, &h5))) return st;
    if ((st = check_outputs(o, h5)) || (st = load(&m, argv[2]))) return st;
    default_dir(dir, sizeof dir, &m, d);
    long nb = (m.npoints + m.batch - 1) / m.batch;
    if (!strcmp(verb, "check")) {
      printf("# name = %s\n# engine = %s\n# points = %ld\n# batches = %ld\n", m.name, m.engine,
             m.npoints, nb);
      dg_manifest_free(&m);
      return 0;
    }
    st = dg_sweep_expand(&m, dir);
    dg_manifest_free(&m);
    if (st) return fail(st);
    if (!strcmp(verb, "expand")) {
      printf("# dir = %s\n# batches = %ld\n", dir, nb);
      return 0;
    }
    if ((st = run_batches(dir, 0, NULL, 1))) return st;
    char tsv[DG_PATH_MAX + 16];
    if (!o) snprintf(tsv, sizeof tsv, "%s/table.tsv", dir), o = tsv;
    if ((st = dg_sweep_collect(dir, o, h5))) return fail(st);
    return 0;
  }
  if (!strcmp(verb, "run")) return run_batches(argv[2], argc - 3, argv + 3, 0);
  if (!strcmp(verb, "todo")) {
    if ((st = options(argc, argv, 3, "", &d, &o, &h5))) return st;
    return todo(argv[2]);
  }
  if (!strcmp(verb, "collect")) {
    if ((st = options(argc, argv, 3, "oh", &d, &o, &h5))) return st;
    if (!o) {
      fprintf(stderr, "dustgas sweep collect: -o TABLE.tsv is required\n");
      return DG_EINPUT;
    }
    if ((st = check_outputs(o, h5))) return st;
    if ((st = dg_sweep_collect(argv[2], o, h5))) return fail(st);
    return 0;
  }
  fprintf(stderr, "dustgas sweep: unknown action '%s' (try dustgas sweep --help)\n", verb);
  return DG_EINPUT;
}
