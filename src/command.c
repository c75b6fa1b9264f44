/* command.c: the driver of every engine's subcommand (commands.h): parse, load, require, run,
 * the HDF5 file of -o, print; and the progress callback it installs (engine.h). */
#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

#include "commands.h"
#include "engine.h"

/* Progress on stderr. A status is rewritten in place on a terminal; in a log the engine
 * reports lines instead (dg_progress.tty). */
static void report(void *user, int kind, const char *text) {
  int *shown = user; /* a status line is open */
  if (kind == DG_PROGRESS_STATUS) {
    *shown = 1;
    fprintf(stderr, "\r%s   ", text);
  } else if (kind == DG_PROGRESS_END) {
    if (*shown) fprintf(stderr, "\n");
    *shown = 0;
  } else {
    fprintf(stderr, "%s\n", text);
  }
}

/* The options refused before the scene loads: the command's own check, then every output
 * file writable. */
static int check_options(const struct dg_command *c, void *out, const struct dg_args *a) {
  int st = c->setup ? c->setup(out, a) : DG_OK;
  for (int e = 0; !st && c->options[e]; e++)
    if (c->outputs >> e & 1 && a->extra_value[e]) st = dg_output_check(a->extra_value[e]);
  if (st) fprintf(stderr, "%s: %s\n", c->out_prefix, dg_error_message());
  return st;
}

/* require, run (with progress on stderr), the note, the outputs, the record on stdout. */
static int run(const struct dg_engine *e, const struct dg_args *a, const struct dg_scene *s,
               void *out) {
  const struct dg_command *c = e->command;
  int shown = 0;
  struct dg_progress p = {report, &shown, isatty(2)};
  struct dg_engine_io io = {&p, out, a->out != NULL};
  struct dg_record rec;
  dg_record_init(&rec, e->name, s);
  if (c->interrupt) c->interrupt(out, 1);
  int st = e->require(s);
  if (!st) st = e->run(s, &rec, &io);
  if (c->interrupt) c->interrupt(out, 0);
  if (rec.note[0]) fprintf(stderr, "dustgas %s: %s\n", e->name, rec.note);
  if (!st && a->out) st = dg_record_h5(a->out, &rec);
  if (!st || (c->print_failed && rec.nscalar)) {
    int st2 = dg_record_write(stdout, &rec, NULL);
    if (!st) st = st2;
  }
  if (st) fprintf(stderr, "%s: %s\n", c->prefix, dg_error_message());
  dg_record_free(&rec);
  return st;
}

int dg_command_run(const struct dg_engine *e, int argc, char **argv) {
  const struct dg_command *c = e->command;
  struct dg_args a;
  if (dg_args_parse(&a, argc, argv, c->options)) {
    fprintf(stderr, "%s: %s\n", c->prefix, dg_error_message());
    return DG_EINPUT;
  }
  if (a.help) {
    dg_args_help(e->name, c->options, c->help, e->sections);
    return 0;
  }
  void *out = c->out_size ? calloc(1, c->out_size) : NULL;
  struct dg_scene *s = malloc(sizeof *s);
  int st = !s || (c->out_size && !out) ? dg_error_set(DG_EFAIL, "out of memory") : DG_OK;
  if (st) fprintf(stderr, "%s: %s\n", c->out_prefix, dg_error_message());
  if (!st) st = check_options(c, out, &a);
  if (!st && !(st = dg_args_scene(&a, s))) st = run(e, &a, s, out);
  free(out);
  free(s);
  return st;
}
