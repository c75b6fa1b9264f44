/* fuzz_manifest.c: libFuzzer harness of the sweep manifest loader and validator
 * (sweep_manifest.c, lex.c). The input is the manifest; a loaded one with at most 200 points
 * is validated (every value and every point through the scene loader) and its run ids
 * computed. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "sweep.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  static char path[96];
  if (!path[0]) snprintf(path, sizeof path, "/tmp/fuzz_manifest.%ld.ini", (long)getpid());
  FILE *f = fopen(path, "wb");
  if (!f) abort();
  fwrite(data, 1, size, f);
  fclose(f);
  struct dg_manifest m;
  int st = dg_manifest_load(&m, path);
  if (st && st != DG_EINPUT) abort();
  if (st) return 0;
  if (m.npoints < 1 || m.npoints > DG_SWEEP_POINTS_MAX) abort();
  if (m.npoints <= 200) {
    st = dg_manifest_validate(&m);
    if (st && st != DG_EINPUT) abort();
    char id[17];
    for (long p = 0; p < m.npoints; p++) dg_manifest_run_id(&m, p, id);
  }
  dg_manifest_free(&m);
  return 0;
}
