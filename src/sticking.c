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
    for (int i = 0; i < K; i++) {
      size_t e = (size_t)k * K + i;
      double W = dg_astro_wad(mt->chi_J_m2, mt->Y_Pa, mt->nu, sigma_m[k], sigma_m[i]); /* Eq. Wad */
      double T = dg_pair_T_eff(m_kg[k], m_kg[i], T_J[k], T_J[i]);
      st->W_ad_J[e] = W, st->T_eff_J[e] = T;
      st->bounce[e] = T > W;           /* Eq. cond for the pair */
      st->f_stick[e] = -expm1(-W / T); /* docs/corrections.md §15 */
    }
  return DG_OK;
}

void dg_sticking_free(struct dg_sticking *st) {
  free(st->W_ad_J), free(st->T_eff_J), free(st->f_stick), free(st->bounce);
  memset(st, 0, sizeof *st);
}
