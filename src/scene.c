/* scene.c: scene files (INI, read by lex.c's dg_ini_parse) and their validation.
 *
 * Every key of every section is one row of the table below: type, offset in struct dg_scene,
 * physical range, default and meaning. Loading is: defaults, then the file, then the
 * command-line overrides "section.key=value" (each key once), then the checks that involve
 * several keys.
 * Any failure is reported as "file:line: section.key: reason" and returns DG_EINPUT. */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

#include "scene.h"

enum key_type { T_DOUBLE, T_INT, T_ULONG, T_STRING, T_ENUM, T_BOOL };

struct key {
  const char *section, *name;
  enum key_type type;
  size_t offset, size;      /* size: for strings */
  double min, max;          /* allowed range of numbers */
  int open_min, open_max;   /* 1: the bound itself is excluded */
  const char *const *choices; /* enum names, index = value */
  const char *def;          /* default as text; NULL: no default (required where used) */
  const char *help;         /* meaning and unit */
};

/* Names, index = value: from the lists of scene.h. */
static const char *const dist_names[] = {DG_DISTRIBUTIONS(DG_ENUM_NAME) NULL};
static const char *const list_size_names[] = {DG_LIST_SIZES(DG_ENUM_NAME) NULL};
static const char *const model_names[] = {DG_EPS_MODELS(DG_ENUM_NAME) NULL};
static const char *const visco_names[] = {DG_VISCO_FORMS(DG_ENUM_NAME) NULL};
static const char *const thermo_names[] = {DG_THERMOSTATS(DG_ENUM_NAME) NULL};
static const char *const spacing_names[] = {DG_SPACINGS(DG_ENUM_NAME) NULL};
const char *const dg_d2g_by_names[] = {DG_D2G_BYS(DG_ENUM_NAME) NULL};
const char *const dg_drag_names[] = {DG_DRAGS(DG_ENUM_NAME) NULL};
static const char *const disk_model_names[] = {DG_DISK_MODELS(DG_ENUM_NAME) NULL};
static const char *const preset_names[] = {DG_PRESETS(DG_ENUM_NAME) NULL};
static const char *const adhesion_names[] = {DG_ADHESIONS(DG_ENUM_NAME) NULL};
static const char *const closure_names[] = {DG_CLOSURES(DG_ENUM_NAME) NULL};

#define OFF(f) offsetof(struct dg_scene, f)
#define NUM(sec, key, ty, f, lo, hi, olo, ohi, def, help) \
  {sec, key, ty, OFF(f), 0, lo, hi, olo, ohi, NULL, def, help}
#define STR(sec, key, f, def, help) \
  {sec, key, T_STRING, OFF(f), sizeof(((struct dg_scene *)0)->f), 0, 0, 0, 0, NULL, def, help}
#define ENUM(sec, key, f, names, def, help) \
  {sec, key, T_ENUM, OFF(f), 0, 0, 0, 0, 0, names, def, help}
#define BOOL(sec, key, f, def, help) {sec, key, T_BOOL, OFF(f), 0, 0, 1, 0, 0, NULL, def, help}

static const double INF = HUGE_VAL;

