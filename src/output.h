/* output.h: atomic files, TSV lines and HDF5 writers (output.c). Part of the library whose
 * umbrella is dustgas.h. */
#ifndef DG_OUTPUT_H
#define DG_OUTPUT_H
#include <stddef.h>
#include <stdio.h>
#include "scene.h"

/* Atomic files: dg_atomic_open writes to "path.tmp.PID"; dg_atomic_commit renames it onto
 * path; dg_atomic_abort removes it. */
struct dg_atomic { char path[DG_PATH_MAX], tmp[DG_PATH_MAX + 32]; FILE *f; };
int dg_atomic_open(struct dg_atomic *a, const char *path);
/* Can `path` be written (its temporary created beside it, not a directory)? Checked before a
 * run computes anything; DG_EINPUT "path: ..." if not. */
int dg_output_check(const char *path);
int dg_atomic_commit(struct dg_atomic *a);
void dg_atomic_abort(struct dg_atomic *a);
/* Scalar lines of the TSV contract: "# name = value". */
void dg_tsv_scalar(FILE *f, const char *name, double v);
void dg_tsv_scalar_str(FILE *f, const char *name, const char *v);
/* Header lines every table starts with: program, version, command, scene path and the
 * scene's command-line overrides ("none", or s->overrides). */
void dg_tsv_preamble(FILE *f, const char *command, const struct dg_scene *s);

/* HDF5 output (a record's file: dg_record_h5, record.h). The file is written under a
 * temporary name and renamed by dg_h5_close(h, 1); dg_h5_close(h, 0) removes it. The root
 * carries attributes program, version, command, scene (the resolved INI text), scene_path
 * and overrides. */
struct dg_h5;
int dg_h5_open(struct dg_h5 **h, const char *path, const char *command, const struct dg_scene *s);
int dg_h5_attr_double(struct dg_h5 *h, const char *name, double v);
int dg_h5_attr_string(struct dg_h5 *h, const char *name, const char *v);
int dg_h5_close(struct dg_h5 *h, int commit);
/* A file with only the program and version attributes (dg_h5_open adds command and scene),
 * and 1-D datasets at `path` ("columns/T_g_K"; groups are created as needed). */
int dg_h5_open_bare(struct dg_h5 **h, const char *path);
int dg_h5_column_double(struct dg_h5 *h, const char *path, long n, const double *v);
int dg_h5_column_string(struct dg_h5 *h, const char *path, long n, char *const *v);
/* Datasets of rank 1..3 (dims[0] slowest) of doubles (units NULL: from the name's suffix)
 * or of ints; an int root attribute. */
int dg_h5_array_double(struct dg_h5 *h, const char *path, int rank, const long *dims,
                       const double *v, const char *units);
int dg_h5_array_int(struct dg_h5 *h, const char *path, int rank, const long *dims,
                    const int *v, const char *units);
int dg_h5_attr_int(struct dg_h5 *h, const char *name, int v);
/* Dimension scales (HDF5 high-level H5DS): make the dataset at `path` a scale named `name`;
 * attach the scale at `scale` to dimension `dim` of the dataset at `path`. */
int dg_h5_scale(struct dg_h5 *h, const char *path, const char *name);
int dg_h5_attach(struct dg_h5 *h, const char *path, int dim, const char *scale);
#endif
