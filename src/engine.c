/* engine.c: the engine table (engine.h). Adding an engine is adding one entry here, its run
 * function and its command's hooks (docs/engines.md). */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "astro.h"
#include "disk.h"
#include "commands.h"
#include "engine.h"

/* A theory scene in reduced units, or in disk units (disk.h) with its own keys; [disk] and
 * [material] keys in a reduced scene are refused (they would be silently ignored). */
static int require_theory(const struct dg_scene *s) {
  if (dg_disk_mode(s)) return dg_disk_require(s);
  const char *key = dg_scene_given_in(s, "disk");
  if (!key) key = dg_scene_given_in(s, "material");
  if (key)
    return dg_scene_fail(s, key, "[disk] and [material] need grain sizes in metres "
                         "(disk.sigma_m, or mixture.distribution = size_power, size_list or "
                         "mass_grid; "
                         "docs/disk.md)");
  return dg_scene_require_theory(s);
}

/* A dense K x K Jacobian (steady's full system, evolve's implicit steppers; 2K x 2K with
 * theory.closure = sonine) above DG_MAX_JACOBIAN_BYTES, refused naming the key that sets K
 * (kmax or bins; with a list file the solver refuses it once K is read) and the way out:
 * `instead`, or the Maxwellian closure when its K x K Jacobian would fit. */
static int jacobian_fits(const struct dg_scene *s, const char *what, const char *instead) {
  int d = s->mixture.distribution;
  const char *key = d == DG_DIST_SIZE_POWER ? "mixture.bins" : "mixture.kmax";
  double K = d == DG_DIST_SIZE_POWER ? s->mixture.bins
             : d == DG_DIST_POWER || d == DG_DIST_FLAT ? s->mixture.kmax : 0;
  double n = s->theory.closure == DG_CLOSURE_SONINE ? 2 * K : K; /* T_k, and a2_k (sonine) */
  if (8 * n * n <= DG_MAX_JACOBIAN_BYTES) return DG_OK;
  char hint[128];
  if (n == K) snprintf(hint, sizeof hint, "%s", instead);
  else if (8 * K * K <= DG_MAX_JACOBIAN_BYTES) snprintf(hint, sizeof hint, "theory.closure = maxwell");
  else snprintf(hint, sizeof hint, "theory.closure = maxwell and %s", instead);
  return dg_scene_fail(s, key, "K = %.0f species: %s needs a %.0f x %.0f Jacobian, %.3g GB "
                       "(limit %.3g GB); use %s or fewer species", K, what, n, n, 8e-9 * n * n,
                       1e-9 * DG_MAX_JACOBIAN_BYTES, hint);
}

/* theory.closure = sonine: the pair moments are derived for constant eps in reduced units
 * (docs/theory.md, "The Sonine closure"). */
static int require_closure(const struct dg_scene *s) {
  if (s->theory.closure != DG_CLOSURE_SONINE) return DG_OK;
  if (dg_disk_mode(s))
    return dg_scene_fail(s, "theory.closure", "sonine is for reduced-unit scenes; disk scenes "
                         "use maxwell");
  if (s->collisions.model != DG_EPS_CONSTANT)
    return dg_scene_fail(s, "theory.closure", "sonine needs collisions.model = constant (the "
                         "Sonine pair moments are derived for a constant eps; viscoelastic "
                         "grains have no Sonine closure here)");
  return DG_OK;
}

/* steady: output.pairs asks for the table of the sticking matrix, which needs size bins in
 * metres and the full system's T_k (docs/sticking.md). */
static int require_steady(const struct dg_scene *s) {
  int st = require_theory(s);
  if (!st) st = require_closure(s);
  if (!st && s->theory.closure == DG_CLOSURE_SONINE && !s->output.full)
    st = dg_scene_fail(s, "theory.closure", "sonine solves the full system: needs "
                       "output.full = 1");
  if (!st && s->output.full)
    st = jacobian_fits(s, "the full system", "output.full = 0");
  /* the full system has no steady state without drag: gamma_1 = gamma01 T_g^p sqrt(T_g)
   * (mixture.c) must be a positive finite number; blamed on the key that makes it 0 or
   * overflow */
  const struct dg_gas_params *g = &s->gas;
  double g1 = g->gamma01 * pow(g->T_g, g->gamma01_Tg_power) * sqrt(g->T_g);
  if (!st && s->output.full && !dg_disk_mode(s) && !(g1 > 0 && isfinite(g1)))
    st = dg_scene_fail(s, g->gamma01 == 0 ? "gas.gamma01" : dg_scene_given(s, "gas.gamma01_Tg_power")
                          ? "gas.gamma01_Tg_power" : "gas.T_g",
                       "no steady state: the gas drag gamma_1 = gamma01 T_g^p sqrt(T_g) is %g at "
                       "T_g = %g (gas.gamma01, gas.T_g, gas.gamma01_Tg_power)", g1, g->T_g);
  if (!st && s->output.pairs && !dg_disk_mode(s))
    st = dg_scene_fail(s, "output.pairs", "the sticking matrix needs grain sizes in metres "
                       "(a disk scene: docs/sticking.md)");
  if (!st && s->output.pairs && !s->output.full)
    st = dg_scene_fail(s, "output.pairs", "the sticking matrix is taken at the full system's "
                       "T_k: needs output.full = 1");
  if (!st && s->disk.nradii && (s->output.pairs || !s->output.full))
    st = dg_scene_fail(s, s->output.pairs ? "output.pairs" : "output.full", "a radial profile "
                       "(disk.radii_AU) is the sticking matrix of the full system at each "
                       "radius: needs output.full = 1, output.pairs = 0 (the pairs' TSV: one run "
                       "a radius)");
  return st;
}

