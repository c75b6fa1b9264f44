/* restitution.h: the restitution model: eps of the impact speed and its thermal moments
 * (restitution.c). Part of the library whose umbrella is dustgas.h. */
#ifndef DG_RESTITUTION_H
#define DG_RESTITUTION_H
#include "scene.h"

/* eps depends on the impact through s = (A kappa_ki^(2/5))^(1/2) |v_n|^(1/10) (Eq. epsx). A
 * restitution model also gives the collision-rate-weighted thermal moments used by the
 * cooling rates: F_p(q) = int_0^inf y e^-y (1 + eps(q y^(1/20)))^p dy, p = 1, 2, where
 * q = (A kappa_ki^(2/5))^(1/2) (2 s2)^(1/20) and s2 = T_k/m_k + T_i/m_i, with dF_p/dq. */
struct dg_restitution {
  const char *name;
  double epsilon;        /* constant model only */
  double akappa;         /* viscoelastic: A kappa^(2/5) of the monomer pair (0 for constant);
                            may be reset between calls (it does not enter the exact table) */
  double s_valid;        /* eps(s) holds for s <= s_valid (series: DG_SERIES_S_VALID; else inf) */
  int varies;            /* 1 when eps depends on s (viscoelastic), 0 for constant */
  double (*eps)(const struct dg_restitution *r, double s);
  void (*moments)(const struct dg_restitution *r, double q, double F[2], double dF[2]);
  void *table;           /* exact model: the tabulated eps(s) */
};
int dg_restitution_create(struct dg_restitution *r, const struct dg_collision_params *p);
void dg_restitution_free(struct dg_restitution *r);
double dg_eps_series(double s);          /* Eq. epsx, 20 terms, docs/corrections.md §10 */
int dg_eps_contact(double s, double *eps);/* integrate the contact ODE once (docs/corrections.md §10) */
extern const double dg_h[21];            /* h_0..h_20 (h_0 = 1 unused) */
#define DG_SERIES_S_VALID 0.7            /* series error 1.5e-6 here; beyond it, invalid */
/* eps(s) held to [0, 1], for a collision: the 20-term series leaves [0, 1] far beyond its
 * range (s > 1.117, docs/corrections.md §10). */
static inline double dg_restitution_eps_clamped(const struct dg_restitution *r, double s) {
  double eps = r->eps(r, s);
  return eps < 0 ? 0 : eps > 1 ? 1 : eps;
}
/* The moments of a constant model, F_1 = 1 + eps and F_2 = (1 + eps)^2 (what r->moments gives
 * at every q), for the loops that skip the call when !r->varies. */
static inline void dg_restitution_constant_F(const struct dg_restitution *r, double F[2]) {
  F[0] = 1 + r->epsilon, F[1] = F[0] * F[0];
}
/* Elastic grains, which do not cool: eps = 1, or viscoelastic with akappa = 0. */
static inline int dg_restitution_elastic(const struct dg_restitution *r) {
  return r->varies ? r->akappa == 0 : r->epsilon == 1;
}
/* A kappa_ki^(2/5) = akappa (kappa_ki/kappa_11)^(2/5) = akappa G^(1/10) for species indices
 * a, b of the mixture (Eq. kappa corrected, docs/corrections.md §2). */
double dg_akappa_pair(const struct dg_mixture *mx, double akappa, int a, int b);
/* s of Eq. epsx at the thermal normal speed sqrt(4 T1/m1) of a monomer pair (mass m1) at
 * temperature T1 (reduced units): the largest s of a mixture at T1, checked against
 * r->s_valid by the estimator and the theory engines. */
double dg_restitution_s_thermal(const struct dg_restitution *r, double T1, double m1);
#endif