static const struct key keys[] = {
    ENUM("mixture", "distribution", mixture.distribution, dist_names, "power",
         "size distribution: k-mers power (n_k = n1 k^-theta), flat (n_k = n1), list (file); "
         "size bins in SI (docs/disk.md) size_power (dn/dsigma ~ sigma^-q), size_list (file), "
         "mass_grid (grains of the masses of a log grid)"),
    NUM("mixture", "theta", T_DOUBLE, mixture.theta, -50, 50, 0, 0, "3",
        "power-law exponent of n_k = n1 k^-theta"),
    NUM("mixture", "kmax", T_INT, mixture.kmax, 1, DG_MAX_SPECIES, 0, 0, NULL,
        "largest species K (masses m_k = k m1, k = 1..K)"),
    NUM("mixture", "n1", T_DOUBLE, mixture.n1, 0, INF, 1, 0, "1",
        "monomer number density [reduced units]"),
    NUM("mixture", "m1", T_DOUBLE, mixture.m1, 0, INF, 1, 0, "1", "monomer mass [reduced]"),
    NUM("mixture", "sigma1", T_DOUBLE, mixture.sigma1, 0, INF, 1, 0, "1",
        "monomer diameter [reduced]; sigma_k = sigma1 k^(1/3)"),
    STR("mixture", "list", mixture.list, "",
        "list: file of 'k n_k' rows; size_list: 'sigma_m n' rows, n in m^-3 or relative "
        "when disk.dust_to_gas is given (path relative to the scene)"),
    NUM("mixture", "sigma_min_m", T_DOUBLE, mixture.sigma_min_m, 0, INF, 1, 0, NULL,
        "size_power: smallest grain diameter [m]"),
    NUM("mixture", "sigma_max_m", T_DOUBLE, mixture.sigma_max_m, 0, INF, 1, 0, NULL,
        "size_power: largest grain diameter [m]"),
    NUM("mixture", "radius_min_m", T_DOUBLE, mixture.radius_min_m, 0, INF, 1, 0, NULL,
        "size_power: smallest grain radius [m] (instead of sigma_min_m = 2 radius_min_m)"),
    NUM("mixture", "radius_max_m", T_DOUBLE, mixture.radius_max_m, 0, INF, 1, 0, NULL,
        "size_power: largest grain radius [m] (instead of sigma_max_m = 2 radius_max_m)"),
    NUM("mixture", "bins", T_INT, mixture.bins, 1, DG_MAX_SPECIES, 0, 0, NULL,
        "size_power: logarithmic bins of diameter; mass_grid: grid points (at least 2)"),
    NUM("mixture", "q", T_DOUBLE, mixture.q, -50, 50, 0, 0, "3.5",
        "size_power, mass_grid: dn/dsigma ~ sigma^-q (MRN: 3.5)"),
    NUM("mixture", "m_min_kg", T_DOUBLE, mixture.m_min_kg, 0, INF, 1, 0, NULL,
        "mass_grid: the smallest grain mass, the grid's first point [kg]"),
    NUM("mixture", "m_max_kg", T_DOUBLE, mixture.m_max_kg, 0, INF, 1, 0, NULL,
        "mass_grid: the largest grain mass, the grid's last point [kg]"),
    ENUM("mixture", "list_size", mixture.list_size, list_size_names, NULL,
         "size_list: the first column is each bin's diameter sigma_m (default), radius a_m "
         "[m] or mass m_kg [kg]"),

    ENUM("collisions", "model", collisions.model, model_names, "constant",
         "restitution model: constant | viscoelastic"),
    NUM("collisions", "epsilon", T_DOUBLE, collisions.epsilon, 0, 1, 1, 0, NULL,
        "constant restitution coefficient, in (0,1] (model = constant)"),
    NUM("collisions", "akappa", T_DOUBLE, collisions.akappa, 0, INF, 0, 0, NULL,
        "A kappa^(2/5) of the monomer pair [reduced, velocity^-1/5] (model = viscoelastic)"),
    ENUM("collisions", "viscoelastic", collisions.visco, visco_names, "series",
         "viscoelastic eps: series (Eq. epsx, 20 terms) | exact (contact ODE, tabulated)"),

    NUM("gas", "T_g", T_DOUBLE, gas.T_g, 0, INF, 1, 0, NULL, "gas temperature [reduced]"),
    NUM("gas", "gamma01", T_DOUBLE, gas.gamma01, 0, INF, 0, 0, "0.5",
        "gamma_01 (gamma_1 = gamma_01 sqrt(T_g)) before the T_g^p factor [reduced]"),
    NUM("gas", "gamma01_Tg_power", T_DOUBLE, gas.gamma01_Tg_power, -10, 10, 0, 0, "0",
        "p in gamma_01 = gamma01 T_g^p (p = -1.5: the paper's Fig. 1 choice T_g^(-3/2)/2)"),

    BOOL("output", "cubic", output.cubic, "1", "steady: solve the cubic, Eq. x"),
    BOOL("output", "single", output.single, "1", "steady: solve EqT1 with b = b(T_1)"),
    BOOL("output", "full", output.full, "1", "steady: solve the full system, Eq. Tsteady"),
    STR("output", "species", output.species, "all",
        "species written to tables: all, or k and ranges, e.g. 1-10,20,100"),
    BOOL("output", "a2", output.a2, "1", "dsmc: Sonine coefficient a2 per species"),
    BOOL("output", "pair_counts", output.pair_counts, "0",
         "dsmc: collision counts by species pair"),
    BOOL("output", "pairs", output.pairs, "0",
         "steady, disk units: the table of the pairs k <= i of the sticking matrix instead "
         "of the bins (docs/sticking.md)"),

    ENUM("theory", "closure", theory.closure, closure_names, "maxwell",
         "steady, evolve: maxwell (each species Maxwellian at T_k, the paper) | sonine "
         "(first Sonine correction a2_k per species, constant eps; docs/theory.md)"),

    NUM("steady", "tol", T_DOUBLE, steady.tol, 0, 1, 1, 1, "1e-12",
        "relative residual the Newton solve must reach"),
    NUM("steady", "max_iter", T_INT, steady.max_iter, 1, 100000, 0, 0, "100",
        "Newton iterations at most"),

    STR("evolve", "stepper", evolve.stepper, "auto",
        "GSL odeiv2 stepper: auto (rk8pd, msbdf if stiff) rk8pd rkf45 rkck rk4 rk2imp "
        "rk4imp bsimp msadams msbdf"),
    NUM("evolve", "T0", T_DOUBLE, evolve.T0, 0, INF, 1, 0, "1",
        "initial temperature of every species [reduced; K in disk units, default T_g]"),
    NUM("evolve", "t_end", T_DOUBLE, evolve.t_end, 0, INF, 1, 0, "100",
        "end time [reduced; s in disk units, required there]"),
    NUM("evolve", "samples", T_INT, evolve.samples, 2, 10000000, 0, 0, "101",
        "output times, t = 0 and t_end included"),
    ENUM("evolve", "spacing", evolve.spacing, spacing_names, "linear",
         "output times: linear, or log (t_end 10^(-6 (1 - i/(samples-1))), after t = 0)"),
    NUM("evolve", "rtol", T_DOUBLE, evolve.rtol, 0, 1, 1, 1, "1e-10", "relative tolerance"),
    NUM("evolve", "atol", T_DOUBLE, evolve.atol, 0, INF, 0, 0, "0", "absolute tolerance"),
    NUM("evolve", "stop_tol", T_DOUBLE, evolve.stop_tol, 0, INF, 0, 0, "0",
        "stop when max_k |dT_k/dt|/T_k < stop_tol (0: run to t_end)"),
    NUM("evolve", "max_steps", T_INT, evolve.max_steps, 1, 2e9, 0, 0, "1000000",
        "step budget; past it the stepper is reported too slow or unstable"),

    NUM("dsmc", "N1", T_DOUBLE, dsmc.N1, 1, 1e11, 0, 0, NULL,
        "grains of species 1 simulated (monomers; disk units: of bin 1); N_k = floor(N1 n_k/n1)"),
    NUM("dsmc", "t_end", T_DOUBLE, dsmc.t_end, 0, INF, 1, 0, "10",
        "simulated time [reduced; s in disk units, required there]"),
    NUM("dsmc", "transient", T_DOUBLE, dsmc.transient, 0, INF, 0, 0, NULL,
        "averages use t > transient [reduced; s in disk units] (default: t_end/2)"),
    NUM("dsmc", "samples", T_INT, dsmc.samples, 2, 10000000, 0, 0, NULL,
        "sample times (default: one every tenth of the fastest 1/(2 gamma_k))"),
    ENUM("dsmc", "thermostat", dsmc.thermostat, thermo_names, "exact",
         "gas thermostat: exact (Ornstein-Uhlenbeck, no step) | paper (Eq. vthch) | gaussian"),
    NUM("dsmc", "h", T_DOUBLE, dsmc.h, 0, INF, 1, 0, "0.1",
        "paper/gaussian: thermostat step = time of N h collisions"),
    NUM("dsmc", "seed", T_ULONG, dsmc.seed, 0, 1.8e19, 0, 0, "1", "random seed"),
    NUM("dsmc", "threads", T_INT, dsmc.threads, 1, 256, 0, 0, "2", "worker threads"),
    NUM("dsmc", "T0", T_DOUBLE, dsmc.T0, 0, INF, 1, 0, "1",
        "initial temperature [reduced; K in disk units, default T_g]"),
    NUM("dsmc", "min_grains", T_DOUBLE, dsmc.min_grains, 1, 1e11, 0, 0, "100",
        "disk units: bins that would get fewer grains are left out (and named)"),
    NUM("dsmc", "max_updates", T_DOUBLE, dsmc.max_updates, 1, INF, 0, 0, "1e11",
        "refuse a run estimated above this many grain updates (candidates + grains x epochs)"),

    NUM("disk", "T_g_K", T_DOUBLE, disk.T_g_K, 0, INF, 1, 0, NULL, "gas temperature [K]"),
    NUM("disk", "n_g_m3", T_DOUBLE, disk.n_g_m3, 0, INF, 1, 0, NULL,
        "gas number density [m^-3]"),
    NUM("disk", "m_g_g_mol", T_DOUBLE, disk.m_g_g_mol, 0, INF, 1, 0, "40",
        "molar mass of the gas molecules [g/mol] (the paper used 40)"),
    NUM("disk", "dust_to_gas", T_DOUBLE, disk.dust_to_gas, 0, INF, 1, 0, "1e-3",
        "dust-to-gas ratio: n_1/n_g (by = number) or dust/gas mass density (by = mass)"),
    ENUM("disk", "dust_to_gas_by", disk.dust_to_gas_by, dg_d2g_by_names, "number",
         "how dust_to_gas is given: number (n_1/n_g) | mass (rho_dust/rho_gas)"),
    ENUM("disk", "drag", disk.drag, dg_drag_names, "paper",
         "gas drag: paper (Sec. II) | epstein_specular | epstein_diffuse (docs/corrections.md §9)"),
    NUM("disk", "sigma_m", T_DOUBLE, disk.sigma_m, 0, INF, 1, 0, NULL,
        "diameter of the smallest grains sigma_1 [m]"),
    NUM("disk", "radius_m", T_DOUBLE, disk.radius_m, 0, INF, 1, 0, NULL,
        "radius of the smallest grains [m] (instead of sigma_m = 2 radius_m)"),
    NUM("disk", "sigma_c_min_m", T_DOUBLE, disk.sigma_c_min_m, 0, INF, 1, 0, "1e-9",
        "smallest diameter searched for the critical size [m]"),
    NUM("disk", "sigma_c_max_m", T_DOUBLE, disk.sigma_c_max_m, 0, INF, 1, 0, "1e-3",
        "largest diameter searched for the critical size [m]"),
    NUM("disk", "pair_sigma2_m", T_DOUBLE, disk.pair_sigma2_m, 0, INF, 0, 0, "0",
        "diameter of a second grain for an extra W_ad pair [m] (0: none)"),
    ENUM("disk", "model", disk.model, disk_model_names, "fixed",
         "gas: fixed (T_g_K, n_g_m3 as given) | mmsn (midplane of the minimum-mass solar "
         "nebula at r_AU: T = 280 K r^-1/2, Sigma_g = 1700 g cm^-2 r^-3/2)"),
    NUM("disk", "r_AU", T_DOUBLE, disk.r_AU, 0, INF, 1, 0, "1",
        "model = mmsn: distance from the Sun [AU]"),
    STR("disk", "radii_AU", disk.radii_AU, NULL,
        "model = mmsn, steady: a radial profile in one run, radii [AU] increasing, "
        "comma-separated (instead of r_AU; docs/coupling.md)"),
    NUM("disk", "mu", T_DOUBLE, disk.mu, 0, INF, 1, 0, "2.34",
        "model = mmsn: mean molecular weight for c_s and n_mid"),

    NUM("material", "rho_kg_m3", T_DOUBLE, material.rho_kg_m3, 0, INF, 1, 0, "2000",
        "grain material density [kg/m^3]"),
    NUM("material", "Y_Pa", T_DOUBLE, material.Y_Pa, 0, INF, 1, 0, "2e9",
        "Young's modulus [Pa]"),
    NUM("material", "nu", T_DOUBLE, material.nu, -1, 0.5, 1, 0, "0.25", "Poisson ratio"),
    NUM("material", "chi_J_m2", T_DOUBLE, material.chi_J_m2, 0, INF, 1, 0, "0.01",
        "surface tension [J/m^2]"),
    NUM("material", "A_s", T_DOUBLE, material.A_s, 0, INF, 0, 0, "0",
        "viscous constant A, Eq. A [s] (collisions.model = viscoelastic)"),
    ENUM("material", "preset", material.preset, preset_names, "paper",
         "values for the material keys not given (docs/estimate.md): paper (rho 2000, Y 2e9, "
         "nu 0.25, chi 0.01) | silica (amorphous: rho 2000, Y 5.4e10, nu 0.17, chi 0.2) | "
         "water_ice (rho 1000, Y 7e9, nu 0.25, chi 0.19)"),
    ENUM("material", "adhesion", material.adhesion, adhesion_names, "paper",
         "threshold energy of sticking (docs/sticking.md): paper (Eq. Wad) | chokshi (Chokshi "
         "et al. 1993, prefactor of Dominik & Tielens 1997) | thornton_ning (1998)"),
    NUM("material", "W_ad_scale", T_DOUBLE, material.W_ad_scale, 0, INF, 1, 0, "1",
        "a plain factor on the threshold energy, for calibrating to an experiment"),
};
#define NKEYS (sizeof keys / sizeof keys[0])
_Static_assert(NKEYS <= sizeof(((struct dg_scene *)0)->key_line) / sizeof(int),
               "key_line too short for the key table");

