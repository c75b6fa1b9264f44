/* dsmc.c: the DSMC engine (dsmc.h): set-up, the run loop over epochs and slices, the
 * measurement, freeing. The other parts are listed in dsmc_priv.h.
 *
 * Why this samples the process of dsmc.h exactly (up to the counted overshoots). In a
 * sub-system of volume V_p = V/P the pair (a, b), a of species i in class c_a and b of
 * species k in class c_b, must collide at rate pi sigma_ik^2 |g| / V_p. Candidates come at
 * the constant rate R = sum_{i, l} S_i dU_il cap_il (between table rebuilds), where
 * dU_il = U_il - U_i,l-1 and cap_il >= the number of grains of species i in classes >= l
 * (the level-l suffix of the species' range), S_i = sum_k c pi sigma_ik^2 capP_k / V_p. A
 * candidate draws (i, l) from an alias table of these weights, a slot uniform among cap_il
 * (empty if it falls before the suffix: a null candidate), a partner species k with weight
 * sigma_ik^2 capP_k and a slot uniform among capP_k (empty beyond the species' grains in
 * this sub-system, or on the carrier itself). The ordered pair (a, b) is thus proposed at
 * rate c pi sigma_ik^2 dU_il / V_p for every level l <= c_a, in all c pi sigma_ik^2 U_a / V_p,
 * and the unordered pair at c pi sigma_ik^2 (U_a + U_b) / V_p; accepting with probability
 * |g| / (U_a + U_b) (c = 1) or |g.e| / (U_a + U_b) with e uniform (c = 2) leaves the rate
 * pi sigma_ik^2 |g| / V_p. Classes are kept by moving a grain across class boundaries with
 * swaps (a grain's identity does not matter, only its velocity and time stamp), so a
 * grain's class is implied by its position, and the tables change only when a level outgrows
 * its slots or a top bound is raised (the tables and R are then rebuilt, which thinning
 * allows at any time). The bounds must hold for the velocity at the candidate's time: with
 * the exact thermostat a grain drifts between touches, and the margin mu covers that drift
 * except in rare cases, which show as ratios above 1 (counted as overshoots).
 *
 * Reproducibility. Candidate n of sub-system p uses only the random numbers of counter
 * (p, n) (rng.h); the exchanges and sorting passes use counters of their own. Sub-systems
 * never touch each other's grains within an epoch, so the result is the same for any thread
 * count and any order in which threads take the sub-systems. */
#include <stddef.h>
#include <omp.h>
#include <sys/mman.h>

#include "dsmc_priv.h"
#include "restitution.h"

#define SUB_GRAINS 131072u      /* a sub-system holds at least this many grains ... */
#define SUB_MAX 1024            /* ... and there are at most this many */
#define SLICES 8                /* slices of an epoch (the times a run can be stopped) */
/* At most this many species with grains: then P K L < 2^28, and the (sub-system, species,
 * level) indices of the stage pass fit the signed 32-bit indices of its gathers. */
#define MAX_SPECIES 65535
/* Time stamps: 2^32 ticks cover TICK_SPAN t_end, so that a run to t_end never re-bases them
 * and a longer one (continued from a checkpoint) seldom does. */
#define TICK_SPAN 1.25
/* A slice whose end lies beyond this many ticks from t_base first re-bases the time stamps
 * (dg_dsmc_sync): 2^32 less a margin for the rounding of tick_of. */
#define TICK_LIMIT 4294967000.0

/* The grain store: 2 MB aligned and marked for transparent huge pages, because candidates
 * touch it at random (with 4 kB pages nearly every touch of a large system is a TLB miss). */
static void *big_alloc(size_t size) {
  void *p = NULL;
  size_t align = (size_t)2 << 20;
  if (posix_memalign(&p, align, (size + align - 1) / align * align)) return NULL;
#ifdef MADV_HUGEPAGE
  madvise(p, (size + align - 1) / align * align, MADV_HUGEPAGE);
#endif
  return p;
}

#define INIT_BATCH 256 /* grains drawn at a time by init_velocities */

/* Initial velocities: Maxwellian at T0 from the INIT stream of each grain (dg_maxwell_one,
 * drawn INIT_BATCH grains at a time by dg_maxwell_fill, the grains it leaves by
 * dg_maxwell_one itself); then, per species with N_k >= 2, the mean removed and the
 * temperature scaled to T0 exactly. Two passes over the fixed chunks (sums per chunk, then
 * per species in chunk order: deterministic). DG_EFAIL without memory for the sums. */
