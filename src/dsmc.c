/* dsmc.c: the DSMC engine (dsmc.h): set-up, the pair table, the collision step, the
 * thermostats and the batched parallel loop. Checkpoints are in dsmc_io.c.
 *
 * The parallel scheme. Candidates are numbered n = 0, 1, 2, ... and candidate n uses only the
 * random numbers of counter n (rng.h), so the sequence of candidates is fixed by the seed. A
 * batch of B consecutive candidates is split into T contiguous pieces, one per thread:
 *   A. each thread draws its candidates' pairs and grains, prefetches the grains and enters
 *      their indices in its own hash set;
 *   B. each thread runs its candidates in order, except that a candidate of thread t that
 *      touches a grain also touched by a thread s < t (or by one of t's own deferred
 *      candidates) is deferred;
 *   C. one thread replays the deferred candidates in their order.
 * Every grain therefore sees its candidates in the serial order: the result is the serial
 * algorithm's, bit for bit, for any thread count and any split of the batch (the split
 * follows the threads' measured speeds). The species bounds and the candidate rate are
 * frozen within a batch and updated between batches; that is part of the algorithm, not of
 * the threading. Conflicts are rare ((2B)^2/N per batch), so the replay costs little. */
#include <math.h>
#include <omp.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>

#include "dsmc.h"
#include "rng.h"

#define BATCH_MAX 16384u        /* candidates per batch, all threads together: N/64 within */
#define BATCH_MIN 512u          /* these bounds (depends on N only, never on the threads) */
#ifndef PREFETCH
#define PREFETCH 12             /* candidates ahead whose grains are prefetched */
#endif
#define SERIAL_BELOW 262144u    /* fewer grains: one thread (conflicts would dominate) */
#define RAISE_MARGIN 1.02f      /* a raised bound sits this much above the speed seen */
#define PI 3.14159265358979323846

static int chunks_build(struct dg_dsmc *d);
static inline uint64_t chunk_end(const struct dg_dsmc *d, uint64_t ch);

struct dg_dsmc_thread {
  uint32_t *ga, *gb, *code;     /* the batch piece: grains and pair code of each candidate */
  uint32_t *wacc, *wphi;        /* its acceptance and azimuth words */
  float *z[6];                  /* its OU noise: three normals for each grain */
  uint32_t *w[4];               /* scratch words */
  uint32_t *defer;              /* positions deferred in phase B */
  int ndefer;
  uint32_t *hash, *dirty;       /* open-addressing sets of grain index + 1 */
  uint32_t hmask;
  float *vseen;                 /* largest speed seen above the bound, per species */
  int raised;
  struct dg_dsmc_stats st;      /* this batch's counts */
  uint64_t *coll_species, *coll_pairs;
  uint64_t n0;                  /* first candidate of the piece */
  int len;                      /* candidates in the piece */
  double share, run_s;          /* fraction of a batch this thread takes; its last phase B time */
  char pad[64];
};

/* ---- small helpers ------------------------------------------------------------------- */
static inline uint32_t hslot(uint32_t key, uint32_t mask) { return (key * 0x9E3779B1u) & mask; }
static inline void hset_put(uint32_t *h, uint32_t mask, uint32_t g) {
  uint32_t key = g + 1, s = hslot(key, mask);
  while (h[s] && h[s] != key) s = (s + 1) & mask;
  h[s] = key;
}
static inline int hset_has(const uint32_t *h, uint32_t mask, uint32_t g) {
  uint32_t key = g + 1, s = hslot(key, mask);
  while (h[s]) {
    if (h[s] == key) return 1;
    s = (s + 1) & mask;
  }
  return 0;
}

static struct dg_rng rng_of(const struct dg_dsmc *d) { return d->rng; }

/* The time stamp of time t: the nearest tick (t >= t_base). */
static inline uint32_t tick_of(const struct dg_dsmc *d, double t) {
  return (uint32_t)(int64_t)((t - d->t_base) * d->inv_tick + 0.5);
}

/* The Ornstein-Uhlenbeck factors over dt for species j: v <- f v + s z, z ~ N(0, I),
 * f = exp(-gamma dt), s^2 = (T_g/m)(1 - f^2). 1 - f^2 comes from expm1 so that it keeps its
 * relative precision when gamma dt is small. */
static inline void ou_factors(const struct dg_dsmc *d, int j, double dt, float *f, float *s2) {
  double em = expm1(-d->gamma[j] * dt);
  *f = (float)(1 + em);
  *s2 = (float)(d->T_g / d->m[j] * (-em * (2 + em)));
}
/* expm1(-y), y >= 0, in float: below 1/2 the Taylor series in nested form (error y^9/9!,
 * 1e-8 relative), above it expf (no cancellation there). */
static inline float expm1_neg(float y) {
  if (y >= 0.5f) return expf(-y) - 1;
  return -y * (1 - y * (1.f / 2) * (1 - y * (1.f / 3) * (1 - y * (1.f / 4) * (1 - y * (1.f / 5) *
         (1 - y * (1.f / 6) * (1 - y * (1.f / 7) * (1 - y * (1.f / 8))))))));
}

/* ---- the collision rule -------------------------------------------------------------- */
/* Eq. v1v2 with m_eff = m_a m_b/(m_a + m_b): v_a -= (m_eff/m_a)(1+eps)(g.e)e,
 * v_b += (m_eff/m_b)(1+eps)(g.e)e. The kinetic energy drops by (1-eps^2) m_eff (g.e)^2/2. */
