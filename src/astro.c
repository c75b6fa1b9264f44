/* astro.c: the SI estimator (paper Sec. IV): T_1, W_ad, bounce/stick, sigma_c, tau.
 *
 * Inside, every temperature is an energy k_B T in J and every quantity SI. The k-mers of a
 * diameter and their reduced units are the disk code's (dg_disk_kmers, dg_disk_reduce), the
 * SI physics si.h's, the sticking rule sticking.h's; the estimator adds the monomer's steady
 * temperature and the critical-size search. The monomer cooling rate is the theory's
 * (dg_b_of_T1, cooling.c). For a constant restitution coefficient b = 2 gamma_01/xi_01 does
 * not depend on T_1 and B = x^2 with x the root of the cubic, Eq. x (dg_cubic_root). For
 * viscoelastic grains b depends on T_1: the library's EqT1 solver, with A kappa_11^(2/5) of
 * each diameter's monomer pair (docs/corrections.md §2).
 */
#include "astro.h"
#include "disk.h"
#include "si.h"
#include "sticking.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "constants.h"
#include "steady.h"
#include <gsl/gsl_errno.h>
#include <gsl/gsl_roots.h>

int dg_astro_require(const struct dg_scene *s) {
  int st;
  if (s->mixture.distribution >= DG_DIST_SIZE_POWER) /* size_power, size_list, mass_grid */
    return dg_scene_fail(s, "mixture.distribution", "estimate takes one grain size (k-mers of "
                         "disk.sigma_m); for size bins run steady, evolve or dsmc (docs/disk.md)");
  if (s->disk.model == DG_DISK_FIXED) {
    if ((st = dg_scene_require(s, "disk.T_g_K"))) return st;
    if ((st = dg_scene_require(s, "disk.n_g_m3"))) return st;
  }
  if ((st = dg_scene_require(s, "disk.sigma_m"))) return st;
  if (s->collisions.model == DG_EPS_CONSTANT) return dg_scene_require(s, "collisions.epsilon");
  if (!(s->material.A_s > 0))
    return dg_scene_fail(s, "material.A_s", "viscoelastic collisions need A > 0 [s]");
  return DG_OK;
}

/* What does not change when only the grain diameter does, and the k-mers of the last. */
struct astro_ctx {
  const struct dg_scene *s;
  int K;
  double *w;                 /* n_k/n_1, k = 1..K (index k-1) */
  double sum_wk;             /* sum_k w_k k: mass of the distribution in units of n_1 m_1 */
  int visco;
  struct dg_restitution r;
  int have_r;
  struct dg_disk d;          /* the k-mers of the last diameter, SI and reduced units */
  struct dg_mixture mx;      /* d in reduced units (dg_disk_reduce) */
  double s_thermal;          /* visco: s of Eq. epsx at the thermal speed, last ctx_T1 */
  struct dg_material_params mt; /* the grains' material: the scene's, or a band's variant */
};

static void ctx_free(struct astro_ctx *c) {
  free(c->w);
  if (c->have_r) dg_restitution_free(&c->r);
  dg_mixture_free(&c->mx);
  dg_disk_free(&c->d);
}

/* The context, with the k-mers of the scene's diameter disk.sigma_m. */
static int ctx_init(struct astro_ctx *c, const struct dg_scene *s) {
  memset(c, 0, sizeof *c);
  c->s = s;
  c->mt = s->material;
  c->visco = s->collisions.model == DG_EPS_VISCOELASTIC;
  if (c->visco && !(s->material.A_s > 0))
    return dg_error_set(DG_EINPUT,
                        "%s: material.A_s: viscoelastic collisions need the viscous constant A > 0 "
                        "[s]", s->path);
  int st = dg_kmer_weights(s, &c->K, &c->w, &c->sum_wk);
  if (st) return st;
  st = dg_restitution_create(&c->r, &s->collisions);
  if (st) return st;
  c->have_r = 1;
  if ((st = dg_mixture_alloc(&c->mx, c->K))) return st;
  return dg_disk_kmers(&c->d, s, &c->mt, s->disk.sigma_m, c->K, c->w, c->sum_wk);
}