static const char *type_name(const struct key *k) {
  return k->type == T_ULONG ? "a non-negative integer" : "an integer";
}

static const struct key *find_key(const char *section, const char *name) {
  for (size_t i = 0; i < NKEYS; i++)
    if (!strcmp(keys[i].section, section) && !strcmp(keys[i].name, name)) return &keys[i];
  return NULL;
}

static int section_known(const char *section) {
  for (size_t i = 0; i < NKEYS; i++)
    if (!strcmp(keys[i].section, section)) return 1;
  return 0;
}

/* Parse `text` into the field of key `k`; on failure write the reason to `why`. */
static int set_value(struct dg_scene *s, const struct key *k, const char *text, char *why,
                     size_t nwhy) {
  char *end;
  void *field = (char *)s + k->offset;
  while (isspace((unsigned char)*text)) text++;
  if (k->type == T_STRING) {
    if (strlen(text) >= k->size) {
      snprintf(why, nwhy, "value longer than %zu characters", k->size - 1);
      return -1;
    }
    strcpy(field, text);
    return 0;
  }
  if (k->type == T_ENUM || k->type == T_BOOL) {
    static const char *const bools[] = {"0", "1", "no", "yes", "false", "true", NULL};
    const char *const *names = k->type == T_ENUM ? k->choices : bools;
    for (int i = 0; names[i]; i++)
      if (!strcmp(text, names[i])) {
        *(int *)field = k->type == T_ENUM ? i : i % 2;
        return 0;
      }
    int n = snprintf(why, nwhy, "'%s' is not one of:", text);
    for (int i = 0; names[i] && n < (int)nwhy; i++)
      n += snprintf(why + n, nwhy - n, " %s", names[i]);
    return -1;
  }
  errno = 0;
  if (k->type == T_ULONG) { /* seeds: every 64-bit value, exactly (strtod would round) */
    unsigned long long u = strtoull(text, &end, 10);
    while (end != text && isspace((unsigned char)*end)) end++;
    if (end == text || *end || *text == '-' || errno == ERANGE) {
      snprintf(why, nwhy, "'%s' is not %s", text, type_name(k));
      return -1;
    }
    *(unsigned long *)field = (unsigned long)u;
    return 0;
  }
  double v;
  if (dg_number_parse(text, &v, why, nwhy)) return -1;
  if ((k->type == T_INT || k->type == T_ULONG) && v != floor(v)) {
    snprintf(why, nwhy, "'%s' is not %s", text, type_name(k));
    return -1;
  }
  if (v < k->min || v > k->max || (k->open_min && v == k->min) ||
      (k->open_max && v == k->max)) {
    snprintf(why, nwhy, "%s = %g is outside its range %s%g, %g%s", k->name, v,
             k->open_min ? "(" : "[", k->min, k->max, k->open_max ? ")" : "]");
    return -1;
  }
  switch (k->type) {
  case T_DOUBLE: *(double *)field = v; break;
  case T_INT: *(int *)field = (int)v; break;
  default: break;
  }
  return 0;
}

