/* test_dsmc.c: the DSMC engine (dsmc.h) against exact results and the kinetic theory.
 * Tolerances are 3 standard errors of the measured quantity (from the sampling variance of
 * a Maxwellian, or from batch means), plus, where stated, the known systematic term.
 * DG_LONG=1 runs larger systems. Run from the repository root (scenes/dsmc-fig1.ini). */
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

#include "dustgas.h"
#include "check.h"
#include "dsmc.h"
#include "dsmc_priv.h"
#include "rng.h"
#include "simd.h"

static int LONG;

#include "dsmc_sys.h"

/* Mean and batch-means standard error (`batches` batches, 10 unless a test sets more) of
 * x[0..n-1]. The error has batches - 1 degrees of freedom: a deviation over it is Student t. */
static int batches = 10;
static void mean_err(const double *x, int n, double *m, double *e) {
  double s = 0, sb = 0, sbb = 0;
  int nb = batches;
  for (int i = 0; i < n; i++) s += x[i];
  *m = s / n;
  for (int b = 0; b < nb; b++) {
    double mb = 0;
    int lo = n * b / nb, hi = n * (b + 1) / nb;
    for (int i = lo; i < hi; i++) mb += x[i];
    mb /= hi - lo;
    sb += mb, sbb += mb * mb;
  }
  *e = sqrt((sbb - sb * sb / nb) / (nb - 1) / nb);
}

/* ---- random numbers ---------------------------------------------------------------- */
static void test_rng(void) {
  CHECK(dg_rng_selftest() == 0, "rng philox known answer", "Random123 kat vector");
  struct dg_rng r;
  dg_rng_init(&r, 2385);
  enum { N = 4096 };
  static uint32_t w[4][N], z[4];
  dg_rng_fill(&r, 1234567, N, 3, DG_RNG_TEST, w[0], w[1], w[2], w[3]);
  int bad = 0;
  for (int i = 0; i < N; i++) {
    dg_rng_block(&r, 1234567 + i, 3, DG_RNG_TEST, z);
    for (int c = 0; c < 4; c++) bad += z[c] != w[c][i];
  }
  CHECK(bad == 0, "rng batch equals block", "%d mismatches", bad);
  /* across a wrap of the counter's low word (the carry of the 16-lane form), and a length
   * that is not a multiple of 16 */
  uint64_t i0 = ((uint64_t)7 << 32) - 21;
  dg_rng_fill(&r, i0, 45, 0, DG_RNG_TEST, w[0], w[1], w[2], w[3]);
  bad = 0;
  for (int i = 0; i < 45; i++) {
    dg_rng_block(&r, i0 + (uint64_t)i, 0, DG_RNG_TEST, z);
    for (int c = 0; c < 4; c++) bad += z[c] != w[c][i];
  }
  CHECK(bad == 0, "rng batch equals block across a counter carry", "%d mismatches", bad);
  /* moments of the batch normals: <z^2> = 1, <z^4> = 3 within 3 standard errors */
  static float z0[N], z1[N];
  double s1 = 0, s2 = 0, s4 = 0;
  int M = 0;
  for (int rep = 0; rep < 256; rep++) {
    dg_rng_fill(&r, (uint64_t)rep * N, N, 0, DG_RNG_TEST, w[0], w[1], w[2], w[3]);
    dg_normals_fill(N, w[0], w[1], z0, z1);
    for (int i = 0; i < N; i++)
      for (int c = 0; c < 2; c++) {
        double x = c ? z1[i] : z0[i];
        s1 += x, s2 += x * x, s4 += x * x * x * x, M++;
      }
  }
  s1 /= M, s2 /= M, s4 /= M;
  CHECK(fabs(s1) < 3 / sqrt(M) && fabs(s2 - 1) < 3 * sqrt(2.0 / M) &&
            fabs(s4 - 3) < 3 * sqrt(96.0 / M),
        "rng normals moments", "mean %.2e var-1 %.2e kurt-3 %.2e (n %d)", s1, s2 - 1, s4 - 3, M);
}

/* The vectorised initial velocities (dg_maxwell_fill) against libm's (dg_maxwell_one), bit
 * for bit, in both forms (simd.h), for 2^20 grains of each of four scales sd; and the share
 * of grains left to libm (ok = 0), expected near 6 2^-40 2^23 = 5e-5 (three components, a
 * float boundary within the margin): below 1e-3, or the fast path is not the one taken. */
