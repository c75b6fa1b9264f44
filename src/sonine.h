/* sonine.h: the Sonine closure (sonine.c; docs/theory.md). Part of the library whose umbrella
 * is dustgas.h. */
#ifndef DG_SONINE_H
#define DG_SONINE_H
#include "mixture.h"
#include "restitution.h"

/* The polynomials of the half pair k <- i at beta = (1 + eps) m_i/(m_k + m_i) and
 * r = (T_k/m_k)/(T_k/m_k + T_i/m_i): P[0..2] = P_0, P_k, P_i and E[0..2] = E_0, E_k, E_i
 * (docs/theory.md, "The Sonine closure"), with their derivatives in r. */
void dg_sonine_coefficients(double beta, double r, double P[3], double E[3], double dP[3],
                            double dE[3]);
/* y = (T_1..T_K, a2_1..a2_K): f = dy/dt, and with J (2K x 2K, row-major) df_a/dy_b, for the
 * constant-eps model r (its 1 + eps, dg_restitution_constant_F). */
void dg_sonine_rhs(const struct dg_mixture *mx, const struct dg_restitution *r,
                   const double *y, double *f, double *J);
/* The steady state: on entry y[0..K-1] holds a start (the Maxwellian T_k); on return y holds
 * (T_k, a2_k). */
int dg_sonine_steady(const struct dg_mixture *mx, const struct dg_restitution *r,
                     const struct dg_steady_params *p, double *y, int *iterations,
                     double *residual);
#endif
