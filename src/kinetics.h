/* kinetics.h: the transient: Eq. sys integrated in time (kinetics.c). Part of the library
 * whose umbrella is dustgas.h. */
#ifndef DG_KINETICS_H
#define DG_KINETICS_H
#include "mixture.h"
#include "restitution.h"

/* Right-hand side of Eq. sys, and its Jacobian J[k*K + i] = d(dT_k/dt)/dT_i (J may be NULL);
 * allocates nothing. dTdt must not overlap T. */
void dg_sys_rhs(const struct dg_mixture *mx, const struct dg_restitution *r, const double *T,
                double *dTdt, double *J);

/* Integrate Eq. sys from T_k(0) = p->T0 and record T_k at the `nt` times t[] (t[0] = 0),
 * into T[j*K + k] (p->sonine: T_k and a2_k from a2_k(0) = 0, into T[j*2K + k], T[j*2K + K + k]). Stops early when max_k |dT_k/dt|/T_k < p->stop_tol at a sample time;
 * *nt_done tells how many samples were written, *steps the stepper's steps. Fails with a
 * message naming the stepper when it needs more than p->max_steps steps (a stiff problem for
 * an explicit stepper) or cannot proceed. */
int dg_evolve(const struct dg_mixture *mx, const struct dg_restitution *r,
              const struct dg_evolve_params *p, int nt, const double *t, double *T,
              int *nt_done, unsigned long *steps);
/* Is `name` one of the steppers, and is it implicit (uses the Jacobian)? -1: unknown; "auto"
 * counts as explicit (0). */
int dg_stepper_implicit(const char *name);
/* The stepper dg_evolve runs for p: p->stepper, or for "auto" rk8pd when max_k (2 gamma_k +
 * 2 |sum_i Q_ki|/T_k) t_end at T_k = p->T0 is below 1e4 (an explicit stepper needs of order
 * that many right-hand sides for stability), msbdf otherwise. */
const char *dg_stepper_choose(const struct dg_mixture *mx, const struct dg_restitution *r,
                              const struct dg_evolve_params *p);
/* Max relative error of the F_p table dg_evolve uses (kinetics.c) against r->moments over
 * q in [qmin, qmax] (10^5 log-spaced points); 0 for constant eps. */
double dg_evolve_table_error(const struct dg_restitution *r, double qmin, double qmax);
#endif