static void test_maxwell(void) {
  struct dg_rng r;
  dg_rng_init(&r, 77);
  enum { N = 4096, REPS = 256 };
  static uint32_t w[4][N];
  static float v[3][N];
  static uint8_t ok[N];
  const double sds[4] = {1, 0.37, 3.1e-3, 41};
  for (int u = 1; u >= 0; u--) {
    dg_simd_portable(u);
    long bad = 0, left = 0, n = 0;
    for (int rep = 0; rep < REPS; rep++) {
      double sd = sds[rep % 4];
      dg_rng_fill(&r, (uint64_t)rep * N, N, 0, DG_RNG_TEST, w[0], w[1], w[2], w[3]);
      dg_maxwell_fill(N, sd, w[0], w[1], w[2], w[3], v[0], v[1], v[2], ok);
      for (int i = 0; i < N; i++, n++) {
        float want[3];
        dg_maxwell_one(w[0][i], w[1][i], w[2][i], w[3][i], sd, want);
        left += !ok[i];
        if (ok[i]) bad += memcmp(want, (float[3]){v[0][i], v[1][i], v[2][i]}, sizeof want) != 0;
      }
    }
    CHECK(bad == 0 && left < 1e-3 * n,
          u ? "initial velocities = libm (portable form, bit for bit)"
            : "initial velocities = libm (default form, bit for bit)",
          "%ld of %ld grains differ, %ld left to libm", bad, n, left);
  }
  dg_simd_portable(0);
}

/* The epoch's class sort (dg_dsmc_sort_range) against the plain in-place American flag sort
 * (one swap at a time, the class bytes re-read), grain for grain: the order it leaves is what
 * every later candidate draws from, so a sort that leaves another order (still sorted)
 * changes every DSMC result. On the 1e5 monomers (of 1.2e5 grains) of N1 = 1e5, shuffled. */
static void test_sort(void) {
  struct sys y;
  if (sys_make(&y, NULL, "dsmc.N1=1e5", NULL)) return;
  struct dg_dsmc *d = y.d;
  uint32_t lo = d->plo[0], n = d->phi[0] - lo;
  struct dg_grain *g = d->g + lo, *ref = malloc(n * sizeof *ref);
  uint8_t *cls = malloc(n + 8), *rc = malloc(n);
  struct dg_rng r;
  dg_rng_init(&r, 5);
  for (uint32_t x = n - 1; x > 0; x--) { /* Fisher-Yates */
    uint32_t w[4];
    dg_rng_block(&r, x, 0, DG_RNG_TEST, w);
    uint32_t t = dg_uint_below(w[0], x + 1);
    struct dg_grain h = g[x];
    g[x] = g[t], g[t] = h;
  }
  memcpy(ref, g, n * sizeof *ref);
  uint32_t next[L] = {0}, end[L], s = 0, above = 0;
  const float *tt = d->pT;
  for (uint32_t x = 0; x < n; x++) {
    const float *v = ref[x].v;
    float q = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
    int c = (tt[0] < q) + (tt[1] < q) + (tt[2] < q) + (tt[3] < q);
    above += c == L, rc[x] = (uint8_t)c, next[c]++;
  }
  for (int c = 0; c < L; c++) end[c] = s + next[c], next[c] = s, s = end[c];
  for (int c = 0; c < L; c++)
    for (;;) {
      uint32_t x = next[c];
      while (x < end[c] && rc[x] == c) x++;
      next[c] = x;
      if (x >= end[c]) break;
      int e = rc[x];
      uint32_t t = next[e]++;
      struct dg_grain h = ref[x];
      ref[x] = ref[t], ref[t] = h;
      rc[x] = rc[t], rc[t] = (uint8_t)e;
    }
  int raised = dg_dsmc_sort_range(d, 0, 0, cls);
  CHECK(!above && !raised && memcmp(g, ref, n * sizeof *ref) == 0,
        "class sort = plain American flag sort (grain for grain)", "%u grains, %u above the top",
        n, above);
  free(ref), free(cls), free(rc);
  sys_free(&y);
}

