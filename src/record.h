/* record.h: the result record an engine fills (named scalars and one table, units in the
 * names), its TSV and HDF5 writers and its reader (record.c; docs/engines.md).
 *
 * A command (cmd_*.c) writes the record to stdout; a sweep writes it to a point file. Both go
 * through dg_record_write, so a point file holds exactly what the command prints. Units are
 * part of the names, as everywhere in dustgas' tables (T_g_K, wall_s, tau_yr; no suffix:
 * reduced units or a pure number).
 */
#ifndef DG_RECORD_H
#define DG_RECORD_H
#include "output.h"

#define DG_RECORD_NAME 64 /* longest scalar or column name, NUL included */

struct dg_record_scalar {
  char name[DG_RECORD_NAME];
  int is_text;           /* 1: the word `text`; 0: the number v */
  char text[DG_RECORD_NAME];
  double v;              /* written with %.17g: read back, the same double */
};

struct dg_record_column {
  char name[DG_RECORD_NAME];
  const char *format;    /* printf format of one double: "%.17g" (exact; integers print as
                            integers, NaN as nan), or fewer digits for a statistical error */
  int species;           /* the species k of a per-species column, else 0 */
};

struct dg_record {
  const char *command;   /* the program's subcommand, for the preamble ("steady") */
  const struct dg_scene *scene;
  char note[512];        /* a warning for the reader ("" if none): stderr, or a point's
                            point_message */
  int nscalar, scalar_cap;
  struct dg_record_scalar *scalar;
  int ncol;
  struct dg_record_column *col;
  long nrow, row_cap;
  double *cell;          /* cell[r * ncol + c] */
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
/* The table: columns first, then rows of ncol values each. */
void dg_record_column(struct dg_record *r, const char *name, const char *format, int species);
void dg_record_row(struct dg_record *r, const double *v);
/* The TSV contract: preamble (program, version, command, scene), "# name = value" scalars,
 * the table's header and rows. DG_EFAIL if the record is incomplete or the write fails. */
int dg_record_write(FILE *f, const struct dg_record *r);
/* Every scalar as an attribute of the HDF5 root (numbers as doubles, words as strings). */
int dg_record_h5_attrs(struct dg_h5 *h, const struct dg_record *r);
/* The table as one dataset a column, GROUP/<column name>, each with its units attribute. */
int dg_record_h5_table(struct dg_h5 *h, const struct dg_record *r, const char *group);
/* The same with the columns named in `ints` (NULL-terminated) as ints, and those named in
 * `axes` as dimension scales attached to the rows of every other column. */
int dg_record_h5_table_axes(struct dg_h5 *h, const struct dg_record *r, const char *group,
                            const char *const *ints, const char *const *axes);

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
