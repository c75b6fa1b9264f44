/* bench_theory.c: timings of the kinetic theory, written to bench/theory.tsv.
 *  1. the full steady solve (Eq. Tsteady, Newton) at K = 669, the paper's k range, for the
 *     constant, viscoelastic-series and viscoelastic-exact models: median of 7 runs;
 *  2. a work-precision table of the ODE steppers on the Fig. 1 mixture with K = 100 from
 *     T0 = 1 to t = 20: the max relative error of T_k at t = 1, 2, ..., 20 against a
 *     reference (rk8pd, rtol 1e-13), and the wall time, at rtol 1e-4 .. 1e-10;
 *  3. dg_evolve (tabulated F_p, vectorised pair loop, stepper auto) against the direct
 *     evaluation of dg_sys_rhs for every pair at every call, driven the same way (old_evolve
 *     below: the evolve of dustgas before the table), on the Fig. 1 scenes with K = 669 to
 *     t = 20 at rtol 1e-10 (101 samples), in one sitting, alternated: max relative deviation
 *     of T_k(t) between the two and the wall times;
 *  4. the Sonine closure at K = 669: steady (Maxwell then Sonine Newton), and evolve to t = 20
 *     against the Maxwellian evolve in one sitting (sonine() below). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>

#include "dustgas.h"

static int cmp(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

static struct dg_scene fig1(int K, int model, int visco) {
  struct dg_scene s;
  memset(&s, 0, sizeof s);
  s.mixture.kmax = K, s.mixture.theta = 3, s.mixture.n1 = 1, s.mixture.m1 = 1;
  s.mixture.sigma1 = 1, s.gas.T_g = 1, s.gas.gamma01 = 0.5, s.gas.gamma01_Tg_power = -1.5;
  s.collisions.model = model, s.collisions.epsilon = 0.7, s.collisions.akappa = 0.1;
  s.collisions.visco = visco;
  s.steady.tol = 1e-12, s.steady.max_iter = 100;
  s.evolve.T0 = 1, s.evolve.max_steps = 10000000;
  return s;
}

/* The direct evolve: dg_sys_rhs and its Jacobian at every call, GSL's driver. */
struct old_ctx { const struct dg_mixture *mx; const struct dg_restitution *r; };
static int old_rhs(double t, const double y[], double f[], void *p) {
  (void)t;
  const struct old_ctx *c = p;
  dg_sys_rhs(c->mx, c->r, y, f, NULL);
  return GSL_SUCCESS;
}
static int old_jac(double t, const double y[], double *J, double dfdt[], void *p) {
  (void)t;
  const struct old_ctx *c = p;
  double *f = malloc(c->mx->K * sizeof *f);
  dg_sys_rhs(c->mx, c->r, y, f, J);
  free(f);
  memset(dfdt, 0, c->mx->K * sizeof *dfdt);
  return GSL_SUCCESS;
}
static unsigned long old_evolve(const struct dg_mixture *mx, const struct dg_restitution *r,
                                const gsl_odeiv2_step_type *type, int nt,
                                const double *t, double *T) {
  int K = mx->K;
  struct old_ctx c = {mx, r};
  gsl_odeiv2_system sys = {old_rhs, old_jac, (size_t)K, &c};
  double *y = malloc(K * sizeof *y), *f = malloc(K * sizeof *f), rate = 0;
  for (int k = 0; k < K; k++) y[k] = T[k] = 1;
  dg_sys_rhs(mx, r, y, f, NULL);
  for (int k = 0; k < K; k++) rate = fmax(rate, fmax(fabs(f[k]), 2 * mx->gamma[k]));
  gsl_odeiv2_driver *d =
      gsl_odeiv2_driver_alloc_y_new(&sys, type, fmin(1e-3 * t[nt - 1], 1e-3 / rate), 0, 1e-10);
  double tt = 0;
  for (int j = 1; j < nt; j++) {
    gsl_odeiv2_driver_apply(d, &tt, t[j], y);
    memcpy(T + (size_t)j * K, y, K * sizeof *y);
  }
  unsigned long n = d->e->count;
  gsl_odeiv2_driver_free(d);
  free(y), free(f);
  return n;
}

/* The Sonine closure on the Fig. 1 constant-eps mixture, K = 669: steady (the Maxwellian
 * full solve, then the Sonine Newton solve from it), median of 7; evolve to t = 20 (rk8pd,
 * rtol 1e-10, 101 samples), Sonine against Maxwell alternated twice in one sitting. */