/* ---- one collision ------------------------------------------------------------------ */
static void test_collision(void) {
  float va[3] = {0.7385f, -1.2043f, 0.3311f}, vb[3] = {-0.5127f, 0.2219f, 1.0937f};
  float e[3] = {0.48f, -0.6f, 0.64f}; /* unit */
  double ma = 2.385, mb = 7.13, eps = 0.713;
  double g[3], ge = 0, P0[3], E0 = 0, P1[3], E1 = 0;
  for (int c = 0; c < 3; c++) {
    g[c] = (double)va[c] - vb[c];
    ge += g[c] * e[c];
    P0[c] = ma * va[c] + mb * vb[c];
    E0 += 0.5 * (ma * va[c] * va[c] + mb * vb[c] * vb[c]);
  }
  dg_dsmc_collide(va, vb, ma, mb, e, eps);
  double dp = 0;
  for (int c = 0; c < 3; c++) {
    P1[c] = ma * va[c] + mb * vb[c];
    E1 += 0.5 * (ma * va[c] * va[c] + mb * vb[c] * vb[c]);
    dp = fmax(dp, fabs(P1[c] - P0[c]));
  }
  double meff = ma * mb / (ma + mb), want = (1 - eps * eps) * meff * ge * ge / 2;
  /* float velocities: round-off 6e-8 relative per component */
  CHECK(dp < 1e-6 * (ma + mb), "collision momentum", "max |dP| %.2e", dp);
  CHECK(fabs((E0 - E1) - want) < 1e-5 * E0, "collision energy loss",
        "lost %.9g want (1-eps^2) m_eff (g.e)^2/2 = %.9g", E0 - E1, want);
  double gn = 0;
  for (int c = 0; c < 3; c++) gn += ((double)va[c] - vb[c]) * e[c];
  CHECK(fabs(gn + eps * ge) < 1e-6, "collision restitution", "g'.e %.9g want %.9g", gn, -eps * ge);
}

/* ---- thermostat alone ------------------------------------------------------------- */
static void test_thermostat(int thermo, const char *name) {
  struct sys y;
  struct dg_dsmc_opts o = {0};
  o.no_collisions = 1;
  o.subsystems = 1; /* one sub-system: one time of the last paper/gaussian step */
  char th[64];
  snprintf(th, sizeof th, "dsmc.thermostat=%s", name);
  if (sys_make(&y, &o, LONG ? "dsmc.N1=1e6" : "dsmc.N1=1e5", "dsmc.T0=2.385",
               "dsmc.t_end=2", th, "dsmc.h=0.1", "mixture.kmax=10", NULL))
    return;
  (void)thermo;
  struct dg_dsmc *d = y.d;
  double T[16], worst = 0;
  int kw = 0, ok = 1;
  double times[3] = {0.3, 0.8, 1.7};
  for (int it = 0; it < 3; it++) {
    dg_dsmc_advance(d, times[it], NULL);
    dg_dsmc_measure(d, T, NULL);
    /* paper/gaussian: the state is that of the last step */
    double te = d->thermostat == DG_THERMO_EXACT ? d->t : d->sub[0].t_step;
    for (int j = 0; j < 3; j++) {
      double want = d->T_g + (2.385 - d->T_g) * exp(-2 * d->gamma[j] * te);
      /* a grain's m v^2/3 has variance 2 T^2/3 for a Gaussian; the paper kick is not one, its
       * fourth moment is larger: 5/3 of the Gaussian's; use that bound for all */
      double se = want * sqrt(2.0 / 3 * 5 / 3 / d->cnt[j]);
      double z = (T[j] - want) / se;
      if (fabs(z) > fabs(worst)) worst = z, kw = j + 1;
      if (fabs(z) > 3) ok = 0;
    }
  }
  char nm[96];
  snprintf(nm, sizeof nm, "thermostat alone %s: T_k(t) = T_g + (T0-T_g) exp(-2 gamma_k t)", name);
  CHECK(ok, nm, "worst deviation %.2f standard errors (k = %d), %llu steps", worst, kw,
        (unsigned long long)d->st.steps);
  sys_free(&y);
}

/* ---- collision frequency ---------------------------------------------------------- */
static void test_frequency(int kernel) {
  struct sys y;
  struct dg_dsmc_opts o = {0};
  o.no_gas = 1;
  o.kernel = kernel;
  if (sys_make(&y, &o, LONG ? "dsmc.N1=1e6" : "dsmc.N1=2e5", "mixture.kmax=1",
               "collisions.epsilon=1", "dsmc.T0=1.7", "dsmc.t_end=1", NULL))
    return;
  struct dg_dsmc *d = y.d;
  dg_dsmc_advance(d, 0.5, NULL);
  double T[1];
  dg_dsmc_measure(d, T, NULL);
  double n = d->cnt[0] / d->V, nu = 4 * n * d->sigma[0] * d->sigma[0] * sqrt(3.14159265358979 * T[0] / d->m[0]);
  double C = (double)d->st.collisions, got = 2 * C / (d->N * d->t);
  double se = got / sqrt(C);
  char nm[96];
  snprintf(nm, sizeof nm, "collision frequency elastic (%s kernel) = 4 n sigma^2 sqrt(pi T/m)",
           kernel == DG_KERNEL_PAPER ? "paper" : "sampled");
  CHECK(fabs(got - nu) < 3 * se, nm, "got %.6g want %.6g (%.2f se), T %.6g", got, nu,
        (got - nu) / se, T[0]);
  sys_free(&y);
}

