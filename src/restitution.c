/* restitution.c: restitution models (Eq. epsx and the contact equation behind it).
 *
 * All models depend on the impact through s = (A kappa_ki^(2/5))^(1/2) |v_n|^(1/10).
 *   constant      eps = const, independent of s;
 *   series        Eq. epsx: eps = 1 + sum_{j=1}^{20} h_j s^j, h_j in docs/corrections.md §10;
 *   exact         the contact equation of viscoelastic spheres in scaled form
 *                 x'' = -sqrt(x) (x + s^2 x'), x(0) = 0, x'(0) = 1, ending when the force
 *                 vanishes, x + s^2 x' = 0 (delayed recovery), eps = -x'(end) (docs/corrections.md §10),
 *                 integrated with GSL odeiv2 on a grid once and interpolated.
 * Each model also gives the thermal moments F_p(q) used by the cooling rates (cooling.c),
 * F_p(q) = int_0^inf y e^-y (1 + eps(q y^(1/20)))^p dy: the average of (1+eps)^p over the
 * collision-rate-weighted normal impact speed of two Maxwellians (see cooling.c). */
#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>
#include <gsl/gsl_odeiv2.h>
#include <gsl/gsl_sf_gamma.h>
#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>

#include "mixture.h"
#include "restitution.h"

/* docs/corrections.md §10: h_j of Eq. epsx, fitted to the contact equation (h_2 = -C1, h_4 = C2). */
const double dg_h[21] = {1.0,
                         0.0,
                         -1.153448858095289,
                         0.0,
                         0.7982665609447954,
                         0.2666666666666667,
                         -0.5228825680884150,
                         -0.4613795432381155,
                         0.3487426752603850,
                         0.4523510512020507,
                         -0.1464314653525777,
                         -0.3677283008381452,
                         -0.04324898301527630,
                         0.2818042342185353,
                         0.1478525877319106,
                         -0.1794420601693080,
                         -0.1784660334286049,
                         0.06593358947484127,
                         0.1713586185469710,
                         0.02524982204952053,
                         -0.1379234993765173};

/* Eq. epsx, Horner's rule. */
double dg_eps_series(double s) {
  double e = 0;
  for (int j = 20; j >= 1; j--) e = (e + dg_h[j]) * s;
  return 1 + e;
}

/* Eq. kappa as corrected in docs/corrections.md §2: A kappa_ki^(2/5) = akappa G^(1/10); for
 * k-mers G^(1/4) = f(k,i)/sqrt 2, f(k,i) = (k+i) / (k^(5/6) i^(5/6) sqrt(k^(1/3) + i^(1/3))). */
double dg_akappa_pair(const struct dg_mixture *mx, double akappa, int a, int b) {
  return akappa * pow(dg_mixture_pair_G(mx, a, b), 0.1);
}

/* s of Eq. epsx at the thermal normal speed of a monomer pair, |v_n| ~ sqrt(2 T1/m_eff) =
 * sqrt(4 T1/m1): sqrt(akappa) (4 T1/m1)^(1/20). */
double dg_restitution_s_thermal(const struct dg_restitution *r, double T1, double m1) {
  return sqrt(r->akappa) * pow(4 * T1 / m1, 0.05);
}

/* ---- the contact equation --------------------------------------------------------------- */
static int contact_rhs(double t, const double y[], double dydt[], void *params) {
  (void)t;
  double s2 = *(const double *)params, x = y[0] > 0 ? y[0] : 0;
  dydt[0] = y[1];
  dydt[1] = -sqrt(x) * (x + s2 * y[1]);
  return GSL_SUCCESS;
}

/* Integrate until the force x + s^2 x' changes sign, then locate the zero by bisection on
 * the last step (each trial a fresh rk8pd step from the saved state, accurate to round-off
 * for such short steps). */
int dg_eps_contact(double s, double *eps) {
  double s2 = s * s;
  if (s == 0) return *eps = 1, DG_OK;
  gsl_odeiv2_system sys = {contact_rhs, NULL, 2, &s2};
  const gsl_odeiv2_step_type *T = gsl_odeiv2_step_rk8pd;
  gsl_odeiv2_step *step = gsl_odeiv2_step_alloc(T, 2);
  gsl_odeiv2_control *c = gsl_odeiv2_control_y_new(1e-14, 1e-14);
  gsl_odeiv2_evolve *ev = gsl_odeiv2_evolve_alloc(2);
  double t = 0, h = 1e-3, y[2] = {0, 1}, tmax = 1e6;
  int st = DG_OK;
  for (;;) {
    double t0 = t, y0[2] = {y[0], y[1]};
    if (gsl_odeiv2_evolve_apply(ev, c, step, &sys, &t, tmax, &h, y) != GSL_SUCCESS ||
        t >= tmax) {
      st = dg_error_set(DG_EFAIL, "contact equation: no end of contact for s = %g", s);
      break;
    }
    if (y[0] + s2 * y[1] > 0) continue;
    /* the force vanished inside [t0, t]: bisect on the step length */
    double lo = 0, hi = t - t0, yt[2], yerr[2];
    for (int it = 0; it < 200 && hi - lo > 1e-16 * (t0 + hi); it++) {
      double mid = 0.5 * (lo + hi);
      memcpy(yt, y0, sizeof yt);
      gsl_odeiv2_step_reset(step);
      gsl_odeiv2_step_apply(step, t0, mid, yt, yerr, NULL, NULL, &sys);
      if (yt[0] + s2 * yt[1] > 0) lo = mid;
      else hi = mid;
    }
    memcpy(yt, y0, sizeof yt);
    gsl_odeiv2_step_reset(step);
    gsl_odeiv2_step_apply(step, t0, 0.5 * (lo + hi), yt, yerr, NULL, NULL, &sys);
    *eps = -yt[1];
    break;
  }
  gsl_odeiv2_evolve_free(ev);
  gsl_odeiv2_control_free(c);
  gsl_odeiv2_step_free(step);
  return st;
}