void dg_dsmc_collide(float va[3], float vb[3], double ma, double mb, const float e[3],
                     double eps) {
  float ge = (va[0] - vb[0]) * e[0] + (va[1] - vb[1]) * e[1] + (va[2] - vb[2]) * e[2];
  float p = (float)((1 + eps) * ge);
  float ca = (float)(mb / (ma + mb)) * p, cb = (float)(ma / (ma + mb)) * p;
  for (int c = 0; c < 3; c++) {
    va[c] -= ca * e[c];
    vb[c] += cb * e[c];
  }
}

/* ---- the pair table ------------------------------------------------------------------ */
/* Candidate rate of the species pair (i, k): Npairs pi sigma_ik^2 (vmax_i + vmax_k) / V, twice
 * that for the paper's kernel (e uniform: the acceptance |g.e| averages |g|/2). */
static double pair_rate(const struct dg_dsmc *d, int i, int k) {
  double np = i == k ? 0.5 * (double)d->cnt[i] * ((double)d->cnt[i] - 1)
                     : (double)d->cnt[i] * (double)d->cnt[k];
  double s = 0.5 * (d->sigma[i] + d->sigma[k]);
  double w = np * PI * s * s * ((double)d->vmax[i] + d->vmax[k]) / d->V;
  return d->opt.kernel == DG_KERNEL_PAPER ? 2 * w : w;
}

/* Vose's alias method over the K (K+1)/2 pairs i <= k. */
static int alias_build(struct dg_dsmc *d) {
  uint32_t P = d->npairs, *small = malloc(P * sizeof *small), *large = malloc(P * sizeof *large);
  double *q = malloc(P * sizeof *q);
  if (!small || !large || !q) {
    free(small), free(large), free(q);
    return dg_error_set(DG_EFAIL, "dsmc: out of memory for the pair table");
  }
  double R = 0;
  uint32_t p = 0, best = 0;
  for (int i = 0; i < d->K; i++)
    for (int k = i; k < d->K; k++, p++) {
      q[p] = pair_rate(d, i, k);
      R += q[p];
      if (q[p] > q[best]) best = p;
      d->alias[p].self = d->alias[p].alias = (uint32_t)i << 16 | (uint32_t)k;
    }
  d->R = R;
  uint32_t ns = 0, nl = 0;
  for (p = 0; p < P; p++) {
    q[p] *= P / R;
    if (q[p] < 1) small[ns++] = p;
    else large[nl++] = p;
  }
  while (ns && nl) {
    uint32_t s = small[--ns], l = large[nl - 1];
    d->alias[s].thresh = (uint32_t)(q[s] * 4294967296.0);
    d->alias[s].alias = d->alias[l].self;
    q[l] -= 1 - q[s];
    if (q[l] < 1) {
      nl--;
      small[ns++] = l;
    }
  }
  /* Leftovers have q = 1 up to round-off. A pair of weight 0 (the self pair of a species of
   * one grain) must never be drawn, even then: it keeps q = 0 and an alias of positive
   * weight (the heaviest pair). */
  while (nl) d->alias[large[--nl]].thresh = UINT32_MAX;
  while (ns) {
    uint32_t l = small[--ns];
    d->alias[l].thresh = q[l] > 0.5 ? UINT32_MAX : (uint32_t)(q[l] * 4294967296.0);
    d->alias[l].alias = d->alias[best].self;
  }
  free(small), free(large), free(q);
  d->st.rebuilds++;
  return DG_OK;
}

int dg_dsmc_rebuild(struct dg_dsmc *d) { return alias_build(d); }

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

/* ---- set-up ------------------------------------------------------------------------- */
static void *xcalloc(size_t n, size_t size, int *fail) {
  void *p = calloc(n ? n : 1, size);
  if (!p) *fail = 1;
  return p;
}

/* Initial velocities: Maxwellian at T0 from the INIT stream of each grain; then, per species
 * with N_k >= 2, the mean removed and the temperature scaled to T0 exactly. Two passes over
 * the fixed chunks (sums per chunk, then per species in chunk order: deterministic). */
static void init_velocities(struct dg_dsmc *d, double T0) {
  struct dg_rng rng = rng_of(d);
  double *cs = calloc(d->nchunk * 4, sizeof *cs), *sp = calloc((size_t)d->K * 5, sizeof *sp);
  if (!cs || !sp) { /* no memory for the correction: keep the raw Maxwellian */
    free(cs), free(sp);
    cs = sp = NULL;
  }
#pragma omp parallel for schedule(dynamic, 4) num_threads(d->threads)
  for (uint64_t ch = 0; ch < d->nchunk; ch++) {
    int j = d->ch_sp[ch];
    double sd = sqrt(T0 / d->m[j]), s[4] = {0, 0, 0, 0};
    for (uint64_t a = d->ch_lo[ch], hi = chunk_end(d, ch); a < hi; a++) {
      uint32_t w[4];
      double z[4];
      dg_rng_block(&rng, a, 0, DG_RNG_INIT, w);
      dg_normal2(w[0], w[1], &z[0], &z[1]);
      dg_normal2(w[2], w[3], &z[2], &z[3]);
      for (int c = 0; c < 3; c++) {
        float v = (float)(sd * z[c]);
        d->g[a].v[c] = v;
        s[c] += v, s[3] += (double)v * v;
      }
      d->g[a].tick = 0;
    }
    if (cs)
      for (int c = 0; c < 4; c++) cs[4 * ch + c] = s[c];
  }
  if (!cs) return;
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
}