/* ---- Haff's law ------------------------------------------------------------------- */
static void test_haff(void) {
  struct sys y;
  struct dg_dsmc_opts o = {0};
  o.no_gas = 1;
  if (sys_make(&y, &o, LONG ? "dsmc.N1=1e6" : "dsmc.N1=2e5", "mixture.kmax=1",
               "collisions.epsilon=0.9", "dsmc.T0=1", "dsmc.t_end=3", NULL))
    return;
  struct dg_dsmc *d = y.d;
  double dQ[2], Q = dg_cooling_Q(&y.mx, &y.r, 1, 1, 1, 1, dQ); /* dT/dt = -Q = -c T^(3/2) */
  double t0 = 2 / Q;
  /* Sonine: a2 = 16(1-e)(1-2e^2)/(81-17e+30e^2(1-e)) (van Noije-Ernst) multiplies the
   * cooling rate by 1 + 3 a2/16; T(t) moves by at most 2 (t/t0)/(1+t/t0) of that. */
  double e = 0.9, a2 = 16 * (1 - e) * (1 - 2 * e * e) / (81 - 17 * e + 30 * e * e * (1 - e));
  int ok = 1;
  double worst = 0, tw = 0;
  for (int it = 1; it <= 3; it++) {
    double t = it * 0.5 * t0;
    dg_dsmc_advance(d, t, NULL);
    double T[1], A2[1];
    dg_dsmc_measure(d, T, A2);
    double want = 1 / ((1 + d->t / t0) * (1 + d->t / t0));
    double sys = 2 * (d->t / t0) / (1 + d->t / t0) * fabs(3 * a2 / 16) * want;
    double se = want * sqrt(2.0 / 3 / d->N);
    double dev = T[0] - want;
    if (fabs(dev) > 3 * se + sys) ok = 0;
    if (fabs(dev) / (3 * se + sys) > fabs(worst)) worst = dev / (3 * se + sys), tw = d->t / t0;
  }
  CHECK(ok, "Haff's law T0/(1+t/t0)^2 (eps 0.9, within 3 se + Sonine term)",
        "worst deviation %.2f of the tolerance at t/t0 = %.2f, t0 = %.6g", worst, tw, t0);
  sys_free(&y);
}

/* ---- driven mixture: steady state ------------------------------------------------- */
struct steady { double T[16], err[16], a2[16], a2err[16]; };
static int steady_parts; /* sub-systems of run_steady (0: from N) */
static int run_steady(struct steady *out, const char *thermo, const char *h, const char *eps,
                      const char *N1, double t_end, double transient, int ns, uint64_t *steps) {
  struct sys y;
  char th[64], hh[64], ee[64], te[64];
  snprintf(th, sizeof th, "dsmc.thermostat=%s", thermo);
  snprintf(hh, sizeof hh, "dsmc.h=%s", h);
  snprintf(ee, sizeof ee, "collisions.epsilon=%s", eps);
  snprintf(te, sizeof te, "dsmc.t_end=%g", t_end);
  struct dg_dsmc_opts o = {0};
  o.subsystems = steady_parts;
  if (sys_make(&y, &o, N1, th, hh, ee, te, NULL)) return 1;
  struct dg_dsmc *d = y.d;
  int K = d->K < 16 ? d->K : 16;
  double *T = malloc(sizeof(double) * ns * d->K), *A = malloc(sizeof(double) * ns * d->K);
  double x[4096], z[4096];
  for (int i = 0; i < ns; i++) {
    dg_dsmc_advance(d, transient + (t_end - transient) * (i + 1) / ns, NULL);
    dg_dsmc_measure(d, T + (size_t)i * d->K, A + (size_t)i * d->K);
  }
  for (int j = 0; j < K; j++) {
    for (int i = 0; i < ns; i++) x[i] = T[(size_t)i * d->K + j], z[i] = A[(size_t)i * d->K + j];
    mean_err(x, ns, &out->T[j], &out->err[j]);
    mean_err(z, ns, &out->a2[j], &out->a2err[j]);
  }
  if (steps) *steps = d->st.steps;
  free(T), free(A);
  sys_free(&y);
  return 0;
}

