/* cooling.h: the cooling rates of the temperature equations (cooling.c). Part of the library
 * whose umbrella is dustgas.h. */
#ifndef DG_COOLING_H
#define DG_COOLING_H
#include "mixture.h"
#include "restitution.h"

/* Q_ki = T_k xi_ki, the rate at which collisions with species i lower T_k, at arbitrary T_k,
 * T_i (Eqs. xikconst, xikvisc). dQ[0] = dQ/dT_k, dQ[1] = dQ/dT_i (for i == k the two add). */
double dg_cooling_Q(const struct dg_mixture *mx, const struct dg_restitution *r, int k, int i,
                    double Tk, double Ti, double dQ[2]);
#endif
