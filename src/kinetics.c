/* kinetics.c: the transient of Eq. sys with GSL odeiv2. The stepper is chosen by name from
 * the table below ("auto": rk8pd unless the scene is stiff, then msbdf); the implicit ones get
 * the analytic Jacobian. The right-hand side is the one of cooling.c (dg_sys_rhs) with the
 * moments F_p tabulated (below). */
#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "cooling_pair.h"
#include "kinetics.h"
#include "simd.h" /* DG_SIMD_FORMS: the x86-64-v4 form of the pair rows */
#include "wall.h"
#include "sonine.h"

static const struct {
  const char *name;
  const gsl_odeiv2_step_type *const *type;
  int implicit;
} steppers[] = {
    {"rk8pd", &gsl_odeiv2_step_rk8pd, 0},   {"rkf45", &gsl_odeiv2_step_rkf45, 0},
    {"rkck", &gsl_odeiv2_step_rkck, 0},     {"rk4", &gsl_odeiv2_step_rk4, 0},
    {"msadams", &gsl_odeiv2_step_msadams, 0}, {"rk2imp", &gsl_odeiv2_step_rk2imp, 1},
    {"rk4imp", &gsl_odeiv2_step_rk4imp, 1}, {"bsimp", &gsl_odeiv2_step_bsimp, 1},
    {"msbdf", &gsl_odeiv2_step_msbdf, 1},
};
#define NSTEPPERS (int)(sizeof steppers / sizeof steppers[0])

int dg_stepper_implicit(const char *name) {
  if (!strcmp(name, "auto")) return 0;
  for (int i = 0; i < NSTEPPERS; i++)
    if (!strcmp(name, steppers[i].name)) return steppers[i].implicit;
  return -1;
}

/* ---- the fast right-hand side ----------------------------------------------------------- *
 * dg_sys_rhs evaluates F_p(q) and q = sqrt(akappa) (G 2 s2)^(1/20) (cooling.c) for each of the
 * K(K+1)/2 pairs at every call. Here F_p is tabulated once as a function of u = q^20 =
 * akappa^10 G 2 s2, so that a pair costs no power or series: u = C_ki s2 with C_ki =
 * 2 akappa^10 G_ki kept per pair, and the table is indexed by the bits of u (exponent and the
 * top FT_LM bits of the mantissa: FT_M intervals per binade, uniform in u inside each), with a
 * cubic Hermite interpolant on each interval from F_p and dF_p/du at its ends. Over one
 * interval q changes by at most a factor (1 + 1/FT_M)^(1/20); the interpolation error against
 * the restitution model's own F_p (dg_evolve_table_error, tests/test_evolve.c) is 3.8e-11
 * relative at most for q <= 1 (the series is valid to q ~ 0.7), 5e-9 where the series' F_1
 * crosses zero (q ~ 1.2, far outside its validity). Below u = 2^FT_EMIN (q < 1e-9) F_p is constant to
 * 1e-17; rows whose u can reach 2^FT_EMAX (q > 84) are evaluated directly. */
#define FT_LM 6
#define FT_M (1 << FT_LM)
#define FT_EMIN (-640)
#define FT_EMAX 128
#define FT_N ((FT_EMAX - FT_EMIN) * FT_M)
#define FT_SHIFT (52 - FT_LM)

struct ftab {
  double c[FT_N][8]; /* F_1 and F_2: cubic coefficients in x in [0,1) on each interval */
  double idu[FT_N];  /* 1/(interval width in u) */
};

static double ft_u(int j) { /* the start of interval j */
  return ldexp(1 + (double)(j % FT_M) / FT_M, FT_EMIN + j / FT_M);
}

static void ft_point(const struct dg_restitution *r, double u, double F[2], double dFdu[2]) {
  double q = exp(0.05 * log(u)), dF[2];
  r->moments(r, q, F, dF);
  for (int p = 0; p < 2; p++) dFdu[p] = dF[p] * q / (20 * u);
}

