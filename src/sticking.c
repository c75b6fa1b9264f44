/* sticking.c: the sticking matrix (sticking.h, docs/sticking.md). */
#include "sticking.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "astro.h"

int dg_sticking_create(struct dg_sticking *st, const struct dg_material_params *mt, int K,
                       const double *sigma_m, const double *m_kg, const double *T_J) {
  size_t n = (size_t)K * K;
  memset(st, 0, sizeof *st);
  st->K = K;
  st->W_ad_J = malloc(n * sizeof(double)), st->T_eff_J = malloc(n * sizeof(double));
  st->f_stick = malloc(n * sizeof(double)), st->bounce = malloc(n * sizeof(int));
  if (!st->W_ad_J || !st->T_eff_J || !st->f_stick || !st->bounce) {
    dg_sticking_free(st);
    return dg_error_set(DG_EFAIL, "out of memory for the %d x %d sticking matrix", K, K);
  }
  for (int k = 0; k < K; k++)
    for (int i = k; i < K; i++) { /* pairs k <= i, mirrored: the matrix is symmetric */
      size_t e = (size_t)k * K + i, f = (size_t)i * K + k;
      double W = dg_astro_wad(mt->chi_J_m2, mt->Y_Pa, mt->nu, sigma_m[k], sigma_m[i]); /* Eq. Wad */
      double T = dg_pair_T_eff(m_kg[k], m_kg[i], T_J[k], T_J[i]);
      st->W_ad_J[e] = st->W_ad_J[f] = W, st->T_eff_J[e] = st->T_eff_J[f] = T;
      st->bounce[e] = st->bounce[f] = T > W;           /* Eq. cond for the pair */
      st->f_stick[e] = st->f_stick[f] = -expm1(-W / T); /* docs/corrections.md §15 */
    }
  return DG_OK;
}

void dg_sticking_free(struct dg_sticking *st) {
  free(st->W_ad_J), free(st->T_eff_J), free(st->f_stick), free(st->bounce);
  memset(st, 0, sizeof *st);
}

double dg_pair_collision_rate(double nk, double ni, double sk, double si, double mk, double mi,
                              double Tk, double Ti, int same) {
  double s = 0.5 * (sk + si);
  return (same ? 0.5 : 1.0) * nk * ni * M_PI * s * s * sqrt(8 * (Tk / mk + Ti / mi) / M_PI);
}

void dg_sticking_summarize(const struct dg_sticking *st, const double *sigma_m,
                           const double *m_kg, const double *n_m3, const double *T_J,
                           struct dg_sticking_summary *out) {
  int K = st->K;
  double nmax = 0, pairs = 0, bounce = 0, w_all = 0, w_bounce = 0, w_stick = 0;
  for (int k = 0; k < K; k++) nmax = fmax(nmax, n_m3[k]);
  out->sigma_stick_self_m = NAN;
  for (int k = 0; k < K; k++) {
    if (!st->bounce[(size_t)k * K + k] && isnan(out->sigma_stick_self_m))
      out->sigma_stick_self_m = sigma_m[k];
    for (int i = k; i < K; i++) {
      size_t e = (size_t)k * K + i;
      /* densities over the largest: the weights' ratios, without under- or overflow */
      double w = dg_pair_collision_rate(n_m3[k] / nmax, n_m3[i] / nmax, sigma_m[k], sigma_m[i],
                                        m_kg[k], m_kg[i], T_J[k], T_J[i], k == i);
      pairs += 1, bounce += st->bounce[e];
      w_all += w, w_bounce += st->bounce[e] ? w : 0, w_stick += w * st->f_stick[e];
    }
  }
  out->bounce_pair_fraction = bounce / pairs;
  out->bounce_collision_fraction = w_bounce / w_all;
  out->f_stick_collisions = w_stick / w_all;
}
