/* sticking.h: the sticking rule, and the sticking matrix of a set of size bins
 * (docs/sticking.md).
 *
 * For bins k, i with diameters sigma, masses m and granular temperatures T (energies k_B T,
 * J): the adhesion work W_ad(k, i) of Eq. Wad with the pair's R_eff, the effective
 * temperature T_eff(k, i) = (m_i T_k + m_k T_i)/(m_k + m_i) of the pair's normal impacts
 * (the mean of mu g_n^2/2 over collisions between Maxwellians at T_k, T_i), the bouncing
 * criterion T_eff > W_ad (Eq. cond for the pair) and the sticking fraction
 * f_stick = 1 - exp(-W_ad/T_eff) (a collision sticks when its normal impact energy is below
 * W_ad; docs/corrections.md §15).
 */
#ifndef DG_STICKING_H
#define DG_STICKING_H
#include "scene.h"

/* The sticking rule, one for every output (estimate, the sticking matrix, the DSMC): a
 * collision of grains of diameters sigma_a, sigma_b sticks when its normal impact energy
 * m_eff g_n^2/2 is below the threshold energy E_th = W_ad_scale * E_model(sigma_a, sigma_b)
 * of material.adhesion [J] (docs/sticking.md):
 *   paper          Eq. Wad, q0 (pi^5 chi^5 R^4 D^2)^(1/3), D = (3/2)(1 - nu^2)/Y;
 *   chokshi        (8 pi/3) c^2 (chi^5 R^4/E*^2)^(1/3), c = 1.07: m_eff v_cr^2/2 of Chokshi
 *                  et al. (1993)'s v_cr = c chi^(5/6)/(E*^(1/3) R^(5/6) rho^(1/2)) with
 *                  Dominik & Tielens (1997)'s c, m_eff = (16 pi/3) rho R^3 for equal spheres;
 *   thornton_ning  (c^2/2) (chi^5 R^4/E*^2)^(1/3), c = 1.84: m* v_s^2/2 of Thornton & Ning
 *                  (1998)'s v_s = c (chi^5 R^4/(m*^3 E*^2))^(1/6);
 * R = R_a R_b/(R_a + R_b) the reduced radius (R = sigma/2), E* = Y/(2 (1 - nu^2)), chi the
 * surface energy of one surface [J/m^2]. Diameters in m; returns J. */
#define DG_CHOKSHI_DT97 1.07  /* Dominik & Tielens 1997 (Chokshi et al. 1993: 3.86) */
#define DG_THORNTON_NING 1.84 /* Thornton & Ning 1998 */
double dg_stick_threshold(const struct dg_material_params *mt, double sigma_a, double sigma_b);
/* What the rule says of a pair of threshold W whose normal impacts have the temperature T
 * (energies, any one unit; T the pair's T_eff, or the common T_1 of the estimate): it
 * bounces when T > W (Eq. cond), and a fraction 1 - exp(-W/T) of its collisions stick (the
 * normal impact energy is exponential with mean T, docs/corrections.md §15). */
int dg_stick_bounces(double W, double T);
double dg_stick_fraction(double W, double T);
/* The names of enum dg_adhesion and enum dg_preset (as the scene keys spell them). */
extern const char *const dg_adhesion_name[3], *const dg_preset_name[3];
/* The values of a preset: rho, Y, nu, chi (A_s is not known for any, left at 0). */
void dg_material_preset(int preset, struct dg_material_params *mt);

/* T_eff of a pair: any consistent units of mass and energy. */
static inline double dg_pair_T_eff(double mk, double mi, double Tk, double Ti) {
  return (mi * Tk + mk * Ti) / (mk + mi);
}

/* K x K matrices, element [k * K + i] for bins k, i (index 0..K-1); symmetric. */
struct dg_sticking {
  int K;
  double *W_ad_J, *T_eff_J, *f_stick;
  int *bounce;               /* 1: T_eff > W_ad */
};
/* The matrix of K bins of diameters sigma_m [m], masses m_kg [kg] at temperatures T_J [J]
 * (k_B T), of the material mt (chi, Y, nu). DG_EFAIL without memory. */
int dg_sticking_create(struct dg_sticking *st, const struct dg_material_params *mt, int K,
                       const double *sigma_m, const double *m_kg, const double *T_J);
void dg_sticking_free(struct dg_sticking *st);

/* The rate of collisions per unit volume between Maxwellian bins k and i (n [m^-3], sigma
 * [m], m [kg], T [J]): n_k n_i pi sigma_ki^2 <|g|>, sigma_ki = (sigma_k + sigma_i)/2,
 * <|g|> = sqrt(8 (T_k/m_k + T_i/m_i)/pi), halved for a bin with itself (same = 1: each
 * collision is one of n_k^2/2 pairs) [m^-3 s^-1]. */
double dg_pair_collision_rate(double nk, double ni, double sk, double si, double mk, double mi,
                              double Tk, double Ti, int same);

/* What a matrix says about the whole distribution (docs/sticking.md), over its K(K+1)/2
 * pairs k <= i, each collision-weighted one by dg_pair_collision_rate. */
struct dg_sticking_summary {
  double bounce_pair_fraction;      /* fraction of the pairs that bounce */
  double bounce_collision_fraction; /* fraction of the collisions in pairs that bounce */
  double f_stick_collisions;        /* fraction of the collisions that stick */
  double sigma_stick_self_m;        /* smallest diameter whose (k, k) pair does not bounce
                                       (T_k <= W_ad), NaN if none */
};
void dg_sticking_summarize(const struct dg_sticking *st, const double *sigma_m,
                           const double *m_kg, const double *n_m3, const double *T_J,
                           struct dg_sticking_summary *out);
#endif
