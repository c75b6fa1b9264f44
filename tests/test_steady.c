/* test_steady.c: steady states of Eq. sys (the cubic, EqT1, the full Newton solve).
 * Tolerances: the Newton solve is asked for a residual of 1e-12 (steady.tol); agreements
 * between two solvers of the same equation are then held to 1e-10 relative (the residual
 * times the condition number, O(10) here). */
#include <gsl/gsl_linalg.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "dustgas.h"

static struct dg_scene base(int K, int model, double eps, double akappa, int visco) {
  struct dg_scene s;
  memset(&s, 0, sizeof s);
  s.mixture.distribution = DG_DIST_POWER;
  s.mixture.kmax = K, s.mixture.theta = 3, s.mixture.n1 = 1, s.mixture.m1 = 1;
  s.mixture.sigma1 = 1, s.gas.T_g = 1.37, s.gas.gamma01 = 0.5, s.gas.gamma01_Tg_power = -1.5;
  s.collisions.model = model, s.collisions.epsilon = eps, s.collisions.akappa = akappa;
  s.collisions.visco = visco;
  s.steady.tol = 1e-12, s.steady.max_iter = 100;
  return s;
}

struct solved {
  double b, x, T1, *T, residual;
  int it, st, K;
};

static struct solved solve(const struct dg_scene *s) {
  struct dg_mixture mx;
  struct dg_restitution r;
  struct solved o = {0};
  dg_mixture_create(&mx, &s->mixture, &s->gas);
  dg_restitution_create(&r, &s->collisions);
  o.K = mx.K;
  o.b = dg_b_of_T1(&mx, &r, mx.T_g);
  o.x = dg_cubic_root(o.b);
  o.st = dg_steady_single(&mx, &r, &o.T1);
  o.T = malloc(mx.K * sizeof *o.T);
  if (!o.st) o.st = dg_steady_full(&mx, &r, &s->steady, o.T, &o.it, &o.residual);
  dg_restitution_free(&r);
  dg_mixture_free(&mx);
  return o;
}

/* GSL reports by status in a program linked with the library (error.c switches its aborting
 * handler off at start; this program never touches the handler): the LU solve of a singular
 * matrix, which the Newton solves meet, returns an error instead of aborting. */
static void test_gsl_status(void) {
  double a[4] = {1, 2, 2, 4};
  gsl_matrix_view A = gsl_matrix_view_array(a, 2, 2);
  gsl_permutation *p = gsl_permutation_alloc(2);
  gsl_vector *b = gsl_vector_calloc(2), *x = gsl_vector_calloc(2);
  int sign, st = gsl_linalg_LU_decomp(&A.matrix, p, &sign);
  if (!st) st = gsl_linalg_LU_solve(&A.matrix, p, b, x);
  CHECK(st != 0, "GSL's singular LU solve returns a status, without aborting", "status %d", st);
  gsl_permutation_free(p), gsl_vector_free(b), gsl_vector_free(x);
}

int main(void) {
  test_gsl_status();
  /* eps = 1: T_k = T_g for every solver */
  struct dg_scene s = base(40, DG_EPS_CONSTANT, 1.0, 0, 0);
  struct solved o = solve(&s);
  double worst = 0;
  for (int k = 0; k < o.K; k++) worst = fmax(worst, fabs(o.T[k] / 1.37 - 1));
  CHECK(o.st == 0 && o.x == 1 && o.T1 == 1.37 && worst <= 1e-12, "eps=1: T_k = T_g",
        "cubic x %.17g single T1 %.17g full max |T_k/T_g - 1| %.3g", o.x, o.T1, worst);
  free(o.T);
  s = base(40, DG_EPS_VISCOELASTIC, 0, 0.0, DG_VISCO_EXACT); /* akappa = 0: elastic */
  o = solve(&s);
  worst = 0;
  for (int k = 0; k < o.K; k++) worst = fmax(worst, fabs(o.T[k] / 1.37 - 1));
  CHECK(o.st == 0 && fabs(o.T1 / 1.37 - 1) < 1e-12 && worst <= 1e-12,
        "viscoelastic akappa=0: T_k = T_g", "single %.17g full worst %.3g", o.T1, worst);
  free(o.T);

  /* monodisperse (K = 1): equipartition is exact, so all three solvers agree */
  s = base(1, DG_EPS_CONSTANT, 0.613, 0, 0);
  o = solve(&s);
  CHECK(o.st == 0 && fabs(o.T[0] / (o.x * o.x * 1.37) - 1) <= 1e-10 &&
            fabs(o.T1 / o.T[0] - 1) <= 1e-10,
        "K=1 constant: full = single = cubic", "cubic %.15g single %.15g full %.15g",
        o.x * o.x * 1.37, o.T1, o.T[0]);
  free(o.T);
  for (int v = 0; v < 2; v++) {
    s = base(1, DG_EPS_VISCOELASTIC, 0, 0.2385, v);
    o = solve(&s);
    CHECK(o.st == 0 && fabs(o.T1 / o.T[0] - 1) <= 1e-10,
          v ? "K=1 viscoelastic exact: full = EqT1" : "K=1 viscoelastic series: full = EqT1",
          "single %.15g full %.15g", o.T1, o.T[0]);
    free(o.T);
  }

  /* b over 1e-12..1e12 (b is proportional to gamma01): Newton converges, 0 < T_k < T_g,
   * and the monomer temperature is close to the cubic's (equipartition) */
  for (double b = 1e-12; b <= 1.1e12; b *= 1e4) {
    s = base(100, DG_EPS_CONSTANT, 0.7, 0, 0);
    struct solved p = solve(&s);
    s.gas.gamma01 *= b / p.b;
    free(p.T);
    o = solve(&s);
    int ok = o.st == 0 && o.residual <= 1e-12;
    for (int k = 0; k < o.K; k++) ok &= o.T[k] > 0 && o.T[k] < 1.37;
    char name[64];
    snprintf(name, sizeof name, "full Newton converges at b=%.0e", o.b);
    CHECK(ok && fabs(o.T[0] / (o.x * o.x * 1.37) - 1) < 0.1, name,
          "status %d iterations %d residual %.2g T1/T1_cubic %.6f", o.st, o.it, o.residual,
          o.T[0] / (o.x * o.x * 1.37));
    free(o.T);
  }
  /* the paper's k range and more: K = 2000 species, both models */
  s = base(2000, DG_EPS_CONSTANT, 0.7, 0, 0);
  o = solve(&s);
  CHECK(o.st == 0 && o.residual <= 1e-12, "full Newton K=2000 constant",
        "iterations %d residual %.2g", o.it, o.residual);
  free(o.T);
  s = base(2000, DG_EPS_VISCOELASTIC, 0, 0.1, DG_VISCO_SERIES);
  o = solve(&s);
  CHECK(o.st == 0 && o.residual <= 1e-12, "full Newton K=2000 viscoelastic",
        "iterations %d residual %.2g", o.it, o.residual);
  free(o.T);
  CHECK_DONE();
}