/* A radial profile (disk.radii_AU) is steady's alone. */
static int no_profile(const struct dg_scene *s, const char *command) {
  if (!s->disk.nradii) return DG_OK;
  return dg_scene_fail(s, "disk.radii_AU", "a radial profile is steady's; %s takes one radius "
                       "(disk.r_AU)", command);
}

static int require_estimate(const struct dg_scene *s) {
  int st = no_profile(s, "estimate");
  return st ? st : dg_astro_require(s);
}

static int require_evolve(const struct dg_scene *s) {
  int st = no_profile(s, "evolve");
  if (!st) st = require_theory(s);
  if (!st) st = require_closure(s);
  if (!st && dg_disk_mode(s)) st = dg_scene_require(s, "evolve.t_end");
  if (!st && s->output.pairs)
    st = dg_scene_fail(s, "output.pairs", "evolve writes a time series; the sticking matrix is "
                       "steady's (docs/sticking.md)");
  if (!st && dg_stepper_implicit(s->evolve.stepper) == 1)
    st = jacobian_fits(s, s->evolve.stepper, "an explicit stepper");
  /* each of the samples - 1 intervals between sample times takes a step at least */
  if (!st && s->evolve.samples - 1 > s->evolve.max_steps)
    st = dg_scene_fail(s, "evolve.samples", "%d sample times need %d steps at least (one an "
                       "interval), more than evolve.max_steps = %d", s->evolve.samples,
                       s->evolve.samples - 1, s->evolve.max_steps);
  return st;
}

static int require_dsmc(const struct dg_scene *s) {
  int st = no_profile(s, "dsmc");
  if (!st) st = dg_scene_require(s, "dsmc.N1");
  if (!st) st = require_theory(s);
  if (!st && dg_disk_mode(s)) st = dg_scene_require(s, "dsmc.t_end");
  return st;
}

const struct dg_engine dg_engines[] = {
    {"estimate", "SI estimate for a disk: T_1, W_ad, bounce/stick, critical size, tau",
     "disk material mixture collisions", require_estimate, dg_engine_estimate, 0, "",
     "pairs", &dg_command_estimate},
    {"steady", "steady states: the cubic (Eq. x), EqT1 and the full K-species system",
     "mixture collisions gas disk material output theory steady", require_steady,
     dg_engine_steady, 1, "", "species bins pairs profile", &dg_command_steady},
    {"evolve", "integrate the temperature equations, Eq. sys, with GSL odeiv2",
     "mixture collisions gas disk material output theory evolve", require_evolve,
     dg_engine_evolve, 1, "", "temperature", &dg_command_evolve},
    {"dsmc", "Direct Simulation Monte Carlo of the mixture and the gas thermostat",
     "mixture collisions gas disk material dsmc output", require_dsmc, dg_engine_dsmc, 1,
     "temperature a2", "steady", &dg_command_dsmc},
    {NULL, NULL, NULL, NULL, NULL, 0, NULL, NULL, NULL},
};

void dg_progress_say(const struct dg_progress *p, int kind, const char *fmt, ...) {
  if (!p) return;
  char text[512];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(text, sizeof text, fmt, ap);
  va_end(ap);
  p->report(p->user, kind, text);
}

int dg_word_in(const char *list, const char *word) {
  size_t n = strlen(word);
  for (const char *p = list; (p = strstr(p, word)); p += n)
    if ((p == list || p[-1] == ' ') && (p[n] == ' ' || !p[n])) return n > 0;
  return 0;
}

int dg_engine_table(const struct dg_engine *e, const char *table) {
  return dg_word_in(e->tables, table);
}

const struct dg_engine *dg_engine_find(const char *name) {
  for (const struct dg_engine *e = dg_engines; e->name; e++)
    if (!strcmp(e->name, name)) return e;
  return NULL;
}

const char *dg_engine_names(const char *sep) {
  static _Thread_local char buf[256];
  size_t n = 0;
  buf[0] = 0;
  for (const struct dg_engine *e = dg_engines; e->name && n < sizeof buf; e++)
    n += snprintf(buf + n, sizeof buf - n, "%s%s", e == dg_engines ? "" : sep, e->name);
  return buf;
}