/* Steady T_1 [J] at monomer diameter sigma, with b and B: the theory on the k-mers of sigma in
 * their reduced units (disk.h). */
static int ctx_T1(struct astro_ctx *c, double sigma, double *T1, double *b, double *B) {
  int st = dg_disk_kmers(&c->d, c->s, &c->mt, sigma, c->K, c->w, c->sum_wk);
  if (st) return st;
  dg_disk_reduce(&c->d, c->s, &c->mx, &c->r);
  if (!c->visco) { /* b does not depend on T_1 */
    if (dg_restitution_elastic(&c->r)) { /* no cooling: T_1 = T_g exactly */
      *b = INFINITY;
      *B = 1.0;
    } else {
      *b = dg_b_of_T1(&c->mx, &c->r, 1.0);
      double x = dg_cubic_root(*b); /* Eq. x */
      *B = x * x;
    }
    *T1 = *B * c->d.energy_J;
    return DG_OK;
  }
  /* Viscoelastic: EqT1 with b = b(T_1), the reduced akappa of this diameter. */
  double T1r;
  if ((st = dg_steady_single(&c->mx, &c->r, &T1r))) return st;
  *B = T1r;
  *b = dg_b_of_T1(&c->mx, &c->r, T1r);
  c->s_thermal = dg_restitution_s_thermal(&c->r, T1r, c->mx.m[0]);
  *T1 = T1r * c->d.energy_J;
  return DG_OK;
}

/* g(ln sigma) = ln T_1(sigma) - ln W_ad(sigma): positive where grains bounce. */
struct sc_arg { struct astro_ctx *c; int status; };
static double sc_f(double lns, void *p) {
  struct sc_arg *a = p;
  double sigma = exp(lns), T1, b, B;
  if (ctx_T1(a->c, sigma, &T1, &b, &B)) { a->status = DG_EFAIL; return NAN; }
  return log(T1) - log(dg_stick_threshold(&a->c->mt, sigma, sigma));
}

/* sigma_c in [lo, hi]: a log grid of 48 cells locates the sign changes of g, Brent's method
 * refines the first to 1e-12 relative in sigma. Sizes where T_1 cannot be computed (a
 * viscoelastic series beyond its range) are left out: a crossing is looked for between
 * neighbours where it can; *outside counts those sizes and *why says why the first failed. */
static int critical_size(struct astro_ctx *c, double lo, double hi, double *sc, int *status,
                         int *outside, char *why, size_t nwhy) {
  enum { NGRID = 48 };
  struct sc_arg a = {c, 0};
  double x[NGRID + 1], g[NGRID + 1];
  int changes = 0, first = -1, valid = -1;
  *outside = 0;
  for (int i = 0; i <= NGRID; i++) {
    x[i] = log(lo) + (log(hi) - log(lo)) * i / NGRID;
    a.status = 0;
    g[i] = sc_f(x[i], &a);
    if (a.status) {
      if (!(*outside)++ && why)
        snprintf(why, nwhy, "T_1 failed at sigma = %g m: %s", exp(x[i]), dg_error_message());
      continue;
    }
    if (valid < 0) valid = i;
    if (i > 0 && !isnan(g[i - 1]) && (g[i - 1] > 0) != (g[i] > 0)) {
      changes++;
      if (first < 0) first = i - 1;
    }
  }
  *sc = NAN;
  if (changes == 0) {
    /* no crossing: every size bounces, every size sticks, or (3) none where the model holds */
    *status = *outside ? 3 : g[0] > 0 ? -1 : 1;
    return DG_OK;
  }
  *status = changes > 1 ? 2 : 0;
  a.status = 0;
  gsl_function F = {sc_f, &a};
  gsl_root_fsolver *s = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
  if (!s) return dg_error_set(DG_EFAIL, "estimate: out of memory");
  gsl_root_fsolver_set(s, &F, x[first], x[first + 1]);
  int st = GSL_CONTINUE;
  for (int it = 0; it < 200 && st == GSL_CONTINUE; it++) {
    if (gsl_root_fsolver_iterate(s)) break;
    st = gsl_root_test_interval(gsl_root_fsolver_x_lower(s), gsl_root_fsolver_x_upper(s),
                                1e-13, 0);
  }
  double root = gsl_root_fsolver_root(s);
  gsl_root_fsolver_free(s);
  if (st != GSL_SUCCESS || a.status)
    return dg_error_set(DG_EFAIL, "estimate: critical size did not converge");
  *sc = exp(root);
  return DG_OK;
}