/* ---- tables: uniform in t = u/(1+u), 6-point Lagrange interpolation ---------------------- */
struct table {
  int n;            /* points t_j = j dt, j = 0..n-1 */
  double dt, tmax;
  double *v;        /* values at t_j */
  double base;      /* the limit of v as u -> infinity */
  double tail_p;    /* beyond tmax: v = base + (v[n-1] - base) (u/u_max)^tail_p */
};

/* Value (and d/du if `du`) of the table at u >= 0. */
static double table_eval(const struct table *tb, double u, double *du) {
  double t = u / (1 + u);
  if (t >= tb->tmax) {
    double umax = tb->tmax / (1 - tb->tmax);
    double d = (tb->v[tb->n - 1] - tb->base) * pow(u / umax, tb->tail_p);
    if (du) *du = tb->tail_p * d / u;
    return tb->base + d;
  }
  double x = t / tb->dt;
  int j0 = (int)x - 2;
  if (j0 < 0) j0 = 0;
  if (j0 > tb->n - 6) j0 = tb->n - 6;
  double val = 0, der = 0;
  for (int a = 0; a < 6; a++) {
    double la = 1, dla = 0;
    for (int b = 0; b < 6; b++) {
      if (b == a) continue;
      double w = (x - (j0 + b)) / (a - b);
      dla = dla * w + la / (a - b);
      la *= w;
    }
    val += la * tb->v[j0 + a];
    der += dla * tb->v[j0 + a];
  }
  if (du) *du = der / tb->dt * (1 - t) * (1 - t); /* dt/du = (1-t)^2 */
  return val;
}

static void table_tail(struct table *tb) {
  double t1 = (tb->n - 2) * tb->dt, t2 = (tb->n - 1) * tb->dt;
  double u1 = t1 / (1 - t1), u2 = t2 / (1 - t2);
  tb->tail_p = log((tb->v[tb->n - 1] - tb->base) / (tb->v[tb->n - 2] - tb->base)) / log(u2 / u1);
}

struct exact_tables {
  struct table eps;    /* eps(s) */
  struct table F[2];   /* F_1(q), F_2(q) */
};

#define EPS_POINTS 2001
#define EPS_TMAX 0.98   /* s up to 49 */
#define F_POINTS 801
#define F_TMAX 0.95     /* q up to 19 */
#define GL_POINTS 300
#define W_MAX 1.3       /* y = w^20 up to 190: e^-190 beyond */

struct restitution_ctx {
  const struct dg_restitution *r;
  gsl_integration_glfixed_table *gl;
};

/* F_p(q) by Gauss-Legendre in w, y = w^20: F_p = int_0^W 20 w^39 e^(-w^20) (1+eps(qw))^p dw. */
static void moments_quadrature(const struct restitution_ctx *ctx, double q, double F[2]) {
  F[0] = F[1] = 0;
  for (int i = 0; i < GL_POINTS; i++) {
    double w, wt;
    gsl_integration_glfixed_point(0, W_MAX, i, &w, &wt, ctx->gl);
    double w19 = pow(w, 19), y = w19 * w;
    double dens = 20 * w19 * y * exp(-y) * wt, e1 = 1 + ctx->r->eps(ctx->r, q * w);
    F[0] += dens * e1;
    F[1] += dens * e1 * e1;
  }
}

static double eps_constant(const struct dg_restitution *r, double s) {
  (void)s;
  return r->epsilon;
}
static void moments_constant(const struct dg_restitution *r, double q, double F[2],
                             double dF[2]) {
  (void)q;
  dg_restitution_constant_F(r, F);
  dF[0] = dF[1] = 0;
}

static double eps_series(const struct dg_restitution *r, double s) {
  (void)r;
  return dg_eps_series(s);
}

