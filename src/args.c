/* args.c: the command line shared by the scene-driven subcommands (commands.h). */
#include <stdio.h>
#include <string.h>

#include "commands.h"

const char *const dg_args_h5[] = {"-o OUT.h5", NULL};

int dg_args_parse(struct dg_args *a, int argc, char **argv, const char *const *extra) {
  memset(a, 0, sizeof *a);
  a->override = argv + argc; /* overrides are gathered at the front of argv below */
  char **ov = argv + 1;
  int nov = 0;
  for (int i = 1; i < argc; i++) {
    const char *arg = argv[i];
    if (!strcmp(arg, "--help") || !strcmp(arg, "-h")) {
      a->help = 1;
      return DG_OK;
    }
    int matched = 0;
    for (int e = 0; extra && extra[e] && !matched; e++) {
      size_t n = strcspn(extra[e], " ");
      if (strncmp(arg, extra[e], n) || arg[n]) continue;
      if (++i >= argc)
        return dg_error_set(DG_EINPUT, "%s: %s needs a value (%s)", argv[0], arg, extra[e] + n + 1);
      if (a->extra_value[e])
        return dg_error_set(DG_EINPUT, "%s: %s given twice", argv[0], arg);
      a->extra_value[e] = argv[i];
      if (!strcmp(arg, "-o")) a->out = argv[i];
      matched = 1;
    }
    if (matched) continue;
    if (arg[0] == '-')
      return dg_error_set(DG_EINPUT, "%s: '%s' is not one of its options (dustgas %s --help)",
                          argv[0], arg, argv[0]);
    if (strchr(arg, '=')) {
      ov[nov++] = argv[i]; /* in place: argv entries before i are already consumed */
      continue;
    }
    if (a->scene)
      return dg_error_set(DG_EINPUT, "%s: one scene only ('%s' and '%s')", argv[0], a->scene,
                          arg);
    a->scene = arg;
  }
  a->override = ov;
  a->noverride = nov;
  if (!a->scene) return dg_error_set(DG_EINPUT, "%s: no scene file given (try --help)", argv[0]);
  return DG_OK;
}

void dg_args_help(const char *name, const char *const *extra, const char *description,
                  const char *sections) {
  printf("usage: dustgas %s SCENE.ini [section.key=value ...]", name);
  for (int e = 0; extra && extra[e]; e++) printf(" [%s]", extra[e]);
  printf("\n\n%s\n\n"
         "Scene keys (INI sections; any key can be overridden as section.key=value):\n",
         description);
  dg_scene_print_keys(stdout, sections);
}

int dg_args_scene(const struct dg_args *a, struct dg_scene *s) {
  int st = dg_scene_load(s, a->scene, a->noverride, a->override);
  if (st) fprintf(stderr, "dustgas: %s\n", dg_error_message());
  return st;
}
