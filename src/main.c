/* main.c: the dustgas command: the subcommands (one an engine of engine.h, then eps and
 * sweep), --help, --version. */
#include <stdio.h>
#include <string.h>

#include "dustgas.h"
#include "commands.h"
#include "engine.h"

/* The subcommands beyond the engines (engine.h's table gives the others). */
static const struct {
  const char *name, *summary;
  int (*run)(int argc, char **argv); /* argv[0] is the subcommand name */
} others[] = {
    {"eps", "restitution coefficient against impact speed (series and exact)", dg_cmd_eps},
    {"sweep", "expand a sweep manifest into a job table, run it, collect tables",
     dg_cmd_sweep},
};
#define NOTHERS (sizeof others / sizeof others[0])

static void usage(FILE *f) {
  fprintf(f,
          "usage: dustgas SUBCOMMAND SCENE.ini [section.key=value ...] [options]\n"
          "       dustgas SUBCOMMAND --help (its options) | dustgas --help | dustgas --version\n\n"
          "Size-polydisperse dust in a molecular gas (Osinsky, Bodrova, Brilliantov).\n"
          "Tables go to stdout as TSV ('# name = value' scalars, a header, rows);\n"
          "diagnostics to stderr. Exit status: 0 ok, 1 run failed, 2 bad input.\n\n"
          "subcommands:\n");
  for (const struct dg_engine *e = dg_engines; e->name; e++)
    fprintf(f, "  %-9s %s\n", e->name, e->summary);
  for (size_t i = 0; i < NOTHERS; i++) fprintf(f, "  %-9s %s\n", others[i].name, others[i].summary);
}

/* Every byte written to stdout must arrive: a failed write, flush or close is exit 1. */
static int finish(int st) {
  int bad = ferror(stdout);
  if (fflush(stdout)) bad = 1;
  if (fclose(stdout)) bad = 1;
  if (bad) {
    perror("dustgas: writing stdout");
    return st ? st : DG_EFAIL;
  }
  return st;
}

static int run(int argc, char **argv) {
  if (argc < 2) {
    usage(stderr);
    return DG_EINPUT;
  }
  if (!strcmp(argv[1], "--help") || !strcmp(argv[1], "-h")) {
    usage(stdout);
    return 0;
  }
  if (!strcmp(argv[1], "--version")) {
    printf("dustgas %s\n", dg_version);
    return 0;
  }
  const struct dg_engine *e = dg_engine_find(argv[1]);
  if (e) return dg_command_run(e, argc - 1, argv + 1);
  for (size_t i = 0; i < NOTHERS; i++)
    if (!strcmp(argv[1], others[i].name)) return others[i].run(argc - 1, argv + 1);
  fprintf(stderr, "dustgas: unknown subcommand '%s' (try dustgas --help)\n", argv[1]);
  return DG_EINPUT;
}

int main(int argc, char **argv) { return finish(run(argc, argv)); }
