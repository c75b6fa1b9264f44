/* steady.c: steady states of the temperature equations.
 *
 *   the cubic      x^3 + b x^2 - b = 0, x = sqrt(T1/T_g) (Eq. x), B = x^2 (Eq. Tempconst);
 *   the single     Eq. EqT1 with b = b(T1) = 2 gamma_01/xi_01(T1) for viscoelastic grains;
 *   the full       Eq. Tsteady: T_k sum_i xi_ki = 2 gamma_k (T_g - T_k), k = 1..K, with the
 *                  cooling rates at the actual T_i, T_k, by Newton's method. */
#include <gsl/gsl_errno.h>
#include <gsl/gsl_linalg.h>
#include <gsl/gsl_roots.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "wall.h"
#include "cooling.h"
#include "steady.h"
#include "kinetics.h"

/* Eq. x. The printed closed form (Eq. x2) fails for b > 2.598 and loses digits for small b
 * (docs/corrections.md §4), so solve x^2 (x + b) = b in u = ln x instead:
 *   g(u) = 2u + log1p(e^u / b) = 0.
 * g is increasing (g' = 2 + x/(x+b) in [2,3]) and convex (g'' = x b/(x+b)^2 > 0), and
 * g(0) = log1p(1/b) > 0, so Newton's method from u = 0 decreases monotonically to the root;
 * it stops when an iterate no longer decreases, i.e. at the root to round-off. Every
 * operation is relative, so this holds from b = 1e-300 to b = inf (x = 1). */
double dg_cubic_root(double b) {
  if (!(b > 0)) return b == 0 ? 0 : NAN;
  if (isinf(b)) return 1;
  double u = 0;
  for (int it = 0; it < 200; it++) {
    double x = exp(u), r = x / b;
    double g = 2 * u + log1p(r), dg = 2 + r / (1 + r);
    double un = u - g / dg;
    if (!(un < u)) break;
    u = un;
  }
  /* g has an absolute rounding error of a few ulp of |2u| (|u| up to ~9 at b = 1e-12), so
   * polish with Newton on f(x) = x^2 (x + b) - b, whose rounding error is ~1e-16 b and hence
   * a relative error ~1e-16 in x for every b. */
  double x = exp(u);
  for (int it = 0; it < 2; it++) x -= fma(x * x, x + b, -b) / (x * (3 * x + 2 * b));
  return x;
}

/* Eq. x2 as printed, for comparison (NaN for b > sqrt(27/4)). */
double dg_cubic_paper(double b) {
  double z = cbrt(2) * pow(27 * b - 2 * b * b * b + 3 * sqrt(3) * sqrt(27 * b * b - 4 * pow(b, 4)),
                           -1.0 / 3.0);
  return (-b + z * b * b + 1 / z) / 3;
}

/* sum_i Q_1i at equipartition T_i = T1 (Eq. EqT1's T1^(3/2) xi_01). */
static double cooling_monomer(const struct dg_mixture *mx, const struct dg_restitution *r,
                              double T1) {
  double sum = 0;
  for (int i = 1; i <= mx->K; i++) sum += dg_cooling_Q(mx, r, 1, i, T1, T1, NULL);
  return sum;
}

double dg_b_of_T1(const struct dg_mixture *mx, const struct dg_restitution *r, double T1) {
  /* b = 2 gamma_01 / xi_01, gamma_01 = gamma_1/sqrt(T_g), xi_01 = sum_i xi_1i / sqrt(T1) */
  double Q = cooling_monomer(mx, r, T1);
  return 2 * mx->gamma[0] / sqrt(mx->T_g) * T1 * sqrt(T1) / Q;
}

/* EqT1 written as ln(T1^(3/2) xi_01(T1)) = ln(2 gamma_1 (T_g - T1)), in u = ln(T1/T_g) < 0:
 * the left side falls without bound as u -> -inf, the right side's log diverges as u -> 0,
 * so phi(u) = left - right changes sign on (-inf, 0); Brent's method on a bracket. */
struct single_ctx {
  const struct dg_mixture *mx;
  const struct dg_restitution *r;
};
static double single_phi(double u, void *p) {
  const struct single_ctx *c = p;
  double Tg = c->mx->T_g, T1 = Tg * exp(u), Q = cooling_monomer(c->mx, c->r, T1);
  /* two logs, so that 2 gamma_1 T_g (1 - e^u) cannot underflow in any units */
  return Q > 0 ? log(Q) - log(2 * c->mx->gamma[0] * Tg) - log(-expm1(u)) : NAN;
}

