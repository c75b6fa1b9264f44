/* output.c: atomic files, the TSV contract (README.md, "Output files") and HDF5 files.
 * Every file is written under a temporary name in the same folder and renamed when complete,
 * so an interrupted run never leaves a file that looks finished; the temporaries of killed
 * writers are removed by the next writer of the same file. Only a regular file (or the
 * regular file a symbolic link points to) is replaced that way (output_target). */
#include <errno.h>
#include <fcntl.h>
#include <glob.h>
#include <hdf5.h>
#include <hdf5_hl.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "version.h"
#include "output.h"

/* Remove path.tmp.PID files of writers that were killed (no process PID any more). */
static void clean_stale(const char *path) {
  char pat[DG_PATH_MAX + 16];
  if (snprintf(pat, sizeof pat, "%s.tmp.*", path) >= (int)sizeof pat) return;
  glob_t g;
  if (glob(pat, GLOB_NOSORT, NULL, &g)) return;
  size_t n = strlen(path) + 5;
  for (size_t i = 0; i < g.gl_pathc; i++) {
    const char *pid = g.gl_pathv[i] + n;
    char *end;
    long p = strtol(pid, &end, 10);
    if (end != pid && !*end && p > 0 && kill((pid_t)p, 0) && errno == ESRCH)
      remove(g.gl_pathv[i]);
  }
  globfree(&g);
}

/* The file an output at `path` replaces: path itself when nothing or a regular file is
 * there; the target of a symbolic link to a regular file, so that the link stays and its
 * target is replaced (a link to nothing is refused). Anything else (a FIFO, a
 * device, a socket, a directory, a link to one of those) is refused, DG_EINPUT naming the
 * path and what it is: a rename would put a regular file in its place. */
static int output_target(const char *path, char *target, size_t n) {
  struct stat sb;
  if (strlen(path) >= n) return dg_error_set(DG_EINPUT, "%.64s...: output path too long", path);
  strcpy(target, path);
  if (lstat(path, &sb)) return DG_OK; /* nothing there: created (or refused) when written */
  if (S_ISLNK(sb.st_mode)) {
    char *real = realpath(path, NULL);
    if (!real) return dg_error_set(DG_EINPUT, "%s: is a symbolic link that cannot be followed "
                                   "(%s): nothing to replace", path, strerror(errno));
    int toolong = strlen(real) >= n;
    if (!toolong) strcpy(target, real);
    free(real);
    if (toolong) return dg_error_set(DG_EINPUT, "%.64s...: output path too long", path);
    if (stat(target, &sb)) return DG_OK; /* removed meanwhile */
  }
  if (S_ISREG(sb.st_mode)) return DG_OK;
  const char *what = S_ISDIR(sb.st_mode) ? "a directory" : S_ISFIFO(sb.st_mode) ? "a FIFO"
                     : S_ISCHR(sb.st_mode) ? "a character device"
                     : S_ISBLK(sb.st_mode) ? "a block device"
                     : S_ISSOCK(sb.st_mode) ? "a socket" : "not a regular file";
  return dg_error_set(DG_EINPUT, "%s: is %s%s, not a file to write (outputs are written under "
                      "a temporary name and renamed, which only a regular file allows)", path,
                      strcmp(target, path) ? "a symbolic link to " : "", what);
}

int dg_atomic_open(struct dg_atomic *a, const char *path) {
  int st = output_target(path, a->path, sizeof a->path);
  if (st) return st;
  clean_stale(a->path);
  snprintf(a->tmp, sizeof a->tmp, "%s.tmp.%ld", a->path, (long)getpid());
  if (!(a->f = fopen(a->tmp, "w")))
    return dg_error_set(DG_EFAIL, "%s: cannot write: %s", a->tmp, strerror(errno));
  return DG_OK;
}

int dg_output_check(const char *path) {
  char target[DG_PATH_MAX], tmp[DG_PATH_MAX + 32];
  int st = output_target(path, target, sizeof target);
  if (st) return st;
  snprintf(tmp, sizeof tmp, "%s.tmp.%ld", target, (long)getpid());
  int fd = open(tmp, O_WRONLY | O_CREAT | O_EXCL, 0666);
  if (fd < 0) return dg_error_set(DG_EINPUT, "%s: cannot be written: %s", path, strerror(errno));
  close(fd);
  remove(tmp);
  return DG_OK;
}

