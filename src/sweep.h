/* sweep.h: sweep manifests, their expansion into a job table, and collection of results.
 *
 * A manifest is an INI file: a [sweep] section (engine, batch, row) and scene
 * sections whose values may be
 *   a single value          T_g_K = 300
 *   a list                  chi_J_m2 = 0.002, 0.025        (numbers or words)
 *   a linear range          T_g_K = 50:400:8               (FROM:TO:COUNT, ends included)
 *   a logarithmic range     n_g_m3 = 1e10..1e16:7          (FROM..TO:COUNT, ends included)
 *   a quoted value          species = "1-10,100"           (one value, taken literally)
 * The points are the Cartesian product, the last key varying fastest; the keys named in
 * [sweep] zip (same number of values each) vary together, as one key at the place of the
 * first of them. Each point has a
 * stable run id: 16 hex digits of a 64-bit FNV-1a hash of the engine and every key=value of
 * the point, sorted, so the id does not depend on the order of lines or on the other points.
 *
 * Work folder layout (one per manifest, sweeps/work/<name>/ by default):
 *   base.ini            the keys with one value, as a scene
 *   jobs.tsv            the job table: run_id, index, batch and the value of every swept key,
 *                       after a header with the manifest, its hash and its single-valued keys
 *                       ("# base.section.key = value"); written once per manifest content and
 *                       never modified
 *   points/<id>.tsv     one engine output per point, ending in "# point_done = <id>"; a file
 *                       without that last line (truncated, or from a killed run) is redone
 */
#ifndef DG_SWEEP_H
#define DG_SWEEP_H
#include "scene.h"

#define DG_SWEEP_KEY_MAX 96
#define DG_SWEEP_KEYS_MAX 256            /* keys of a manifest (a scene has fewer) */
#define DG_SWEEP_POINTS_MAX 1000000L     /* points of a manifest (and values of a range) */
#define DG_SWEEP_TABLES 8                /* tables of [sweep] table (a record's at most) */
#define DG_SWEEP_TABLE_NAME 64           /* a table's name, NUL included */

struct dg_sweep_key {
  char key[DG_SWEEP_KEY_MAX]; /* "section.key" */
  int line;                   /* line in the manifest */
  int n;                      /* number of values, >= 1 */
  char **value;               /* the values as text (ranges expanded with %.12g once the
                                 manifest's point count is known to be within the limit) */
  int zip;                    /* 1: named in [sweep] zip, takes the value index of the others */
  double lo, hi;              /* a range: its ends, */
  int range;                  /* 1 linear, 2 logarithmic, 0 not a range */
};

struct dg_manifest {
  char path[DG_PATH_MAX];
  char name[128];             /* the file name without .ini */
  char engine[16];            /* a name in the engine table (engine.h) */
  int batch;                  /* points per job ([sweep] batch, default 64) */
  char row[8];                /* none | first | last: a table row to add to the summary;
                                 all: every row, one collected row each */
  char table[DG_SWEEP_TABLES * DG_SWEEP_TABLE_NAME];
                              /* [sweep] table: the engine's tables each point file holds,
                                 space-separated ("": its first, the one the command prints);
                                 `row` takes rows of each, collected into a table each */
  int ntable;                 /* names in table (0: none given) */
  int nkeys;
  int zip_leader;             /* the first key of [sweep] zip (its place in the product), or -1 */
  int row_line, zip_line;     /* lines of [sweep] row and zip (0: not given) */
  int table_line;             /* line of [sweep] table (0: not given) */
  struct dg_sweep_key *keys;  /* every scene key, in manifest order */
  long npoints;               /* product of the value counts */
  unsigned long long hash;    /* of the engine, batch and every key's values */
};

/* Parse and check the syntax of a manifest: sections, [sweep] keys, lists and ranges.
 * DG_EINPUT with "file:line: key: reason" on the first error. */
int dg_manifest_load(struct dg_manifest *m, const char *path);
/* Check every key and value against the scene key table, then every point as a whole
 * (cross-key rules and the keys the engine requires), before anything runs. */
int dg_manifest_validate(const struct dg_manifest *m);
void dg_manifest_free(struct dg_manifest *m);
/* Value index of each key for point `index` (0 <= index < npoints). */
void dg_manifest_choice(const struct dg_manifest *m, long index, int *choice);
/* The run id of point `index`: 16 hex digits and a NUL (DG_EFAIL when out of memory). */
int dg_manifest_run_id(const struct dg_manifest *m, long index, char id[17]);

/* Write dir/base.ini and dir/jobs.tsv (kept as it is when it already describes this
 * manifest; replaced, with a note on stderr, when the manifest changed). */
int dg_sweep_expand(const struct dg_manifest *m, const char *dir);

/* The job table read back. */
struct dg_jobs {
  char name[128], engine[16];
  char hash[17];
  char manifest[DG_PATH_MAX]; /* the manifest's path as the sweep was given it */
  int nbase;
  char **base;                /* the keys with one value as written: "section.key = value" */
  char row[8];                /* none | first | last | all */
  char table[DG_SWEEP_TABLES * DG_SWEEP_TABLE_NAME];
                              /* the tables of each point file, space-separated ("": the
                                 engine's first) */
  int ntable;                 /* names in table (0: none given) */
  char tables[DG_SWEEP_TABLES][DG_SWEEP_TABLE_NAME]; /* table split: tables[0..ntable) */
  long n;                     /* points */
  int nbatch;
  int naxis;
  char **axis;                /* swept keys, "section.key" */
  char (*run_id)[17];
  int *batch;
  char **values;              /* values[p * naxis + a] */
};
int dg_jobs_read(struct dg_jobs *j, const char *dir);
void dg_jobs_free(struct dg_jobs *j);

/* Run point p of the job table of dir with engine e: the scene is dir/base.ini with the
 * point's values as overrides; the point file holds the engine's record (dg_record_write)
 * and the trailer "[# point_message = M] # point_status = S # point_done = <id>", written
 * under a temporary name and renamed. A point whose engine fails is recorded with its
 * status; only a failure to write the point file is returned (DG_EFAIL). */
struct dg_engine;
int dg_sweep_run_point(const struct dg_engine *e, const char *dir, const struct dg_jobs *j,
                       long p);
/* Is `path` a complete point file for `run_id`? */
int dg_sweep_point_done(const char *path, const char *run_id);
/* Path of a point file: dir/points/<id>.tsv */
void dg_sweep_point_path(char *buf, size_t n, const char *dir, const char *run_id);

/* Gather every point of dir into one table: a header naming the manifest, its hash, its
 * single-valued keys (# base.section.key = value) and the swept keys (# swept = ...; their
 * values are the row's columns), then run_id, the swept keys, the engine's "# name =
 * value" scalars (and, with [sweep] row = first or last, the columns of that row of the
 * engine's table as first_<col> / last_<col>), point_status. With row = all, one row per row
 * of each point's table (a point without one: one row of nan), the table's columns under
 * their own names between the scalars and point_status. TSV at `tsv` and, if h5 is not
 * NULL, HDF5 (/columns/<name> datasets), both written atomically. DG_EFAIL if a point is
 * missing. */
int dg_sweep_collect(const char *dir, const char *tsv, const char *h5);

#endif
