/* test_cooling.c: cooling rates Q_ki = T_k xi_ki at unequal temperatures.
 *  - constant eps against Eq. xikconst as printed (independent code; round-off 1e-14);
 *  - viscoelastic series against Eq. xikvisc as printed, with the paper's B_n and A_n
 *    (sums to n = 40 so that both are exact for the 20-term eps; round-off 1e-12);
 *  - both viscoelastic forms against a Monte Carlo average of the energy change of Eq. v1v2
 *    over two Maxwellians, within 3 standard errors of the Monte Carlo mean;
 *  - the analytic derivatives against central differences (error h^2 ~ 1e-10 relative). */
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <gsl/gsl_sf_gamma.h>
#include <string.h>

#include "check.h"
#include "dustgas.h"

static struct dg_mixture mixture(int K) {
  struct dg_mixture_params p = {.kmax = K, .theta = 2.5, .n1 = 0.83, .m1 = 1.3, .sigma1 = 0.77};
  struct dg_gas_params g = {.T_g = 1.1, .gamma01 = 0.4};
  struct dg_mixture mx;
  dg_mixture_create(&mx, &p, &g);
  return mx;
}

/* Q_ki of model r with its akappa set to `akappa` (viscoelastic models). */
static double Q_at(const struct dg_mixture *mx, struct dg_restitution *r, double akappa, int k,
                   int i, double Tk, double Ti, double dQ[2]) {
  if (r->varies) r->akappa = akappa;
  return dg_cooling_Q(mx, r, k, i, Tk, Ti, dQ);
}

/* Eq. xikconst as printed, times T_k. */
static double xi_const_paper(const struct dg_mixture *mx, double eps, int k, int i, double Tk,
                             double Ti) {
  double mk = mx->m[k - 1], mi = mx->m[i - 1], sig = (mx->sigma[k - 1] + mx->sigma[i - 1]) / 2;
  double xi = 8.0 / 3 * sqrt(2 * M_PI) * mx->n[i - 1] * sig * sig *
              sqrt((Tk * mi + Ti * mk) / (mi * mk)) * (1 + eps) * (mi / (mi + mk)) *
              (1 - 0.5 * (1 + eps) * (Ti * mk + Tk * mi) / (Tk * (mi + mk)));
  return Tk * xi;
}

/* Eq. xikvisc and Eq. Bnk as printed, times T_k. */
static double xi_visc_paper(const struct dg_mixture *mx, double akappa, int k, int i, double Tk,
                            double Ti) {
  double mk = mx->m[k - 1], mi = mx->m[i - 1], sig = (mx->sigma[k - 1] + mx->sigma[i - 1]) / 2;
  double R = (Tk * mi + Ti * mk) / (Tk * (mi + mk)), akki = dg_akappa_pair(mx, akappa, k - 1, i - 1);
  double sum = 0;
  for (int n = 2; n <= 40; n++) {
    double hn = n <= 20 ? dg_h[n] : 0, An = 4 * hn;
    for (int j = 1; j < n; j++)
      if (j <= 20 && n - j <= 20) An += dg_h[j] * dg_h[n - j];
    double Bn = pow(akki, n / 2.0) * pow(2 * Tk / mk + 2 * Ti / mi, n / 20.0) *
                ((20.0 + n) * n / 800) * gsl_sf_gamma(n / 20.0);
    sum += Bn * (hn - 0.5 * R * An);
  }
  double xi = 16.0 / 3 * sqrt(2 * M_PI) * mx->n[i - 1] * sig * sig *
              sqrt((Tk * mi + Ti * mk) / (mi * mk)) * (mi / (mi + mk)) * (1 - R + sum);
  return Tk * xi;
}

/* Monte Carlo: Q_ki = -(2/3) n_i sigma^2 2 pi E[|g.e| dE_k] with v_k, v_i Maxwellian and e
 * uniform on the sphere (the collision integral over the half sphere is half the full one,
 * and Eq. v1v2 is even in e). */
static void q_monte_carlo(const struct dg_mixture *mx, const struct dg_restitution *r,
                          double akappa, int k, int i, double Tk, double Ti, long n,
                          double *mean, double *se) {
  gsl_rng *g = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(g, 2385 + 31 * k + i);
  double mk = mx->m[k - 1], mi = mx->m[i - 1], meff = mk * mi / (mk + mi);
  double sak = sqrt(dg_akappa_pair(mx, akappa, k - 1, i - 1)), sum = 0, sum2 = 0;
  for (long j = 0; j < n; j++) {
    double vk[3], vi[3], e[3], gn = 0, vke = 0;
    gsl_ran_dir_3d(g, &e[0], &e[1], &e[2]);
    for (int c = 0; c < 3; c++) {
      vk[c] = gsl_ran_gaussian(g, sqrt(Tk / mk));
      vi[c] = gsl_ran_gaussian(g, sqrt(Ti / mi));
      gn += (vk[c] - vi[c]) * e[c];
      vke += vk[c] * e[c];
    }
    double eps = r->eps(r, sak * pow(fabs(gn), 0.1));
    double dv = -(meff / mk) * (1 + eps) * gn; /* velocity change of k along e */
    double dE = mk * vke * dv + 0.5 * mk * dv * dv;
    double x = fabs(gn) * dE;
    sum += x, sum2 += x * x;
  }
  gsl_rng_free(g);
  double sig = (mx->sigma[k - 1] + mx->sigma[i - 1]) / 2, c = -2.0 / 3 * mx->n[i - 1] * sig * sig * 2 * M_PI;
  double m = sum / n, var = (sum2 / n - m * m) / (n - 1);
  *mean = c * m, *se = fabs(c) * sqrt(var);
}