/* Series moments, exact for the 20-term eps: with <s^n> = G_n q^n, G_n = Gamma(2 + n/20),
 *   F_1 = 2 + sum_n h_n G_n q^n,  F_2 = 4 + sum_n (4 h_n + S_n) G_n q^n,
 * S_n = sum_{j+l=n} h_j h_l, n up to 40. This is Eq. xikvisc (B_n = G_n q^n / 2,
 * A_n = 4 h_n + S_n); the paper stops at n = 20, which drops terms O(q^22). The table is
 * filled once per process (pthread_once: models may be created from several threads), by the
 * first dg_restitution_create, and only read after. */
static double series_G[41], series_S[41];
static pthread_once_t series_once = PTHREAD_ONCE_INIT;
static void series_init(void) {
  for (int n = 0; n <= 40; n++) {
    double S = 0;
    for (int j = 1; j <= 20; j++)
      if (n - j >= 1 && n - j <= 20) S += dg_h[j] * dg_h[n - j];
    series_S[n] = S;
    series_G[n] = gsl_sf_gamma(2 + n / 20.0);
  }
}
static void moments_series(const struct dg_restitution *r, double q, double F[2],
                           double dF[2]) {
  (void)r;
  double f1 = 0, f2 = 0, d1 = 0, d2 = 0, qn = 1; /* qn = q^(n-1) */
  for (int n = 1; n <= 40; n++) {
    double h = n <= 20 ? dg_h[n] : 0;
    double c1 = h * series_G[n], c2 = (4 * h + series_S[n]) * series_G[n];
    d1 += n * c1 * qn, d2 += n * c2 * qn;
    qn *= q;
    f1 += c1 * qn, f2 += c2 * qn;
  }
  F[0] = 2 + f1, F[1] = 4 + f2, dF[0] = d1, dF[1] = d2;
}

static double eps_exact(const struct dg_restitution *r, double s) {
  const struct exact_tables *x = r->table;
  return table_eval(&x->eps, s, NULL);
}
static void moments_exact(const struct dg_restitution *r, double q, double F[2],
                          double dF[2]) {
  const struct exact_tables *x = r->table;
  for (int p = 0; p < 2; p++) F[p] = table_eval(&x->F[p], q, &dF[p]);
}

static int exact_create(struct dg_restitution *r) {
  struct exact_tables *x = calloc(1, sizeof *x);
  if (!x) return dg_error_set(DG_EFAIL, "out of memory");
  x->eps.n = EPS_POINTS, x->eps.tmax = EPS_TMAX, x->eps.dt = EPS_TMAX / (EPS_POINTS - 1);
  x->eps.v = malloc(EPS_POINTS * sizeof(double));
  for (int p = 0; p < 2; p++) {
    x->F[p].n = F_POINTS, x->F[p].tmax = F_TMAX, x->F[p].dt = F_TMAX / (F_POINTS - 1);
    x->F[p].v = malloc(F_POINTS * sizeof(double));
  }
  r->table = x;
  if (!x->eps.v || !x->F[0].v || !x->F[1].v) return dg_error_set(DG_EFAIL, "out of memory");
  for (int j = 0; j < EPS_POINTS; j++) {
    double t = j * x->eps.dt;
    int st = dg_eps_contact(t / (1 - t), &x->eps.v[j]);
    if (st) return st;
  }
  table_tail(&x->eps);
  struct restitution_ctx ctx = {r, gsl_integration_glfixed_table_alloc(GL_POINTS)};
  for (int j = 0; j < F_POINTS; j++) {
    double t = j * x->F[0].dt, F[2];
    moments_quadrature(&ctx, t / (1 - t), F);
    x->F[0].v[j] = F[0], x->F[1].v[j] = F[1];
  }
  gsl_integration_glfixed_table_free(ctx.gl);
  /* F_p -> 1 as q -> infinity (eps -> 0): the tails are power laws in F_p - 1. */
  x->F[0].base = x->F[1].base = 1;
  table_tail(&x->F[0]);
  table_tail(&x->F[1]);
  return DG_OK;
}

int dg_restitution_create(struct dg_restitution *r, const struct dg_collision_params *p) {
  memset(r, 0, sizeof *r);
  pthread_once(&series_once, series_init);
  r->s_valid = INFINITY;
  if (p->model == DG_EPS_CONSTANT) {
    r->name = "constant";
    r->epsilon = p->epsilon;
    r->eps = eps_constant;
    r->moments = moments_constant;
    return DG_OK;
  }
  r->akappa = p->akappa;
  if (p->visco == DG_VISCO_SERIES) {
    r->varies = 1;
    r->s_valid = DG_SERIES_S_VALID;
    r->name = "viscoelastic series";
    r->eps = eps_series;
    r->moments = moments_series;
    return DG_OK;
  }
  r->varies = 1;
  r->name = "viscoelastic exact";
  r->eps = eps_exact;
  r->moments = moments_exact;
  int st = exact_create(r);
  if (st) dg_restitution_free(r);
  return st;
}

void dg_restitution_free(struct dg_restitution *r) {
  struct exact_tables *x = r->table;
  if (x) {
    free(x->eps.v);
    free(x->F[0].v);
    free(x->F[1].v);
    free(x);
  }
  r->table = NULL;
}