static int run_steady_visco(struct steady *out, const char *N1, double t_end, double transient) {
  struct sys y;
  char te[64];
  snprintf(te, sizeof te, "dsmc.t_end=%g", t_end);
  if (sys_make(&y, NULL, N1, te, "collisions.model=viscoelastic", "collisions.akappa=0.1",
               "collisions.viscoelastic=exact", NULL))
    return 1;
  struct dg_dsmc *d = y.d;
  int ns = 40;
  double x[3][64];
  for (int i = 0; i < ns; i++) {
    double T[4096];
    dg_dsmc_advance(d, transient + (t_end - transient) * (i + 1) / ns, NULL);
    dg_dsmc_measure(d, T, NULL);
    for (int j = 0; j < 3; j++) x[j][i] = T[j];
  }
  for (int j = 0; j < 3; j++) mean_err(x[j], ns, &out->T[j], &out->err[j]);
  sys_free(&y);
  return 0;
}

static void test_elastic(void) {
  struct steady s;
  /* 40 batches of 2 time units (longer than the relaxation time 1/(2 gamma_1) = 1): each
   * deviation over its error is Student t with 39 degrees of freedom. A bound of 3
   * standard errors; over 5 species with estimated errors that would fail 2.3 % of correct
   * runs for T and again for a2, so the bound is the t39 value that 5 species exceed with
   * probability 7.5e-4: 4.2 (the worst deviation is printed, to be read against 3) */
  batches = 40;
  int bad = run_steady(&s, "exact", "0.1", "1", LONG ? "dsmc.N1=1e6" : "dsmc.N1=3e4", 82, 2, 400,
                       NULL);
  batches = 10;
  if (bad) return;
  double wt = 0, wa = 0;
  int ok = 1, oka = 1;
  for (int j = 0; j < 5; j++) {
    double zt = (s.T[j] - 1) / s.err[j], za = s.a2[j] / s.a2err[j];
    if (fabs(zt) > 4.2) ok = 0;
    if (fabs(za) > 4.2) oka = 0;
    if (fabs(zt) > fabs(wt)) wt = zt;
    if (fabs(za) > fabs(wa)) wa = za;
  }
  CHECK(ok, "elastic + thermostat: T_k = T_g, k = 1..5", "worst %.2f se; T_1 %.6f +- %.2g", wt,
        s.T[0], s.err[0]);
  CHECK(oka, "elastic + thermostat: Maxwellian, a2_k = 0, k = 1..5",
        "worst %.2f se; a2_1 %.2e +- %.2g", wa, s.a2[0], s.a2err[0]);
}

