/* cmd_sweep.c: placeholder until the sweep engine lands (owned by its helper). */
#include "commands.h"
#include <stdio.h>

int dg_cmd_sweep(int argc, char **argv) {
  (void)argc;
  (void)argv;
  fprintf(stderr, "dustgas sweep: not built yet\n");
  return DG_EFAIL;
}