/* ---- reading the file ------------------------------------------------------------------ */
static int on_key(void *user, const char *section, char *name, char *value, int line) {
  struct dg_scene *s = user;
  if (!name) return DG_OK; /* a section header: its keys are checked one by one */
  char why[512];
  const struct key *k = find_key(section, name);
  if (!k) {
    if (!section_known(section))
      snprintf(why, sizeof why, "unknown section [%s]", section);
    else
      snprintf(why, sizeof why, "unknown key (the keys of [%s]: dustgas SUBCOMMAND --help)",
               section);
  } else if (s->key_line[k - keys] > 0) {
    snprintf(why, sizeof why, "given twice (first at line %d)", s->key_line[k - keys]);
  } else if (set_value(s, k, value, why, sizeof why) == 0) {
    s->key_line[k - keys] = line;
    return DG_OK;
  }
  return dg_error_set(DG_EINPUT, "%s:%d: %s.%s: %s", s->path, line, section, name, why);
}

/* ---- cross-key checks ------------------------------------------------------------------ */
static int key_index(const char *section_dot_key) {
  const char *dot = strchr(section_dot_key, '.');
  if (!dot) return -1;
  for (size_t i = 0; i < NKEYS; i++) /* the name first: most differ at its first letter */
    if (!strcmp(keys[i].name, dot + 1) &&
        strlen(keys[i].section) == (size_t)(dot - section_dot_key) &&
        !strncmp(keys[i].section, section_dot_key, dot - section_dot_key))
      return (int)i;
  return -1;
}