static int threads_alloc(struct dg_dsmc *d) {
  /* a piece is at most 1.5/T of a batch (the load balance below keeps it there) */
  int fail = 0, C = d->threads == 1 ? d->opt.batch : (3 * d->opt.batch) / (2 * d->threads) + 2;
  uint32_t H = 1;
  while (H < 4u * (uint32_t)C) H <<= 1; /* 2C keys at most: load factor <= 1/2 */
  d->thr = xcalloc(d->threads, sizeof *d->thr, &fail);
  if (fail) return dg_error_set(DG_EFAIL, "dsmc: out of memory");
  for (int t = 0; t < d->threads; t++) {
    struct dg_dsmc_thread *th = &d->thr[t];
    th->ga = xcalloc(C, 4, &fail), th->gb = xcalloc(C, 4, &fail);
    th->wacc = xcalloc(C, 4, &fail);
    th->wphi = xcalloc(C, 4, &fail);
    for (int c = 0; c < 6; c++) th->z[c] = xcalloc(C, 4, &fail);
    for (int c = 0; c < 4; c++) th->w[c] = xcalloc(C, 4, &fail);
    th->code = xcalloc(C, 4, &fail), th->defer = xcalloc(C, 4, &fail);
    if (d->threads > 1) th->hash = xcalloc(H, 4, &fail), th->dirty = xcalloc(H, 4, &fail);
    th->hmask = H - 1;
    th->share = 1.0 / d->threads;
    th->vseen = xcalloc(d->K, sizeof(float), &fail);
    th->coll_species = xcalloc(d->K, 8, &fail);
    if (d->opt.pair_counts) th->coll_pairs = xcalloc((size_t)d->K * d->K, 8, &fail);
  }
  return fail ? dg_error_set(DG_EFAIL, "dsmc: out of memory for thread buffers") : DG_OK;
}

int dg_dsmc_create(struct dg_dsmc **dp, const struct dg_mixture *mx,
                   const struct dg_restitution *r, int eps_model, double akappa,
                   const struct dg_dsmc_params *p, const struct dg_dsmc_opts *o) {
  *dp = NULL;
  struct dg_dsmc *d = calloc(1, sizeof *d);
  if (!d) return dg_error_set(DG_EFAIL, "dsmc: out of memory");
  if (o) d->opt = *o;

  double n1 = mx->n[0];
  /* N_k = floor(N1 n_k / n1); the 1e-12 guards against n_k = k^-3 rounding just below. */
  int K = 0;
  uint64_t N = 0;
  for (int j = 0; j < mx->K; j++) {
    double nk = floor(p->N1 * mx->n[j] / n1 * (1 + 1e-12));
    if (nk >= 1) K = j + 1;
    N += (uint64_t)nk;
  }
  if (K > 65535) {
    free(d);
    return dg_error_set(DG_EINPUT, "dsmc: %d species with grains; at most 65535", K);
  }
  if (N < 2 || N >= UINT32_MAX) {
    free(d);
    return dg_error_set(DG_EINPUT, "dsmc: %llu grains; need 2 .. 2^32 - 2 (dsmc.N1)",
                        (unsigned long long)N);
  }
  d->K = K, d->N = N, d->T_g = mx->T_g, d->V = p->N1 / n1;
  if (d->opt.batch <= 0) {
    uint64_t b = N / 64;
    d->opt.batch = (int)(b < BATCH_MIN ? BATCH_MIN : b > BATCH_MAX ? BATCH_MAX : b);
  }
  d->thermostat = p->thermostat, d->h = p->h, d->seed = p->seed;
  dg_rng_init(&d->rng, d->seed);
  d->threads = p->threads < 1 ? 1 : p->threads;
  if (N < SERIAL_BELOW) d->threads = 1;
  d->r = r;
  d->eps_const = eps_model == DG_EPS_CONSTANT;
  d->epsilon = r->epsilon;
  int fail = 0;
  d->off = xcalloc(K, 8, &fail), d->cnt = xcalloc(K, 8, &fail);
  d->m = xcalloc(K, 8, &fail), d->sigma = xcalloc(K, 8, &fail), d->gamma = xcalloc(K, 8, &fail);
  d->vmax = xcalloc(K, 4, &fail);
  d->gtick = xcalloc(K, 4, &fail), d->tgm = xcalloc(K, 4, &fail);
  d->coll_species = xcalloc(K, 8, &fail);
  if (d->opt.pair_counts) d->coll_pairs = xcalloc((size_t)K * K, 8, &fail);
  d->npairs = (uint32_t)((uint64_t)K * (K + 1) / 2);
  d->alias = xcalloc(d->npairs, sizeof *d->alias, &fail);
  d->g = fail ? NULL : big_alloc(N * sizeof *d->g);
  if (!d->eps_const) d->sqrt_akappa = xcalloc((size_t)K * K, 4, &fail);
  if (fail || !d->g) {
    dg_dsmc_free(d);
    return dg_error_set(DG_EFAIL, "dsmc: out of memory for %llu grains (%.2f GB)",
                        (unsigned long long)N, N * 16e-9);
  }
  uint64_t off = 0;
  for (int j = 0; j < K; j++) {
    d->cnt[j] = (uint64_t)floor(p->N1 * mx->n[j] / n1 * (1 + 1e-12));
    d->off[j] = off;
    off += d->cnt[j];
    d->m[j] = mx->m[j], d->sigma[j] = mx->sigma[j];
    d->gamma[j] = d->opt.no_gas ? 0 : mx->gamma[j];
  }
  /* Time stamps: 2^32 ticks cover 1.25 t_end; a longer run re-bases them (dg_dsmc_sync). */
  d->tick = 1.25 * (p->t_end > 0 ? p->t_end : 1) / 4294967296.0;
  d->inv_tick = 1 / d->tick;
  for (int j = 0; j < K; j++) {
    d->gtick[j] = (float)(d->gamma[j] * d->tick);
    d->tgm[j] = (float)(d->T_g / d->m[j]);
  }
  if (d->sqrt_akappa)
    for (int i = 0; i < K; i++)
      for (int k = 0; k < K; k++)
        d->sqrt_akappa[(size_t)i * K + k] = (float)sqrt(dg_akappa_pair(akappa, i + 1, k + 1));
  int st = threads_alloc(d);
  if (!st) st = chunks_build(d);
  if (st) {
    dg_dsmc_free(d);
    return st;
  }
  init_velocities(d, p->T0);
  dg_dsmc_measure(d, NULL, NULL); /* sets the bounds */
  st = alias_build(d);
  if (st) {
    dg_dsmc_free(d);
    return st;
  }
  d->st.rebuilds = 0;
  *dp = d;
  return DG_OK;
}