static void sonine(FILE *f) {
  struct dg_scene s = fig1(669, DG_EPS_CONSTANT, 0);
  struct dg_mixture mx;
  struct dg_restitution r;
  dg_mixture_create(&mx, &s.mixture, &s.gas);
  dg_restitution_create(&r, &s.collisions);
  int K = mx.K, it = 0, sit = 0, done, n = 101;
  double *y = malloc(2 * (size_t)K * sizeof *y), times[7], res, sres, tt[101];
  for (int rep = 0; rep < 7; rep++) {
    double t0 = dg_wall_seconds();
    dg_steady_full(&mx, &r, &s.steady, y, &it, &res);
    dg_sonine_steady(&mx, &r, &s.steady, y, &sit, &sres);
    times[rep] = dg_wall_seconds() - t0;
  }
  qsort(times, 7, sizeof *times, cmp);
  fprintf(f, "steady-sonine\tconstant\tnewton\t%g\t%d\t%d\t0\t%.3g\t%.4f\n", s.steady.tol, K,
          it + sit, sres, times[3]);
  printf("steady K=%d sonine: %d + %d iterations, residual %.2g, median %.4f s\n", K, it, sit,
         sres, times[3]);
  for (int j = 0; j < n; j++) tt[j] = 0.2 * j;
  double *Y = malloc((size_t)n * 2 * K * sizeof *Y);
  unsigned long steps;
  s.evolve.rtol = 1e-10, s.evolve.t_end = 20;
  strcpy(s.evolve.stepper, "rk8pd");
  for (int rep = 0; rep < 2; rep++)
    for (int son = 0; son < 2; son++) {
      s.evolve.sonine = son;
      double t0 = dg_wall_seconds();
      int st = dg_evolve(&mx, &r, &s.evolve, n, tt, Y, &done, &steps);
      double w = dg_wall_seconds() - t0;
      fprintf(f, "evolve-%s\tconstant\trk8pd\t1e-10\t%d\t0\t%lu\t%s\t%.3f\n",
              son ? "sonine" : "maxwell", K, steps, st ? "nan" : "0", w);
      printf("evolve K=%d %s rk8pd: %lu steps %.3f s\n", K, son ? "sonine" : "maxwell", steps, w);
    }
  free(y), free(Y);
  dg_restitution_free(&r);
  dg_mixture_free(&mx);
}

