/* test_sonine.c: the Sonine closure (src/sonine.c, docs/theory.md "The Sonine closure").
 *  - every pair polynomial (P_0, P_k, P_i, E_0, E_k, E_i of both halves of a pair) against a
 *    Monte Carlo quadrature of the collision integral over the two Gaussians, with the
 *    Sonine weights S_2(c_k^2), S_2(c_i^2) (the coefficients of the linear form): mass ratios
 *    1, 8, 669, eps 0.5 and 0.9, T_i/T_k = 1 and 1.7; NMC samples each, within ZTOL standard
 *    errors of the sample (4.5 sigma: all 144 checks pass with probability 0.999);
 *  - one species without gas: the homogeneous cooling state a2 = 16(1-e)(1-2e^2)/(81-17e+30e^2(1-e))
 *    and the cooling-rate factor 1 + 3 a2/16 (round-off);
 *  - one species heated by white noise: a2 = 16(1-e)(1-2e^2)/(241-177e+30e^2(1-e)) through
 *    the steady solver and the gas term (to O(T/T_g), the limit's own error);
 *  - two identical species solve as one (round-off);
 *  - the Maxwellian part of dT_k/dt equals -sum_i Q_ki of cooling.c (round-off);
 *  - the Jacobian of dg_sonine_rhs against central differences (h^2 error ~1e-9);
 *  - the steady state solves the 2K equations and at eps = 1 is T_k = T_g, a2_k = 0. */
#include <string.h>

#include "check.h"
#include "dustgas.h"
#include "rng.h"

#ifdef __SANITIZE_ADDRESS__
#define NMC 100000 /* the sanitizer build: ten times fewer (the tolerance is in standard errors) */
#else
#define NMC 1000000
#endif
#define ZTOL 4.5
#define SQRT_2PI_T 2.5066282746310002

static double S2(double x) { return x * x / 2 - 2.5 * x + 1.875; }

/* The constant-eps restitution model (it holds no allocation: nothing to free). */
static struct dg_restitution constant(double eps) {
  struct dg_collision_params cp = {.model = DG_EPS_CONSTANT, .epsilon = eps};
  struct dg_restitution r;
  dg_restitution_create(&r, &cp);
  return r;
}

/* One pair: species k (mass mk, T_k = 1) and i (mass mi, T_i = Ti). */
static void mc_pair(double mk, double mi, double Ti, double eps, uint64_t seed) {
  struct dg_rng rng;
  dg_rng_init(&rng, seed);
  double ak = 1 / mk, ai = Ti / mi, s2 = ak + ai, s = sqrt(s2);
  /* sums of the 12 quantities (6 per half) and of their squares */
  double sum[12] = {0}, sq[12] = {0};
  for (long n = 0; n < NMC; n++) {
    uint32_t w[4], u[4];
    dg_rng_block(&rng, (uint64_t)n, 0, DG_RNG_TEST, w);
    dg_rng_block(&rng, (uint64_t)n, 1, DG_RNG_TEST, u);
    double z[8], v1[3], v2[3], e[3], g[3];
    dg_normal2(w[0], w[1], &z[0], &z[1]);
    dg_normal2(w[2], w[3], &z[2], &z[3]);
    dg_normal2(u[0], u[1], &z[4], &z[5]);
    double ct = 2 * dg_u01(u[2]) - 1, st = sqrt(1 - ct * ct), ph = 6.283185307179586 * dg_u01(u[3]);
    e[0] = st * cos(ph), e[1] = st * sin(ph), e[2] = ct; /* uniform on the sphere */
    double gn = 0, q1 = 0, q2 = 0;
    for (int c = 0; c < 3; c++) {
      v1[c] = sqrt(ak) * z[c], v2[c] = sqrt(ai) * z[3 + c], g[c] = v1[c] - v2[c];
      gn += g[c] * e[c], q1 += v1[c] * v1[c], q2 += v2[c] * v2[c];
    }
    if (gn <= 0) continue; /* the sample contributes zeros */
    double b1 = (1 + eps) * mi / (mk + mi), b2 = (1 + eps) * mk / (mk + mi), p1 = 0, p2 = 0;
    for (int c = 0; c < 3; c++) {
      double x1 = v1[c] - b1 * gn * e[c], x2 = v2[c] + b2 * gn * e[c];
      p1 += x1 * x1, p2 += x2 * x2;
    }
    double rate = 4 * M_PI * gn, W1 = S2(q1 / (2 * ak)), W2 = S2(q2 / (2 * ai));
    /* half k <- i: X2 = rate dv1^2, Y = rate (dv1^4/(15 a_k^2) - (2/3) dv1^2/a_k) */
    double X1 = rate * (p1 - q1), Y1 = rate * ((p1 * p1 - q1 * q1) / (15 * ak * ak) - 2.0 / 3 * (p1 - q1) / ak);
    double X2 = rate * (p2 - q2), Y2 = rate * ((p2 * p2 - q2 * q2) / (15 * ai * ai) - 2.0 / 3 * (p2 - q2) / ai);
    double x[12] = {X1, W1 * X1, W2 * X1, Y1, W1 * Y1 - 2.0 / 3 * X1 / ak, W2 * Y1,
                    X2, W2 * X2, W1 * X2, Y2, W2 * Y2 - 2.0 / 3 * X2 / ai, W1 * Y2};
    for (int j = 0; j < 12; j++) sum[j] += x[j], sq[j] += x[j] * x[j];
  }
  static const char *const lab[6] = {"P_0", "P_k", "P_i", "E_0", "E_k", "E_i"};
  for (int h = 0; h < 2; h++) {
    double beta = (1 + eps) * (h ? mk : mi) / (mk + mi), r = (h ? ai : ak) / s2;
    double P[3], E[3], dP[3], dE[3];
    dg_sonine_coefficients(beta, r, P, E, dP, dE);
    for (int j = 0; j < 6; j++) {
      double want = SQRT_2PI_T * beta * (j < 3 ? s2 * s * P[j] : s * E[j - 3]);
      double mean = sum[6 * h + j] / NMC;
      double se = sqrt((sq[6 * h + j] / NMC - mean * mean) / (NMC - 1));
      char name[160];
      snprintf(name, sizeof name, "Monte Carlo %s of half %s, m_i/m_k = %g, T_i/T_k = %g, eps = %g",
               lab[j], h ? "i <- k" : "k <- i", mi / mk, Ti, eps);
      CHECK(fabs(mean - want) <= ZTOL * se, name, "closed %.6g quadrature %.6g +- %.2g (%.2f sigma, %d samples)",
            want, mean, se, (mean - want) / se, NMC);
    }
  }
}

