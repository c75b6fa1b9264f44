/* record.h: the result record an engine fills (named scalars, named tables and named
 * matrices, each with its units), its one TSV writer, its one HDF5 writer and its reader
 * (record.c; docs/engines.md, docs/outputs.md).
 *
 * A command (command.c) writes the record's first table with the scalars to stdout and, with
 * -o, the whole record to HDF5; a sweep writes the table it collects to a point file. Both go
 * through dg_record_write, so a point file holds exactly what the command prints. Units are
 * part of the names, as everywhere in dustgas' tables (T_g_K, wall_s, tau_yr; no suffix:
 * reduced units or a pure number); a column or matrix may state them in full (its units).
 */
#ifndef DG_RECORD_H
#define DG_RECORD_H
#include "output.h"

#define DG_RECORD_NAME 64    /* longest scalar, table, column or matrix name, NUL included */
#define DG_RECORD_TABLES 8   /* tables of one record */
#define DG_RECORD_MATRICES 8 /* matrices of one record */

struct dg_record_scalar {
  char name[DG_RECORD_NAME];
  int is_text;           /* 1: the word `text`; 0: the number v */
  char text[DG_RECORD_NAME];
  double v;              /* written with %.17g: read back, the same double */
};

enum {
  DG_COLUMN_INT = 1,  /* an integer (k, a count, a 0/1 flag): an int dataset in HDF5 */
  DG_COLUMN_AXIS = 2  /* a coordinate of the rows (k, r_AU): an HDF5 dimension scale of the
                         table's other columns and of the matrices whose axis this table is */
};

/* The units of reduced-unit columns (k_B = 1 and the scene's sigma1, m1 and T_g scale). */
#define DG_UNITS_TIME "reduced time L sqrt(M/E) (the scene's sigma1, m1, T_g unit)"
#define DG_UNITS_ENERGY "reduced energy (k_B = 1, the unit of gas.T_g)"
#define DG_UNITS_A2 "1 (Sonine coefficient)"

struct dg_record_column {
  char name[DG_RECORD_NAME];
  const char *format;    /* printf format of one double: "%.17g" (exact; integers print as
                            integers, NaN as nan), or fewer digits for a statistical error */
  int species;           /* the species k of a per-species column, else 0 */
  const char *units;     /* NULL: from the name's suffix (_K: K, none: reduced or 1) */
  unsigned flags;        /* DG_COLUMN_* */
};

/* A table: its name (the HDF5 group of its columns), columns, then rows of ncol values. */
struct dg_record_table {
  char name[DG_RECORD_NAME];
  int ncol;
  struct dg_record_column *col;
  long nrow, row_cap;
  double *cell;          /* cell[r * ncol + c] */
};

/* A matrix: an array of rank 1..3, v[(i * dim[1] + j) * dim[2] + l], at an HDF5 path
 * ("sticking/f_stick"); axis[d] names the table whose DG_COLUMN_AXIS columns are the
 * coordinates of dimension d (NULL: none). */
struct dg_record_matrix {
  char path[2 * DG_RECORD_NAME];
  const char *units;
  int rank;
  long dim[3];
  const char *axis[3];
  double *v;
};

struct dg_record {
  const char *command;   /* the program's subcommand, for the preamble ("steady") */
  const struct dg_scene *scene;
  char note[512];        /* a warning for the reader ("" if none): stderr, or a point's
                            point_message */
  int nscalar, scalar_cap;
  struct dg_record_scalar *scalar;
  int ntable;            /* table[0] is the one the command prints */
  struct dg_record_table table[DG_RECORD_TABLES];
  int nmatrix;
  struct dg_record_matrix matrix[DG_RECORD_MATRICES];
  int failed;            /* an allocation failed: the record is incomplete (DG_EFAIL) */
};

/* An empty record for `command` on scene `s` (kept by pointer). */
void dg_record_init(struct dg_record *r, const char *command, const struct dg_scene *s);
void dg_record_free(struct dg_record *r);
/* Scalars, in the order they are written. */
void dg_record_num(struct dg_record *r, const char *name, double v);
void dg_record_text(struct dg_record *r, const char *name, const char *text);
/* Append a warning to the record's note (separated by "; "; cut at the note's size). */
void dg_record_note(struct dg_record *r, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/* A new table called `name`: the columns and rows that follow are its. */
void dg_record_table(struct dg_record *r, const char *name);
/* The newest table's columns first, then its rows of ncol values each. */
void dg_record_column(struct dg_record *r, const char *name, const char *format, int species);
/* The units (NULL: from the name) and DG_COLUMN_* flags of the newest column. */
void dg_record_column_is(struct dg_record *r, const char *units, unsigned flags);
void dg_record_row(struct dg_record *r, const double *v);
/* The table called `name` (NULL: the first), or NULL. */
const struct dg_record_table *dg_record_find(const struct dg_record *r, const char *name);
/* A matrix of `rank` dimensions dim[], zeroed, for the caller to fill; axis as in struct
 * dg_record_matrix (NULL: none). NULL if memory is short (the record is then failed). */
double *dg_record_matrix(struct dg_record *r, const char *path, const char *units, int rank,
                         const long *dim, const char *const *axis);

/* The TSV contract: preamble (program, version, command, scene, overrides), "# name = value"
 * scalars, then the header and rows of the table called `table` (NULL: the first; a table
 * the record lacks: none). DG_EFAIL if the record is incomplete or the write fails. */
int dg_record_write(FILE *f, const struct dg_record *r, const char *table);
/* The whole record as an HDF5 file at `path` (written atomically): the root's attributes
 * program, version, command, scene, overrides, layout = "dustgas record", layout_version and
 * every scalar (numbers as doubles, words as strings); a group per table with a dataset per
 * column (ints for DG_COLUMN_INT, each with its units, axes as dimension scales of the other
 * columns); a dataset per matrix with its units and its axes' scales. */
int dg_record_h5(const char *path, const struct dg_record *r);

/* A record read back from the lines dg_record_write wrote (a sweep's point file without its
 * trailer), every value as the text written, so that a table gathered from records repeats
 * it exactly: the scalars after the preamble, and the table's header, its rows (row[0..nrow),
 * a slice of the caller's lines) and its first and last rows (NULL without a table or
 * rows). The lines are split in place and the pointers point into them. No lines: the empty
 * record of a failed run. DG_EINPUT "line N: ..." if the lines are not a record. */
struct dg_record_text {
  int nscalar;
  char **name, **value;
  char *header, *first, *last;
  char **row;
  long nrow;
};
int dg_record_parse(char **line, long n, struct dg_record_text *t);
void dg_record_text_free(struct dg_record_text *t);
#endif