/* gamma_k = 0, inf or NaN: gas.gamma01 = 0, or T_g^(p + 1/2) under- or overflows. */
static int no_drag(const struct dg_mixture *mx, int k) {
  return dg_error_set(DG_EINPUT, "no steady state: the gas drag gamma_%d = gamma01 T_g^p "
                      "sqrt(T_g) (sigma_k/sigma_1)^2 m_1/m_k is %g at T_g = %g (gas.gamma01, "
                      "gas.T_g, gas.gamma01_Tg_power)", k + 1, mx->gamma[k], mx->T_g);
}

int dg_steady_single(const struct dg_mixture *mx, const struct dg_restitution *r, double *T1) {
  struct single_ctx c = {mx, r};
  if (dg_restitution_elastic(r)) return *T1 = mx->T_g, DG_OK;
  if (!(mx->gamma[0] > 0 && isfinite(mx->gamma[0]))) return no_drag(mx, 0);
  double hi = -1e-300, lo = -1, phi_lo, phi_hi = single_phi(hi, &c);
  while ((phi_lo = single_phi(lo, &c)) > 0) {
    if ((lo *= 2) < -1e4)
      return dg_error_set(DG_EFAIL, "EqT1: no root with T1/T_g above e^-10000");
  }
  if (!(phi_lo < 0 && phi_hi > 0)) /* NaN: the cooling rate is not positive somewhere */
    return dg_error_set(DG_EFAIL,
                        r->varies ? "EqT1: the cooling rate is not positive for T1 in [%g, %g] "
                                    "T_g (a viscoelastic series beyond its range? try "
                                    "viscoelastic = exact)"
                                  : "EqT1: the cooling rate or the drag is not a positive "
                                    "finite number for T1 in [%g, %g] T_g (T_g and gas.gamma01 "
                                    "far from 1 in reduced units under- or overflow)",
                        exp(lo), exp(hi));
  gsl_function F = {single_phi, &c};
  gsl_root_fsolver *s = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
  if (gsl_root_fsolver_set(s, &F, lo, hi)) {
    gsl_root_fsolver_free(s);
    return dg_error_set(DG_EFAIL, "EqT1: no bracket");
  }
  int status = GSL_CONTINUE;
  for (int it = 0; it < 500 && status == GSL_CONTINUE; it++) {
    gsl_root_fsolver_iterate(s);
    status = gsl_root_test_interval(gsl_root_fsolver_x_lower(s), gsl_root_fsolver_x_upper(s),
                                    1e-15, 4e-16);
  }
  double u = gsl_root_fsolver_root(s);
  gsl_root_fsolver_free(s);
  if (status != GSL_SUCCESS) return dg_error_set(DG_EFAIL, "EqT1: Brent did not converge");
  *T1 = mx->T_g * exp(u);
  return DG_OK;
}

/* Newton's method on y_k = ln T_k (so temperatures stay positive and every b from 1e-12 to
 * 1e12 is the same problem) with residuals r_k = F_k / (2 gamma_k T_g), F_k the right side of
 * Eq. sys, and the analytic Jacobian of cooling.c. A backtracking line search halves the
 * step until |r| decreases; below a residual of 1e-6 the last factorisation is reused (a
 * chord step). Starts from T_k = B T_g of the single equation. */