static struct dg_mixture mixture(int K, double eps_gamma01) {
  struct dg_mixture_params p = {.kmax = K, .theta = 1.5, .n1 = 0.83, .m1 = 1.3, .sigma1 = 0.77};
  struct dg_gas_params g = {.T_g = 1.1, .gamma01 = eps_gamma01};
  struct dg_mixture mx;
  dg_mixture_create(&mx, &p, &g);
  return mx;
}

static void hcs(double eps) {
  double P[3], E[3], dP[3], dE[3];
  dg_sonine_coefficients((1 + eps) / 2, 0.5, P, E, dP, dE);
  double a2 = -E[0] / (E[1] + E[2]);
  double want = 16 * (1 - eps) * (1 - 2 * eps * eps) / (81 - 17 * eps + 30 * eps * eps * (1 - eps));
  char name[96];
  snprintf(name, sizeof name, "homogeneous cooling a2 at eps = %g", eps);
  CHECK(fabs(a2 - want) <= 1e-14, name, "got %.17g want %.17g", a2, want);
  snprintf(name, sizeof name, "cooling rate factor 1 + 3 a2/16 at eps = %g", eps);
  CHECK_REL((P[1] + P[2]) / P[0], 3.0 / 16, 1e-14, name);
}

/* K species of one kind (mass 1.3, diameter 0.77) at densities n[], in a gas at T_g with
 * drag gamma: the Sonine steady state (T_k, a2_k) in y[2K] from T_k = T0. */
static int uniform_steady(int K, const double *n, double T_g, double gamma, double eps,
                          double T0, double *y) {
  struct dg_mixture mx;
  dg_mixture_alloc(&mx, K);
  for (int k = 0; k < K; k++)
    mx.n[k] = n[k], mx.m[k] = 1.3, mx.sigma[k] = 0.77, mx.gamma[k] = gamma, y[k] = T0;
  mx.T_g = T_g;
  struct dg_steady_params p = {.tol = 1e-14, .max_iter = 60};
  int it, st;
  double res;
  struct dg_restitution r = constant(eps);
  st = dg_sonine_steady(&mx, &r, &p, y, &it, &res);
  dg_mixture_free(&mx);
  return st;
}