static int init_velocities(struct dg_dsmc *d, double T0) {
  struct dg_rng rng = rng_of(d);
  double *cs = calloc(d->nchunk * 4, sizeof *cs), *sp = calloc((size_t)d->K * 5, sizeof *sp);
  if (!cs || !sp) {
    free(cs), free(sp);
    return dg_error_set(DG_EFAIL, "dsmc: out of memory for the initial velocities");
  }
#pragma omp parallel for schedule(dynamic, 4) num_threads(d->threads)
  for (uint64_t ch = 0; ch < d->nchunk; ch++) {
    int j = d->ch_sp[ch];
    double sd = sqrt(T0 / d->m[j]), s0 = 0, s1 = 0, s2 = 0, s3 = 0;
    uint32_t w[4][INIT_BATCH];
    float v[3][INIT_BATCH];
    uint8_t ok[INIT_BATCH];
    for (uint64_t a0 = d->ch_lo[ch], hi = chunk_end(d, ch); a0 < hi; a0 += INIT_BATCH) {
      int n = hi - a0 < INIT_BATCH ? (int)(hi - a0) : INIT_BATCH;
      dg_rng_fill(&rng, a0, n, 0, DG_RNG_INIT, w[0], w[1], w[2], w[3]);
      if (sd > 0) dg_maxwell_fill(n, sd, w[0], w[1], w[2], w[3], v[0], v[1], v[2], ok);
      else memset(ok, 0, (size_t)n);
      for (int i = 0; i < n; i++) {
        float u[3] = {v[0][i], v[1][i], v[2][i]};
        if (!ok[i]) dg_maxwell_one(w[0][i], w[1][i], w[2][i], w[3][i], sd, u);
        struct dg_grain *g = d->g + a0 + i;
        g->v[0] = u[0], g->v[1] = u[1], g->v[2] = u[2], g->tick = 0;
        s0 += u[0], s3 += (double)u[0] * u[0];
        s1 += u[1], s3 += (double)u[1] * u[1];
        s2 += u[2], s3 += (double)u[2] * u[2];
      }
    }
    cs[4 * ch] = s0, cs[4 * ch + 1] = s1, cs[4 * ch + 2] = s2, cs[4 * ch + 3] = s3;
  }
  for (uint64_t ch = 0; ch < d->nchunk; ch++)
    for (int c = 0; c < 4; c++) sp[5 * d->ch_sp[ch] + c] += cs[4 * ch + c];
  for (int j = 0; j < d->K; j++) {
    double n = (double)d->cnt[j], *x = sp + 5 * j;
    if (n < 2) {
      x[0] = x[1] = x[2] = 0, x[4] = 1;
      continue;
    }
    for (int c = 0; c < 3; c++) x[c] /= n;
    double v2 = x[3] - n * (x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
    x[4] = sqrt(3 * T0 * n / d->m[j] / v2);
  }
#pragma omp parallel for schedule(dynamic, 4) num_threads(d->threads)
  for (uint64_t ch = 0; ch < d->nchunk; ch++) {
    const double *x = sp + 5 * d->ch_sp[ch];
    for (uint64_t a = d->ch_lo[ch], hi = chunk_end(d, ch); a < hi; a++)
      for (int c = 0; c < 3; c++) d->g[a].v[c] = (float)((d->g[a].v[c] - x[c]) * x[4]);
  }
  free(cs), free(sp);
  return DG_OK;
}

/* The most grains of one species in one sub-system (capP, before the tables exist). */
static uint32_t longest_range(const struct dg_dsmc *d) {
  uint64_t longest = 0;
  for (int j = 0; j < d->K; j++) {
    uint64_t n = (d->cnt[j] + (uint64_t)d->P - 1) / (uint64_t)d->P;
    longest = n > longest ? n : longest;
  }
  return (uint32_t)longest;
}

/* The thread spaces and their buffers (THREAD_BUFFERS). */
static int threads_alloc(struct dg_dsmc *d) {
  int fail = 0;
  uint32_t longest = longest_range(d);
  d->thr = xcalloc(d->threads, sizeof *d->thr, &fail);
  if (fail) return dg_error_set(DG_EFAIL, "dsmc: out of memory");
  for (int t = 0; t < d->threads; t++) {
    struct dg_dsmc_thread *th = &d->thr[t];
#define ALLOC(ptrs, np, n)                                                                  \
  for (int i = 0; i < (np); i++)                                                            \
    if ((n) > 0) (ptrs)[i] = xcalloc((n), sizeof *(ptrs)[i], &fail);
    THREAD_BUFFERS(ALLOC, th, d, longest)
#undef ALLOC
  }
  return fail ? dg_error_set(DG_EFAIL, "dsmc: out of memory for thread buffers") : DG_OK;
}
static void threads_free(struct dg_dsmc *d) {
  for (int t = 0; d->thr && t < d->threads; t++) {
    struct dg_dsmc_thread *th = &d->thr[t];
#define FREE(ptrs, np, n)                                                                   \
  for (int i = 0; i < (np); i++) free((ptrs)[i]);
    THREAD_BUFFERS(FREE, th, d, 0)
#undef FREE
  }
  free(d->thr);
}
/* Bytes of the buffers of one thread space. */
static double thread_bytes(const struct dg_dsmc *d) {
  const struct dg_dsmc_thread *th = d->thr;
  size_t b = 0;
#define BYTES(ptrs, np, n) b += (size_t)(np) * (n) * sizeof *(ptrs)[0];
  THREAD_BUFFERS(BYTES, th, d, longest_range(d))
#undef BYTES
  return (double)b;
}

/* The fixed chunks of the passes over all grains (CHUNK). */
static int chunks_build(struct dg_dsmc *d) {
  uint64_t n = 0;
  for (int j = 0; j < d->K; j++) n += (d->cnt[j] + CHUNK - 1) / CHUNK;
  d->nchunk = n;
  d->ch_sp = malloc((n ? n : 1) * sizeof *d->ch_sp);
  d->ch_lo = malloc((n ? n : 1) * sizeof *d->ch_lo);
  d->ch_f = malloc((n ? n : 1) * 3 * sizeof *d->ch_f);
  if (!d->ch_sp || !d->ch_lo || !d->ch_f) return dg_error_set(DG_EFAIL, "dsmc: out of memory");
  uint64_t c = 0;
  for (int j = 0; j < d->K; j++)
    for (uint64_t a = 0; a < d->cnt[j]; a += CHUNK) d->ch_sp[c] = j, d->ch_lo[c++] = d->off[j] + a;
  return DG_OK;
}

/* the 1e-12 guards against n_k = k^-3 rounding just below an integer */
double dg_dsmc_grains(double N1, double n_k, double n_1) {
  return floor(N1 * n_k / n_1 * (1 + 1e-12));
}

int dg_dsmc_new(struct dg_dsmc **dp, const struct dg_mixture *mx, const struct dg_restitution *r,
                const struct dg_dsmc_params *p, const struct dg_dsmc_opts *o) {
  *dp = NULL;
  struct dg_dsmc *d = calloc(1, sizeof *d);
  if (!d) return dg_error_set(DG_EFAIL, "dsmc: out of memory");
  if (o) d->opt = *o;

  double n1 = mx->n[0];
  int K = 0;
  uint64_t N = 0;
  for (int j = 0; j < mx->K; j++) {
    double nk = dg_dsmc_grains(p->N1, mx->n[j], n1);
    if (!(nk < UINT32_MAX)) { /* also before the cast, which would overflow */
      free(d);
      return dg_error_set(DG_EINPUT, "species %d: N_k = N1 n_k/n1 = %g grains; at most 2^32 - 2 "
                          "in all (dsmc.N1, the size distribution)", j + 1, nk);
    }
    if (nk >= 1) K = j + 1;
    N += (uint64_t)nk;
  }
  if (K > MAX_SPECIES) {
    free(d);
    return dg_error_set(DG_EINPUT, "%d species with grains; at most %d", K, MAX_SPECIES);
  }
  if (N < 2 || N >= UINT32_MAX) {
    free(d);
    return dg_error_set(DG_EINPUT, "%llu grains; need 2 .. 2^32 - 2",
                        (unsigned long long)N);
  }
  d->K = K, d->N = N, d->T_g = mx->T_g, d->V = p->N1 / n1;
  int P = d->opt.subsystems;
  if (P <= 0)
    for (P = 1; P < SUB_MAX && (uint64_t)P * 2 * SUB_GRAINS <= N;) P *= 2;
  if (P & (P - 1) || P > SUB_MAX) {
    free(d);
    return dg_error_set(DG_EINPUT, "%d sub-systems; need a power of two up to %d", P,
                        SUB_MAX);
  }
  d->P = P;
  d->thermostat = p->thermostat, d->h = p->h, d->seed = p->seed;
  dg_rng_init(&d->rng, d->seed);
  d->threads = p->threads < 1 ? 1 : p->threads > P ? P : p->threads;
  d->r = r;
  int fail = 0;
  d->off = xcalloc(K, 8, &fail), d->cnt = xcalloc(K, 8, &fail);
  d->m = xcalloc(K, 8, &fail), d->sigma = xcalloc(K, 8, &fail), d->gamma = xcalloc(K, 8, &fail);
  d->gtick = xcalloc(K, 4, &fail), d->tgm = xcalloc(K, 4, &fail);
  d->coll_species = xcalloc(K, 8, &fail);
  if (d->opt.pair_counts) d->coll_pairs = xcalloc((size_t)K * K, 8, &fail);
  d->g = fail ? NULL : big_alloc(N * sizeof *d->g);
  if (r->varies) d->sqrt_akappa = xcalloc((size_t)K * K, 4, &fail);
  if (fail || !d->g) {
    dg_dsmc_free(d);
    return dg_error_set(DG_EFAIL, "dsmc: out of memory for %llu grains (%.2f GB)",
                        (unsigned long long)N, N * 16e-9);
  }
  uint64_t off = 0;
  for (int j = 0; j < K; j++) {
    d->cnt[j] = (uint64_t)dg_dsmc_grains(p->N1, mx->n[j], n1);
    d->off[j] = off;
    off += d->cnt[j];
    d->m[j] = mx->m[j], d->sigma[j] = mx->sigma[j];
    d->gamma[j] = d->opt.no_gas ? 0 : mx->gamma[j];
  }
  /* Time stamps: 2^32 ticks cover TICK_SPAN t_end; a longer run re-bases them. */
  d->tick = TICK_SPAN * (p->t_end > 0 ? p->t_end : 1) / 4294967296.0;
  d->inv_tick = 1 / d->tick;
  for (int j = 0; j < K; j++) {
    d->gtick[j] = (float)(d->gamma[j] * d->tick);
    d->tgm[j] = (float)(d->T_g / d->m[j]);
  }
  if (d->sqrt_akappa)
    for (int i = 0; i < K; i++)
      for (int k = 0; k < K; k++)
        d->sqrt_akappa[(size_t)i * K + k] = (float)sqrt(dg_akappa_pair(mx, r->akappa, i, k));
  int st = threads_alloc(d);
  if (!st) st = chunks_build(d);
  if (!st) st = dg_dsmc_subs_build(d);
  if (!st) st = init_velocities(d, p->T0);
  if (st) {
    dg_dsmc_free(d);
    return st;
  }
  dg_dsmc_epoch_start(d, 0);
  *dp = d;
  return DG_OK;
}

int dg_dsmc_stick_counts(struct dg_dsmc *d, const double *W) {
  int K = d->K, fail = 0;
  size_t KK = (size_t)K * K;
  d->stick_g2 = xcalloc(KK, 4, &fail);
  d->stick = xcalloc(2 * KK, 8, &fail);
  for (int t = 0; t < d->threads; t++) d->thr[t].stick = xcalloc(2 * KK, 8, &fail);
  if (fail) return dg_error_set(DG_EFAIL, "dsmc: out of memory for the sticking counts");
  /* m_eff (g.e)^2/2 < W_ad: (g.e)^2 < 2 W_ad (m_i + m_k)/(m_i m_k) */
  for (int i = 0; i < K; i++)
    for (int k = 0; k < K; k++)
      d->stick_g2[(size_t)i * K + k] =
          (float)(2 * W[(size_t)i * K + k] * (d->m[i] + d->m[k]) / (d->m[i] * d->m[k]));
  return DG_OK;
}

void dg_dsmc_free(struct dg_dsmc *d) {
  if (!d) return;
  for (int t = 0; d->thr && t < d->threads; t++) free(d->thr[t].stick);
  threads_free(d);
  free(d->off), free(d->cnt), free(d->m), free(d->sigma), free(d->gamma);
  free(d->gtick), free(d->tgm);
  free(d->coll_species), free(d->coll_pairs), free(d->g), free(d->sqrt_akappa);
  free(d->stick_g2), free(d->stick);
  free(d->sub), free(d->plo), free(d->phi), free(d->pb), free(d->pcap), free(d->pU), free(d->pT);
  free(d->mu), free(d->ptop), free(d->partner), free(d->capP), free(d->S);
  free(d->ch_sp), free(d->ch_lo), free(d->ch_f);
  free(d);
}

double dg_dsmc_bytes(const struct dg_dsmc *d) {
  size_t KL = (size_t)d->K * L;
  double b = (double)d->N * sizeof *d->g + offsetof(struct dg_dsmc, stick_g2);
  /* per species: off, cnt, m, sigma, gamma; gtick, tgm, mu, capP; S; coll_species */
  b += d->K * (8.0 * 5 + 4 * 4 + 8 + 8) + (double)d->K * d->K * sizeof *d->partner;
  b += d->P * (sizeof *d->sub + 8.0 * d->K + KL * (16.0 + sizeof *d->ptop));
  if (d->sqrt_akappa) b += 4.0 * d->K * d->K;
  if (d->coll_pairs) b += 8.0 * d->K * d->K;
  if (d->stick) /* the two pointers, the run's and the threads' counts */
    b += sizeof *d - offsetof(struct dg_dsmc, stick_g2) + (20.0 + 16.0 * d->threads) * d->K * d->K;
  b += d->threads * thread_bytes(d);
  b += d->nchunk * (4 + 8 + 24.0);
  return b;
}


/* ---- the loop ----------------------------------------------------------------------- */
/* d->st: the sub-systems' counters summed (the exchanges are counted in d->st
 * itself). */
static void stats_sum(struct dg_dsmc *d) {
  uint64_t exchanges = d->st.exchanges;
  memset(&d->st, 0, sizeof d->st);
  for (int p = 0; p < d->P; p++) {
    const struct dg_dsmc_stats *s = &d->sub[p].st;
    d->st.candidates += s->candidates, d->st.collisions += s->collisions;
    d->st.nulls += s->nulls, d->st.raises += s->raises, d->st.overshoots += s->overshoots;
    d->st.steps += s->steps, d->st.rebuilds += s->rebuilds;
  }
  d->st.exchanges = exchanges;
}

/* The threads' collision counts into the run's. */
static void merge_counts(struct dg_dsmc *d) {
  for (int t = 0; t < d->threads; t++) {
    struct dg_dsmc_thread *th = &d->thr[t];
    for (int j = 0; j < d->K; j++) d->coll_species[j] += th->coll_species[j];
    memset(th->coll_species, 0, d->K * sizeof *th->coll_species);
    if (th->coll_pairs) {
      for (size_t p = 0; p < (size_t)d->K * d->K; p++) d->coll_pairs[p] += th->coll_pairs[p];
      memset(th->coll_pairs, 0, (size_t)d->K * d->K * sizeof *th->coll_pairs);
    }
    if (th->stick) {
      for (size_t p = 0; p < 2 * (size_t)d->K * d->K; p++) d->stick[p] += th->stick[p];
      memset(th->stick, 0, 2 * (size_t)d->K * d->K * sizeof *th->stick);
    }
  }
}

int dg_dsmc_rebuild(struct dg_dsmc *d) {
  for (int p = 0; p < d->P; p++) {
    for (int j = 0; j < d->K; j++) thresholds(d, pk_index(d, p, j), j);
    dg_dsmc_sub_table(d, p, &d->thr[0]);
  }
  stats_sum(d);
  return DG_OK;
}

int dg_dsmc_advance(struct dg_dsmc *d, double t_end, volatile sig_atomic_t *stop) {
  if (!isfinite(t_end)) return dg_error_set(DG_EINPUT, "dsmc: end time %g is not finite", t_end);
  while (d->t < t_end && !(stop && *stop)) {
    double ts = d->t + d->dt_epoch / SLICES;
    if (ts > d->t_epoch) ts = d->t_epoch;
    if (ts > t_end) ts = t_end;
    if (d->thermostat == DG_THERMO_EXACT && (ts - d->t_base) * d->inv_tick > TICK_LIMIT)
      dg_dsmc_sync(d);
    if (d->threads == 1) {
      for (int p = 0; p < d->P; p++) dg_dsmc_sub_run(d, p, &d->thr[0], ts);
    } else {
#pragma omp parallel for schedule(dynamic, 1) num_threads(d->threads)
      for (int p = 0; p < d->P; p++) dg_dsmc_sub_run(d, p, &d->thr[omp_get_thread_num()], ts);
    }
    d->t = ts;
    if (d->t >= d->t_epoch) dg_dsmc_epoch_start(d, 1);
  }
  stats_sum(d);
  merge_counts(d);
  return DG_OK;
}