static void test_fig1(void) {
  struct steady s, p, p10, x10;
  const char *N1 = LONG ? "dsmc.N1=2e6" : "dsmc.N1=2e5";
  double te = LONG ? 24 : 10, tr = LONG ? 6 : 4;
  if (run_steady(&s, "exact", "0.1", "0.7", N1, te, tr, 40, NULL)) return;
  /* theory: the full K-species steady state for the DSMC's species and densities */
  struct sys y;
  char n1[64];
  snprintf(n1, sizeof n1, "%s", N1);
  if (sys_make(&y, NULL, n1, NULL)) return;
  struct dg_mixture m = y.mx;
  m.K = y.d->K;
  m.n = malloc(m.K * sizeof *m.n);
  for (int j = 0; j < m.K; j++) m.n[j] = (double)y.d->cnt[j] / y.d->V;
  double *Tth = malloc(m.K * sizeof *Tth), res;
  int it;
  int st = dg_steady_full(&m, &y.r, &y.s.steady, Tth, &it, &res);
  /* The Maxwellian approximation errs by a few per cent at eps = 0.7; the bound: 3 per cent
   * plus 3 standard errors. */
  double worst = 0;
  int kw = 0, ok = !st;
  for (int j = 0; j < 10; j++) {
    double dev = s.T[j] / Tth[j] - 1, tol = 0.03 + 3 * s.err[j] / Tth[j];
    if (fabs(dev) > tol) ok = 0;
    if (fabs(dev) > fabs(worst)) worst = dev, kw = j + 1;
    printf("  fig1 k %2d: DSMC %.5f +- %.5f  theory %.5f  dev %+.4f  a2 %+.4f +- %.4f\n", j + 1,
           s.T[j], s.err[j], Tth[j], dev, s.a2[j], s.a2err[j]);
  }
  CHECK(ok, "Fig. 1 scene (eps 0.7): DSMC T_k vs theory, k = 1..10, |dev| < 3% + 3 se",
        "worst %+.4f at k = %d", worst, kw);
  free(m.n), free(Tth);
  sys_free(&y);

  /* viscoelastic grains (exact eps(s), akappa = 0.1): the same comparison for T_1..T_3 */
  struct steady v;
  if (run_steady_visco(&v, N1, te, tr)) return;
  if (sys_make(&y, NULL, n1, "collisions.model=viscoelastic", "collisions.akappa=0.1",
               "collisions.viscoelastic=exact", NULL))
    return;
  m = y.mx;
  m.K = y.d->K;
  m.n = malloc(m.K * sizeof *m.n);
  for (int j = 0; j < m.K; j++) m.n[j] = (double)y.d->cnt[j] / y.d->V;
  Tth = malloc(m.K * sizeof *Tth);
  st = dg_steady_full(&m, &y.r, &y.s.steady, Tth, &it, &res);
  ok = !st, worst = 0, kw = 0;
  for (int j = 0; j < 3; j++) {
    double dev = v.T[j] / Tth[j] - 1, tol = 0.03 + 3 * v.err[j] / Tth[j];
    if (fabs(dev) > tol) ok = 0;
    if (fabs(dev) > fabs(worst)) worst = dev, kw = j + 1;
  }
  CHECK(ok, "viscoelastic (exact eps, akappa 0.1): DSMC T_k vs theory, k = 1..3, < 3% + 3 se",
        "worst %+.4f at k = %d (T_1 %.5f theory %.5f)", worst, kw, v.T[0], Tth[0]);
  free(m.n), free(Tth);
  sys_free(&y);

  /* exact vs paper at h = 0.1: one steady state */
  uint64_t steps;
  if (run_steady(&p, "paper", "0.1", "0.7", N1, te, tr, 40, &steps)) return;
  double z = (p.T[0] - s.T[0]) / hypot(p.err[0], s.err[0]);
  CHECK(fabs(z) < 3, "paper thermostat h = 0.1 agrees with exact (T_1)",
        "exact %.5f paper %.5f: %.2f se (%llu steps)", s.T[0], p.T[0], z,
        (unsigned long long)steps);
  /* at h = 10 the paper scheme is biased; exact has no step and gives the same numbers */
  if (run_steady(&p10, "paper", "10", "0.7", N1, te, tr, 40, &steps)) return;
  if (run_steady(&x10, "exact", "10", "0.7", N1, te, tr, 40, NULL)) return;
  z = (p10.T[0] - s.T[0]) / hypot(p10.err[0], s.err[0]);
  CHECK(fabs(z) > 3, "paper thermostat h = 10 is biased (T_1)",
        "exact %.5f paper %.5f: %.1f se (%llu steps)", s.T[0], p10.T[0], z,
        (unsigned long long)steps);
  /* eight sub-systems of 3e4 grains exchanging grains each epoch: the same steady state as
   * one system of 2.4e5 (the sub-system scheme keeps one well-mixed system) */
  struct steady s8;
  steady_parts = 8;
  int bad8 = run_steady(&s8, "exact", "0.1", "0.7", N1, te, tr, 40, NULL);
  steady_parts = 0;
  if (bad8) return;
  double w8 = 0;
  for (int j = 0; j < 5; j++) {
    double z8 = (s8.T[j] - s.T[j]) / hypot(s8.err[j], s.err[j]);
    if (fabs(z8) > fabs(w8)) w8 = z8;
  }
  /* each se is a batch-means estimate from 10 batches, so the difference over its combined
   * se is Student t with about 18 degrees of freedom (Welch), and the worst of 5 species is
   * taken: |t| > 4.6 has probability 1.1e-3 under agreement (|t| > 3 would have 3.8e-2) */
  CHECK(fabs(w8) < 4.6, "8 sub-systems = 1 system (T_1..T_5, Fig. 1 scene)",
        "worst %.2f se; T_1 %.5f vs %.5f", w8, s8.T[0], s.T[0]);
  CHECK(x10.T[0] == s.T[0] && x10.T[9] == s.T[9], "exact thermostat does not depend on h",
        "T_1 %.9g vs %.9g", x10.T[0], s.T[0]);
}

