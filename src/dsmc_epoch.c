/* dsmc_epoch.c: epochs of the DSMC engine (dsmc.h). At every epoch boundary (about
 * EPOCH_COLLISIONS collisions per grain) pairs of sub-systems exchange a random half of their
 * grains, and from the velocities as they are then each species gets new class bounds and
 * thermostat margins, every range is sorted into its classes and every table is rebuilt.
 * Within an epoch the sub-systems run independently (dsmc_commit.c). */
#include <omp.h>

#include "dsmc_priv.h"
#include "simd.h"

#define EPOCH_COLLISIONS 2.0    /* collisions per grain in an epoch (docs/dsmc.md: why 2) */
/* An epoch lasts at most this fraction of the fastest thermostat relaxation time 1/gamma: a
 * mixture far from the gas temperature changes its speeds on that time, and the bounds must
 * follow. */
#define EPOCH_GAMMA_FRACTION 0.125
#define MARGIN 2.0              /* the thermostat margin in units of the drift over 1/nu */
/* The top bound at least this much above the one below it, also for a species whose fastest
 * grain is slower than that bound (a species of few grains): the bounds then increase, and
 * every weight dU of the table is positive. */
#define TOP_ABOVE_NEXT 1.1f
#define MIN_SPEED 1e-30         /* thermal speed floor: a species at rest keeps bounds > 0 */
#define EXCHANGE_BLOCK 128      /* grains decided by one counter block (4 words of 32 bits) */
/* The counter index of block b of species j in the pair (p, p ^ bit) of an exchange:
 * j << 42 | p << 32 | b (p < SUB_MAX = 2^10, b < 2^32). */
#define EXCHANGE_SPECIES_SHIFT 42
#define EXCHANGE_SUB_SHIFT 32


/* Class bounds below the top one, in units of the species' thermal speed sqrt(T/m): the
 * three that minimise the mean bound over a Maxwellian (2.08 sqrt(T/m), top class at
 * 5.5, against 1.60 for <|v|>), found numerically. Four classes, not more: the margin mu
 * is added to every bound (about 1.1 sqrt(T/m) for the monomers of the Fig. 1 scene), so
 * finer classes gain little acceptance (0.43 with 8 classes, 0.39 with 4) and cost class
 * moves; 4 classes ran 15-25 % more collisions per second than 8 (bench, N1 = 1e6). */
static const float QB[L - 1] = {1.4f, 2.1f, 3.0f};


/* The classes of the n grains whose velocities start at gv (stride 4 floats), in cls, and
 * their counts cnt[c] (a grain above the top bound counted in the top class, and stored
 * as L); *above the number above it, *qmax the largest |v|^2. tt: the thresholds T_l,
 * class_for's test, vectorised. */
static inline __attribute__((always_inline)) void
class_counts_body(const float *restrict gv, uint32_t n, const float tt[L], uint8_t *restrict cls,
                  uint32_t cnt[L], float *qmax, uint32_t *above) {
  uint32_t n0 = 0, n1 = 0, n2 = 0, n3 = 0, n4 = 0;
  float q = 0;
  _Static_assert(L == 4, "class_counts counts 4 classes");
#pragma omp simd reduction(+ : n0, n1, n2, n3, n4) reduction(max : q)
  for (uint32_t x = 0; x < n; x++) {
    const float *v = gv + 4 * (size_t)x;
    float s2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
    int c = (tt[0] < s2) + (tt[1] < s2) + (tt[2] < s2) + (tt[3] < s2);
    cls[x] = (uint8_t)c;
    n0 += c == 0, n1 += c == 1, n2 += c == 2, n3 += c == 3, n4 += c == 4;
    q = s2 > q ? s2 : q;
  }
  cnt[0] = n0, cnt[1] = n1, cnt[2] = n2, cnt[3] = n3 + n4;
  *qmax = q;
  *above = n4;
}
DG_SIMD_FORMS(class_counts,
              (const float *restrict gv, uint32_t n, const float tt[L], uint8_t *restrict cls,
               uint32_t cnt[L], float *qmax, uint32_t *above),
              (gv, n, tt, cls, cnt, qmax, above))
/* The first x in [x, end) with cls[x] != c, or end: 8 bytes at a time. */
static inline uint32_t skip_class(const uint8_t *cls, uint32_t x, uint32_t end, int c) {
  const uint64_t pat = 0x0101010101010101ull * (uint8_t)c;
  for (; x + 8 <= end; x += 8) {
    uint64_t w;
    memcpy(&w, cls + x, 8);
    if (w ^ pat) return x + (uint32_t)__builtin_ctzll(w ^ pat) / 8;
  }
  while (x < end && cls[x] == c) x++;
  return x;
}

