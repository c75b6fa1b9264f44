/* sticking.h: the sticking matrix of a set of size bins (docs/sticking.md).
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
#include "dustgas.h"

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