/* The last failure about one key: its key and reason, and the whole message, so that a later
 * error of another kind is not mistaken for it. */
static _Thread_local struct {
  char key[128], reason[1024], message[2048];
} failure;

static int fail_v(const char *where, const char *key, const char *fmt, va_list ap) {
  snprintf(failure.key, sizeof failure.key, "%s", key);
  vsnprintf(failure.reason, sizeof failure.reason, fmt, ap);
  dg_error_set(DG_EINPUT, "%s: %s", where, failure.reason);
  snprintf(failure.message, sizeof failure.message, "%s", dg_error_message());
  return DG_EINPUT;
}

int dg_scene_fail(const struct dg_scene *s, const char *key, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  int st = fail_v(dg_scene_where(s, key), key, fmt, ap);
  va_end(ap);
  return st;
}

static int fail_override(const char *key, const char *fmt, ...) {
  char where[160];
  snprintf(where, sizeof where, "command line: %s", key);
  va_list ap;
  va_start(ap, fmt);
  int st = fail_v(where, key, fmt, ap);
  va_end(ap);
  return st;
}

int dg_scene_blame(const struct dg_scene *s, const char *section_dot_key, int st) {
  if (st != DG_EINPUT || dg_scene_failed_key(NULL)) return st;
  char msg[1024];
  snprintf(msg, sizeof msg, "%s", dg_error_message());
  return dg_scene_fail(s, section_dot_key, "%s", msg);
}

const char *dg_scene_failed_key(const char **reason) {
  if (!failure.key[0] || strcmp(failure.message, dg_error_message())) return NULL;
  if (reason) *reason = failure.reason;
  return failure.key;
}

const char *dg_scene_where(const struct dg_scene *s, const char *section_dot_key) {
  static _Thread_local char where[DG_PATH_MAX + 128];
  int i = key_index(section_dot_key);
  int line = i >= 0 ? s->key_line[i] : 0;
  if (line > 0) snprintf(where, sizeof where, "%s:%d: %s", s->path, line, section_dot_key);
  else if (line < 0) snprintf(where, sizeof where, "command line: %s", section_dot_key);
  else snprintf(where, sizeof where, "%s: %s", s->path, section_dot_key);
  return where;
}

int dg_scene_given(const struct dg_scene *s, const char *section_dot_key) {
  int i = key_index(section_dot_key);
  return i >= 0 && s->key_line[i] != 0;
}

const char *dg_scene_given_in(const struct dg_scene *s, const char *section) {
  static _Thread_local char key[128];
  for (size_t i = 0; i < NKEYS; i++)
    if (!strcmp(keys[i].section, section) && s->key_line[i]) {
      snprintf(key, sizeof key, "%s.%s", keys[i].section, keys[i].name);
      return key;
    }
  return NULL;
}

int dg_scene_require(const struct dg_scene *s, const char *section_dot_key) {
  int i = key_index(section_dot_key);
  if (i >= 0 && s->key_line[i] != 0) return DG_OK;
  return dg_scene_fail(s, section_dot_key, "required key missing (%s)",
                       i >= 0 ? keys[i].help : "");
}

/* "all" or comma-separated k and k1-k2 ranges of positive integers (at most
 * DG_MAX_SPECIES); *first is the smallest k it names (1 for all). */
static int species_match(const char *spec, int k, int *valid, long *first) {
  *valid = 1, *first = 1;
  if (!strcmp(spec, "all")) return 1;
  const char *p = spec;
  int hit = 0;
  *first = DG_MAX_SPECIES + 1L;
  if (!*p) return *valid = 0, 0;
  while (*p) {
    char *end;
    errno = 0;
    if (!isdigit((unsigned char)*p)) return *valid = 0, 0;
    long a = strtol(p, &end, 10), b = a;
    if (a < 1 || a > DG_MAX_SPECIES || errno) return *valid = 0, 0;
    p = end;
    if (*p == '-') {
      if (!isdigit((unsigned char)p[1])) return *valid = 0, 0;
      b = strtol(p + 1, &end, 10);
      if (b < a || b > DG_MAX_SPECIES || errno) return *valid = 0, 0;
      p = end;
    }
    if (k >= a && k <= b) hit = 1;
    if (a < *first) *first = a;
    if (*p == ',' && p[1]) p++;
    else if (*p) return *valid = 0, 0;
  }
  return hit;
}

int dg_scene_species_selected(const struct dg_scene *s, int k) {
  int valid;
  long first;
  return species_match(s->output.species, k, &valid, &first);
}

int dg_scene_species_check(const struct dg_scene *s, int K) {
  int valid;
  long first;
  species_match(s->output.species, 1, &valid, &first);
  if (first > K)
    return dg_scene_fail(s, "output.species", "'%s' selects no species of the %d (k = 1..%d)",
                         s->output.species, K, K);
  return DG_OK;
}

static int key_index(const char *section_dot_key);