int main(void) {
  struct dg_mixture mx = mixture(12);
  struct dg_collision_params c = {.model = DG_EPS_CONSTANT, .epsilon = 0.6137};
  struct dg_restitution rc, rs, rx;
  dg_restitution_create(&rc, &c);
  c.model = DG_EPS_VISCOELASTIC, c.visco = DG_VISCO_SERIES;
  dg_restitution_create(&rs, &c);
  c.visco = DG_VISCO_EXACT;
  dg_restitution_create(&rx, &c);

  int pairs[][2] = {{1, 1}, {1, 5}, {4, 2}, {11, 3}};
  double temps[][2] = {{0.7, 1.9}, {2.385, 0.41}, {1, 1}};
  double worst_c = 0, worst_v = 0;
  for (int p = 0; p < 4; p++)
    for (int t = 0; t < 3; t++) {
      int k = pairs[p][0], i = pairs[p][1];
      double Tk = temps[t][0], Ti = temps[t][1];
      double a = dg_cooling_Q(&mx, &rc, k, i, Tk, Ti, NULL);
      double b = xi_const_paper(&mx, 0.6137, k, i, Tk, Ti);
      worst_c = fmax(worst_c, fabs(a - b) / fabs(b));
      a = Q_at(&mx, &rs, 0.0831, k, i, Tk, Ti, NULL);
      b = xi_visc_paper(&mx, 0.0831, k, i, Tk, Ti);
      worst_v = fmax(worst_v, fabs(a - b) / fabs(b));
    }
  CHECK(worst_c <= 1e-13, "Q constant = Eq. xikconst", "max rel diff %.3g", worst_c);
  CHECK(worst_v <= 1e-12, "Q series = Eq. xikvisc", "max rel diff %.3g", worst_v);

  /* Monte Carlo, 4e6 samples a point: standard error ~ 0.1 % of Q */
  struct dg_restitution *models[] = {&rs, &rx};
  const char *names[] = {"series", "exact"};
  double ak[] = {0.0831, 0.9};
  for (int m = 0; m < 2; m++)
    for (int t = 0; t < 2; t++) {
      int k = t ? 3 : 1, i = t ? 1 : 2;
      double Tk = temps[t][0], Ti = temps[t][1], mean, se;
      double Q = Q_at(&mx, models[m], ak[m], k, i, Tk, Ti, NULL);
      q_monte_carlo(&mx, models[m], ak[m], k, i, Tk, Ti, 4000000, &mean, &se);
      char name[96];
      snprintf(name, sizeof name, "Q %s akappa=%g k=%d i=%d Tk=%g Ti=%g vs Monte Carlo",
               names[m], ak[m], k, i, Tk, Ti);
      CHECK(fabs(Q - mean) <= 3 * se && se < 0.01 * fabs(Q), name,
            "Q %.6g MC %.6g +- %.2g (%.2f SE)", Q, mean, se, fabs(Q - mean) / se);
    }

  /* derivatives */
  double worst_d = 0;
  struct dg_restitution *all[] = {&rc, &rs, &rx};
  for (int m = 0; m < 3; m++) {
    double akappa = m ? 0.31 : 0, dQ[2], h = 1e-5;
    double Tk = 0.83, Ti = 1.37;
    Q_at(&mx, all[m], akappa, 2, 7, Tk, Ti, dQ);
    double nk = (Q_at(&mx, all[m], akappa, 2, 7, Tk + h, Ti, NULL) -
                 Q_at(&mx, all[m], akappa, 2, 7, Tk - h, Ti, NULL)) / (2 * h);
    double ni = (Q_at(&mx, all[m], akappa, 2, 7, Tk, Ti + h, NULL) -
                 Q_at(&mx, all[m], akappa, 2, 7, Tk, Ti - h, NULL)) / (2 * h);
    worst_d = fmax(worst_d, fmax(fabs(nk - dQ[0]) / fabs(nk), fabs(ni - dQ[1]) / fabs(ni)));
  }
  CHECK(worst_d <= 1e-7, "dQ/dT analytic vs central differences", "max rel diff %.3g",
        worst_d);

  /* Jacobian of Eq. sys against differences, viscoelastic exact, K = 12 */
  int K = mx.K;
  double T[12], f0[12], fp[12], fm[12], J[144], worst_j = 0;
  for (int k = 0; k < K; k++) T[k] = 0.5 + 0.07 * k;
  rx.akappa = 0.31;
  dg_sys_rhs(&mx, &rx, T, f0, J);
  for (int j = 0; j < K; j++) {
    double h = 1e-6 * T[j], keep = T[j];
    T[j] = keep + h, dg_sys_rhs(&mx, &rx, T, fp, NULL);
    T[j] = keep - h, dg_sys_rhs(&mx, &rx, T, fm, NULL);
    T[j] = keep;
    for (int k = 0; k < K; k++) {
      double num = (fp[k] - fm[k]) / (2 * h), scale = fabs(J[k * K + k]);
      worst_j = fmax(worst_j, fabs(num - J[k * K + j]) / scale);
    }
  }
  CHECK(worst_j <= 1e-6, "Jacobian of Eq. sys vs differences (exact eps)",
        "max diff / |J_kk| %.3g", worst_j);
  dg_restitution_free(&rx);
  dg_mixture_free(&mx);
  CHECK_DONE();
}