static struct ftab *ft_create(const struct dg_restitution *r) {
  struct ftab *t = malloc(sizeof *t);
  if (!t) return NULL;
  double Fa[2], Da[2], Fb[2], Db[2];
  ft_point(r, ft_u(0), Fa, Da);
  for (int j = 0; j < FT_N; j++) {
    double ua = ft_u(j), ub = ft_u(j + 1), w = ub - ua;
    ft_point(r, ub, Fb, Db);
    for (int p = 0; p < 2; p++) {
      double f0 = Fa[p], f1 = Fb[p], d0 = Da[p] * w, d1 = Db[p] * w, *c = t->c[j] + 4 * p;
      c[0] = f0, c[1] = d0, c[2] = 3 * (f1 - f0) - 2 * d0 - d1, c[3] = 2 * (f0 - f1) + d0 + d1;
      Fa[p] = Fb[p], Da[p] = Db[p];
    }
    t->idu[j] = 1 / w;
  }
  return t;
}

/* Inlined also into the vectorised rows, whose optimisation options differ (ROW_OPT). */
#define DG_INLINE static inline __attribute__((always_inline))
/* The table interval of u >= 0 from its bits b (u < 2^FT_EMIN: interval 0, where F_p is
 * constant to 1e-17), and the bits of 1 + x, x in [0, 1) the position inside the interval. */
DG_INLINE int ft_interval(uint64_t b) {
  int64_t j = (int64_t)(b >> FT_SHIFT) - ((int64_t)(FT_EMIN + 1023) << FT_LM);
  return j < 0 ? 0 : (int)j;
}
DG_INLINE uint64_t ft_one_plus_x(uint64_t b) {
  return (b & ((UINT64_C(1) << FT_SHIFT) - 1)) << FT_LM | UINT64_C(0x3ff) << 52;
}
DG_INLINE double ft_cubic(const double *c, double x) {
  return ((c[3] * x + c[2]) * x + c[1]) * x + c[0];
}

/* F_1, F_2 (and d/du if `D`) at u >= 0, u < 2^FT_EMAX. */
static inline void ft_eval(const struct ftab *t, double u, double F[2], double D[2]) {
  uint64_t b, xb;
  double x;
  memcpy(&b, &u, sizeof b);
  int j = ft_interval(b);
  xb = ft_one_plus_x(b);
  memcpy(&x, &xb, sizeof x);
  x -= 1;
  const double *c = t->c[j];
  F[0] = ft_cubic(c, x), F[1] = ft_cubic(c + 4, x);
  if (D) {
    D[0] = ((3 * c[3] * x + 2 * c[2]) * x + c[1]) * t->idu[j];
    D[1] = ((3 * c[7] * x + 2 * c[6]) * x + c[5]) * t->idu[j];
  }
}


struct ctx {
  const struct dg_mixture *mx;
  const struct dg_restitution *r;
  const struct ftab *tab; /* viscoelastic: the F_p table; NULL for constant eps */
  double *C;              /* C_ki = 2 akappa^10 G_ki, i = k..K-1 at C[off[k] + i - k] */
  size_t *off;
  double *Cmax;           /* max_i C_ki of row k */
  double *a, *sum;        /* T_k/m_k and sum_i Q_ki */
  double *ub, *xb;        /* a row's u = C_ki s2, and 1 + x (written as bits, below) */
  int *jb;                /* a row's table intervals (times 8: offsets into the table) */
  double *fj;             /* jac's right-hand side, which it does not return (2K) */
  int sonine;             /* theory.closure = sonine: y = (T_k, a2_k), sonine.c's system */
};

enum { ROW_CONSTANT, ROW_TABLE, ROW_DIRECT };

/* Pair (k, i >= k) of Eq. sys, as dg_sys_rhs (cooling.c) with F_p and dF_p/ds2 from `mode`. */
static inline void pair(const struct ctx *c, int mode, int k, int i, double Cki,
                        const double *T, double *sk, double *J) {
  const struct dg_mixture *mx = c->mx;
  double s2 = c->a[k] + c->a[i], s = sqrt(s2), F[2], D[2] = {0, 0};
  if (mode == ROW_CONSTANT) {
    dg_restitution_constant_F(c->r, F);
  } else if (mode == ROW_TABLE) {
    ft_eval(c->tab, Cki * s2, F, J ? D : NULL);
    D[0] *= Cki, D[1] *= Cki;
  } else {
    double u = Cki * s2, q = u > 0 ? exp(0.05 * log(u)) : 0, dF[2];
    c->r->moments(c->r, q, F, dF);
    D[0] = dF[0] * q / (20 * s2), D[1] = dF[1] * q / (20 * s2);
  }
  dg_cooling_pair(mx, k, i, s, s2, F, D, 1.0, T, sk, &c->sum[i], J);
}