int dg_atomic_commit(struct dg_atomic *a) {
  int bad = ferror(a->f);
  if (fflush(a->f) || fsync(fileno(a->f))) bad = 1;
  if (fclose(a->f)) bad = 1;
  a->f = NULL;
  if (bad || rename(a->tmp, a->path)) {
    int e = errno;
    remove(a->tmp);
    return dg_error_set(DG_EFAIL, "%s: write failed: %s", a->path, strerror(e));
  }
  return DG_OK;
}

void dg_atomic_abort(struct dg_atomic *a) {
  if (a->f) fclose(a->f);
  a->f = NULL;
  remove(a->tmp);
}

void dg_tsv_scalar(FILE *f, const char *name, double v) { fprintf(f, "# %s = %.17g\n", name, v); }

void dg_tsv_scalar_str(FILE *f, const char *name, const char *v) {
  fprintf(f, "# %s = %s\n", name, v);
}

void dg_tsv_preamble(FILE *f, const char *command, const struct dg_scene *s) {
  dg_tsv_scalar_str(f, "program", "dustgas");
  dg_tsv_scalar_str(f, "version", dg_version);
  dg_tsv_scalar_str(f, "command", command);
  dg_tsv_scalar_str(f, "scene", s->path);
  dg_tsv_scalar_str(f, "overrides", s->overrides[0] ? s->overrides : "none");
}

/* ---- HDF5 ------------------------------------------------------------------------------- */
struct dg_h5 {
  hid_t file;
  char path[DG_PATH_MAX], tmp[DG_PATH_MAX + 32];
};