/* One species heated by white noise (van Noije and Ernst's stochastic thermostat): the gas
 * term of the Fokker-Planck bath without its drag, gamma -> 0 at gamma T_g fixed. Energy
 * balance makes the gas term of da2/dt, 4 gamma T_g a2/T, equal to (4/3) P(a2) a2 in the
 * pair's units, so the steady a2 solves E_0 + a2 (E_k + E_i + (4/3) P_0) + (4/3)(P_k + P_i) a2^2
 * = 0. Dropping the a2^2 term (as the published result does) gives the known first-Sonine
 * value for d = 3, 16(1-e)(1-2e^2)/(241 - 177e + 30e^2(1-e)): checked to round-off. The
 * solver keeps the product (docs/theory.md): its a2 is the quadratic's root, within the drag's
 * share of the balance: gamma = 5e-2/T_g with T_g = 1e8 (T ~ 0.2), a relative departure of
 * order T/T_g (numerics: the limit, not round-off), taken as the tolerance 10 T/T_g. */
static void white_noise(double eps) {
  double n = 0.83, T_g = 1e8, y[2], P[3], E[3], dP[3], dE[3];
  int st = uniform_steady(1, &n, T_g, 5e-2 / T_g, eps, 0.2, y);
  dg_sonine_coefficients((1 + eps) / 2, 0.5, P, E, dP, dE);
  double c0 = E[0], c1 = E[1] + E[2] + 4.0 / 3 * P[0], c2 = 4.0 / 3 * (P[1] + P[2]);
  double linear = -c0 / c1, root = -2 * c0 / (c1 + copysign(sqrt(c1 * c1 - 4 * c2 * c0), c1));
  double want = 16 * (1 - eps) * (1 - 2 * eps * eps) / (241 - 177 * eps + 30 * eps * eps * (1 - eps));
  char name[96];
  snprintf(name, sizeof name, "white-noise a2 at eps = %g, linear in a2: the published value", eps);
  CHECK(fabs(linear - want) <= 1e-12 * fabs(want), name, "got %.17g want %.17g", linear, want);
  snprintf(name, sizeof name, "white-noise a2 at eps = %g from the steady solver (T = %.3g)", eps, y[0]);
  CHECK(!st && fabs(y[1] - root) <= 10 * y[0] / T_g * fabs(root), name,
        "status %d, got %.12g want %.12g, rel %.3g, tol %.3g (published, linear: %.6g)", st,
        y[1], root, fabs(y[1] / root - 1), 10 * y[0] / T_g, want);
}

/* A binary of two identical species is the one-species gas: the unlike-pair sums at mass
 * ratio 1 and the density weights reduce to the like pair (round-off, Newton to 1e-14). */
static void binary_identical(double eps) {
  double n1 = 0.83, n2[2] = {0.83 / 3, 0.83 * 2 / 3}, y1[2], y2[4], worst = 0;
  int st = uniform_steady(1, &n1, 1.1, 0.4, eps, 0.5, y1);
  st |= uniform_steady(2, n2, 1.1, 0.4, eps, 0.5, y2);
  for (int k = 0; k < 2; k++)
    worst = fmax(worst, fmax(fabs(y2[k] / y1[0] - 1), fabs(y2[2 + k] - y1[1]) / fabs(y1[1])));
  char name[96];
  snprintf(name, sizeof name, "two identical species = one species at eps = %g", eps);
  CHECK(!st && worst < 1e-11, name, "status %d, T %.15g a2 %.6g, max rel dev %.3g", st, y1[0],
        y1[1], worst);
}

static void maxwell_part(void) {
  struct dg_mixture mx = mixture(5, 0.4);
  struct dg_collision_params cp = {.model = DG_EPS_CONSTANT, .epsilon = 0.63};
  struct dg_restitution r;
  dg_restitution_create(&r, &cp);
  double y[10], f[10], fm[5], worst = 0;
  for (int k = 0; k < 5; k++) y[k] = 0.3 + 0.17 * k, y[5 + k] = 0;
  dg_sonine_rhs(&mx, &r, y, f, NULL);
  dg_sys_rhs(&mx, &r, y, fm, NULL);
  for (int k = 0; k < 5; k++) worst = fmax(worst, fabs(f[k] - fm[k]) / fabs(fm[k]));
  CHECK(worst < 1e-13, "Maxwellian part of dT_k/dt is -sum_i Q_ki (cooling.c)", "max rel %.3g", worst);
  dg_restitution_free(&r);
  dg_mixture_free(&mx);
}