/* Radii where diameters are: each radius key stands for its diameter key (2 r), which must
 * then not be given too; the diameter key takes the radius key's line (for dg_scene_given and
 * messages) and is left out of the resolved text. */
static const char *const radius_pairs[][2] = {{"mixture.radius_min_m", "mixture.sigma_min_m"},
                                              {"mixture.radius_max_m", "mixture.sigma_max_m"},
                                              {"disk.radius_m", "disk.sigma_m"}};
#define NRADIUS (sizeof radius_pairs / sizeof *radius_pairs)

static int radius_keys(struct dg_scene *s) {
  double *r[] = {&s->mixture.radius_min_m, &s->mixture.radius_max_m, &s->disk.radius_m};
  double *d[] = {&s->mixture.sigma_min_m, &s->mixture.sigma_max_m, &s->disk.sigma_m};
  for (size_t j = 0; j < NRADIUS; j++) {
    int ir = key_index(radius_pairs[j][0]), id = key_index(radius_pairs[j][1]);
    if (!s->key_line[ir]) continue;
    if (j < 2 && s->mixture.distribution != DG_DIST_SIZE_POWER)
      return dg_scene_fail(s, radius_pairs[j][0], "only for mixture.distribution = size_power");
    if (s->key_line[id])
      return dg_scene_fail(s, radius_pairs[j][0], "give %s or %s (its diameter), not both",
                           radius_pairs[j][0], radius_pairs[j][1]);
    *d[j] = 2 * *r[j];
    s->key_line[id] = s->key_line[ir];
  }
  return DG_OK;
}

static int radius_alias(const struct dg_scene *s, const char *section, const char *name) {
  char key[128];
  snprintf(key, sizeof key, "%s.%s", section, name);
  for (size_t j = 0; j < NRADIUS; j++)
    if (!strcmp(key, radius_pairs[j][1])) return s->key_line[key_index(radius_pairs[j][0])] != 0;
  return 0;
}

/* disk.radii_AU: numbers > 0, strictly increasing, at most DG_MAX_RADII, mmsn only. */
static int radii_list(struct dg_scene *s) {
  struct dg_disk_params *d = &s->disk;
  d->nradii = 0;
  if (!dg_scene_given(s, "disk.radii_AU")) return DG_OK;
  if (d->model != 1)
    return dg_scene_fail(s, "disk.radii_AU", "a radial profile needs disk.model = mmsn (the "
                         "gas at each radius)");
  if (dg_scene_given(s, "disk.r_AU"))
    return dg_scene_fail(s, "disk.radii_AU", "give disk.r_AU (one radius) or disk.radii_AU "
                         "(a profile), not both");
  const char *p = d->radii_AU;
  for (;;) {
    while (isspace((unsigned char)*p)) p++;
    char *end;
    errno = 0;
    double r = strtod(p, &end);
    if (end == p || errno || !isfinite(r) || !(r > 0))
      return dg_scene_fail(s, "disk.radii_AU", "'%s' is not a list of radii > 0 [AU] like "
                           "1, 2.5, 5", d->radii_AU);
    if (d->nradii == DG_MAX_RADII)
      return dg_scene_fail(s, "disk.radii_AU", "more than %d radii", DG_MAX_RADII);
    if (d->nradii && !(r > d->radii[d->nradii - 1]))
      return dg_scene_fail(s, "disk.radii_AU", "radii must increase (%g after %g)", r,
                           d->radii[d->nradii - 1]);
    d->radii[d->nradii++] = r;
    for (p = end; isspace((unsigned char)*p); p++) {}
    if (!*p) return DG_OK;
    if (*p++ != ',')
      return dg_scene_fail(s, "disk.radii_AU", "'%s' is not a list of radii > 0 [AU] like "
                           "1, 2.5, 5", d->radii_AU);
  }
}

