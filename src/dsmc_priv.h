/* dsmc_priv.h (private to the DSMC files): what the parts of the engine share. The engine
 * (dsmc.h) is in six files:
 *   dsmc.c        set-up, the run loop (epochs, slices, threads), freeing;
 *   dsmc_tables.c the pair tables of the sub-systems (alias tables, slots, candidate rate);
 *   dsmc_epoch.c  epochs: exchange between sub-systems, class bounds and margins, sorting;
 *   dsmc_stage.c  a draw of candidates: random numbers, pairs, and the vectorised stage pass;
 *   dsmc_commit.c the candidate loop of a sub-system: commit in order, collisions, class
 *                 moves; the thermostat steps and synchronisation;
 *   dsmc_sample.c the sampling pass (dg_dsmc_measure);
 * and dsmc_io.c writes and reads checkpoints. */
#ifndef DG_DSMC_PRIV_H
#define DG_DSMC_PRIV_H
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "dsmc.h"
#include "rng.h"

#define L DG_DSMC_LEVELS
#define CH 256                  /* candidates drawn at a time */
#define RAISE_MARGIN 1.02f      /* a raised top bound sits this much above the speed seen */
#define PI 3.14159265358979323846
/* The positions written during a draw, hashed into a bit set of this many bits: 8 kB, in the
 * first-level cache; a draw marks at most about 4 CH positions (two grains a candidate and
 * the swaps of their class moves), so a clean grain is taken for written with probability
 * below 4 CH / DIRTY_BITS = 1.6 % (and then merely staged again). */
#define DIRTY_BITS 65536u
/* Passes over all grains run over fixed chunks of this many grains of one species, so that
 * their random numbers and the order of their sums do not depend on the thread count. */
#define CHUNK 65536u
/* The counter index of candidate n of sub-system p (rng.h): p << CAND_BITS | n, room for
 * 2^40 = 1.1e12 candidates a sub-system. */
#define CAND_BITS 40

/* The first two blocks of words of each candidate of a draw and its pairs: carrier slot,
 * partner slot, (i, l), k. */
struct pair_bufs {
  uint32_t *w[8];
  uint32_t *cx, *cy, *code, *ck;
};
/* Per-thread work space. */
struct dg_dsmc_thread {
  struct pair_bufs pr, ahead;   /* the draw being committed; the next one, drawn ahead */
  uint32_t *wb[8];              /* words 8 .. 15: the other two blocks of the draw */
  float *z[6];                  /* their OU normals */
  float *gv[6];                 /* the grains of a draw, loaded: v of a, v of b */
  uint32_t *gt[2];              /* ... and their time stamps */
  float *sv[9];                 /* staged: velocities after the thermostat (a, b), then e */
  uint8_t *sf, *sca, *scb;      /* staged: ST_* flags, the classes of a and b */
  uint32_t *now;                /* the candidates' times as time stamps (exact thermostat) */
  uint64_t *dirty;              /* positions written in this draw (DIRTY_BITS, hashed) */
  uint64_t *coll_species, *coll_pairs;
  uint64_t *stick;              /* dg_dsmc.stick of this thread's collisions (or NULL;
                                   dg_dsmc_stick_counts allocates and frees it) */
  double *q;                    /* scratch weights for table builds (K L) */
  uint32_t *sm, *lg;            /* scratch for the alias build */
  uint8_t *cls;                 /* scratch for sorting a range: its grains' classes */
  char pad[64];                 /* threads' counters on separate cache lines */
};
/* The buffers of thread space th, listed once: X(pointers, how many, elements each), where
 * `pointers` is an array of `how many` pointer fields; 0 elements: the pointers stay NULL.
 * This list drives allocation, freeing and the byte count (dsmc.c). `longest` is the most
 * grains of one species in one sub-system (the sort scratch; 8 more for skip_class). */
#define THREAD_BUFFERS(X, th, d, longest)                                                   \
  X((th)->wb, 8, CH)                                                                        \
  X((th)->pr.w, 8, CH) X(&(th)->pr.cx, 1, CH) X(&(th)->pr.cy, 1, CH)                        \
  X(&(th)->pr.code, 1, CH) X(&(th)->pr.ck, 1, CH)                                           \
  X((th)->ahead.w, 8, CH) X(&(th)->ahead.cx, 1, CH) X(&(th)->ahead.cy, 1, CH)               \
  X(&(th)->ahead.code, 1, CH) X(&(th)->ahead.ck, 1, CH)                                     \
  X((th)->z, 6, CH) X((th)->sv, 9, CH) X((th)->gv, 6, CH) X((th)->gt, 2, CH)                \
  X(&(th)->sf, 1, CH) X(&(th)->sca, 1, CH) X(&(th)->scb, 1, CH)                             \
  X(&(th)->dirty, 1, DIRTY_BITS / 64) X(&(th)->now, 1, CH)                                  \
  X(&(th)->q, 1, (size_t)(d)->K * L) X(&(th)->sm, 1, (size_t)(d)->K * L)                    \
  X(&(th)->lg, 1, (size_t)(d)->K * L) X(&(th)->coll_species, 1, (size_t)(d)->K)             \
  X(&(th)->coll_pairs, 1, (d)->opt.pair_counts ? (size_t)(d)->K * (d)->K : 0)               \
  X(&(th)->cls, 1, (size_t)(longest) + 8)

