/* engine.h: the engines (estimate, steady, evolve, dsmc) behind one interface
 * (docs/engines.md). An engine takes a loaded scene and fills a record (record.h).
 */
#ifndef DG_ENGINE_H
#define DG_ENGINE_H
#include "dustgas.h"
#include "record.h"

/* One engine: its name, the scene sections it reads (for --help), the check of the keys it
 * requires (DG_EINPUT naming the first missing key, through dg_scene_fail), and the run that
 * fills a record from a scene. A run sets the message (dg_error_set) on failure and prints
 * nothing. A record may be filled even when the run fails (a DSMC run interrupted by
 * SIGINT: the samples so far); record->nscalar > 0 tells. */
struct dg_engine {
  const char *name;
  const char *sections;
  int (*require)(const struct dg_scene *s);
  int (*run)(const struct dg_scene *s, struct dg_record *r);
  int row_all; /* 1: no column of its table is named as one of its scalars, so a sweep can
                  collect every row (sweep.row = all; test_engine checks it) */
};

/* The engine table (engine.c), ended by an entry with name NULL. */
extern const struct dg_engine dg_engines[];
/* The engine called `name`, or NULL. */
const struct dg_engine *dg_engine_find(const char *name);
/* "estimate, steady, evolve, dsmc" (the names joined by `sep`), for messages and help. */
const char *dg_engine_names(const char *sep);

/* The runs (cmd_estimate.c, cmd_theory.c, cmd_dsmc.c). */
int dg_engine_estimate(const struct dg_scene *s, struct dg_record *r);
int dg_engine_steady(const struct dg_scene *s, struct dg_record *r);
int dg_engine_evolve(const struct dg_scene *s, struct dg_record *r);
int dg_engine_dsmc(const struct dg_scene *s, struct dg_record *r);
#endif