void dg_dsmc_free(struct dg_dsmc *d) {
  if (!d) return;
  if (d->thr)
    for (int t = 0; t < d->threads; t++) {
      struct dg_dsmc_thread *th = &d->thr[t];
      free(th->ga), free(th->gb), free(th->code), free(th->defer);
      free(th->wacc), free(th->wphi);
      for (int c = 0; c < 6; c++) free(th->z[c]);
      for (int c = 0; c < 4; c++) free(th->w[c]);
      free(th->hash), free(th->dirty), free(th->vseen);
      free(th->coll_species), free(th->coll_pairs);
    }
  free(d->thr);
  free(d->off), free(d->cnt), free(d->m), free(d->sigma), free(d->gamma), free(d->vmax);
  free(d->gtick), free(d->tgm);
  free(d->coll_species), free(d->coll_pairs), free(d->alias), free(d->g), free(d->sqrt_akappa);
  free(d->ch_sp), free(d->ch_lo), free(d->ch_f);
  free(d);
}

double dg_dsmc_bytes(const struct dg_dsmc *d) {
  double b = (double)d->N * sizeof *d->g + sizeof *d;
  b += d->K * (8.0 * 5 + 4 + 8) + (double)d->npairs * sizeof *d->alias;
  if (d->sqrt_akappa) b += 4.0 * d->K * d->K;
  if (d->coll_pairs) b += 8.0 * d->K * d->K * (1 + d->threads);
  uint32_t H = d->threads > 1 ? d->thr[0].hmask + 1 : 0;
  b += 64.0 * d->opt.batch + d->threads * (8.0 * H + 12.0 * d->K);
  return b;
}

/* ---- one candidate ------------------------------------------------------------------ */
struct batch {
  int done, nthreads;
  uint64_t n0;          /* first candidate */
  uint64_t B;           /* candidates in the batch */
  double t0, invR;      /* time before the batch, time per candidate */
  int kick;             /* a paper/gaussian step follows the batch */
  double kick_dt;       /* its time step */
  uint32_t kick_step;   /* its number (random stream) */
};

static inline void note_speed(const struct dg_dsmc *d, struct dg_dsmc_thread *th, int j,
                              const float v[3]) {
  float s2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
  if (s2 > d->vmax[j] * d->vmax[j]) {
    float s = sqrtf(s2);
    if (s > th->vseen[j]) th->vseen[j] = s;
    th->raised = 1;
  }
}

/* The exact OU transition of grain G (species j) from its time stamp to `now`, with the
 * noise z[z0 .. z0+2][cx]; v is its velocity, updated in place. */
static inline void ou_touch(const struct dg_dsmc *d, struct dg_grain *G, int j, uint32_t now,
                            float *const *z, int z0, int cx, float v[3]) {
  if (G->tick != now) {
    float em = expm1_neg(d->gtick[j] * (float)(now - G->tick)), f = 1 + em;
    float s = sqrtf(d->tgm[j] * (-em * (2 + em)));
    for (int c = 0; c < 3; c++) v[c] = f * v[c] + s * z[z0 + c][cx];
    G->tick = now;
  }
}