/* What the stage pass finds for a candidate (thread space sf). */
enum { ST_REJECT = 0, ST_ACCEPT = 1, ST_NULL = 2, ST_OVER = 4 };

/* calloc, recording a failure in *fail. */
static inline void *xcalloc(size_t n, size_t size, int *fail) {
  void *p = calloc(n ? n : 1, size);
  if (!p) *fail = 1;
  return p;
}
static inline struct dg_rng rng_of(const struct dg_dsmc *d) { return d->rng; }

/* The time stamp of time t: the nearest tick (t >= t_base). */
static inline uint32_t tick_at(double t_base, double inv_tick, double t) {
  return (uint32_t)(int64_t)((t - t_base) * inv_tick + 0.5);
}
static inline uint32_t tick_of(const struct dg_dsmc *d, double t) {
  return tick_at(d->t_base, d->inv_tick, t);
}

/* The (sub-system, species) index of species j in sub-system p. */
static inline size_t pk_index(const struct dg_dsmc *d, int p, int j) {
  return (size_t)p * d->K + j;
}
/* T_l = (U_l - mu)^2 from the bounds of (sub-system, species) index pi of species j: the
 * class test on |v|^2 (dsmc_commit.c: class_for). */
static inline void thresholds(struct dg_dsmc *d, size_t pi, int j) {
  const float *U = d->pU + pi * L;
  for (int l = 0; l < L; l++) d->pT[pi * L + l] = (U[l] - d->mu[j]) * (U[l] - d->mu[j]);
}
static inline void grain_swap(struct dg_grain *g, uint32_t x, uint32_t y) {
  struct dg_grain t = g[x];
  g[x] = g[y], g[y] = t;
}
static inline uint64_t chunk_end(const struct dg_dsmc *d, uint64_t ch) {
  int j = d->ch_sp[ch];
  uint64_t end = d->off[j] + d->cnt[j];
  return d->ch_lo[ch] + CHUNK < end ? d->ch_lo[ch] + CHUNK : end;
}

/* dsmc_tables.c */
/* The sub-systems' ranges and arrays, the partner tables and S_i (at set-up). */
int dg_dsmc_subs_build(struct dg_dsmc *d);
/* The table and candidate rate of sub-system p from its bounds and slots. */
void dg_dsmc_sub_table(struct dg_dsmc *d, int p, struct dg_dsmc_thread *th);
/* New slots from the levels' present sizes, then the table; the clock is re-anchored. */
void dg_dsmc_sub_rebuild(struct dg_dsmc *d, int p, struct dg_dsmc_thread *th);

/* dsmc_epoch.c */
/* The start of an epoch (exchange: after an exchange between sub-systems). */
void dg_dsmc_epoch_start(struct dg_dsmc *d, int exchange);
/* Sort species j of sub-system p into its classes; 1 when its top bound was raised. */
int dg_dsmc_sort_range(struct dg_dsmc *d, int p, int j, uint8_t *cls);

/* dsmc_stage.c */
/* Words and pairs of candidates n0 .. n0 + len - 1 of sub-system p into B (prefetch: their
 * grains too); the other words and the OU normals into th. */
void dg_dsmc_draw_front(const struct dg_dsmc *d, int p, struct pair_bufs *B, uint64_t n0,
                        int len, int prefetch);
void dg_dsmc_draw_back(const struct dg_dsmc *d, int p, struct dg_dsmc_thread *th, uint64_t n0,
                       int len);
/* The candidates' time stamps (exact thermostat), m0 + c counted from the clock's anchor. */
void dg_dsmc_draw_times(double t0, double R, uint64_t m0, double t_base, double inv_tick,
                        uint32_t *restrict now, int len);
/* Stage candidates 0 .. len-1 of the draw in th->pr; stage candidate c alone from the grain
 * store as it is now. */
void dg_dsmc_stage(const struct dg_dsmc *d, int p, struct dg_dsmc_thread *th, int len);
void dg_dsmc_stage_alone(const struct dg_dsmc *d, int p, struct dg_dsmc_thread *th, int c);

/* dsmc_commit.c */
/* Sub-system p runs its candidates up to time t_stop. */
void dg_dsmc_sub_run(struct dg_dsmc *d, int p, struct dg_dsmc_thread *th, double t_stop);
#endif
