/* commands.h: the subcommands of bin/dustgas and the argument handling they share. */
#ifndef DG_COMMANDS_H
#define DG_COMMANDS_H
#include "dustgas.h"

struct dg_engine;
struct dg_args;
struct dg_record;

/* The command of an engine (engine.h, its entry's `command`): what it adds to the driver
 * dg_command_run. The driver parses the command line, loads the scene, runs the engine's
 * require and run, prints the record's note on stderr, writes the whole record to the HDF5
 * file of -o (dg_record_h5) and prints the record on stdout; these are the parts that differ
 * between engines. */
struct dg_command {
  const char *help;            /* the description of NAME --help */
  const char *const *options;  /* its options, "-o OUT.h5" ... (struct dg_args), NULL-ended */
  unsigned outputs;            /* bit e set: the value of options[e] is a file it writes,
                                  checked writable before the scene loads */
  const char *prefix;          /* of its failure messages: "dustgas" or "dustgas steady" */
  const char *out_prefix;      /* of an option refused before the scene loads */
  int print_failed;            /* 1: a failed run's record is printed when it has scalars
                                  (an interrupted DSMC run: its samples so far) */
  size_t out_size;             /* bytes of its output state, io->out of the run (0: none) */
  /* The option values into the output state; DG_EINPUT with the message set. NULL: none. */
  int (*setup)(void *out, const struct dg_args *a);
  /* Around require and run (1 before, 0 after): dsmc's SIGINT handler. NULL: none. */
  void (*interrupt)(void *out, int on);
};
extern const struct dg_command dg_command_estimate, dg_command_steady, dg_command_evolve,
    dg_command_dsmc;

/* `dustgas NAME SCENE.ini [section.key=value ...] [options]` for engine e (argv[0] = NAME):
 * the exit status (0, 1 run failed, 2 bad input). */
int dg_command_run(const struct dg_engine *e, int argc, char **argv);

/* The subcommands that are not engines. */
int dg_cmd_eps(int argc, char **argv);
int dg_cmd_sweep(int argc, char **argv);

/* Parsed command line shared by the scene-driven subcommands:
 *   SUBCOMMAND SCENE.ini [section.key=value ...] [options]
 * `extra` lists the options the subcommand honours, each a flag and the name of its value
 * ("-o OUT.h5", "--checkpoint FILE"); any other option is refused. Their values land in
 * extra_value[] in the same order (NULL when absent); -o also in `out`. */
struct dg_args {
  const char *scene;
  const char *out;            /* -o FILE, or NULL */
  int noverride;
  char **override;
  const char *extra_value[4];  /* values of the options in `extra`, in its order */
  int help;                   /* --help was given */
};
/* The options of a command whose one option is -o OUT.h5. */
extern const char *const dg_args_h5[];
/* Returns DG_OK, or DG_EINPUT with the message set. */
int dg_args_parse(struct dg_args *a, int argc, char **argv, const char *const *extra);
/* Print the subcommand's help: usage line (with the options of `extra`), description, and
 * the scene keys of `sections`. */
void dg_args_help(const char *name, const char *const *extra, const char *description,
                  const char *sections);
/* Load the scene named by the arguments; on error print the message and return 2. */
int dg_args_scene(const struct dg_args *a, struct dg_scene *s);
#endif
