/* cmd_dsmc.c: placeholder until the dsmc engine lands (owned by its helper). */
#include "commands.h"
#include <stdio.h>

int dg_cmd_dsmc(int argc, char **argv) {
  (void)argc;
  (void)argv;
  fprintf(stderr, "dustgas dsmc: not built yet\n");
  return DG_EFAIL;
}