/* ---- reproducibility and restart ------------------------------------------------- */
static uint64_t grains_hash(const struct dg_dsmc *d) {
  uint64_t h = 1469598103934665603ull;
  const unsigned char *p = (const unsigned char *)d->g;
  for (size_t i = 0; i < d->N * sizeof *d->g; i++) h = (h ^ p[i]) * 1099511628211ull;
  return h;
}

static void test_repro(void) {
  struct sys a, b, c;
  /* N large enough for two sub-systems, so two threads really run in parallel; T0 below
   * T_g, so the gas heats the grains and the top bounds are raised often */
  if (sys_make(&a, NULL, "dsmc.N1=3e5", "dsmc.threads=1", "dsmc.t_end=0.6", "dsmc.T0=0.2", NULL))
    return;
  if (sys_make(&b, NULL, "dsmc.N1=3e5", "dsmc.threads=2", "dsmc.t_end=0.6", "dsmc.T0=0.2", NULL))
    return;
  dg_dsmc_advance(a.d, 0.3, NULL);
  dg_dsmc_advance(a.d, 0.6, NULL);
  dg_dsmc_advance(b.d, 0.3, NULL);
  const char *ck = "/tmp/test_dsmc.ckpt";
  double extra[3] = {2.385, 1, 2};
  int st = dg_dsmc_checkpoint_write(b.d, &b.s, ck, extra, 3);
  sys_free(&b);
  double *x = NULL;
  uint64_t nx = 0;
  if (sys_make(&c, NULL, "dsmc.N1=3e5", "dsmc.threads=2", "dsmc.t_end=0.6", "dsmc.T0=0.2", NULL))
    return;
  if (!st) st = dg_dsmc_checkpoint_read(c.d, &c.s, ck, &x, &nx);
  remove(ck);
  dg_dsmc_advance(c.d, 0.6, NULL);
  CHECK(!st && nx == 3 && x[0] == 2.385, "checkpoint round trip", "status %d, %llu extras: %s",
        st, (unsigned long long)nx, st ? dg_error_message() : "");
  CHECK(grains_hash(a.d) == grains_hash(c.d) && a.d->st.collisions == c.d->st.collisions &&
            a.d->t == c.d->t && a.d->P == 2 && a.d->st.exchanges >= 2,
        "1 thread = 2 threads with a restart in between (bit for bit)",
        "collisions %llu vs %llu, %d sub-systems, %llu exchanges, %llu bound raises",
        (unsigned long long)a.d->st.collisions, (unsigned long long)c.d->st.collisions, a.d->P,
        (unsigned long long)a.d->st.exchanges, (unsigned long long)a.d->st.raises);
  free(x);
  sys_free(&a);
  sys_free(&c);
}

/* The vectorised stage pass (dsmc_stage.c) against staging each candidate alone just before its
 * commit: the same run, bit for bit, with the exact, paper and gaussian thermostats, the
 * paper kernel and viscoelastic grains. T0 below T_g: bounds are raised and levels outgrow
 * their slots, so draws are cut short. */
static void test_staged(void) {
  static const char *cases[][4] = {
      {"dsmc.thermostat=exact", "collisions.model=constant", "collisions.viscoelastic=series",
       "sampled kernel"},
      {"dsmc.thermostat=paper", "collisions.model=constant", "collisions.viscoelastic=series",
       "sampled kernel"},
      {"dsmc.thermostat=gaussian", "collisions.model=viscoelastic",
       "collisions.viscoelastic=series", "sampled kernel"},
      {"dsmc.thermostat=exact", "collisions.model=viscoelastic", "collisions.viscoelastic=exact",
       "paper kernel"}};
  for (int i = 0; i < 4; i++) {
    struct dg_dsmc_opts o[2] = {{0}, {0}};
    uint64_t h[2] = {0, 0}, coll[2] = {0, 0};
    for (int u = 0; u < 2; u++) {
      struct sys y;
      o[u].unstaged = u;
      o[u].kernel = cases[i][3][0] == 'p' ? DG_KERNEL_PAPER : DG_KERNEL_SAMPLED;
      if (sys_make(&y, &o[u], "dsmc.N1=3e5", "dsmc.threads=2", "dsmc.t_end=0.3", "dsmc.T0=0.2",
                   cases[i][0], cases[i][1], cases[i][2], "collisions.akappa=0.1", NULL))
        return;
      dg_dsmc_advance(y.d, 0.3, NULL);
      h[u] = grains_hash(y.d), coll[u] = y.d->st.collisions;
      sys_free(&y);
    }
    CHECK(h[0] == h[1] && coll[0] == coll[1] && coll[0] > 0, "staged = unstaged (bit for bit)",
          "%s, %s, %s, %s: collisions %llu vs %llu", cases[i][0], cases[i][1], cases[i][2], cases[i][3],
          (unsigned long long)coll[0], (unsigned long long)coll[1]);
  }
}

