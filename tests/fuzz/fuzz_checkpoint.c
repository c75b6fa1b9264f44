/* fuzz_checkpoint.c: libFuzzer harness of the DSMC checkpoint reader (dsmc_io.c). One small
 * system (the Fig. 1 scene at N1 = 100: 4 species, 116 grains) is built once; each input is
 * written as a checkpoint, its last 4 bytes replaced by the crc32 of the rest (so that the
 * fuzzer gets past the checksum to the field checks), and read into the system. A state that
 * is accepted must run: it is advanced by 0.01 time units and measured. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <zlib.h>

#include "dustgas.h"
#include "dsmc.h"

static struct dg_scene s;
static struct dg_mixture mx;
static struct dg_restitution r;
static struct dg_dsmc *d;
static char path[96];

int LLVMFuzzerInitialize(int *argc, char ***argv) {
  (void)argc, (void)argv;
  char *ov[] = {"dsmc.N1=100", "dsmc.t_end=1", "dsmc.transient=0.5", "dsmc.samples=3",
                "dsmc.threads=1"};
  if (dg_scene_load(&s, "scenes/dsmc-fig1.ini", 5, ov) ||
      dg_mixture_create(&mx, &s.mixture, &s.gas) || dg_restitution_create(&r, &s.collisions) ||
      dg_dsmc_new(&d, &mx, &r, &s.dsmc, NULL)) {
    fprintf(stderr, "fuzz_checkpoint: %s (run from the repository root)\n", dg_error_message());
    abort();
  }
  snprintf(path, sizeof path, "/tmp/fuzz_checkpoint.%ld", (long)getpid());
  /* a seed: the checkpoint of this system after a short run (also written as seed file when
   * DG_FUZZ_SEED names one) */
  dg_dsmc_advance(d, 0.1, NULL);
  double extra[2] = {1, 0};
  const char *seed = getenv("DG_FUZZ_SEED");
  if (seed && dg_dsmc_checkpoint_write(d, &s, seed, extra, 2)) abort();
  return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  uint8_t *buf = malloc(size + 4);
  memcpy(buf, data, size);
  size_t n = size;
  if (n >= 4) {
    n -= 4;
    uint32_t crc = (uint32_t)crc32_z(crc32_z(0, NULL, 0), buf, n);
    memcpy(buf + n, &crc, 4);
    n += 4;
  }
  FILE *f = fopen(path, "wb");
  if (!f) abort();
  fwrite(buf, 1, n, f);
  fclose(f);
  free(buf);
  double *x = NULL;
  uint64_t nx = 0;
  int st = dg_dsmc_checkpoint_read(d, &s, path, &x, &nx);
  if (st && st != DG_EINPUT) abort();
  if (!st) {
    double T[8], a2[8];
    dg_dsmc_advance(d, d->t + 0.01, NULL);
    dg_dsmc_measure(d, T, a2);
  }
  free(x);
  return 0;
}