int dg_steady_full(const struct dg_mixture *mx, const struct dg_restitution *r,
                   const struct dg_steady_params *p, double *T, int *iterations,
                   double *residual) {
  int K = mx->K, st = DG_OK;
  for (int k = 0; k < K; k++)
    if (!(mx->gamma[k] > 0 && isfinite(mx->gamma[k]))) return no_drag(mx, k);
  double T1;
  if (8.0 * K * K > DG_MAX_JACOBIAN_BYTES)
    return dg_error_set(DG_EINPUT, "the full system of K = %d species needs a %.3g GB Jacobian "
                        "(limit %.3g GB); use output.full = 0 or fewer species", K,
                        8e-9 * K * K, 1e-9 * DG_MAX_JACOBIAN_BYTES);
  if ((st = dg_steady_single(mx, r, &T1))) return st;
  size_t nn = (size_t)K * K;
  double *J = malloc(nn * sizeof *J), *F = malloc(K * sizeof *F), *Tn = malloc(K * sizeof *Tn);
  gsl_permutation *perm = gsl_permutation_alloc(K);
  gsl_vector *dy = gsl_vector_alloc(K), *rhs = gsl_vector_alloc(K);
  if (!J || !F || !Tn || !perm || !dy || !rhs) {
    st = dg_error_set(DG_EFAIL, "out of memory for the %d x %d Jacobian", K, K);
    goto done;
  }
  for (int k = 0; k < K; k++) T[k] = T1;
  if (dg_restitution_elastic(r)) { /* T_k = T_g exactly; Newton would only chase round-off */
    *iterations = 0, *residual = 0;
    goto done;
  }
  double rn = 0;
  double t_start = dg_wall_seconds();
  int it, factored = 0; /* factored: J holds the LU factors of the previous iteration */
  dg_sys_rhs(mx, r, T, F, J);
  for (int k = 0; k < K; k++) rn = fmax(rn, fabs(F[k]) / (2 * mx->gamma[k] * mx->T_g));
  for (it = 0; it < p->max_iter && rn > p->tol; it++) {
    /* Close to the root (residual below CHORD) the previous factorisation is reused: the
     * step's error is then the residual times the Jacobian's relative change, ~1e-6, so one
     * such chord step does what a new factorisation would, at the cost of a solve. */
    const double CHORD = 1e-6;
    int chord = factored && rn < CHORD;
    for (int k = 0; k < K; k++) {
      double sk = 1 / (2 * mx->gamma[k] * mx->T_g);
      /* J_r[k][j] = J[k][j] T_j / (2 gamma_k T_g); solve J_r dy = -r */
      if (!chord)
        for (int j = 0; j < K; j++) J[(size_t)k * K + j] *= T[j] * sk;
      gsl_vector_set(rhs, k, -F[k] * sk);
    }
    gsl_matrix_view A = gsl_matrix_view_array(J, K, K);
    int sign;
    if ((!chord && gsl_linalg_LU_decomp(&A.matrix, perm, &sign)) ||
        gsl_linalg_LU_solve(&A.matrix, perm, rhs, dy)) {
      st = dg_error_set(DG_EFAIL, "Newton: singular Jacobian at iteration %d", it);
      goto done;
    }
    factored = 1;
    double lambda = 1, rnew = INFINITY;
    for (; lambda > 1e-12; lambda *= 0.5) {
      for (int k = 0; k < K; k++) Tn[k] = T[k] * exp(lambda * gsl_vector_get(dy, k));
      dg_sys_rhs(mx, r, Tn, F, NULL);
      rnew = 0;
      for (int k = 0; k < K; k++) rnew = fmax(rnew, fabs(F[k]) / (2 * mx->gamma[k] * mx->T_g));
      if (rnew < rn || rnew <= p->tol || chord) break;
    }
    if (chord && !(rnew < 0.1 * rn) && rnew > p->tol) {
      /* the old factors did not help enough: a full Newton step from the same point */
      dg_sys_rhs(mx, r, T, F, J);
      factored = 0;
      continue;
    }
    if (!(rnew < rn) && rnew > p->tol) {
      st = dg_error_set(DG_EFAIL, "Newton: line search failed at iteration %d (residual %g)",
                        it, rn);
      goto done;
    }
    memcpy(T, Tn, K * sizeof *T);
    rn = rnew;
    if (p->progress) p->progress(p->progress_user, it + 1, rn, dg_wall_seconds() - t_start);
    if (rn > p->tol && !(rn < CHORD)) {
      dg_sys_rhs(mx, r, T, F, J);
      factored = 0;
    }
  }
  *iterations = it;
  *residual = rn;
  if (rn > p->tol)
    st = dg_error_set(DG_EFAIL, "Newton: residual %g above steady.tol %g after %d iterations",
                      rn, p->tol, it);
done:
  free(J), free(F), free(Tn);
  if (perm) gsl_permutation_free(perm);
  if (dy) gsl_vector_free(dy);
  if (rhs) gsl_vector_free(rhs);
  return st;
}
