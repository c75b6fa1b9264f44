/* sticking.c: the sticking matrix (sticking.h, docs/sticking.md). */
#include "sticking.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "si.h"

const char *const dg_adhesion_name[3] = {DG_ADHESIONS(DG_ENUM_NAME)};
const char *const dg_preset_name[3] = {DG_PRESETS(DG_ENUM_NAME)};

double dg_stick_threshold(const struct dg_material_params *mt, double sigma_a, double sigma_b) {
  double E;
  if (mt->adhesion == DG_ADH_PAPER) {
    E = dg_si_wad(mt->chi_J_m2, mt->Y_Pa, mt->nu, sigma_a, sigma_b); /* Eq. Wad */
  } else {
    double R = dg_si_pair_radius(sigma_a, sigma_b);
    double Es = mt->Y_Pa / (2.0 * (1.0 - mt->nu * mt->nu));
    double base = cbrt(pow(mt->chi_J_m2, 5) * pow(R, 4) / (Es * Es)); /* (chi^5 R^4/E*^2)^(1/3) */
    double c = mt->adhesion == DG_ADH_CHOKSHI ? DG_CHOKSHI_DT97 : DG_THORNTON_NING;
    E = (mt->adhesion == DG_ADH_CHOKSHI ? 8.0 * M_PI / 3.0 : 0.5) * c * c * base;
  }
  return mt->W_ad_scale * E;
}

int dg_stick_bounces(double W, double T) {
  return T > W; /* Eq. cond */
}

double dg_stick_fraction(double W, double T) {
  return -expm1(-W / T); /* docs/corrections.md §15 */
}

/* docs/estimate.md gives the source of every value. */
void dg_material_preset(int preset, struct dg_material_params *mt) {
  static const double v[3][4] = {
      /* rho [kg/m^3], Y [Pa], nu, chi [J/m^2] */
      {2000, 2e9, 0.25, 0.01},     /* paper: the middle of Sec. IV's ranges */
      {2000, 5.4e10, 0.17, 0.20},  /* amorphous silica, surface energy of Kimura et al. 2015 */
      {1000, 7e9, 0.25, 0.19},     /* water ice, surface energy of Gundlach & Blum 2015 */
  };
  mt->rho_kg_m3 = v[preset][0], mt->Y_Pa = v[preset][1], mt->nu = v[preset][2];
  mt->chi_J_m2 = v[preset][3];
}

void dg_material_apply_preset(struct dg_scene *s) {
  struct dg_material_params p = s->material, *m = &s->material;
  dg_material_preset(m->preset, &p);
  if (!dg_scene_given(s, "material.rho_kg_m3")) m->rho_kg_m3 = p.rho_kg_m3;
  if (!dg_scene_given(s, "material.Y_Pa")) m->Y_Pa = p.Y_Pa;
  if (!dg_scene_given(s, "material.nu")) m->nu = p.nu;
  if (!dg_scene_given(s, "material.chi_J_m2")) m->chi_J_m2 = p.chi_J_m2;
}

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
      double W = dg_stick_threshold(mt, sigma_m[k], sigma_m[i]);
      double T = dg_pair_T_eff(m_kg[k], m_kg[i], T_J[k], T_J[i]);
      st->W_ad_J[e] = st->W_ad_J[f] = W, st->T_eff_J[e] = st->T_eff_J[f] = T;
      st->bounce[e] = st->bounce[f] = dg_stick_bounces(W, T);
      st->f_stick[e] = st->f_stick[f] = dg_stick_fraction(W, T);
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