/* The critical size under every adhesion model for the scene's material, and its band: the
 * smallest and largest over the models and the materials {the scene's, silica, water_ice}
 * (W_ad_scale = 1: the formulas as published), with where each end lies. A combination
 * under which every searched size sticks puts its sigma_c below the range: it enters the band
 * as disk.sigma_c_min_m (an upper bound of its sigma_c) and is counted in sigma_c_band_below. */
static int critical_band(struct astro_ctx *c, struct dg_astro_result *r) {
  const struct dg_disk_params *d = &c->s->disk;
  r->sigma_c_band_min_m = r->sigma_c_band_max_m = NAN;
  r->sigma_c_band_found = r->sigma_c_band_below = 0;
  for (int mat = 0; mat < 3; mat++)
    for (int m = 0; m < 3; m++) {
      c->mt = c->s->material;
      if (mat > 0) dg_material_preset(mat, &c->mt); /* DG_PRESET_SILICA, DG_PRESET_WATER_ICE */
      c->mt.adhesion = m, c->mt.W_ad_scale = 1;
      double sc;
      int status, outside;
      int st = critical_size(c, d->sigma_c_min_m, d->sigma_c_max_m, &sc, &status, &outside,
                             NULL, 0);
      if (st) return st;
      if (mat == 0) r->sigma_c_model_m[m] = sc;
      if (status == 1) /* every size sticks: sigma_c lies below the range, at its lower end */
        r->sigma_c_band_below++, sc = d->sigma_c_min_m;
      if (isnan(sc)) continue;
      r->sigma_c_band_found++;
      if (!(sc >= r->sigma_c_band_min_m)) r->sigma_c_band_min_m = sc, r->band_min_at[0] = m, r->band_min_at[1] = mat;
      if (!(sc <= r->sigma_c_band_max_m)) r->sigma_c_band_max_m = sc, r->band_max_at[0] = m, r->band_max_at[1] = mat;
    }
  c->mt = c->s->material;
  return DG_OK;
}

/* Inputs far outside any disk (sigma_m = 1e-300, r_AU = 1e-300, dust_to_gas = 1e300 by
 * mass) under- or overflow the SI arithmetic; such a result is refused, not printed. b may
 * be infinite (elastic grains do not cool); every other result is a positive finite number. */