/* The pairs (k, i > k) of row k without the Jacobian: the loops that take the time, in a
 * form the compiler vectorises (gathers from the table; the row sum reassociated, so that the
 * x86-64-v4 and the portable form of simd.h differ in the last bits: unlike the DSMC's,
 * these loops are not bit-identical across the two forms). ROW_OPT applies to the v4 form. */
typedef uint64_t bits64 __attribute__((may_alias)); /* the bits of a double, in place */
#define ROW_OPT __attribute__((optimize("O3", "associative-math", "no-signed-zeros", \
                                        "no-trapping-math")))
/* One pair's Q_ki (returned) and Q_ik (added to *sum_i), as in pair(). */
DG_INLINE double row_term(double s2, double F0, double F1, double sk, double si, double mk,
                              double mi, double nk, double ni, double Tk, double Ti,
                              double *sum_i) {
  double sig = 0.5 * (sk + si), base = DG_C_XI * sig * sig * sqrt(s2), mu = mi / (mi + mk);
  double X = 0.5 * mk * mu * s2 * F1;
  *sum_i += base * nk * (1 - mu) * (Ti * F0 - X);
  return base * ni * mu * (Tk * F0 - X);
}

DG_INLINE void row_table_body(const struct ctx *c, int k, const double *T, double *out) {
  const struct dg_mixture *mx = c->mx;
  const int K = mx->K;
  const double *restrict C = c->C + c->off[k], *restrict a = c->a, *restrict m = mx->m,
               *restrict sg = mx->sigma, *restrict n = mx->n, *restrict tc = c->tab->c[0];
  double *restrict sum = c->sum, *ub = c->ub, *xb = c->xb, acc = 0;
  bits64 *ubb = (bits64 *)ub, *xbb = (bits64 *)xb;
  int *restrict jb = c->jb;
  for (int i = k + 1; i < K; i++) ub[i] = C[i - k] * (a[k] + a[i]); /* u = C_ki s2 */
  for (int i = k + 1; i < K; i++) jb[i] = 8 * ft_interval(ubb[i]), xbb[i] = ft_one_plus_x(ubb[i]);
#pragma omp simd reduction(+ : acc)
  for (int i = k + 1; i < K; i++) {
    double x = xb[i] - 1, F0 = ft_cubic(tc + jb[i], x), F1 = ft_cubic(tc + jb[i] + 4, x);
    acc += row_term(a[k] + a[i], F0, F1, sg[k], sg[i], m[k], m[i], n[k], n[i], T[k], T[i],
                    &sum[i]);
  }
  *out = acc;
}
ROW_OPT DG_SIMD_FORMS(row_table, (const struct ctx *c, int k, const double *T, double *out),
                      (c, k, T, out))

DG_INLINE void row_constant_body(const struct ctx *c, int k, const double *T, double *out) {
  const struct dg_mixture *mx = c->mx;
  const int K = mx->K;
  const double *restrict a = c->a, *restrict m = mx->m, *restrict sg = mx->sigma,
               *restrict n = mx->n;
  double *restrict sum = c->sum, acc = 0, F[2];
  dg_restitution_constant_F(c->r, F);
  const double F0 = F[0], F1 = F[1];
#pragma omp simd reduction(+ : acc)
  for (int i = k + 1; i < K; i++)
    acc += row_term(a[k] + a[i], F0, F1, sg[k], sg[i], m[k], m[i], n[k], n[i], T[k], T[i],
                    &sum[i]);
  *out = acc;
}
ROW_OPT DG_SIMD_FORMS(row_constant, (const struct ctx *c, int k, const double *T, double *out),
                      (c, k, T, out))