static int check_scene(struct dg_scene *s) {
  int valid, st;
  long first;
  species_match(s->output.species, 1, &valid, &first);
  if (!valid)
    return dg_scene_fail(s, "output.species", "'%s' is not 'all' or a list like 1-10,20 of k in 1..%d",
                         s->output.species, DG_MAX_SPECIES);
  if ((s->mixture.distribution == DG_DIST_POWER || s->mixture.distribution == DG_DIST_FLAT) &&
      s->key_line[key_index("mixture.kmax")] &&
      (st = dg_scene_species_check(s, s->mixture.kmax)))
    return st;
  int dist = s->mixture.distribution;
  if ((dist == DG_DIST_LIST || dist == DG_DIST_SIZE_LIST) && !s->mixture.list[0])
    return dg_scene_fail(s, "mixture.distribution", "distribution = %s needs mixture.list",
                         dist == DG_DIST_LIST ? "list" : "size_list");
  if ((st = radius_keys(s))) return st;
  if ((st = radii_list(s))) return st;
  static const char *const size_keys[] = {"mixture.sigma_min_m", "mixture.sigma_max_m",
                                          "mixture.bins", "mixture.q"};
  for (size_t j = 0; dist != DG_DIST_SIZE_POWER && j < sizeof size_keys / sizeof *size_keys; j++)
    if (dg_scene_given(s, size_keys[j]) && !(dist == DG_DIST_MASS_GRID && j >= 2))
      return dg_scene_fail(s, size_keys[j], "only for mixture.distribution = size_power%s",
                           j >= 2 ? " or mass_grid" : "");
  static const char *const grid_keys[] = {"mixture.m_min_kg", "mixture.m_max_kg"};
  for (size_t j = 0; dist != DG_DIST_MASS_GRID && j < 2; j++)
    if (dg_scene_given(s, grid_keys[j]))
      return dg_scene_fail(s, grid_keys[j], "only for mixture.distribution = mass_grid");
  if (dist != DG_DIST_SIZE_LIST && dg_scene_given(s, "mixture.list_size"))
    return dg_scene_fail(s, "mixture.list_size", "only for mixture.distribution = size_list");
  if (dist == DG_DIST_MASS_GRID && dg_scene_given(s, "mixture.m_min_kg") &&
      dg_scene_given(s, "mixture.m_max_kg") && !(s->mixture.m_min_kg < s->mixture.m_max_kg))
    return dg_scene_fail(s, "mixture.m_max_kg", "%g must be above mixture.m_min_kg %g",
                         s->mixture.m_max_kg, s->mixture.m_min_kg);
  if (dist == DG_DIST_MASS_GRID && dg_scene_given(s, "mixture.bins") && s->mixture.bins < 2)
    return dg_scene_fail(s, "mixture.bins", "mass_grid needs at least 2 grid points "
                         "(m_min_kg and m_max_kg)");
  if (dist == DG_DIST_SIZE_POWER && dg_scene_given(s, "mixture.sigma_min_m") &&
      dg_scene_given(s, "mixture.sigma_max_m") &&
      !(s->mixture.sigma_min_m < s->mixture.sigma_max_m))
    return dg_scene_fail(s, "mixture.sigma_max_m", "%g must be above mixture.sigma_min_m %g",
                         s->mixture.sigma_max_m, s->mixture.sigma_min_m);
  if (dist >= DG_DIST_SIZE_POWER && dg_scene_given(s, "mixture.kmax"))
    return dg_scene_fail(s, "mixture.kmax", "not used with size bins (mixture.bins, or the "
                         "rows of mixture.list)");
  dg_material_apply_preset(s);
  /* one gas molecule mass per disk model: the MMSN's is mu m_p, a fixed disk's m_g_g_mol */
  if (s->disk.model == 1 && dg_scene_given(s, "disk.m_g_g_mol"))
    return dg_scene_fail(s, "disk.m_g_g_mol", "not used with disk.model = mmsn: its gas "
                         "molecule mass is disk.mu m_p (mu = %g), as in its n_mid and c_s",
                         s->disk.mu);
  if (s->disk.model == 0 && dg_scene_given(s, "disk.mu"))
    return dg_scene_fail(s, "disk.mu", "only for disk.model = mmsn: a fixed disk's gas "
                         "molecule mass is disk.m_g_g_mol");
  if (!s->key_line[key_index("dsmc.transient")]) s->dsmc.transient = 0.5 * s->dsmc.t_end;
  if (s->dsmc.transient >= s->dsmc.t_end)
    return dg_scene_fail(s, "dsmc.transient", "transient %g must be below dsmc.t_end %g",
                         s->dsmc.transient, s->dsmc.t_end);
  if (s->disk.sigma_c_min_m >= s->disk.sigma_c_max_m) {
    /* blame the bound that was given; of two, the one given last (the command line last) */
    int lmin = s->key_line[key_index("disk.sigma_c_min_m")];
    int lmax = s->key_line[key_index("disk.sigma_c_max_m")];
    int max = lmax && (!lmin || lmax < 0 || (lmin > 0 && lmax > lmin));
    if (max)
      return dg_scene_fail(s, "disk.sigma_c_max_m", "%g must be above disk.sigma_c_min_m %g",
                           s->disk.sigma_c_max_m, s->disk.sigma_c_min_m);
    return dg_scene_fail(s, "disk.sigma_c_min_m", "%g must be below disk.sigma_c_max_m %g",
                         s->disk.sigma_c_min_m, s->disk.sigma_c_max_m);
  }
  return DG_OK;
}

/* Keys that a scene needs whatever the command: the mixture and the gas, and the constant
 * of the chosen restitution model. The SI estimator has its own ([disk]). */
int dg_scene_require_theory(const struct dg_scene *s) {
  int st;
  if (s->mixture.distribution != DG_DIST_LIST && (st = dg_scene_require(s, "mixture.kmax")))
    return st;
  if ((st = dg_scene_require(s, "gas.T_g"))) return st;
  if (s->collisions.model == DG_EPS_CONSTANT) return dg_scene_require(s, "collisions.epsilon");
  return dg_scene_require(s, "collisions.akappa");
}

static void resolve_text(struct dg_scene *s) {
  size_t n = 0, cap = sizeof s->resolved;
  const char *last = "";
  for (size_t i = 0; i < NKEYS && n < cap; i++) {
    const struct key *k = &keys[i];
    if (strcmp(k->section, last))
      n += snprintf(s->resolved + n, cap - n, "%s[%s]\n", n ? "\n" : "", last = k->section);
    if (n >= cap) break;
    if (!s->key_line[i] && !k->def) continue; /* no value: not given, no default */
    if (radius_alias(s, k->section, k->name)) continue; /* given as its radius */
    const void *field = (const char *)s + k->offset;
    char v[DG_PATH_MAX];
    switch (k->type) {
    case T_DOUBLE: snprintf(v, sizeof v, "%.17g", *(const double *)field); break;
    case T_INT: snprintf(v, sizeof v, "%d", *(const int *)field); break;
    case T_ULONG: snprintf(v, sizeof v, "%lu", *(const unsigned long *)field); break;
    case T_STRING: snprintf(v, sizeof v, "%s", (const char *)field); break;
    case T_ENUM: snprintf(v, sizeof v, "%s", k->choices[*(const int *)field]); break;
    case T_BOOL: snprintf(v, sizeof v, "%d", *(const int *)field); break;
    }
    n += snprintf(s->resolved + n, cap - n, "%s = %s\n", k->name, v);
  }
}