static void jacobian(void) {
  enum { K = 4, N = 2 * K };
  struct dg_mixture mx = mixture(K, 0.4);
  struct dg_restitution e0_55 = constant(0.55);
  double y[N], f[N], fp[N], fm[N], J[N * N], worst = 0;
  for (int k = 0; k < K; k++) y[k] = 0.4 + 0.21 * k, y[K + k] = 0.03 * (k - 1.5);
  dg_sonine_rhs(&mx, &e0_55, y, f, J);
  for (int b = 0; b < N; b++) {
    double h = 1e-5 * (b < K ? y[b] : 1), y0 = y[b];
    y[b] = y0 + h, dg_sonine_rhs(&mx, &e0_55, y, fp, NULL);
    y[b] = y0 - h, dg_sonine_rhs(&mx, &e0_55, y, fm, NULL);
    y[b] = y0;
    for (int a = 0; a < N; a++) {
      double fd = (fp[a] - fm[a]) / (2 * h), scale = fabs(f[a]) + fabs(J[a * N + b]) * (b < K ? y[b] : 1);
      worst = fmax(worst, fabs(J[a * N + b] - fd) * (b < K ? y[b] : 1) / scale);
    }
  }
  CHECK(worst < 1e-8, "Jacobian of the Sonine system against central differences", "max rel %.3g", worst);
  dg_sonine_rhs(&mx, &e0_55, y, fp, NULL); /* the vectorised rows against the Jacobian's loop */
  worst = 0;
  for (int a = 0; a < N; a++) worst = fmax(worst, fabs(fp[a] - f[a]) / fabs(f[a]));
  CHECK(worst < 1e-13, "Sonine right-hand side: vectorised rows = the Jacobian's pair loop", "max rel %.3g", worst);
  dg_mixture_free(&mx);
}

static void steady(void) {
  enum { K = 6, N = 2 * K };
  struct dg_mixture mx = mixture(K, 0.4);
  struct dg_steady_params p = {.tol = 1e-12, .max_iter = 50};
  struct dg_restitution e0_6 = constant(0.6), e1_0 = constant(1.0);
  double y[N], f[N], worst = 0;
  int it;
  double res;
  for (int k = 0; k < K; k++) y[k] = 0.5;
  int st = dg_sonine_steady(&mx, &e0_6, &p, y, &it, &res);
  dg_sonine_rhs(&mx, &e0_6, y, f, NULL);
  for (int a = 0; a < N; a++) worst = fmax(worst, fabs(f[a]) / (2 * mx.gamma[a % K] * mx.T_g));
  CHECK(!st && worst < 1e-11, "Sonine steady state solves the 2K equations",
        "status %d, %d iterations, residual %.3g, max |f|/(2 gamma T_g) %.3g, a2_1 %.6g", st, it, res, worst, y[K]);
  for (int k = 0; k < K; k++) y[k] = 0.5;
  st = dg_sonine_steady(&mx, &e1_0, &p, y, &it, &res);
  worst = 0;
  for (int k = 0; k < K; k++) worst = fmax(worst, fmax(fabs(y[k] / mx.T_g - 1), fabs(y[K + k])));
  CHECK(!st && worst < 1e-12, "Sonine steady state at eps = 1: T_k = T_g, a2_k = 0", "max dev %.3g", worst);
  /* evolve's Sonine system relaxes to the same steady state (rtol 1e-12; the slowest rate
   * 2 gamma_K ~ 0.1 decays e^-60 by t = 600) */
  for (int k = 0; k < K; k++) y[k] = 0.5;
  dg_sonine_steady(&mx, &e0_6, &p, y, &it, &res);
  struct dg_evolve_params ep = {.stepper = "rk8pd", .T0 = 1, .t_end = 600, .samples = 2,
                                .rtol = 1e-12, .max_steps = 1000000, .sonine = 1};
  double t[2] = {0, 600}, Y[2 * N];
  int done;
  unsigned long steps;
  struct dg_collision_params cp = {.model = DG_EPS_CONSTANT, .epsilon = 0.6};
  struct dg_restitution r;
  dg_restitution_create(&r, &cp);
  st = dg_evolve(&mx, &r, &ep, 2, t, Y, &done, &steps);
  dg_restitution_free(&r);
  worst = 0;
  for (int a = 0; a < N; a++) worst = fmax(worst, fabs(Y[N + a] - y[a]) / (a < K ? y[a] : 1));
  CHECK(!st && done == 2 && worst < 1e-9, "Sonine evolve to t = 600 reaches the Sonine steady state",
        "status %d, max dev %.3g, a2_1 %.6g", st, worst, Y[N + K]);
  dg_mixture_free(&mx);
}

int main(void) {
  static const double ratio[] = {1, 8, 669}, epss[] = {0.5, 0.9}, Tr[] = {1, 1.7};
  uint64_t seed = 1;
  for (int a = 0; a < 3; a++)
    for (int b = 0; b < 2; b++)
      for (int c = 0; c < 2; c++) mc_pair(1, ratio[a], Tr[c], epss[b], seed++);
  hcs(0.5), hcs(0.9), hcs(0.3);
  white_noise(0.3), white_noise(0.5), white_noise(0.9);
  binary_identical(0.5), binary_identical(0.9);
  maxwell_part();
  jacobian();
  steady();
  CHECK_DONE();
}