static int results_finite(const struct dg_scene *s, const struct dg_astro_result *r) {
  /* each result with the input it follows most directly (mmsn: the gas from disk.r_AU) */
  const char *gas_T = s->disk.model == DG_DISK_MMSN ? "disk.r_AU" : "disk.T_g_K";
  const char *gas_n = s->disk.model == DG_DISK_MMSN ? "disk.r_AU" : "disk.n_g_m3";
  const struct { const char *name; double v; const char *key; } x[] = {
      {"T_g_K", r->T_g_K, gas_T}, {"n_g_m3", r->n_g_m3, gas_n},
      {"m1_kg", r->m1_kg, "disk.sigma_m"}, {"n1_m3", r->n1_m3, "disk.dust_to_gas"},
      {"dust_to_gas_number", r->dust_to_gas_number, "disk.dust_to_gas"},
      {"dust_to_gas_mass", r->dust_to_gas_mass, "disk.dust_to_gas"},
      {"gamma01_SI", r->gamma01, gas_n}, {"gamma1_per_s", r->gamma1_s, "disk.sigma_m"},
      {"B", r->B, "disk.dust_to_gas"}, {"T1_J", r->T1_J, gas_T},
      {"W_ad_J", r->W_ad_J, "material.chi_J_m2"}, {"tau_s", r->tau_s, "disk.sigma_m"}};
  for (size_t i = 0; i < sizeof x / sizeof *x; i++)
    if (!(x[i].v > 0 && isfinite(x[i].v)))
      return dg_scene_fail(s, x[i].key, "estimate: %s = %g: the inputs are so far from a "
                           "disk's that the SI arithmetic under- or overflows (disk.*, "
                           "material.*)", x[i].name, x[i].v);
  if (isnan(r->b)) return dg_error_set(DG_EINPUT, "estimate: b is not a number at these inputs");
  return DG_OK;
}

int dg_astro_estimate(const struct dg_scene *s, struct dg_astro_result *r) {
  struct astro_ctx c;
  memset(r, 0, sizeof *r);
  int st = ctx_init(&c, s);
  if (st) { ctx_free(&c); return st; }
  const struct dg_disk_params *d = &s->disk;
  const struct dg_material_params *mt = &s->material;
  double sigma = d->sigma_m, kTg = c.d.energy_J;
  r->T_g_K = c.d.T_g_K;
  r->K = c.K;
  r->epsilon = c.visco ? NAN : c.r.epsilon;
  r->n_g_m3 = c.d.n_g_m3;
  r->r_AU = c.d.r_AU, r->H_m = c.d.H_m;
  r->m_g_kg = c.d.m_g_kg;
  r->m1_kg = c.d.m_kg[0], r->n1_m3 = c.d.n_m3[0];
  r->dust_to_gas_number = r->n1_m3 / r->n_g_m3;
  r->dust_to_gas_mass = r->n1_m3 * r->m1_kg * c.sum_wk / (r->n_g_m3 * r->m_g_kg);
  r->gamma01 = dg_si_gamma0(d->drag, r->n_g_m3, r->m_g_kg, sigma, r->m1_kg);
  r->gamma1_s = r->gamma01 * sqrt(kTg);
  st = ctx_T1(&c, sigma, &r->T1_J, &r->b, &r->B);
  if (st) { ctx_free(&c); return st; }
  r->s_thermal = c.visco ? c.s_thermal : NAN;
  r->s_valid = c.r.s_valid;
  r->xi01 = isfinite(r->b) ? 2.0 * r->gamma01 / r->b : 0.0;
  r->T1_K = r->T1_J / DG_K_B;
  r->W_ad_J = dg_stick_threshold(mt, sigma, sigma);
  r->W_ad_over_T1 = r->W_ad_J / r->T1_J;
  r->bounce = dg_stick_bounces(r->W_ad_J, r->T1_J); /* Eq. cond */
  r->f_stick = dg_stick_fraction(r->W_ad_J, r->T1_J);
  r->tau_s = 0.5 / r->gamma1_s;      /* docs/corrections.md §1 */
  r->W_ad_pair_J = r->f_stick_pair = NAN;
  if (d->pair_sigma2_m > 0) {
    r->W_ad_pair_J = dg_stick_threshold(mt, sigma, d->pair_sigma2_m);
    r->f_stick_pair = dg_stick_fraction(r->W_ad_pair_J, r->T1_J);
  }
  if ((st = results_finite(s, r))) { ctx_free(&c); return st; }
  st = critical_size(&c, d->sigma_c_min_m, d->sigma_c_max_m, &r->sigma_c_m, &r->sigma_c_status,
                     &r->sigma_c_outside, r->sigma_c_why, sizeof r->sigma_c_why);
  if (!st) st = critical_band(&c, r);
  ctx_free(&c);
  return st;
}