/* Sort the grains of species j in sub-system p into classes (in place, American flag sort),
 * with cls (th) as scratch; a grain above the top bound raises it (returns 1 then). The
 * classes are computed once, in a vectorised pass, and move with the grains; most grains
 * are in place in steady state (the classes were kept during the last epoch), and runs of
 * them are skipped 8 at a time. */
int dg_dsmc_sort_range(struct dg_dsmc *d, int p, int j, uint8_t *cls) {
  size_t pi = pk_index(d, p, j);
  uint32_t lo = d->plo[pi], hi = d->phi[pi], *b = d->pb + pi * L;
  float *U = d->pU + pi * L, mu = d->mu[j], *tt = d->pT + pi * L;
  struct dg_grain *g = d->g + lo; /* positions from here on are relative to lo */
  const float *gv = (const float *)(const void *)g;
  uint32_t cnt[L], next[L], end[L], n = hi - lo;
  /* the counts and the largest |v|^2 in one pass (sqrt and + mu keep the order, so top is
   * the largest |v| + mu, with one square root); a grain above the top bound (rare: the
   * epoch's bounds lie above every speed) raises it, and the count is taken again */
  float q;
  uint32_t above;
  DG_SIMD_CALL(class_counts, (gv, n, tt, cls, cnt, &q, &above));
  float top = sqrtf(q) + mu;
  int raised = above || top > U[L - 1];
  if (raised) {
    U[L - 1] = top * RAISE_MARGIN;
    thresholds(d, pi, j);
    DG_SIMD_CALL(class_counts, (gv, n, tt, cls, cnt, &q, &above));
  }
  uint32_t s = 0;
  for (int c = 0; c < L; c++) b[c] = lo + s, next[c] = s, s += cnt[c], end[c] = s;
  /* the cycle through each misplaced x: its grain goes to the next free place of its class,
   * the grain found there takes its turn, until one of class c comes back to x (held in a
   * register meanwhile; the class bytes too, so that no wide load of skip_class follows a
   * narrow store to the same bytes) */
  for (int c = 0; c < L; c++)
    for (uint32_t x = skip_class(cls, next[c], end[c], c); x < end[c];
         x = skip_class(cls, x + 1, end[c], c)) {
      struct dg_grain held = g[x];
      for (int e = cls[x]; e != c;) {
        uint32_t t = next[e]++;
        struct dg_grain here = g[t];
        int f = cls[t];
        g[t] = held, cls[t] = (uint8_t)e;
        held = here, e = f;
      }
      g[x] = held, cls[x] = (uint8_t)c;
    }
  return raised;
}

/* Exchange between sub-systems p and p ^ bit (bit = 2^(exchanges mod log2 P)): for each
 * species, the grains at the same offset in the two ranges trade places with probability
 * 1/2. Over log2 P epochs every sub-system has exchanged with every other. */
static void exchange_pass(struct dg_dsmc *d) {
  struct dg_rng rng = rng_of(d);
  int lg = 0;
  while ((1 << lg) < d->P) lg++;
  int bit = 1 << (int)(d->st.exchanges % (uint64_t)lg), K = d->K, tasks = K * d->P / 2;
  uint32_t number = (uint32_t)d->st.exchanges; /* of this exchange */
#pragma omp parallel for schedule(dynamic, 8) num_threads(d->threads)
  for (int t = 0; t < tasks; t++) {
    int j = t % K, h = t / K;                      /* h-th pair: p has the bit clear */
    int p = (h & (bit - 1)) | ((h & ~(bit - 1)) << 1), q = p | bit;
    size_t a = pk_index(d, p, j), b = pk_index(d, q, j);
    uint32_t n = d->phi[a] - d->plo[a], nb = d->phi[b] - d->plo[b];
    if (nb < n) n = nb;
    for (uint32_t x0 = 0; x0 < n; x0 += EXCHANGE_BLOCK) {
      uint32_t w[4];
      uint64_t index = (uint64_t)j << EXCHANGE_SPECIES_SHIFT |
                       (uint64_t)p << EXCHANGE_SUB_SHIFT | x0 / EXCHANGE_BLOCK;
      dg_rng_block(&rng, index, number, DG_RNG_EXCHANGE, w);
      for (uint32_t x = x0; x < n && x < x0 + EXCHANGE_BLOCK; x++)
        if (w[(x >> 5) & 3] >> (x & 31) & 1) grain_swap(d->g, d->plo[a] + x, d->plo[b] + x);
    }
  }
  d->st.exchanges++;
}

