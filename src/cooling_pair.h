/* cooling_pair.h (private): the term of one unordered species pair (k, i >= k) of Eq. sys,
 * shared by dg_sys_rhs (cooling.c, F_p from the restitution model) and the evolve right-hand
 * side (kinetics.c, F_p from its table). Not part of the public API. */
#ifndef DG_COOLING_PAIR_H
#define DG_COOLING_PAIR_H
#include <stddef.h>

#include "mixture.h"

static const double DG_C_XI = 8.0 / 3.0 * 2.5066282746310002; /* (8/3) sqrt(2 pi) */

/* Add Q_ki to *sk and Q_ik to *si (i != k), and, when J is not NULL, their derivatives to J:
 * s2 = T_k/m_k + T_i/m_i, s = sqrt(s2), F[p] the pair moments F_1, F_2 of the restitution
 * model and dF[p] dq their derivatives with respect to s2 (given as a product, so that each
 * caller keeps its own rounding). */
static inline void dg_cooling_pair(const struct dg_mixture *mx, int k, int i, double s,
                                   double s2, const double F[2], const double dF[2], double dq,
                                   const double *T, double *sk, double *si, double *J) {
  size_t K = (size_t)mx->K;
  double mk = mx->m[k], mi = mx->m[i], sig = 0.5 * (mx->sigma[k] + mx->sigma[i]);
  double base = DG_C_XI * sig * sig * s;
  double mu = mi / (mi + mk), meff = mk * mu; /* mu = mu_ik; mu_ki = 1 - mu */
  double X = 0.5 * meff * s2 * F[1];
  double pki = base * mx->n[i] * mu, pik = base * mx->n[k] * (1 - mu);
  *sk += pki * (T[k] * F[0] - X);
  if (i != k) *si += pik * (T[i] * F[0] - X);
  if (!J) return;
  /* dQ/ds2 = (pre/s) (T_own P - Y) with pre/s = base n mu / s */
  double P = F[0] / (2 * s) + s * dF[0] * dq;
  double Y = 0.5 * meff * (1.5 * s * F[1] + s * s2 * dF[1] * dq);
  double dki = pki / s * (T[k] * P - Y), dik = pik / s * (T[i] * P - Y);
  J[k * K + k] -= pki * F[0] + dki / mk;
  J[k * K + i] -= dki / mi;
  if (i != k) {
    J[i * K + i] -= pik * F[0] + dik / mi;
    J[i * K + k] -= dik / mk;
  }
}
#endif