/* Candidate c of the thread's piece (number n, time t): grains a (species i), b (species k). */
static void candidate(const struct dg_dsmc *d, struct dg_dsmc_thread *th, int cx, uint64_t n,
                      double t) {
  uint32_t code = th->code[cx];
  int i = (int)(code >> 16), k = (int)(code & 0xffff);
  struct dg_grain *A = d->g + th->ga[cx], *Bg = d->g + th->gb[cx];
  float va[3] = {A->v[0], A->v[1], A->v[2]}, vb[3] = {Bg->v[0], Bg->v[1], Bg->v[2]};
  float vs = d->vmax[i] + d->vmax[k];
  float u = dg_u01f(th->wacc[cx]) * vs, e[3];
  int exact = d->thermostat == DG_THERMO_EXACT;
  uint32_t now = exact ? tick_of(d, t) : 0;
  /* Two stages with one uniform u: |g| <= |v_1| + vmax_2, so u (vmax_i + vmax_k) >= |v_1| +
   * vmax_2 rejects before grain 2 is looked at (it stays at its own time). Grain 1 is the one
   * of the species with the larger bound, which makes this early rejection most frequent. */
  int a_first = d->vmax[i] >= d->vmax[k];
  if (a_first) {
    if (exact) ou_touch(d, A, i, now, th->z, 0, cx, va);
    note_speed(d, th, i, va);
    if (u >= sqrtf(va[0] * va[0] + va[1] * va[1] + va[2] * va[2]) + d->vmax[k]) {
      for (int c = 0; c < 3; c++) A->v[c] = va[c];
      return;
    }
    if (exact) ou_touch(d, Bg, k, now, th->z, 3, cx, vb);
    note_speed(d, th, k, vb);
  } else {
    if (exact) ou_touch(d, Bg, k, now, th->z, 3, cx, vb);
    note_speed(d, th, k, vb);
    if (u >= sqrtf(vb[0] * vb[0] + vb[1] * vb[1] + vb[2] * vb[2]) + d->vmax[i]) {
      for (int c = 0; c < 3; c++) Bg->v[c] = vb[c];
      return;
    }
    if (exact) ou_touch(d, A, i, now, th->z, 0, cx, va);
    note_speed(d, th, i, va);
  }
  float g[3] = {va[0] - vb[0], va[1] - vb[1], va[2] - vb[2]};
  if (d->opt.kernel == DG_KERNEL_PAPER) {
    /* e uniform on the sphere, accepted with probability |g.e| / (vmax_i + vmax_k). */
    uint32_t w3[4];
    dg_rng_block(&d->rng, n, 3, DG_RNG_CAND, w3);
    dg_unit_vector(w3[0], th->wphi[cx], e);
    float ge = fabsf(g[0] * e[0] + g[1] * e[1] + g[2] * e[2]);
    if (ge > vs) th->st.overshoots++;
    if (u >= ge) goto store;
  } else {
    /* Accepted with probability |g| / (vmax_i + vmax_k); then e from the kernel |g.e|: in the
     * frame of g, |cos theta| = sqrt(U) has density 2 |cos theta|, the azimuth is uniform. */
    float gn = sqrtf(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
    if (gn > vs) th->st.overshoots++;
    if (u >= gn) goto store;
    uint32_t w3[4];
    dg_rng_block(&d->rng, n, 3, DG_RNG_CAND, w3);
    float c = sqrtf(dg_u01f(w3[0])), sn = sqrtf(fmaxf(0.0f, 1 - c * c));
    float phi = 6.283185307179586f * (float)(th->wphi[cx] >> 8) * 0x1p-24f;
    float cp = cosf(phi) * sn, sp = sinf(phi) * sn;
    float nx = g[0] / gn, ny = g[1] / gn, nz = g[2] / gn;
    /* an orthonormal basis (p, q) of the plane normal to g (Duff et al., JCGT 6, 2017) */
    float sg = copysignf(1.0f, nz), aa = -1.0f / (sg + nz), bb = nx * ny * aa;
    float px = 1 + sg * nx * nx * aa, py = sg * bb, pz = -sg * nx;
    float qx = bb, qy = sg + ny * ny * aa, qz = -ny;
    e[0] = c * nx + cp * px + sp * qx;
    e[1] = c * ny + cp * py + sp * qy;
    e[2] = c * nz + cp * pz + sp * qz;
  }
  th->st.collisions++;
  if (!d->opt.no_collisions) {
    double eps = d->epsilon;
    if (!d->eps_const) {
      float ge = fabsf(g[0] * e[0] + g[1] * e[1] + g[2] * e[2]);
      eps = d->r->eps(d->r, d->sqrt_akappa[(size_t)i * d->K + k] * powf(ge, 0.1f));
      /* the 20-term series leaves [0, 1] far beyond its range (s > 1.2, NOTES.md 3) */
      eps = eps < 0 ? 0 : eps > 1 ? 1 : eps;
    }
    dg_dsmc_collide(va, vb, d->m[i], d->m[k], e, eps);
    note_speed(d, th, i, va);
    note_speed(d, th, k, vb);
    th->coll_species[i]++;
    th->coll_species[k]++;
    if (th->coll_pairs) th->coll_pairs[(size_t)i * d->K + k]++;
  }
store:
  for (int c = 0; c < 3; c++) A->v[c] = va[c], Bg->v[c] = vb[c];
}

/* Phase A: the random numbers of the thread's candidates (vectorised), their pairs and
 * grains, prefetches, and the hash set of the grains. */
static void phase_draw(const struct dg_dsmc *d, struct dg_dsmc_thread *th,
                       const struct dg_rng *rng, int hashed) {
  int len = th->len;
  uint32_t **w = th->w;
  if (hashed) memset(th->hash, 0, (th->hmask + 1) * sizeof *th->hash);
  dg_rng_fill(rng, th->n0, len, 0, DG_RNG_CAND, w[0], w[1], w[2], w[3]);
  for (int c = 0; c < len; c++) {
    const struct dg_alias_entry *en = &d->alias[dg_uint_below(w[0][c], d->npairs)];
    uint32_t code = w[1][c] < en->thresh ? en->self : en->alias;
    int i = (int)(code >> 16), k = (int)(code & 0xffff);
    uint32_t a = (uint32_t)dg_uint_below(w[2][c], (uint32_t)d->cnt[i]), b;
    if (i == k) {
      b = dg_uint_below(w[3][c], (uint32_t)d->cnt[i] - 1);
      if (b >= a) b++;
      b += (uint32_t)d->off[i];
    } else {
      b = (uint32_t)d->off[k] + dg_uint_below(w[3][c], (uint32_t)d->cnt[k]);
    }
    a += (uint32_t)d->off[i];
    th->ga[c] = a, th->gb[c] = b, th->code[c] = code;
    if (hashed) {
      hset_put(th->hash, th->hmask, a);
      hset_put(th->hash, th->hmask, b);
    }
  }
  /* block 2: words 0, 1 the last OU normals, word 2 the acceptance, word 3 the azimuth; block 1
   * four OU normals; block 3 (drawn only on acceptance) |cos theta| of the direction. */
  dg_rng_fill(rng, th->n0, len, 2, DG_RNG_CAND, w[0], w[1], th->wacc, th->wphi);
  if (d->thermostat == DG_THERMO_EXACT) {
    dg_normals_fill(len, w[0], w[1], th->z[4], th->z[5]);
    dg_rng_fill(rng, th->n0, len, 1, DG_RNG_CAND, w[0], w[1], w[2], w[3]);
    dg_normals_fill(len, w[0], w[1], th->z[0], th->z[1]);
    dg_normals_fill(len, w[2], w[3], th->z[2], th->z[3]);
  }
}

/* Phase B: run the thread's candidates, deferring those that share a grain with an earlier
 * thread's piece. */
static void phase_run(const struct dg_dsmc *d, struct dg_dsmc_thread *th, int tid,
                      const struct batch *bt) {
  double w0 = omp_get_wtime();
  th->ndefer = 0;
  int dirty = 0;
  for (int c = 0; c < PREFETCH && c < th->len; c++) {
    __builtin_prefetch(d->g + th->ga[c], 1, 3);
    __builtin_prefetch(d->g + th->gb[c], 1, 3);
  }
  for (int c = 0; c < th->len; c++) {
    uint32_t a = th->ga[c], b = th->gb[c];
    if (c + PREFETCH < th->len) {
      __builtin_prefetch(d->g + th->ga[c + PREFETCH], 1, 3);
      __builtin_prefetch(d->g + th->gb[c + PREFETCH], 1, 3);
    }
    if (tid > 0) {
      int clash = 0;
      for (int s = 0; s < tid && !clash; s++) {
        const struct dg_dsmc_thread *o = &d->thr[s];
        clash = hset_has(o->hash, o->hmask, a) || hset_has(o->hash, o->hmask, b);
      }
      if (!clash && dirty)
        clash = hset_has(th->dirty, th->hmask, a) || hset_has(th->dirty, th->hmask, b);
      if (clash) {
        if (!dirty) memset(th->dirty, 0, (th->hmask + 1) * sizeof *th->dirty);
        dirty = 1;
        hset_put(th->dirty, th->hmask, a);
        hset_put(th->dirty, th->hmask, b);
        th->defer[th->ndefer++] = (uint32_t)c;
        continue;
      }
    }
    uint64_t n = th->n0 + c;
    candidate(d, th, c, n, bt->t0 + (double)(n - bt->n0 + 1) * bt->invR);
  }
  th->run_s = omp_get_wtime() - w0;
}

/* ---- passes over all grains --------------------------------------------------------- */
/* Passes run over fixed chunks (species j, grains [lo, hi)), so their random numbers and
 * the order of their sums do not depend on the thread count. */
#define CHUNK 65536u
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
static inline uint64_t chunk_end(const struct dg_dsmc *d, uint64_t ch) {
  int j = d->ch_sp[ch];
  uint64_t end = d->off[j] + d->cnt[j];
  return d->ch_lo[ch] + CHUNK < end ? d->ch_lo[ch] + CHUNK : end;
}
/* The largest speed of each species from the chunk maxima in ch_f[3 ch + 2]. */
static void chunk_vmax(const struct dg_dsmc *d, float *out, float margin_base) {
  uint64_t c = 0;
  for (int j = 0; j < d->K; j++) {
    float vm = 0;
    for (uint64_t a = 0; a < d->cnt[j]; a += CHUNK, c++)
      if (d->ch_f[3 * c + 2] > vm) vm = (float)d->ch_f[3 * c + 2];
    float margin = margin_base;
    if (margin_base > 1) margin += d->cnt[j] > 0 ? 1.0f / sqrtf((float)d->cnt[j]) : 0;
    out[j] = vm > 0 ? vm * margin : 1e-30f;
  }
}

/* paper: v <- f v + xi e sqrt(3 (T_g/m)(1 - f^2)) (Eq. vthch, e a random unit vector);
 * gaussian: v <- f v + sqrt((T_g/m)(1 - f^2)) z, z three normals; f = exp(-gamma dt).
 * Each chunk also records its largest speed. A work-shared loop: called inside a parallel
 * region every thread must call it. */
static void kick_pass(struct dg_dsmc *d, double dt, uint32_t step) {
  struct dg_rng rng = rng_of(d);
  int paper = d->thermostat == DG_THERMO_PAPER;
#pragma omp for schedule(dynamic, 4)
  for (uint64_t ch = 0; ch < d->nchunk; ch++) {
    int j = d->ch_sp[ch];
    float f, s2, vm = 0;
    ou_factors(d, j, dt, &f, &s2);
    float s = sqrtf(paper ? 3 * s2 : s2);
    for (uint64_t a = d->ch_lo[ch], hi = chunk_end(d, ch); a < hi; a++) {
      uint32_t w[4];
      float z[4];
      dg_rng_block(&rng, a, step, DG_RNG_KICK, w);
      if (paper) {
        float e[3];
        dg_normal2f(w[0], w[1], &z[0], &z[3]); /* xi = z[0]; z[3] unused */
        dg_unit_vector(w[2], w[3], e);
        z[1] = z[0] * e[1], z[2] = z[0] * e[2], z[0] *= e[0];
      } else {
        dg_normal2f(w[0], w[1], &z[0], &z[1]);
        dg_normal2f(w[2], w[3], &z[2], &z[3]);
      }
      float *v = d->g[a].v;
      for (int c = 0; c < 3; c++) v[c] = f * v[c] + s * z[c];
      float sp = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
      if (sp > vm) vm = sp;
    }
    d->ch_f[3 * ch + 2] = sqrtf(vm);
  }
}

void dg_dsmc_sync(struct dg_dsmc *d) {
  if (d->thermostat != DG_THERMO_EXACT) return;
  struct dg_rng rng = rng_of(d);
  uint32_t now = tick_of(d, d->t), s = (uint32_t)d->nsync;
#pragma omp parallel for schedule(dynamic, 4) num_threads(d->threads)
  for (uint64_t ch = 0; ch < d->nchunk; ch++) {
    int j = d->ch_sp[ch];
    for (uint64_t a = d->ch_lo[ch], hi = chunk_end(d, ch); a < hi; a++) {
      struct dg_grain *G = d->g + a;
      if (G->tick != now && d->gamma[j] > 0) {
        uint32_t w[4];
        float z[4], f, s2;
        dg_rng_block(&rng, a, s, DG_RNG_SYNC, w);
        dg_normal2f(w[0], w[1], &z[0], &z[1]);
        dg_normal2f(w[2], w[3], &z[2], &z[3]);
        ou_factors(d, j, (double)(now - G->tick) * d->tick, &f, &s2);
        float sd = sqrtf(s2);
        for (int c = 0; c < 3; c++) G->v[c] = f * G->v[c] + sd * z[c];
      }
      G->tick = 0;
    }
  }
  d->t_base = d->t;
  d->nsync++;
}

/* ---- measurement -------------------------------------------------------------------- */
void dg_dsmc_measure(struct dg_dsmc *d, double *T, double *a2) {
  int exact = d->thermostat == DG_THERMO_EXACT;
  uint32_t now = tick_of(d, d->t);
#pragma omp parallel for schedule(dynamic, 4) num_threads(d->threads)
  for (uint64_t ch = 0; ch < d->nchunk; ch++) {
    int j = d->ch_sp[ch];
    double a2s = 0, a4s = 0, sig2 = d->T_g / d->m[j], f2 = 1, q = 0;
    float vm = 0;
    uint32_t last = UINT32_MAX;
    for (uint64_t a = d->ch_lo[ch], hi = chunk_end(d, ch); a < hi; a++) {
      const struct dg_grain *G = d->g + a;
      double v2 = (double)G->v[0] * G->v[0] + (double)G->v[1] * G->v[1] +
                  (double)G->v[2] * G->v[2];
      if ((float)v2 > vm) vm = (float)v2;
      if (exact && G->tick != now && d->gamma[j] > 0) {
        /* E[v^2(t)] = f^2 v0^2 + 3 s^2, E[v^4(t)] = f^4 v0^4 + 10 f^2 s^2 v0^2 + 15 s^4,
         * s^2 = (T_g/m)(1 - f^2): v(t) = f v0 + s z given v0. */
        if (G->tick != last) {
          double em = expm1(-d->gamma[j] * (double)(now - G->tick) * d->tick);
          f2 = (1 + em) * (1 + em), q = sig2 * (-em * (2 + em)), last = G->tick;
        }
        a2s += f2 * v2 + 3 * q;
        a4s += f2 * f2 * v2 * v2 + 10 * f2 * q * v2 + 15 * q * q;
      } else {
        a2s += v2;
        a4s += v2 * v2;
      }
    }
    d->ch_f[3 * ch] = a2s, d->ch_f[3 * ch + 1] = a4s, d->ch_f[3 * ch + 2] = sqrtf(vm);
  }
  uint64_t c = 0;
  for (int j = 0; j < d->K; j++) {
    double A2 = 0, A4 = 0, n = (double)d->cnt[j];
    for (uint64_t a = 0; a < d->cnt[j]; a += CHUNK, c++)
      A2 += d->ch_f[3 * c], A4 += d->ch_f[3 * c + 1];
    if (T) T[j] = n > 0 ? d->m[j] * A2 / (3 * n) : NAN;
    if (a2) a2[j] = n > 0 ? 0.6 * (A4 / n) / ((A2 / n) * (A2 / n)) - 1 : NAN;
  }
  /* Tighten the bounds to the largest stored speeds, with a margin (larger for species of
   * few grains, whose stored speeds say least about the current ones). Between
   * paper/gaussian steps the stored speeds are the current ones. */
  chunk_vmax(d, d->vmax, RAISE_MARGIN);
  if (d->alias && d->R > 0) alias_build(d);
}

/* ---- the loop ----------------------------------------------------------------------- */
static void plan(struct dg_dsmc *d, double t_end, volatile sig_atomic_t *stop, struct batch *bt) {
  bt->done = d->t >= t_end || (stop && *stop);
  if (bt->done) return;
  uint64_t cap = (uint64_t)d->opt.batch;
  double need = ceil((t_end - d->t) * d->R);
  uint64_t B = need < (double)cap ? (uint64_t)(need < 1 ? 1 : need) : cap;
  if (d->thermostat != DG_THERMO_EXACT && !d->opt.no_gas) {
    /* the step comes after ceil(N h) collisions; a batch overshoots by at most N h / 64 */
    uint64_t target = (uint64_t)ceil(d->N * d->h), left = target > d->acc_kick ? target - d->acc_kick : 0;
    uint64_t lim = left > target / 64 ? left : target / 64;
    if (lim < 1) lim = 1;
    if (B > lim) B = lim;
  }
  bt->invR = 1 / d->R;
  if (d->thermostat == DG_THERMO_EXACT &&
      (d->t + (double)(B + 1) * bt->invR - d->t_base) / d->tick > 4294967000.0)
    dg_dsmc_sync(d);
  bt->n0 = d->ncand, bt->B = B, bt->t0 = d->t;
  /* Pieces in proportion to each thread's measured speed: thread t > 0 also checks the
   * earlier threads' sets, so it is slower. Any split gives the same result (the scheme is
   * serial-equivalent), so this timing-based choice does not touch reproducibility. */
  double cum = 0;
  uint64_t s = 0;
  for (int t = 0; t < bt->nthreads; t++) {
    cum += d->thr[t].share;
    uint64_t e = t == bt->nthreads - 1 ? B : (uint64_t)(cum * (double)B);
    if (e > B) e = B;
    if (e < s) e = s;
    d->thr[t].n0 = bt->n0 + s;
    d->thr[t].len = (int)(e - s);
    s = e;
  }
}

/* New shares from the speeds of the last batch (candidates per second of phase B), smoothed,
 * each kept within [0.5, 1.5]/T. */
static void rebalance(struct dg_dsmc *d, int T) {
  double rate[256], sum = 0;
  for (int t = 0; t < T; t++) {
    struct dg_dsmc_thread *th = &d->thr[t];
    rate[t] = th->run_s > 0 && th->len > 0 ? th->len / th->run_s : 0;
    if (rate[t] <= 0) return;
    sum += rate[t];
  }
  double tot = 0;
  for (int t = 0; t < T; t++) {
    double f = 0.8 * d->thr[t].share + 0.2 * rate[t] / sum;
    f = f < 0.5 / T ? 0.5 / T : f > 1.5 / T ? 1.5 / T : f;
    d->thr[t].share = f, tot += f;
  }
  for (int t = 0; t < T; t++) d->thr[t].share /= tot;
}

/* Phase C: replay deferred candidates, add up counts, raise bounds, time; says whether a
 * paper/gaussian step is due (bt->kick). */
static void finish(struct dg_dsmc *d, struct batch *bt) {
  for (int t = 1; t < bt->nthreads; t++) {
    struct dg_dsmc_thread *th = &d->thr[t];
    for (int x = 0; x < th->ndefer; x++) {
      int c = (int)th->defer[x];
      uint64_t n = th->n0 + c;
      candidate(d, th, c, n, bt->t0 + (double)(n - bt->n0 + 1) * bt->invR);
    }
    d->st.deferred += th->ndefer;
  }
  /* Bounds: the largest speed seen above each bound, over all threads (as one thread would
   * have seen it), raises the bound once. */
  int raised = 0, any = 0;
  for (int t = 0; t < bt->nthreads; t++) {
    struct dg_dsmc_thread *th = &d->thr[t];
    d->st.collisions += th->st.collisions;
    d->st.overshoots += th->st.overshoots;
    d->acc_kick += th->st.collisions;
    memset(&th->st, 0, sizeof th->st);
    any |= th->raised;
  }
  if (any)
    for (int j = 0; j < d->K; j++) {
      float seen = 0;
      for (int t = 0; t < bt->nthreads; t++) {
        struct dg_dsmc_thread *th = &d->thr[t];
        if (th->vseen[j] > seen) seen = th->vseen[j];
        th->vseen[j] = 0;
      }
      if (seen > d->vmax[j]) {
        d->vmax[j] = seen * RAISE_MARGIN;
        d->st.raises++;
        raised = 1;
      }
    }
  for (int t = 0; t < bt->nthreads; t++) d->thr[t].raised = 0;
  if (bt->nthreads > 1) rebalance(d, bt->nthreads);
  d->st.candidates += bt->B;
  d->ncand += bt->B;
  d->t = bt->t0 + (double)bt->B * bt->invR;
  bt->kick = d->thermostat != DG_THERMO_EXACT && !d->opt.no_gas &&
             d->acc_kick >= (uint64_t)ceil(d->N * d->h);
  if (bt->kick) {
    bt->kick_dt = d->t - d->t_kick;
    bt->kick_step = (uint32_t)d->st.kicks;
  } else if (raised) {
    alias_build(d);
  }
}

/* After a paper/gaussian step: the exact bounds it measured, a new table. */
static void kick_done(struct dg_dsmc *d) {
  chunk_vmax(d, d->vmax, 1.0f);
  d->st.kicks++;
  d->t_kick = d->t;
  d->acc_kick = 0;
  alias_build(d);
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
  }
}