/* A string attribute: variable-length UTF-8 (h5py reads it as str). */
static int attr_string(hid_t loc, const char *name, const char *v) {
  hid_t type = H5Tcopy(H5T_C_S1), space = H5Screate(H5S_SCALAR);
  H5Tset_size(type, H5T_VARIABLE);
  H5Tset_cset(type, H5T_CSET_UTF8);
  hid_t a = H5Acreate2(loc, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
  herr_t e = a < 0 ? -1 : H5Awrite(a, type, &v);
  if (a >= 0) H5Aclose(a);
  H5Sclose(space);
  H5Tclose(type);
  return e < 0 ? dg_error_set(DG_EFAIL, "HDF5: cannot write attribute %s", name) : DG_OK;
}

int dg_h5_open(struct dg_h5 **hp, const char *path, const char *command,
               const struct dg_scene *s) {
  int st = dg_h5_open_bare(hp, path);
  if (!st) st = attr_string((*hp)->file, "command", command);
  if (!st) st = attr_string((*hp)->file, "scene", s->resolved);
  if (!st) st = attr_string((*hp)->file, "scene_path", s->path);
  if (!st) st = attr_string((*hp)->file, "overrides", s->overrides[0] ? s->overrides : "none");
  if (st && *hp) dg_h5_close(*hp, 0), *hp = NULL;
  return st;
}

int dg_h5_open_bare(struct dg_h5 **hp, const char *path) {
  *hp = NULL;
  struct dg_h5 *h = calloc(1, sizeof *h);
  if (!h) return dg_error_set(DG_EFAIL, "out of memory");
  int st = output_target(path, h->path, sizeof h->path);
  if (st) {
    free(h);
    return st;
  }
  clean_stale(h->path);
  snprintf(h->tmp, sizeof h->tmp, "%s.tmp.%ld", h->path, (long)getpid());
  H5Eset_auto2(H5E_DEFAULT, NULL, NULL); /* our messages, not HDF5's stack dumps */
  h->file = H5Fcreate(h->tmp, H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (h->file < 0) {
    free(h);
    return dg_error_set(DG_EFAIL, "%s: cannot create HDF5 file", path);
  }
  *hp = h;
  st = attr_string(h->file, "program", "dustgas");
  if (!st) st = attr_string(h->file, "version", dg_version);
  if (st) dg_h5_close(h, 0), *hp = NULL;
  return st;
}

/* A scalar number attribute of the root: stored as `file`, from *v of type `mem`. */
static int attr_number(struct dg_h5 *h, const char *name, hid_t file, hid_t mem, const void *v) {
  hid_t space = H5Screate(H5S_SCALAR);
  hid_t a = H5Acreate2(h->file, name, file, space, H5P_DEFAULT, H5P_DEFAULT);
  herr_t e = a < 0 ? -1 : H5Awrite(a, mem, v);
  if (a >= 0) H5Aclose(a);
  H5Sclose(space);
  return e < 0 ? dg_error_set(DG_EFAIL, "HDF5: cannot write attribute %s", name) : DG_OK;
}

int dg_h5_attr_double(struct dg_h5 *h, const char *name, double v) {
  return attr_number(h, name, H5T_NATIVE_DOUBLE, H5T_NATIVE_DOUBLE, &v);
}

int dg_h5_attr_string(struct dg_h5 *h, const char *name, const char *v) {
  return attr_string(h->file, name, v);
}

/* A dataset with its `units` attribute. */
static herr_t write_dataset(hid_t loc, const char *name, hid_t type, int rank,
                            const hsize_t *dims, const void *data, const char *units) {
  hid_t space = H5Screate_simple(rank, dims, NULL);
  hid_t d = H5Dcreate2(loc, name, type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  herr_t e = d < 0 ? -1 : H5Dwrite(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data);
  if (e >= 0 && attr_string(d, "units", units)) e = -1;
  if (d >= 0) H5Dclose(d);
  H5Sclose(space);
  return e;
}

/* Units of a table column from its name's suffix (the TSV contract puts them there). */
static const char *column_units(const char *path) {
  static const char *const suffix[][2] = {
      {"_kg_m3", "kg m^-3"}, {"_J_m2", "J m^-2"}, {"_g_mol", "g mol^-1"}, {"_per_s", "s^-1"},
      {"_m3", "m^-3"},       {"_um", "um"},       {"_kg", "kg"},          {"_Pa", "Pa"},
      {"_AU", "AU"},         {"_yr", "yr"},       {"_K", "K"},            {"_J", "J"},
      {"_m", "m"},           {"_s", "s"},         {"_h", "h"}};
  size_t n = strlen(path);
  for (size_t i = 0; i < sizeof suffix / sizeof *suffix; i++) {
    size_t k = strlen(suffix[i][0]);
    if (n > k && !strcmp(path + n - k, suffix[i][0])) return suffix[i][1];
  }
  return "1 or reduced units, as its name in the TSV (docs)";
}

/* Create the groups of `path` ("a/b/name") and return the group that holds `name`. */
static hid_t parent_group(hid_t file, const char *path, const char **name) {
  const char *slash = strrchr(path, '/');
  *name = slash ? slash + 1 : path;
  if (!slash) return H5Gopen2(file, "/", H5P_DEFAULT);
  char group[512];
  snprintf(group, sizeof group, "%.*s", (int)(slash - path), path);
  if (H5Lexists(file, group, H5P_DEFAULT) > 0) return H5Gopen2(file, group, H5P_DEFAULT);
  hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
  H5Pset_create_intermediate_group(lcpl, 1);
  hid_t g = H5Gcreate2(file, group, lcpl, H5P_DEFAULT, H5P_DEFAULT);
  H5Pclose(lcpl);
  return g;
}

/* A double dataset of `rank` dimensions at `path` ("a/b/name"), with its units. */
static int dataset_double(struct dg_h5 *h, const char *path, int rank, const hsize_t *dim,
                          const double *v, const char *units) {
  const char *name;
  hid_t g = parent_group(h->file, path, &name);
  herr_t e = g < 0 ? -1 : write_dataset(g, name, H5T_NATIVE_DOUBLE, rank, dim, v, units);
  if (g >= 0) H5Gclose(g);
  return e < 0 ? dg_error_set(DG_EFAIL, "HDF5: cannot write %s", path) : DG_OK;
}

int dg_h5_column_double(struct dg_h5 *h, const char *path, long n, const double *v) {
  hsize_t dim[1] = {(hsize_t)n};
  return dataset_double(h, path, 1, dim, v, column_units(path));
}

int dg_h5_column_string(struct dg_h5 *h, const char *path, long n, char *const *v) {
  size_t w = 1, rows = n > 0 ? (size_t)n : 1;
  for (long i = 0; i < n; i++)
    if (strlen(v[i]) + 1 > w) w = strlen(v[i]) + 1;
  char *buf = calloc(rows, w);
  if (!buf) return dg_error_set(DG_EFAIL, "out of memory");
  for (long i = 0; i < n; i++) memcpy(buf + i * w, v[i], strlen(v[i]));
  const char *name;
  hid_t g = parent_group(h->file, path, &name), type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, w);
  hsize_t dim[1] = {(hsize_t)n};
  herr_t e = g < 0 ? -1 : write_dataset(g, name, type, 1, dim, buf, "1 (text)");
  if (g >= 0) H5Gclose(g);
  H5Tclose(type);
  free(buf);
  return e < 0 ? dg_error_set(DG_EFAIL, "HDF5: cannot write %s", path) : DG_OK;
}

int dg_h5_attr_int(struct dg_h5 *h, const char *name, int v) {
  return attr_number(h, name, H5T_STD_I32LE, H5T_NATIVE_INT, &v);
}

int dg_h5_array_int(struct dg_h5 *h, const char *path, int rank, const long *dims,
                    const int *v, const char *units) {
  hsize_t dim[3];
  for (int j = 0; j < rank && j < 3; j++) dim[j] = (hsize_t)dims[j];
  const char *name;
  hid_t g = parent_group(h->file, path, &name);
  herr_t e = g < 0 || rank > 3 ? -1 : write_dataset(g, name, H5T_NATIVE_INT, rank, dim, v, units);
  if (g >= 0) H5Gclose(g);
  return e < 0 ? dg_error_set(DG_EFAIL, "HDF5: cannot write %s", path) : DG_OK;
}

int dg_h5_array_double(struct dg_h5 *h, const char *path, int rank, const long *dims,
                       const double *v, const char *units) {
  hsize_t dim[3];
  if (rank > 3) return dg_error_set(DG_EFAIL, "HDF5: %s: rank %d", path, rank);
  for (int j = 0; j < rank; j++) dim[j] = (hsize_t)dims[j];
  return dataset_double(h, path, rank, dim, v, units ? units : column_units(path));
}

int dg_h5_scale(struct dg_h5 *h, const char *path, const char *name) {
  hid_t d = H5Dopen2(h->file, path, H5P_DEFAULT);
  herr_t e = d < 0 ? -1 : H5DSset_scale(d, name);
  if (d >= 0) H5Dclose(d);
  return e < 0 ? dg_error_set(DG_EFAIL, "HDF5: cannot make %s a dimension scale", path) : DG_OK;
}

int dg_h5_attach(struct dg_h5 *h, const char *path, int dim, const char *scale) {
  hid_t d = H5Dopen2(h->file, path, H5P_DEFAULT), s = H5Dopen2(h->file, scale, H5P_DEFAULT);
  herr_t e = d < 0 || s < 0 ? -1 : H5DSattach_scale(d, s, (unsigned)dim);
  if (d >= 0) H5Dclose(d);
  if (s >= 0) H5Dclose(s);
  return e < 0 ? dg_error_set(DG_EFAIL, "HDF5: cannot attach %s to dimension %d of %s", scale,
                              dim, path)
               : DG_OK;
}

int dg_h5_close(struct dg_h5 *h, int commit) {
  int st = DG_OK;
  if (H5Fclose(h->file) < 0) st = dg_error_set(DG_EFAIL, "%s: HDF5 close failed", h->path);
  if (commit && !st && rename(h->tmp, h->path))
    st = dg_error_set(DG_EFAIL, "%s: rename failed: %s", h->path, strerror(errno));
  if (!commit || st) remove(h->tmp);
  free(h);
  return st;
}