/* Eq. sys and (J != NULL) its Jacobian, as dg_sys_rhs. */
static void fast_rhs(const struct ctx *c, const double *T, double *f, double *J) {
  const struct dg_mixture *mx = c->mx;
  int K = mx->K;
  double amax = 0;
  for (int k = 0; k < K; k++) {
    c->a[k] = T[k] / mx->m[k], c->sum[k] = 0;
    amax = fmax(amax, c->a[k]);
  }
  if (J) memset(J, 0, (size_t)K * K * sizeof *J);
  for (int k = 0; k < K; k++) {
    const double *C = c->C ? c->C + c->off[k] : NULL;
    int mode = !c->tab ? ROW_CONSTANT
               : c->Cmax[k] * (c->a[k] + amax) < ldexp(1, FT_EMAX) ? ROW_TABLE : ROW_DIRECT;
    double sk = 0;
    if (J || mode == ROW_DIRECT) {
      for (int i = k; i < K; i++) pair(c, mode, k, i, C ? C[i - k] : 0, T, &sk, J);
    } else {
      pair(c, mode, k, k, C ? C[0] : 0, T, &sk, NULL);
      double acc;
      if (mode == ROW_TABLE) DG_SIMD_CALL(row_table, (c, k, T, &acc));
      else DG_SIMD_CALL(row_constant, (c, k, T, &acc));
      sk += acc;
    }
    c->sum[k] += sk;
  }
  for (int k = 0; k < K; k++) {
    f[k] = -c->sum[k] + 2 * mx->gamma[k] * (mx->T_g - T[k]);
    if (J) J[(size_t)k * K + k] -= 2 * mx->gamma[k];
  }
}

static void ctx_free(struct ctx *c) {
  free(c->C), free(c->off), free(c->Cmax), free(c->a), free(c->sum), free(c->ub), free(c->xb);
  free(c->jb), free(c->fj), free((void *)c->tab);
}

static int ctx_init(struct ctx *c, const struct dg_mixture *mx, const struct dg_restitution *r) {
  int K = mx->K;
  memset(c, 0, sizeof *c);
  c->mx = mx, c->r = r;
  c->a = malloc(K * sizeof *c->a), c->sum = malloc(K * sizeof *c->sum);
  c->ub = malloc(K * sizeof *c->ub), c->xb = malloc(K * sizeof *c->xb);
  c->jb = malloc(K * sizeof *c->jb), c->fj = malloc(2 * (size_t)K * sizeof *c->fj);
  if (!c->a || !c->sum || !c->ub || !c->xb || !c->jb || !c->fj) return DG_EFAIL;
  if (!r->varies) return DG_OK;
  size_t np = (size_t)K * (K + 1) / 2;
  c->C = malloc(np * sizeof *c->C), c->off = malloc(K * sizeof *c->off);
  c->Cmax = malloc(K * sizeof *c->Cmax);
  if (!c->C || !c->off || !c->Cmax || !(c->tab = ft_create(r))) return DG_EFAIL;
  double ak10 = pow(r->akappa, 10);
  size_t o = 0;
  for (int k = 0; k < K; k++) {
    const double *x = mx->x, *cr = mx->c, *pr = mx->p;
    c->off[k] = o, c->Cmax[k] = 0; /* C_ki at C[off[k] + i - k] */
    for (int i = k; i < K; i++, o++) {
      double u = (x[k] + x[i]) * (x[k] + x[i]), cs = cr[k] + cr[i];
      c->C[o] = 2 * ak10 * u * u / (4 * pr[k] * pr[i] * cs * cs); /* 2 akappa^10 G, Eq. kappa */
      c->Cmax[k] = fmax(c->Cmax[k], c->C[o]);
    }
  }
  return DG_OK;
}