int dg_dsmc_advance(struct dg_dsmc *d, double t_end, volatile sig_atomic_t *stop) {
  if (!isfinite(t_end)) return dg_error_set(DG_EINPUT, "dsmc: end time %g is not finite", t_end);
  struct dg_rng rng = rng_of(d);
  struct batch bt = {0};
  bt.nthreads = d->threads;
  if (bt.nthreads == 1) {
    struct dg_dsmc_thread *th = &d->thr[0];
    for (;;) {
      plan(d, t_end, stop, &bt);
      if (bt.done) break;
      phase_draw(d, th, &rng, 0);
      phase_run(d, th, 0, &bt);
      finish(d, &bt);
      if (bt.kick) {
        kick_pass(d, bt.kick_dt, bt.kick_step);
        kick_done(d);
      }
    }
    merge_counts(d);
    return DG_OK;
  }
#pragma omp parallel num_threads(bt.nthreads)
  {
    int tid = omp_get_thread_num();
    struct dg_dsmc_thread *th = &d->thr[tid];
    for (;;) {
#pragma omp single
      plan(d, t_end, stop, &bt);
      if (bt.done) break;
      phase_draw(d, th, &rng, 1);
#pragma omp barrier
      phase_run(d, th, tid, &bt);
#pragma omp barrier
#pragma omp single
      finish(d, &bt);
      if (bt.kick) {
        kick_pass(d, bt.kick_dt, bt.kick_step); /* work-shared; ends with a barrier */
#pragma omp single
        kick_done(d);
      }
    }
  }
  merge_counts(d);
  return DG_OK;
}