/* The portable forms of the vectorised loops (simd.h) against the AVX-512 ones: the random
 * number batches word for word and normal for normal, and whole runs bit for bit (exact,
 * gaussian and paper thermostats; sampled and paper kernels; constant and viscoelastic
 * restitution; two sub-systems on two threads). On a CPU without AVX-512, or in the
 * sanitizer build, both sides are portable and the detail line says so. A build that
 * contracts a * b + c into fused multiply-adds fails here (simd.h). */
static void test_portable(void) {
  int avx = dg_simd_avx512();
  const char *forms = avx ? "AVX-512 vs portable" : "portable vs portable (no AVX-512 forms here)";
  enum { N = 1000 }; /* not a multiple of 16: the tails of the AVX-512 forms too */
  static uint32_t w[2][4][N];
  static float z[2][2][N];
  struct dg_rng r;
  dg_rng_init(&r, 2385);
  for (int u = 0; u < 2; u++) {
    dg_simd_portable(u);
    dg_rng_fill(&r, 987654321, N, 7, DG_RNG_TEST, w[u][0], w[u][1], w[u][2], w[u][3]);
    dg_normals_fill(N, w[u][0], w[u][1], z[u][0], z[u][1]);
  }
  dg_simd_portable(0);
  CHECK(!memcmp(w[0], w[1], sizeof w[0]) && !memcmp(z[0], z[1], sizeof z[0]),
        "portable = vectorised: random words and normals (bit for bit)", "%s, %d blocks",
        forms, N);
  static const char *cases[][4] = {
      {"dsmc.thermostat=exact", "collisions.model=constant", "collisions.viscoelastic=series",
       "sampled kernel"},
      {"dsmc.thermostat=gaussian", "collisions.model=viscoelastic",
       "collisions.viscoelastic=series", "sampled kernel"},
      {"dsmc.thermostat=exact", "collisions.model=viscoelastic", "collisions.viscoelastic=exact",
       "paper kernel"},
      {"dsmc.thermostat=paper", "collisions.model=constant", "collisions.viscoelastic=series",
       "paper kernel"}};
  for (int i = 0; i < 4; i++) {
    uint64_t h[2] = {0, 0}, coll[2] = {0, 0}, raises[2] = {0, 0};
    for (int u = 0; u < 2; u++) {
      struct sys y;
      struct dg_dsmc_opts o = {0};
      o.kernel = cases[i][3][0] == 'p' ? DG_KERNEL_PAPER : DG_KERNEL_SAMPLED;
      dg_simd_portable(u);
      if (sys_make(&y, &o, "dsmc.N1=3e5", "dsmc.threads=2", "dsmc.t_end=0.3", "dsmc.T0=0.2",
                   cases[i][0], cases[i][1], cases[i][2], "collisions.akappa=0.1", NULL)) {
        dg_simd_portable(0);
        return;
      }
      dg_dsmc_advance(y.d, 0.3, NULL);
      h[u] = grains_hash(y.d), coll[u] = y.d->st.collisions, raises[u] = y.d->st.raises;
      sys_free(&y);
    }
    dg_simd_portable(0);
    CHECK(h[0] == h[1] && coll[0] == coll[1] && raises[0] == raises[1] && coll[0] > 0,
          "portable = vectorised: a run (bit for bit)",
          "%s; %s, %s, %s, %s: collisions %llu vs %llu", forms, cases[i][0], cases[i][1],
          cases[i][2], cases[i][3], (unsigned long long)coll[0], (unsigned long long)coll[1]);
  }
}

int main(void) {
  LONG = getenv("DG_LONG") && atoi(getenv("DG_LONG"));
  test_rng();
  test_maxwell();
  test_sort();
  test_collision();
  test_thermostat(DG_THERMO_EXACT, "exact");
  test_thermostat(DG_THERMO_GAUSSIAN, "gaussian");
  test_thermostat(DG_THERMO_PAPER, "paper");
  test_frequency(DG_KERNEL_SAMPLED);
  test_frequency(DG_KERNEL_PAPER);
  test_haff();
  test_elastic();
  test_repro();
  test_staged();
  test_portable();
  test_fig1();
  CHECK_DONE();
}