double dg_evolve_table_error(const struct dg_restitution *r, double qmin, double qmax) {
  if (!r->varies) return 0;
  struct ftab *t = ft_create(r);
  if (!t) return NAN;
  double worst = 0;
  for (int j = 0; j <= 100000; j++) {
    double q = qmin * pow(qmax / qmin, j / 100000.0), F[2], dF[2], G[2];
    r->moments(r, q, F, dF);
    ft_eval(t, pow(q, 20), G, NULL);
    for (int p = 0; p < 2; p++) worst = fmax(worst, fabs(G[p] / F[p] - 1));
  }
  free(t);
  return worst;
}

static int rhs(double t, const double y[], double f[], void *p) {
  (void)t;
  const struct ctx *c = p;
  for (int k = 0; k < c->mx->K; k++)
    if (!(y[k] > 0) || !isfinite(y[k])) return GSL_EBADFUNC; /* unstable: T went <= 0 */
  if (c->sonine) dg_sonine_rhs(c->mx, c->r, y, f, NULL);
  else fast_rhs(c, y, f, NULL);
  return GSL_SUCCESS;
}

static int jac(double t, const double y[], double *dfdy, double dfdt[], void *p) {
  (void)t;
  const struct ctx *c = p;
  int n = c->mx->K * (c->sonine ? 2 : 1);
  if (c->sonine) dg_sonine_rhs(c->mx, c->r, y, c->fj, dfdy);
  else fast_rhs(c, y, c->fj, dfdy);
  memset(dfdt, 0, n * sizeof *dfdt);
  return GSL_SUCCESS;
}

/* max_k |dT_k/dt|/T_k (Sonine: and |da2_k/dt|) */
static double max_rate(const struct ctx *c, const double *T, double *f) {
  double m = 0;
  int K = c->mx->K;
  if (c->sonine) dg_sonine_rhs(c->mx, c->r, T, f, NULL);
  else fast_rhs(c, T, f, NULL);
  for (int k = 0; k < K; k++) m = fmax(m, fabs(f[k]) / T[k]);
  for (int k = 0; c->sonine && k < K; k++) m = fmax(m, fabs(f[K + k]));
  return m;
}

/* The stiffness of the start, max_k (2 gamma_k + 2 |sum_i Q_ki|/T_k) t_end: about the
 * largest |lambda| t_end of the Jacobian; an explicit stepper needs a step per few units of
 * it for stability alone. "auto" takes rk8pd below DG_AUTO_STIFF, msbdf above. */
#define DG_AUTO_STIFF 1e4
static double stiffness(const struct ctx *c, const double *T, double *f, double t_end) {
  const struct dg_mixture *mx = c->mx;
  double worst = 0;
  fast_rhs(c, T, f, NULL);
  for (int k = 0; k < mx->K; k++)
    worst = fmax(worst, (2 * mx->gamma[k] + 2 * fabs(c->sum[k]) / T[k]) * t_end);
  return worst;
}

const char *dg_stepper_choose(const struct dg_mixture *mx, const struct dg_restitution *r,
                              const struct dg_evolve_params *p) {
  if (strcmp(p->stepper, "auto")) return p->stepper;
  struct ctx c;
  double *y = malloc(mx->K * sizeof *y), *f = malloc(mx->K * sizeof *f), S = NAN;
  if (!ctx_init(&c, mx, r) && y && f) {
    for (int k = 0; k < mx->K; k++) y[k] = p->T0;
    S = stiffness(&c, y, f, p->t_end);
  }
  ctx_free(&c), free(y), free(f);
  return S < DG_AUTO_STIFF ? "rk8pd" : "msbdf";
}

