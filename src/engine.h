/* engine.h: the engines (estimate, steady, evolve, dsmc) behind one interface
 * (docs/engines.md). An engine takes a loaded scene and fills a record (record.h).
 */
#ifndef DG_ENGINE_H
#define DG_ENGINE_H
#include "dustgas.h"
#include "record.h"

/* Progress of a long run for the user who waits. An engine prints nothing: it hands its
 * progress to the callback the command installs (command.c); a sweep's point installs none,
 * and stays quiet. */
enum {
  DG_PROGRESS_LINE,   /* a line of its own (text without its newline) */
  DG_PROGRESS_STATUS, /* a status the next one replaces, rewritten in place */
  DG_PROGRESS_END     /* the run is over: a status line shown is closed */
};
struct dg_progress {
  void (*report)(void *user, int kind, const char *text);
  void *user;
  int tty; /* 1: the reader is a terminal, where a status can be rewritten in place */
};
/* Format and report to p (NULL: nothing). */
void dg_progress_say(const struct dg_progress *p, int kind, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

/* What a command hands a run besides the scene; a sweep's point hands NULL (no progress, no
 * outputs beyond the record). */
struct dg_engine_io {
  const struct dg_progress *progress; /* NULL: quiet */
  void *out;   /* the command's option state (its struct, zeroed, of the command's out_size
                  bytes: commands.h); NULL: none */
  int whole;   /* 1: the whole record is written (-o, or a sweep collecting a table other
                  than the first): the engine adds its tables and matrices beyond the first */
};

struct dg_command; /* the engine's command: help, options and their hooks (commands.h) */

/* One engine: its name, the summary of its subcommand, the scene sections it reads (for
 * --help), the check of the keys it requires (DG_EINPUT naming the first missing key, through
 * dg_scene_fail), and the run that fills a record from a scene. A run sets the message
 * (dg_error_set) on failure and prints nothing. A record may be filled even when the run
 * fails (a DSMC run interrupted by SIGINT: the samples so far); record->nscalar > 0 tells. */
struct dg_engine {
  const char *name;
  const char *summary;
  const char *sections;
  int (*require)(const struct dg_scene *s);
  int (*run)(const struct dg_scene *s, struct dg_record *r, const struct dg_engine_io *io);
  int row_all; /* 1: no column of its first table nor of `tables` is named as one of its
                  scalars, so a sweep can collect every row (sweep.row = all; test_engine
                  checks it) */
  const char *tables; /* its tables beyond the first that a sweep can collect (sweep.table),
                         space-separated ("": none) */
  const char *first;  /* the names its first table takes (by scene), space-separated: the
                         first of a list in sweep.table may be one of them */
  const struct dg_command *command;
};

/* The engine table (engine.c), ended by an entry with name NULL. */
extern const struct dg_engine dg_engines[];
/* 1 if `table` is one of e->tables. */
int dg_engine_table(const struct dg_engine *e, const char *table);
/* 1 if `word` is one of the space-separated words of `list`. */
int dg_word_in(const char *list, const char *word);
/* The engine called `name`, or NULL. */
const struct dg_engine *dg_engine_find(const char *name);
/* "estimate, steady, evolve, dsmc" (the names joined by `sep`), for messages and help. */
const char *dg_engine_names(const char *sep);

/* The runs, each in an engine file next to the modules it drives, with its command there:
 * astro_engine.c (estimate), theory_engine.c (steady, evolve), dsmc_engine.c (dsmc). */
int dg_engine_estimate(const struct dg_scene *s, struct dg_record *r,
                       const struct dg_engine_io *io);
int dg_engine_steady(const struct dg_scene *s, struct dg_record *r, const struct dg_engine_io *io);
int dg_engine_evolve(const struct dg_scene *s, struct dg_record *r, const struct dg_engine_io *io);
int dg_engine_dsmc(const struct dg_scene *s, struct dg_record *r, const struct dg_engine_io *io);
#endif