int main(int argc, char **argv) {
  const char *path = argc > 1 ? argv[1] : "bench/theory.tsv";
  struct dg_atomic out;
  if (dg_atomic_open(&out, path)) return fprintf(stderr, "%s\n", dg_error_message()), 1;
  FILE *f = out.f;
  fprintf(f, "# dustgas %s: kinetic-theory benchmark (bench/bench_theory.c)\n", dg_version);
  fprintf(f, "# goals: steady K=669 under 0.05 s (constant eps), under 0.5 s (viscoelastic)\n");
  fprintf(f, "section\tmodel\tstepper\trtol\tK\titerations\tsteps\tmax_rel_error\twall_s\n");
  fprintf(f, "# evolve-old/new: max_rel_error is the new T_k(t) against the old one\n");
  fprintf(f, "# steady-sonine: iterations of both solves; evolve-sonine/maxwell: max_rel_error "
             "unused (0)\n");
  fprintf(f, "# goals: Sonine steady K=669 under 1 s, Sonine evolve K=669 to t=20 under 10 s\n");
  const char *names[] = {"constant", "viscoelastic-series", "viscoelastic-exact"};
  for (int m = 0; m < 3; m++) {
    struct dg_scene s = fig1(669, m ? DG_EPS_VISCOELASTIC : DG_EPS_CONSTANT,
                             m == 2 ? DG_VISCO_EXACT : DG_VISCO_SERIES);
    struct dg_mixture mx;
    struct dg_restitution r;
    dg_mixture_create(&mx, &s.mixture, &s.gas);
    dg_restitution_create(&r, &s.collisions); /* the exact table is built once, outside the timing */
    double *T = malloc(mx.K * sizeof *T), times[7], res;
    int it = 0;
    for (int rep = 0; rep < 7; rep++) {
      double t0 = dg_wall_seconds();
      dg_steady_full(&mx, &r, &s.steady, T, &it, &res);
      times[rep] = dg_wall_seconds() - t0;
    }
    qsort(times, 7, sizeof *times, cmp);
    fprintf(f, "steady\t%s\tnewton\t%g\t%d\t%d\t0\t%.3g\t%.4f\n", names[m], s.steady.tol, mx.K,
            it, res, times[3]);
    printf("steady K=%d %-20s %d iterations, residual %.2g, median %.4f s\n", mx.K, names[m],
           it, res, times[3]);
    free(T);
    dg_restitution_free(&r);
    dg_mixture_free(&mx);
  }

  /* work-precision */
  struct dg_scene s = fig1(100, DG_EPS_CONSTANT, 0);
  struct dg_mixture mx;
  struct dg_restitution r;
  dg_mixture_create(&mx, &s.mixture, &s.gas);
  dg_restitution_create(&r, &s.collisions);
  int nt = 21, K = mx.K, done;
  double t[21], *ref = malloc(nt * K * sizeof *ref), *T = malloc(nt * K * sizeof *T);
  unsigned long steps;
  for (int j = 0; j < nt; j++) t[j] = j;
  strcpy(s.evolve.stepper, "rk8pd");
  s.evolve.rtol = 1e-13;
  dg_evolve(&mx, &r, &s.evolve, nt, t, ref, &done, &steps);
  const char *steppers[] = {"rk8pd", "rkf45", "rkck", "msadams", "rk4imp", "bsimp", "msbdf"};
  double rtols[] = {1e-4, 1e-6, 1e-8, 1e-10};
  for (int i = 0; i < 7; i++)
    for (int j = 0; j < 4; j++) {
      strcpy(s.evolve.stepper, steppers[i]);
      s.evolve.rtol = rtols[j];
      double t0 = dg_wall_seconds();
      int st = dg_evolve(&mx, &r, &s.evolve, nt, t, T, &done, &steps);
      double w = dg_wall_seconds() - t0, err = 0;
      for (int a = K; a < nt * K; a++) err = fmax(err, fabs(T[a] / ref[a] - 1));
      fprintf(f, "evolve\tconstant\t%s\t%g\t%d\t0\t%lu\t%.3g\t%.5f\n", steppers[i], rtols[j], K,
              steps, st ? NAN : err, w);
      printf("evolve %-8s rtol %-6g %6lu steps  error %.2e  %.4f s\n", steppers[i], rtols[j],
             steps, err, w);
    }
  free(ref), free(T);
  dg_restitution_free(&r);
  dg_mixture_free(&mx);

  /* evolve: direct (old) against tabulated (new), K = 669, t = 0..20, alternated */
  for (int m = 0; m < 2; m++) {
    struct dg_scene e = fig1(669, m ? DG_EPS_VISCOELASTIC : DG_EPS_CONSTANT, DG_VISCO_SERIES);
    e.evolve.rtol = 1e-10, e.evolve.t_end = 20;
    strcpy(e.evolve.stepper, "auto");
    dg_mixture_create(&mx, &e.mixture, &e.gas);
    dg_restitution_create(&r, &e.collisions);
    int n = 101;
    double tt[101], *To = malloc((size_t)n * mx.K * sizeof *To);
    double *Tn = malloc((size_t)n * mx.K * sizeof *Tn);
    for (int j = 0; j < n; j++) tt[j] = 0.2 * j;
    for (int rep = 0; rep < 2; rep++) {
      double t0 = dg_wall_seconds();
      unsigned long so = old_evolve(&mx, &r, gsl_odeiv2_step_msbdf, n, tt, To);
      double t1 = dg_wall_seconds();
      dg_evolve(&mx, &r, &e.evolve, n, tt, Tn, &done, &steps);
      double t2 = dg_wall_seconds(), dev = 0;
      for (size_t a = mx.K; a < (size_t)n * mx.K; a++) dev = fmax(dev, fabs(Tn[a] / To[a] - 1));
      const char *pick = dg_stepper_choose(&mx, &r, &e.evolve);
      fprintf(f, "evolve-old\t%s\tmsbdf\t1e-10\t%d\t0\t%lu\t0\t%.3f\n", names[m], mx.K, so,
              t1 - t0);
      fprintf(f, "evolve-new\t%s\t%s\t1e-10\t%d\t0\t%lu\t%.3g\t%.3f\n", names[m], pick,
              mx.K, steps, dev, t2 - t1);
      printf("evolve K=%d %s: old msbdf %lu steps %.3f s, new %s %lu steps %.3f s, max dev %.2e\n",
             mx.K, names[m], so, t1 - t0, pick, steps, t2 - t1, dev);
    }
    free(To), free(Tn);
    dg_restitution_free(&r);
    dg_mixture_free(&mx);
  }
  sonine(f);
  if (dg_atomic_commit(&out)) return fprintf(stderr, "%s\n", dg_error_message()), 1;
  printf("wrote %s\n", path);
  return 0;
}
