/* dsmc_io.c: checkpoints of a DSMC run (dsmc.h). The file is a fixed header, the
 * per-species arrays, the grains and the caller's doubles, in native byte order; it is
 * meant for restarting on the same machine, not for exchange (HDF5 is for that). */
#include <stdlib.h>
#include <string.h>

#include "dsmc.h"

#define MAGIC "DGDSMC01"

struct header {
  char magic[8];
  uint64_t K, N, seed, thermostat, kernel, pair_counts, grain_size;
  double t, t_base, tick, t_kick;
  uint64_t ncand, nsync, acc_kick;
  struct dg_dsmc_stats st;
  uint64_t nextra;
};

static int wr(FILE *f, const void *p, size_t size, size_t n) {
  return fwrite(p, size, n, f) == n ? 0 : 1;
}
static int rd(FILE *f, void *p, size_t size, size_t n) { return fread(p, size, n, f) == n ? 0 : 1; }

int dg_dsmc_checkpoint_write(const struct dg_dsmc *d, const char *path, const double *extra,
                             uint64_t nextra) {
  struct dg_atomic a;
  int st = dg_atomic_open(&a, path);
  if (st) return st;
  struct header h;
  memset(&h, 0, sizeof h);
  memcpy(h.magic, MAGIC, 8);
  h.K = (uint64_t)d->K, h.N = d->N, h.seed = d->seed, h.thermostat = (uint64_t)d->thermostat;
  h.kernel = (uint64_t)d->opt.kernel, h.pair_counts = d->coll_pairs != NULL;
  h.grain_size = sizeof *d->g;
  h.t = d->t, h.t_base = d->t_base, h.tick = d->tick, h.t_kick = d->t_kick;
  h.ncand = d->ncand, h.nsync = d->nsync, h.acc_kick = d->acc_kick;
  h.st = d->st, h.nextra = nextra;
  int e = wr(a.f, &h, sizeof h, 1) || wr(a.f, d->vmax, sizeof *d->vmax, (size_t)d->K) ||
          wr(a.f, d->coll_species, 8, (size_t)d->K) ||
          (d->coll_pairs && wr(a.f, d->coll_pairs, 8, (size_t)d->K * d->K)) ||
          wr(a.f, d->g, sizeof *d->g, d->N) || (nextra && wr(a.f, extra, 8, nextra));
  if (e || fflush(a.f)) {
    dg_atomic_abort(&a);
    return dg_error_set(DG_EFAIL, "dsmc: writing checkpoint %s failed", path);
  }
  return dg_atomic_commit(&a);
}

int dg_dsmc_checkpoint_read(struct dg_dsmc *d, const char *path, double **extra,
                            uint64_t *nextra) {
  *extra = NULL, *nextra = 0;
  FILE *f = fopen(path, "rb");
  if (!f) return dg_error_set(DG_EINPUT, "dsmc: cannot open checkpoint %s", path);
  struct header h;
  if (rd(f, &h, sizeof h, 1) || memcmp(h.magic, MAGIC, 8)) {
    fclose(f);
    return dg_error_set(DG_EINPUT, "dsmc: %s is not a dustgas DSMC checkpoint", path);
  }
  if (h.K != (uint64_t)d->K || h.N != d->N || h.seed != d->seed ||
      h.thermostat != (uint64_t)d->thermostat || h.kernel != (uint64_t)d->opt.kernel ||
      h.pair_counts != (d->coll_pairs != NULL) || h.grain_size != sizeof *d->g) {
    fclose(f);
    return dg_error_set(DG_EINPUT,
                        "dsmc: checkpoint %s is of another system (K %llu N %llu seed %llu; "
                        "this scene: K %d N %llu seed %lu)",
                        path, (unsigned long long)h.K, (unsigned long long)h.N,
                        (unsigned long long)h.seed, d->K, (unsigned long long)d->N, d->seed);
  }
  double *x = h.nextra ? malloc(h.nextra * 8) : NULL;
  int e = (h.nextra && !x) || rd(f, d->vmax, sizeof *d->vmax, (size_t)d->K) ||
          rd(f, d->coll_species, 8, (size_t)d->K) ||
          (d->coll_pairs && rd(f, d->coll_pairs, 8, (size_t)d->K * d->K)) ||
          rd(f, d->g, sizeof *d->g, d->N) || (h.nextra && rd(f, x, 8, h.nextra));
  fclose(f);
  if (e) {
    free(x);
    return dg_error_set(DG_EINPUT, "dsmc: checkpoint %s is truncated", path);
  }
  d->t = h.t, d->t_base = h.t_base, d->tick = h.tick, d->t_kick = h.t_kick;
  d->inv_tick = 1 / d->tick;
  for (int j = 0; j < d->K; j++) d->gtick[j] = (float)(d->gamma[j] * d->tick);
  d->ncand = h.ncand, d->nsync = h.nsync, d->acc_kick = h.acc_kick, d->st = h.st;
  uint64_t rebuilds = d->st.rebuilds;
  int st = dg_dsmc_rebuild(d);
  d->st.rebuilds = rebuilds;
  if (st) {
    free(x);
    return st;
  }
  *extra = x, *nextra = h.nextra;
  return DG_OK;
}
