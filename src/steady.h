/* steady.h: the steady states: the cubic, EqT1 and the full system (steady.c). Part of the
 * library whose umbrella is dustgas.h. */
#ifndef DG_STEADY_H
#define DG_STEADY_H
#include "mixture.h"
#include "restitution.h"

double dg_cubic_root(double b);          /* root in (0,1) of x^3 + b x^2 - b = 0, Eq. x */
double dg_cubic_paper(double b);         /* the printed closed form, Eq. x2 (NaN b > 2.598) */
/* b at equipartition T_k = T1 (constant eps: independent of T1). */
double dg_b_of_T1(const struct dg_mixture *mx, const struct dg_restitution *r, double T1);
/* T_1 of Eq. EqT1 (b = b(T_1)) into *T1. */
int dg_steady_single(const struct dg_mixture *mx, const struct dg_restitution *r, double *T1);
/* The full system, Eq. Tsteady, by Newton's method: T_k into T[0..K-1], the iterations taken
 * and the residual reached, max_k |F_k| / (2 gamma_k T_g) with F_k the right side of Eq. sys. */
int dg_steady_full(const struct dg_mixture *mx, const struct dg_restitution *r,
                   const struct dg_steady_params *p, double *T, int *iterations,
                   double *residual);
#endif
