/* cooling.c: cooling rates and the right-hand side of the temperature equations.
 *
 * For Maxwellians at T_k, T_i the relative velocity g has variance s2 = T_k/m_k + T_i/m_i
 * per component, and E[v_k | g] = (T_k/m_k)/s2 g. Averaging the energy change of a k-grain,
 * dE_k = -m_eff (1+eps) g_n (v_k.e) + (m_eff^2/2m_k) (1+eps)^2 g_n^2 (Eq. v1v2), over the
 * collision rate n_k n_i sigma_ki^2 |g_n| gives (3/2) n_k dT_k/dt = -(3/2) n_k Q_ki with
 *
 *   Q_ki = T_k xi_ki = c n_i sigma_ki^2 mu_ik s [T_k F_1(q) - (1/2) m_eff s2 F_2(q)],
 *   c = (8/3) sqrt(2 pi), s = sqrt(s2), mu_ik = m_i/(m_i+m_k), m_eff = m_i m_k/(m_i+m_k),
 *
 * where F_p(q) = <(1+eps)^p> over the rate-weighted normal speed (restitution.c) and
 * q = (A kappa_ki^(2/5))^(1/2) (2 s2)^(1/20). For constant eps, F_1 = 1+eps, F_2 = (1+eps)^2
 * and this is Eq. xikconst term by term. For the viscoelastic series it is Eq. xikvisc:
 * F_1 = 2 + 2 sum B_n h_n, F_2 = 4 + 2 sum B_n A_n with the paper's B_n, A_n, so that
 * xi_ki = (16/3) sqrt(2 pi) n_i sigma_ki^2 mu_ik s [1 - R + sum B_n (h_n - R A_n/2)],
 * R = m_eff s2/T_k, exactly as printed (the general form is right; its equal-temperature
 * reduction is corrected in docs/corrections.md §3). */
#include <math.h>
#include <string.h>

#include "cooling_pair.h"
#include "cooling.h"


/* Q and its partial derivatives for one pair, given the pair's constants: pre = c n_i
 * sigma_ki^2 mu_ik, and (viscoelastic) sak = sqrt(r->akappa) of the monomer pair and
 * G = (f(k,i)/sqrt 2)^4 of Eq. kappa, so that q = sak (G 2 s2)^(1/20). */
static inline double pair_Q(const struct dg_restitution *r, double pre, double meff, double mk,
                            double mi, double sak, double G, double Tk, double Ti, double *dQk,
                            double *dQi) {
  double s2 = Tk / mk + Ti / mi, s = sqrt(s2), F[2], dF[2], q = 0;
  if (r->varies) {
    q = sak > 0 ? sak * exp(0.05 * log(G * 2 * s2)) : 0;
    r->moments(r, q, F, dF);
  } else { /* constant eps: no call in the inner loop */
    dg_restitution_constant_F(r, F), dF[0] = dF[1] = 0;
  }
  double Q = pre * s * (Tk * F[0] - 0.5 * meff * s2 * F[1]);
  if (dQk) {
    double dq = q / (20 * s2); /* dq/ds2 */
    double dQds2 = pre * (Tk * (F[0] / (2 * s) + s * dF[0] * dq) -
                          0.5 * meff * (1.5 * s * F[1] + s * s2 * dF[1] * dq));
    *dQk = pre * s * F[0] + dQds2 / mk;
    *dQi = dQds2 / mi;
  }
  return Q;
}

double dg_cooling_Q(const struct dg_mixture *mx, const struct dg_restitution *r, int k, int i,
                    double Tk, double Ti, double dQ[2]) {
  int a = k - 1, b = i - 1;
  double sig = 0.5 * (mx->sigma[a] + mx->sigma[b]);
  double mk = mx->m[a], mi = mx->m[b], mu = mi / (mi + mk), p = mk * mi;
  /* m_k m_i under- or overflows for masses beyond about 1e+-154: then m_eff = m_k mu_ik */
  double meff = isnormal(p) ? p / (mk + mi) : mk * mu;
  double pre = DG_C_XI * mx->n[b] * sig * sig * mu;
  double dk, di, G = dg_mixture_pair_G(mx, a, b);
  double Q = pair_Q(r, pre, meff, mk, mi, sqrt(r->akappa), G, Tk, Ti, &dk, &di);
  if (dQ) dQ[0] = dk, dQ[1] = di;
  return Q;
}

/* Eq. sys: dT_k/dt = -sum_i Q_ki + 2 gamma_k (T_g - T_k); J[k*K+i] = d(dT_k/dt)/dT_i.
 * s2, sigma_ki, m_eff and q are symmetric in (k, i), so each unordered pair is evaluated
 * once and gives both Q_ki and Q_ik (and their derivatives). */
void dg_sys_rhs(const struct dg_mixture *mx, const struct dg_restitution *r, const double *T,
                double *dTdt, double *J) {
  int K = mx->K;
  double sak = sqrt(r->akappa), *sum = dTdt; /* sum_i Q_ki, in place */
  for (int k = 0; k < K; k++) sum[k] = 0;
  if (J) memset(J, 0, (size_t)K * K * sizeof *J);
  double F[2] = {0, 0}, dF[2] = {0, 0};
  if (!r->varies) dg_restitution_constant_F(r, F);
  for (int k = 0; k < K; k++) {
    double ak = T[k] / mx->m[k];
    for (int i = k; i < K; i++) {
      double s2 = ak + T[i] / mx->m[i], s = sqrt(s2), q = 0;
      if (r->varies) {
        q = sak > 0 ? sak * exp(0.05 * log(dg_mixture_pair_G(mx, k, i) * 2 * s2)) : 0;
        r->moments(r, q, F, dF);
      }
      dg_cooling_pair(mx, k, i, s, s2, F, dF, q / (20 * s2), T, &sum[k], &sum[i], J);
    }
  }
  for (int k = 0; k < K; k++) {
    dTdt[k] = -sum[k] + 2 * mx->gamma[k] * (mx->T_g - T[k]);
    if (J) J[(size_t)k * K + k] -= 2 * mx->gamma[k];
  }
}