int dg_evolve(const struct dg_mixture *mx, const struct dg_restitution *r,
              const struct dg_evolve_params *p, int nt, const double *t, double *T,
              int *nt_done, unsigned long *steps) {
  int K = mx->K, which = -1, aut = !strcmp(p->stepper, "auto");
  for (int i = 0; i < NSTEPPERS; i++)
    if (!strcmp(p->stepper, steppers[i].name)) which = i;
  if (which < 0 && !aut)
    return dg_error_set(DG_EINPUT, "evolve.stepper: unknown '%s'", p->stepper);
  struct ctx c;
  int ny = p->sonine ? 2 * K : K; /* unknowns: T_k (and a2_k) */
  double *y = calloc(ny, sizeof *y), *f = calloc(ny, sizeof *f);
  if (ctx_init(&c, mx, r) || !y || !f) {
    ctx_free(&c), free(y), free(f);
    return dg_error_set(DG_EFAIL, "out of memory for %d species", K);
  }
  for (int k = 0; k < K; k++) y[k] = T[k] = p->T0;
  for (int k = K; k < ny; k++) y[k] = T[k] = 0; /* Sonine: a Maxwellian start, a2_k = 0 */
  if (aut) which = stiffness(&c, y, f, t[nt - 1]) < DG_AUTO_STIFF ? 0 : NSTEPPERS - 1;
  c.sonine = p->sonine;
  if (steppers[which].implicit && 8.0 * ny * ny > DG_MAX_JACOBIAN_BYTES) {
    ctx_free(&c), free(y), free(f);
    return dg_error_set(DG_EINPUT, "evolve: stepper %s needs a %.3g GB Jacobian for K = %d "
                        "(limit %.3g GB); use an explicit stepper or fewer species",
                        steppers[which].name, 8e-9 * ny * ny, K, 1e-9 * DG_MAX_JACOBIAN_BYTES);
  }
  gsl_odeiv2_system sys = {rhs, steppers[which].implicit ? jac : NULL, (size_t)ny, &c};
  /* first step: a thousandth of the fastest relaxation time at T0 */
  double rate = max_rate(&c, y, f);
  for (int k = 0; k < K; k++) rate = fmax(rate, 2 * mx->gamma[k]);
  double h0 = fmin(1e-3 * t[nt - 1], rate > 0 ? 1e-3 / rate : 1e-3 * t[nt - 1]);
  gsl_odeiv2_driver *d =
      gsl_odeiv2_driver_alloc_y_new(&sys, *steppers[which].type, h0, p->atol, p->rtol);
  if (!d) {
    ctx_free(&c), free(y), free(f);
    return dg_error_set(DG_EFAIL, "out of memory for %d species", K);
  }
  double tt = t[0], w0 = dg_wall_seconds(), wlast = w0;
  int st = DG_OK, j = 1;
  *nt_done = 1;
  for (; j < nt; j++) {
    unsigned long n = d->e->count;
    int s = GSL_EMAXITER;
    if (n < (unsigned long)p->max_steps) {
      gsl_odeiv2_driver_set_nmax(d, p->max_steps - n);
      s = gsl_odeiv2_driver_apply(d, &tt, t[j], y);
    }
    if (s == GSL_EMAXITER && steppers[which].implicit) {
      st = dg_error_set(DG_EFAIL,
                        "evolve: stepper %s exceeded evolve.max_steps = %d at t = %g: raise "
                        "evolve.max_steps, loosen evolve.rtol, or shorten evolve.t_end",
                        p->stepper, p->max_steps, tt);
      break;
    }
    if (s == GSL_EMAXITER || (s != GSL_SUCCESS && !steppers[which].implicit)) {
      st = dg_error_set(DG_EFAIL,
                        "evolve: stepper %s %s at t = %g after %lu steps: the system is "
                        "stiff for an explicit stepper; use evolve.stepper = msbdf or bsimp",
                        steppers[which].name,
                        s == GSL_EMAXITER ? "exceeded evolve.max_steps" : "became unstable",
                        tt, (unsigned long)d->e->count);
      break;
    }
    if (s != GSL_SUCCESS) {
      st = dg_error_set(DG_EFAIL, "evolve: stepper %s failed at t = %g (%s)",
                        steppers[which].name, tt, gsl_strerror(s));
      break;
    }
    memcpy(T + (size_t)j * ny, y, ny * sizeof *y);
    *nt_done = j + 1;
    double w = dg_wall_seconds();
    if (p->progress && w - w0 > 2 && w - wlast > 1) {
      p->progress(p->progress_user, tt, t[nt - 1], d->e->count, w - w0);
      wlast = w;
    }
    if (p->stop_tol > 0 && max_rate(&c, y, f) < p->stop_tol) break;
  }
  *steps = d->e->count;
  gsl_odeiv2_driver_free(d);
  ctx_free(&c), free(y), free(f);
  return st;
}