/* mixture.list as a path from the working folder (relative to the scene's folder unless
 * absolute), and where it was given, so that dg_mixture_create needs only [mixture]. */
static void resolve_list(struct dg_scene *s) {
  struct dg_mixture_params *p = &s->mixture;
  const char *slash = strrchr(s->path, '/');
  if (p->list[0] == '/' || !slash) snprintf(p->list_path, sizeof p->list_path, "%s", p->list);
  else
    snprintf(p->list_path, sizeof p->list_path, "%.*s/%s", (int)(slash - s->path), s->path,
             p->list);
  snprintf(p->list_where, sizeof p->list_where, "%s", dg_scene_where(s, "mixture.list"));
}

int dg_scene_set(struct dg_scene *s, const char *section_dot_key, const char *value) {
  const char *dot = strchr(section_dot_key, '.');
  char section[64], name[64], why[512];
  size_t ls = dot ? (size_t)(dot - section_dot_key) : 0, ln = dot ? strlen(dot + 1) : 0;
  if (!dot) return fail_override(section_dot_key, "expected section.key");
  if (ls >= sizeof section || ln >= sizeof name)
    return fail_override(section_dot_key, "name too long");
  memcpy(section, section_dot_key, ls), section[ls] = 0;
  memcpy(name, dot + 1, ln + 1);
  const struct key *k = find_key(section, name);
  if (!k)
    return fail_override(section_dot_key, "unknown %s",
                         section_known(section) ? "key" : "section");
  if (s->key_line[k - keys] < 0) return fail_override(section_dot_key, "given twice");
  if (set_value(s, k, value, why, sizeof why)) return fail_override(section_dot_key, "%s", why);
  s->key_line[k - keys] = -1;
  return DG_OK;
}

/* Append override o to s->overrides (tab-separated), or refuse an overlong set. */
static int record_override(struct dg_scene *s, const char *o) {
  size_t n = strlen(s->overrides), lo = strlen(o);
  if (n + (n > 0) + lo >= sizeof s->overrides)
    return dg_error_set(DG_EINPUT, "command line: the overrides take more than %zu characters "
                        "in all", sizeof s->overrides - 1);
  if (n) s->overrides[n++] = '\t';
  memcpy(s->overrides + n, o, lo + 1);
  return DG_OK;
}

/* "section.key=value" overrides, as from the command line; again = 1: a key set this way
 * before takes the new value (dg_scene_vary). */
static int set_overrides(struct dg_scene *s, int noverride, char *const *overrides, int again) {
  for (int i = 0; i < noverride; i++) {
    const char *o = overrides[i], *dot = strchr(o, '.'), *eq = strchr(o, '=');
    char key[128];
    if (!dot || !eq || dot > eq)
      return dg_error_set(DG_EINPUT, "command line: '%s': expected section.key=value", o);
    if ((size_t)(eq - o) >= sizeof key)
      return dg_error_set(DG_EINPUT, "command line: '%s': name too long", o);
    memcpy(key, o, eq - o), key[eq - o] = 0;
    int k = again ? key_index(key) : -1;
    if (k >= 0 && s->key_line[k] < 0) s->key_line[k] = 0;
    int st = dg_scene_set(s, key, eq + 1);
    if (st) return st;
    if (!again && (st = record_override(s, o))) return st;
  }
  return DG_OK;
}

int dg_scene_defaults(struct dg_scene *s, const char *path) {
  memset(s, 0, sizeof *s);
  char why[512];
  if (strlen(path) >= sizeof s->path)
    return dg_error_set(DG_EINPUT, "%.64s...: scene path too long", path);
  strcpy(s->path, path);
  for (size_t i = 0; i < NKEYS; i++)
    if (keys[i].def && set_value(s, &keys[i], keys[i].def, why, sizeof why))
      return dg_error_set(DG_EFAIL, "internal: default of %s.%s: %s", keys[i].section,
                          keys[i].name, why);
  return DG_OK;
}

int dg_scene_load(struct dg_scene *s, const char *path, int noverride, char *const *overrides) {
  int st = dg_scene_defaults(s, path);
  if (st) return st;
  st = dg_ini_parse(path, "scene", on_key, s);
  if (!st) st = set_overrides(s, noverride, overrides, 0);
  if (!st) st = check_scene(s);
  if (st) return st;
  resolve_text(s);
  resolve_list(s);
  return DG_OK;
}

int dg_scene_vary(struct dg_scene *s, int noverride, char *const *overrides) {
  int st = set_overrides(s, noverride, overrides, 1);
  if (!st) st = check_scene(s);
  if (!st) resolve_list(s);
  return st;
}

void dg_scene_print_keys(FILE *f, const char *sections) {
  const char *last = "";
  for (size_t i = 0; i < NKEYS; i++) {
    const struct key *k = &keys[i];
    if (sections && !strstr(sections, k->section)) continue;
    if (strcmp(k->section, last)) fprintf(f, "\n  [%s]\n", last = k->section);
    /* a help text that names its own default (dsmc.transient: t_end/2) says it once */
    if (strstr(k->help, "(default:")) fprintf(f, "    %-17s %s\n", k->name, k->help);
    else fprintf(f, "    %-17s %s (default: %s)\n", k->name, k->help, k->def ? k->def : "none");
  }
}