/* The start of an epoch (exchange: after an exchange): from the stored velocities, each
 * species' thermal speed s and largest speed; the thermostat margins; the class bounds
 * s QB + mu (top: above the largest speed); every range sorted; new tables; the epoch's
 * length (about EPOCH_COLLISIONS collisions per grain, from the Maxwellian collision
 * frequencies, and at most EPOCH_GAMMA_FRACTION / gamma). */
void dg_dsmc_epoch_start(struct dg_dsmc *d, int exchange) {
  int K = d->K;
  if (exchange && d->P > 1) exchange_pass(d);
#pragma omp parallel for schedule(dynamic, 4) num_threads(d->threads)
  for (uint64_t ch = 0; ch < d->nchunk; ch++) {
    double s2 = 0;
    float vm = 0;
    for (uint64_t a = d->ch_lo[ch], hi = chunk_end(d, ch); a < hi; a++) {
      const float *v = d->g[a].v;
      float q = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
      s2 += q;
      if (q > vm) vm = q;
    }
    d->ch_f[3 * ch] = s2, d->ch_f[3 * ch + 2] = sqrtf(vm);
  }
  double *sth = d->thr[0].q; /* K L doubles of scratch: s in [0, K), vmax in [K, 2K) */
  for (int j = 0; j < 2 * K; j++) sth[j] = 0;
  for (uint64_t ch = 0; ch < d->nchunk; ch++) {
    int j = d->ch_sp[ch];
    sth[j] += d->ch_f[3 * ch];
    if (d->ch_f[3 * ch + 2] > sth[K + j]) sth[K + j] = d->ch_f[3 * ch + 2];
  }
  for (int j = 0; j < K; j++) {
    double s = d->cnt[j] ? sqrt(sth[j] / (3.0 * d->cnt[j])) : 1;
    sth[j] = s > MIN_SPEED ? s : MIN_SPEED;
  }
  /* collision frequencies nu_j = sum_k pi sigma_jk^2 n_k <|g_jk|> of Maxwellians, and the
   * margin: MARGIN times the OU drift sqrt((T_g/m)(1 - exp(-2 gamma / nu))) over 1/nu */
  double rate = 0;
  for (int j = 0; j < K; j++) {
    double nu = 0;
    for (int k = 0; k < K; k++) {
      double s = 0.5 * (d->sigma[j] + d->sigma[k]);
      nu += PI * s * s * (double)d->cnt[k] / d->V * sqrt(8 / PI) *
            sqrt(sth[j] * sth[j] + sth[k] * sth[k]);
    }
    rate += (double)d->cnt[j] * nu;
    double mu = 0;
    if (d->thermostat == DG_THERMO_EXACT && d->gamma[j] > 0 && nu > 0)
      mu = MARGIN * sqrt(d->T_g / d->m[j] * -expm1(-2 * d->gamma[j] / nu));
    d->mu[j] = (float)mu;
  }
  double gmax = 0;
  for (int j = 0; j < K; j++)
    if (d->gamma[j] > gmax) gmax = d->gamma[j];
  d->dt_epoch = rate > 0 ? EPOCH_COLLISIONS * d->N / rate : 1;
  if (gmax > 0 && d->dt_epoch > EPOCH_GAMMA_FRACTION / gmax)
    d->dt_epoch = EPOCH_GAMMA_FRACTION / gmax;
  d->t_epoch = d->t + d->dt_epoch;
  for (int p = 0; p < d->P; p++)
    for (int j = 0; j < K; j++) {
      float *U = d->pU + pk_index(d, p, j) * L, s = (float)sth[j], mu = d->mu[j];
      for (int l = 0; l < L - 1; l++) U[l] = s * QB[l] + mu;
      float top = (float)sth[K + j] + mu;
      float floor_top = TOP_ABOVE_NEXT * U[L - 2];
      U[L - 1] = (top > floor_top ? top : floor_top) * RAISE_MARGIN;
      thresholds(d, pk_index(d, p, j), j);
    }
  int tasks = d->P * K;
#pragma omp parallel for schedule(dynamic, 4) num_threads(d->threads)
  for (int t = 0; t < tasks; t++)
    if (dg_dsmc_sort_range(d, t / K, t % K, d->thr[omp_get_thread_num()].cls)) {
#pragma omp atomic
      d->sub[t / K].st.raises++;
    }
#pragma omp parallel for schedule(dynamic, 1) num_threads(d->threads)
  for (int p = 0; p < d->P; p++) dg_dsmc_sub_rebuild(d, p, &d->thr[omp_get_thread_num()]);
}
