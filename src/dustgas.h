/* dustgas.h: the public API of dustgas, a toolkit for size-polydisperse dust in a
 * molecular gas (Osinsky, Bodrova, Brilliantov, "Size-polydisperse dust in molecular gas:
 * Energy equipartition versus non-equipartition"; equation labels below are the paper's).
 *
 * Units. The kinetic theory and the DSMC work in reduced units: k_B = 1, masses in units of
 * the scene's m1, lengths in units of sigma1, temperatures in units chosen by the user (T_g is
 * given in them). Disk scenes and the SI estimator convert to these units before calling the
 * theory (dg_disk_reduce, disk.h; the SI physics is si.h).
 *
 * Errors. Functions return a DG_* status (0 = success). A failing function stores a message
 * with dg_error_set(); the command line prints dg_error_message() and exits with the status:
 * DG_EINPUT (2) bad input, DG_EFAIL (1) a run that failed. Nothing in the library calls exit().
 * GSL's error handler is off from the start of any program linked with the library (error.c):
 * GSL's failures come back as status codes, which the library turns into messages.
 *
 * Verbs. dg_X_create(struct dg_X *x, ...) fills a struct the caller holds, dg_X_new(struct
 * dg_X **x, ...) allocates one; dg_X_free releases either. dg_X_open / dg_X_close: files.
 */
#ifndef DUSTGAS_H
#define DUSTGAS_H

#include <stddef.h>
#include <stdio.h>

/* ---- status codes and the one error path ---------------------------------------------- */
enum { DG_OK = 0, DG_EFAIL = 1, DG_EINPUT = 2 };

/* Record a printf-style message for the current failure and return `status`, so that a
 * caller writes `return dg_error_set(DG_EINPUT, "%s:%d: %s: %s", ...)`. The message is kept in
 * a thread-local buffer until the next call. */
int dg_error_set(int status, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
const char *dg_error_message(void);

/* The program version: the commit (`git describe --always`), "-dirty" when the sources
 * (src/, Makefile) differ from it, and "sources N", a checksum of the sources (Makefile). */
extern const char dg_version[];

/* Seconds on a monotonic clock from an arbitrary origin (wall.c): differences of two calls
 * time a run (progress reports, the wall_s columns). */
double dg_wall_seconds(void);

/* ---- text inputs (lex.c; the grammar is docs/input.md) ---------------------------------- */
#define DG_LINE_MAX 1048576  /* characters in a line of a scene, manifest or list file */
/* Open a file for reading (a directory is refused); NULL with the
 * message "path: ..." set. `what` names the file's role in messages ("scene"). */
FILE *dg_text_open(const char *path, const char *what);
/* Read line `lineno` of any length up to DG_LINE_MAX into *buf (malloc'd, grown as needed,
 * free it after), without its newline or a CR before it. *eof = 1 at the end of the file.
 * DG_EINPUT "path:line: ..." for an over-long line or a control byte (NUL included). */
int dg_text_line(FILE *f, const char *path, int lineno, char **buf, size_t *cap, int *eof);
/* The INI layout shared by scenes and manifests: [section] headers, key = value lines,
 * comments from ';' or '#' at the start of a line or after a blank, a UTF-8 BOM allowed.
 * Calls fn for each section header (name and value NULL) and each key (name and value
 * trimmed); stops at fn's first nonzero status, which
 * it returns. Layout errors are DG_EINPUT "path:line: reason". */
typedef int (*dg_ini_handler)(void *user, const char *section, char *name, char *value,
                              int line);
int dg_ini_parse(const char *path, const char *what, dg_ini_handler fn, void *user);
/* The number grammar: optional sign, decimal digits with an optional fraction and exponent,
 * blanks around; no hex, inf or nan. A value beyond a double's range or one that underflows to
 * zero is refused (subnormals are kept). 0, or -1 with the reason in why. */
int dg_number_parse(const char *text, double *v, char *why, size_t nwhy);

/* ---- scene ------------------------------------------------------------------------------ */
#define DG_PATH_MAX 1024
#define DG_MAX_SPECIES 100000
#define DG_MAX_RADII 256     /* radii of one radial profile (disk.radii_AU) */
#define DG_MAX_JACOBIAN_BYTES 4e9  /* dense K x K Jacobians above this are refused */
#define DG_OVERRIDES_MAX 16384      /* characters of a scene's overrides in all, NUL included */

/* The values of each enum-valued key and their names in a scene, one list X(id, name) each:
 * the enum is made of its ids (DG_ENUM_ID), scene.c's table of names (and any other) of its
 * names (DG_ENUM_NAME), so that a value and its name cannot drift apart. */
#define DG_ENUM_ID(id, name) id,
#define DG_ENUM_NAME(id, name) name,
#define DG_DISTRIBUTIONS(X)                                                                    \
  X(DG_DIST_POWER, "power") X(DG_DIST_FLAT, "flat") X(DG_DIST_LIST, "list")                   \
  X(DG_DIST_SIZE_POWER, "size_power") X(DG_DIST_SIZE_LIST, "size_list")                       \
  X(DG_DIST_MASS_GRID, "mass_grid")
#define DG_LIST_SIZES(X) \
  X(DG_LIST_DIAMETER, "diameter") X(DG_LIST_RADIUS, "radius") X(DG_LIST_MASS, "mass")
#define DG_EPS_MODELS(X) X(DG_EPS_CONSTANT, "constant") X(DG_EPS_VISCOELASTIC, "viscoelastic")
#define DG_VISCO_FORMS(X) X(DG_VISCO_SERIES, "series") X(DG_VISCO_EXACT, "exact")
#define DG_THERMOSTATS(X) \
  X(DG_THERMO_EXACT, "exact") X(DG_THERMO_PAPER, "paper") X(DG_THERMO_GAUSSIAN, "gaussian")
#define DG_SPACINGS(X) X(DG_SPACING_LINEAR, "linear") X(DG_SPACING_LOG, "log")
#define DG_CLOSURES(X) X(DG_CLOSURE_MAXWELL, "maxwell") X(DG_CLOSURE_SONINE, "sonine")
#define DG_PRESETS(X) \
  X(DG_PRESET_PAPER, "paper") X(DG_PRESET_SILICA, "silica") X(DG_PRESET_WATER_ICE, "water_ice")
#define DG_ADHESIONS(X)                                                                        \
  X(DG_ADH_PAPER, "paper") X(DG_ADH_CHOKSHI, "chokshi") X(DG_ADH_THORNTON_NING, "thornton_ning")
enum dg_distribution { DG_DISTRIBUTIONS(DG_ENUM_ID) };
enum dg_list_size { DG_LIST_SIZES(DG_ENUM_ID) };
enum dg_eps_model { DG_EPS_MODELS(DG_ENUM_ID) };
enum dg_visco_form { DG_VISCO_FORMS(DG_ENUM_ID) };
enum dg_thermostat { DG_THERMOSTATS(DG_ENUM_ID) };
enum dg_spacing { DG_SPACINGS(DG_ENUM_ID) };
enum dg_closure { DG_CLOSURES(DG_ENUM_ID) };
enum dg_preset { DG_PRESETS(DG_ENUM_ID) };
enum dg_adhesion { DG_ADHESIONS(DG_ENUM_ID) };

/* What a run computes: [output] keys. Nothing that is not asked for is computed. */
struct dg_output_params {
  int cubic;             /* steady: solve the cubic, Eq. x (default 1) */
  int single;            /* steady: solve the single equation EqT1 (default 1) */
  int full;              /* steady: solve the full K-species system, Eq. Tsteady (default 1) */
  char species[256];     /* species in tables: "all" or a list of k and ranges "1-10,20" */
  int a2;                /* dsmc: write the Sonine coefficient a2 per species (default 1) */
  int pair_counts;       /* dsmc: write collision counts by species pair (default 0) */
  int pairs;             /* disk units: the sticking matrix as long-form rows (default 0) */
};

/* [mixture] k-mers: species k = 1..K, m_k = k m1, sigma_k = sigma1 k^(1/3) (power, flat,
 * list). Size bins in SI (size_power, size_list; disk.h): grains of any diameter and mass. */
struct dg_mixture_params {
  int distribution;      /* power (n_k = n1 k^-theta), flat (n_k = n1, k <= kmax), list;
                            size_power (dn/dsigma ~ sigma^-q in bins), size_list (file) */
  double theta;          /* power-law exponent (default 3) */
  int kmax;              /* largest species K (required unless distribution = list) */
  double n1;             /* number density of monomers, reduced units (default 1) */
  double m1;             /* monomer mass (default 1) */
  double sigma1;         /* monomer diameter (default 1) */
  char list[DG_PATH_MAX];/* list: file of "k n_k" rows; size_list: "sigma_m n" rows
                            (path relative to the scene) */
  double sigma_min_m, sigma_max_m; /* size_power: range of grain diameters [m] */
  double radius_min_m, radius_max_m; /* size_power: the same as radii (sigma = 2 radius) */
  int bins;              /* size_power: logarithmic bins of diameter; mass_grid: points */
  double q;              /* size_power, mass_grid: dn/dsigma ~ sigma^-q (MRN: 3.5) */
  double m_min_kg, m_max_kg; /* mass_grid: first and last grain mass of the log grid [kg] */
  int list_size;         /* size_list: first column diameter, radius or mass (dg_list_size) */
  /* Not keys: filled by dg_scene_load for a list, so that the mixture needs no scene. */
  char list_path[2 * DG_PATH_MAX]; /* mixture.list as a path from the working folder */
  char list_where[DG_PATH_MAX + 128]; /* "file:line: mixture.list", for messages */
};

/* [collisions] */
struct dg_collision_params {
  int model;             /* constant | viscoelastic */
  double epsilon;        /* constant restitution coefficient, in (0,1] (model = constant) */
  double akappa;         /* A kappa^(2/5) of the monomer pair, reduced units (viscoelastic);
                            kappa_ki per Eq. kappa corrected as in docs/corrections.md §2 */
  int visco;             /* series (Eq. epsx, 20 terms) | exact (contact ODE, tabulated) */
};

/* [gas] gamma_0k = gamma01 (sigma_k/sigma1)^2 m1/m_k, gamma_k = gamma_0k sqrt(T_g). */
struct dg_gas_params {
  double T_g;            /* gas temperature, reduced units (required) */
  double gamma01;        /* drag coefficient of monomers before the T_g factor (default 0.5) */
  double gamma01_Tg_power; /* gamma01 is multiplied by T_g^p: p = -1.5 gives the paper's
                              Fig. 1 choice gamma01 = T_g^(-3/2)/2 (default 0) */
};

/* [steady] Newton solver of the full system. */
struct dg_steady_params {
  double tol;            /* relative residual to reach (default 1e-12) */
  int max_iter;          /* Newton iterations at most (default 100) */
  /* not a scene key: called by dg_steady_full after every Newton iteration (NULL: nothing);
     iterations done, residual reached, wall seconds so far */
  void (*progress)(int iterations, double residual, double wall_s);
};

/* [theory] The closure of the kinetic theory. */
struct dg_theory_params {
  int closure;           /* maxwell (the paper) | sonine (T_k and a2_k, constant eps) */
};

/* [evolve] Transient of Eq. sys with GSL odeiv2. */
struct dg_evolve_params {
  char stepper[16];      /* auto | rk8pd rkf45 rkck rk4 msadams | rk2imp rk4imp bsimp msbdf
                            (implicit); auto: rk8pd, or msbdf when the start is stiff */
  double T0;             /* initial temperature of every species (default 1) */
  double t_end;          /* end time, reduced units (default 100) */
  int samples;           /* output times (default 101) */
  int spacing;           /* linear | log (log: t = 0, then t_end 10^(-6 (1 - i/(samples-1)))) */
  double rtol, atol;     /* error control (defaults 1e-10, 0) */
  double stop_tol;       /* stop when max_k |dT_k/dt|/T_k < stop_tol (default 0: never) */
  int max_steps;         /* step budget; exceeded = too slow or unstable (default 1000000) */
  int sonine;            /* not a scene key: 1 to integrate the Sonine system (theory.closure,
                            constant eps): y = (T_k, a2_k) */
  /* not a scene key: called by dg_evolve about once a second after the first 2 s of a run
     (NULL: nothing); t reached, t_end, steps taken, wall seconds so far */
  void (*progress)(double t, double t_end, unsigned long steps, double wall_s);
};

/* [dsmc] Direct Simulation Monte Carlo (dsmc.h). A paper or gaussian thermostat whose step
 * dt has gamma_1 dt above DG_THERMO_GDT_MAX is warned about (report/REPORT.md: the bias of
 * T_k grows with gamma_1 dt). */
#define DG_THERMO_GDT_MAX 0.1
struct dg_dsmc_params {
  double N1;             /* monomers; N_k = floor(N1 n_k / n1) (required for dsmc) */
  double t_end;          /* simulated time, reduced units (default 10) */
  double transient;      /* averages are taken for t > transient (default t_end/2) */
  int samples;           /* sample times (default 101) */
  int thermostat;        /* exact | paper | gaussian (default exact) */
  double h;              /* paper/gaussian: thermostat step = time of N h collisions (0.1) */
  unsigned long seed;    /* random seed (default 1) */
  int threads;           /* worker threads (default 2) */
  double T0;             /* initial temperature (default 1; disk units: K, default T_g) */
  double min_grains;     /* disk units: bins with fewer grains are left out (default 100) */
  double max_updates;    /* refuse a run estimated above this many grain updates (1e11) */
};

/* [disk] and [material]: disk scenes (disk.h) and the SI estimator (astro.h), SI physics si.h. */
struct dg_disk_params {
  double T_g_K;          /* gas temperature [K] */
  double n_g_m3;         /* gas number density [m^-3] */
  double m_g_g_mol;      /* gas molecule molar mass [g/mol] (default 40, as the paper) */
  double dust_to_gas;    /* n_1/n_g (dust_to_gas_by = number) or dust/gas mass ratio (mass) */
  int dust_to_gas_by;    /* number | mass */
  int drag;              /* paper | epstein_specular | epstein_diffuse */
  double sigma_m;        /* diameter of the smallest grains [m] */
  double radius_m;       /* the same as a radius (sigma_m = 2 radius_m) */
  double sigma_c_min_m, sigma_c_max_m; /* range searched for the critical diameter [m] */
  double pair_sigma2_m;  /* second grain diameter for an extra W_ad pair [m] (0 = none) */
  int model;             /* fixed (T_g_K, n_g_m3 as given) | mmsn (both from r_AU) */
  double r_AU;           /* mmsn: distance from the Sun [AU] (default 1) */
  char radii_AU[4096];   /* mmsn, steady: a radial profile, "1, 2.5, 5" (default: none) */
  int nradii;            /* not a key: the radii of radii_AU, increasing, in radii[] */
  double radii[DG_MAX_RADII];
  double mu;             /* mmsn: mean molecular weight for c_s and n_mid (default 2.34) */
};
struct dg_material_params {
  double rho_kg_m3;      /* material density [kg/m^3] */
  double Y_Pa;           /* Young's modulus [Pa] */
  double nu;             /* Poisson ratio */
  double chi_J_m2;       /* surface tension [J/m^2] */
  double A_s;            /* viscous constant A [s] (collisions.model = viscoelastic) */
  int preset;            /* dg_preset: the values of the keys above that are not given */
  int adhesion;          /* dg_adhesion: the threshold energy of sticking (sticking.h) */
  double W_ad_scale;     /* a plain factor on that energy (default 1) */
};
struct dg_scene;
/* Give the [material] keys that the scene did not give the values of its preset
 * (sticking.c, docs/estimate.md); called once by dg_scene_load. */
void dg_material_apply_preset(struct dg_scene *s);

/* One scene: every section, resolved (file, then command-line overrides, then defaults). */
struct dg_scene {
  char path[DG_PATH_MAX];        /* the scene file */
  struct dg_mixture_params mixture;
  struct dg_collision_params collisions;
  struct dg_gas_params gas;
  struct dg_output_params output;
  struct dg_theory_params theory;
  struct dg_steady_params steady;
  struct dg_evolve_params evolve;
  struct dg_dsmc_params dsmc;
  struct dg_disk_params disk;
  struct dg_material_params material;
  char resolved[16384];          /* the resolved scene as INI text, for output metadata */
  char overrides[DG_OVERRIDES_MAX]; /* the overrides dg_scene_load applied, as given
                                    ("section.key=value", tab-separated; "" for none) */
  int key_line[192];             /* where each key of the table got its value: > 0 the file
                                    line, -1 the command line, 0 the default */
};

/* Fail with "file:line: section.key: required by this command" unless the key was given. */
int dg_scene_require_theory(const struct dg_scene *s); /* kmax, T_g, epsilon or akappa */
int dg_scene_require(const struct dg_scene *s, const char *section_dot_key);
/* Was the key given (file or command line), not left at its default? */
int dg_scene_given(const struct dg_scene *s, const char *section_dot_key);
/* The first key of [section] that was given, as "section.key", or NULL. */
const char *dg_scene_given_in(const struct dg_scene *s, const char *section);
/* "file:line: section.key" (or "file: section.key" / "command line: ...") for messages. */
const char *dg_scene_where(const struct dg_scene *s, const char *section_dot_key);
/* Fail with "<where the key is>: reason" (DG_EINPUT), remembering the key and the reason. */
int dg_scene_fail(const struct dg_scene *s, const char *section_dot_key, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
/* The key and reason of the current error when it is a scene error about one key (from
 * dg_scene_load, dg_scene_set, dg_scene_require*, dg_scene_fail), else NULL. */
const char *dg_scene_failed_key(const char **reason);
/* A refusal (DG_EINPUT) that names no scene key, from code that has no scene, blamed on the
 * key that caused it: "file:line: key: message"; any other status is returned as it is. */
int dg_scene_blame(const struct dg_scene *s, const char *section_dot_key, int st);
/* Set one key from text, as the override section.key=value does; DG_EINPUT "command line:
 * section.key: reason" for an unknown key or a bad value (dg_scene_failed_key names it). */
int dg_scene_set(struct dg_scene *s, const char *section_dot_key, const char *value);

/* Read `path`, apply `noverride` overrides "section.key=value" (kept as given in
 * s->overrides, for the tables' preamble), fill defaults and validate.
 * On bad input returns DG_EINPUT with a message "file:line: section.key: reason". */
int dg_scene_load(struct dg_scene *s, const char *path, int noverride, char *const *overrides);
/* Every key at its default, nothing read: a scene to set keys on with dg_scene_vary (the
 * sweep's checks of a manifest's values); `path` names it in messages and anchors relative
 * list paths. */
int dg_scene_defaults(struct dg_scene *s, const char *path);
/* Set keys of a loaded scene again ("section.key=value" overrides; a key set so before takes
 * the new value) and redo dg_scene_load's cross-key checks, not its resolved text nor
 * s->overrides: a sweep checks its points against one base scene this way. */
int dg_scene_vary(struct dg_scene *s, int noverride, char *const *overrides);
/* Print every known key with its default and meaning (for --help). */
void dg_scene_print_keys(FILE *f, const char *sections);
/* Is species k selected by output.species? */
int dg_scene_species_selected(const struct dg_scene *s, int k);
/* DG_EINPUT "where: output.species: ... selects no species" unless it selects one of 1..K. */
int dg_scene_species_check(const struct dg_scene *s, int K);

/* ---- mixture ---------------------------------------------------------------------------- */
/* Species arrays, index 0..K-1 for k = 1..K. For k-mers m[j] = k m1 with k = j+1; for size
 * bins (disk.h) any masses and diameters, in units of the first bin's. */
struct dg_mixture {
  int K;                 /* number of species */
  double *n;             /* number densities n_k */
  double *m;             /* masses m_k (k-mers: k m1) */
  double *sigma;         /* diameters sigma_k (k-mers: sigma1 k^(1/3)) */
  double *gamma;         /* drag rates gamma_k = gamma_0k sqrt(T_g) */
  /* Shape of species k against species 1, for the pair constant of Eq. kappa: x = m_k/m_1,
   * c = sigma_k/sigma_1, p = x^4/c^2 (k-mers: k, k^(1/3), k^(10/3) = pow(c, 10)). */
  double *x, *c, *p;
  double T_g;            /* gas temperature */
};
/* The species of [mixture] in the gas of [gas] (T_g and the drag; list files are read from
 * p->list_path). */
int dg_mixture_create(struct dg_mixture *mx, const struct dg_mixture_params *p,
                      const struct dg_gas_params *g);
/* K species with every array allocated (n, m, sigma, gamma, x, c, p; contents unset). */
int dg_mixture_alloc(struct dg_mixture *mx, int K);
void dg_mixture_free(struct dg_mixture *mx);
/* The pair constant of Eq. kappa (docs/corrections.md §2): kappa_ki/kappa_11 = G^(1/4) with
 * G = (x_k + x_i)^4 / (4 p_k p_i (c_k + c_i)^2), species indices a = k-1, b = i-1. */
static inline double dg_mixture_pair_G(const struct dg_mixture *mx, int a, int b) {
  double u = (mx->x[a] + mx->x[b]) * (mx->x[a] + mx->x[b]), cs = mx->c[a] + mx->c[b];
  return u * u / (4 * mx->p[a] * mx->p[b] * cs * cs);
}

/* ---- restitution (restitution.c) ------------------------------------------------------- */
/* eps depends on the impact through s = (A kappa_ki^(2/5))^(1/2) |v_n|^(1/10) (Eq. epsx). A
 * restitution model also gives the collision-rate-weighted thermal moments used by the
 * cooling rates: F_p(q) = int_0^inf y e^-y (1 + eps(q y^(1/20)))^p dy, p = 1, 2, where
 * q = (A kappa_ki^(2/5))^(1/2) (2 s2)^(1/20) and s2 = T_k/m_k + T_i/m_i, with dF_p/dq. */
struct dg_restitution {
  const char *name;
  double epsilon;        /* constant model only */
  double akappa;         /* viscoelastic: A kappa^(2/5) of the monomer pair (0 for constant);
                            may be reset between calls (it does not enter the exact table) */
  double s_valid;        /* eps(s) holds for s <= s_valid (series: DG_SERIES_S_VALID; else inf) */
  int varies;            /* 1 when eps depends on s (viscoelastic), 0 for constant */
  double (*eps)(const struct dg_restitution *r, double s);
  void (*moments)(const struct dg_restitution *r, double q, double F[2], double dF[2]);
  void *table;           /* exact model: the tabulated eps(s) */
};
int dg_restitution_create(struct dg_restitution *r, const struct dg_collision_params *p);
void dg_restitution_free(struct dg_restitution *r);
double dg_eps_series(double s);          /* Eq. epsx, 20 terms, docs/corrections.md §10 */
int dg_eps_contact(double s, double *eps);/* integrate the contact ODE once (docs/corrections.md §10) */
extern const double dg_h[21];            /* h_0..h_20 (h_0 = 1 unused) */
#define DG_SERIES_S_VALID 0.7            /* series error 1.5e-6 here; beyond it, invalid */
/* eps(s) held to [0, 1], for a collision: the 20-term series leaves [0, 1] far beyond its
 * range (s > 1.117, docs/corrections.md §10). */
static inline double dg_restitution_eps_clamped(const struct dg_restitution *r, double s) {
  double eps = r->eps(r, s);
  return eps < 0 ? 0 : eps > 1 ? 1 : eps;
}
/* The moments of a constant model, F_1 = 1 + eps and F_2 = (1 + eps)^2 (what r->moments gives
 * at every q), for the loops that skip the call when !r->varies. */
static inline void dg_restitution_constant_F(const struct dg_restitution *r, double F[2]) {
  F[0] = 1 + r->epsilon, F[1] = F[0] * F[0];
}
/* Elastic grains, which do not cool: eps = 1, or viscoelastic with akappa = 0. */
static inline int dg_restitution_elastic(const struct dg_restitution *r) {
  return r->varies ? r->akappa == 0 : r->epsilon == 1;
}
/* A kappa_ki^(2/5) = akappa (kappa_ki/kappa_11)^(2/5) = akappa G^(1/10) for species indices
 * a, b of the mixture (Eq. kappa corrected, docs/corrections.md §2). */
double dg_akappa_pair(const struct dg_mixture *mx, double akappa, int a, int b);
/* s of Eq. epsx at the thermal normal speed sqrt(4 T1/m1) of a monomer pair (mass m1) at
 * temperature T1 (reduced units): the largest s of a mixture at T1, checked against
 * r->s_valid by the estimator and the theory engines. */
double dg_restitution_s_thermal(const struct dg_restitution *r, double T1, double m1);

/* ---- cooling rates (cooling.c) ---------------------------------------------------------- */
/* Q_ki = T_k xi_ki, the rate at which collisions with species i lower T_k, at arbitrary T_k,
 * T_i (Eqs. xikconst, xikvisc). dQ[0] = dQ/dT_k, dQ[1] = dQ/dT_i (for i == k the two add). */
double dg_cooling_Q(const struct dg_mixture *mx, const struct dg_restitution *r, int k, int i,
                    double Tk, double Ti, double dQ[2]);

/* ---- steady states (steady.c) ----------------------------------------------------------- */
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

/* ---- transient (kinetics.c) ------------------------------------------------------------- */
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

/* ---- the Sonine closure (sonine.c, constant eps) ------------------------------------------ */
/* The polynomials of the half pair k <- i at beta = (1 + eps) m_i/(m_k + m_i) and
 * r = (T_k/m_k)/(T_k/m_k + T_i/m_i): P[0..2] = P_0, P_k, P_i and E[0..2] = E_0, E_k, E_i
 * (docs/theory.md, "The Sonine closure"), with their derivatives in r. */
void dg_sonine_coefficients(double beta, double r, double P[3], double E[3], double dP[3],
                            double dE[3]);
/* y = (T_1..T_K, a2_1..a2_K): f = dy/dt, and with J (2K x 2K, row-major) df_a/dy_b. */
void dg_sonine_rhs(const struct dg_mixture *mx, double eps, const double *y, double *f,
                   double *J);
/* The steady state: on entry y[0..K-1] holds a start (the Maxwellian T_k); on return y holds
 * (T_k, a2_k). */
int dg_sonine_steady(const struct dg_mixture *mx, double eps, const struct dg_steady_params *p,
                     double *y, int *iterations, double *residual);

/* ---- output (output.c) ------------------------------------------------------------------ */
/* Atomic files: dg_atomic_open writes to "path.tmp.PID"; dg_atomic_commit renames it onto
 * path; dg_atomic_abort removes it. */
struct dg_atomic { char path[DG_PATH_MAX], tmp[DG_PATH_MAX + 32]; FILE *f; };
int dg_atomic_open(struct dg_atomic *a, const char *path);
/* Can `path` be written (its temporary created beside it, not a directory)? Checked before a
 * run computes anything; DG_EINPUT "path: ..." if not. */
int dg_output_check(const char *path);
int dg_atomic_commit(struct dg_atomic *a);
void dg_atomic_abort(struct dg_atomic *a);
/* Scalar lines of the TSV contract: "# name = value". */
void dg_tsv_scalar(FILE *f, const char *name, double v);
void dg_tsv_scalar_str(FILE *f, const char *name, const char *v);
/* Header lines every table starts with: program, version, command, scene path and the
 * scene's command-line overrides ("none", or s->overrides). */
void dg_tsv_preamble(FILE *f, const char *command, const struct dg_scene *s);

/* HDF5 output, H5MD-style: observables/<name>/{time,value} with value[t][j] for the selected
 * columns (species numbers k in observables/<name>/species). The file is written under a
 * temporary name and renamed by dg_h5_close(h, 1); dg_h5_close(h, 0) removes it. The root
 * carries attributes program, version, command, scene (the resolved INI text). */
struct dg_h5;
int dg_h5_open(struct dg_h5 **h, const char *path, const char *command, const struct dg_scene *s);
int dg_h5_attr_double(struct dg_h5 *h, const char *name, double v);
int dg_h5_attr_string(struct dg_h5 *h, const char *name, const char *v);
/* si_units: NULL for reduced units, else the units of time and of the values ({"s", "K"}). */
int dg_h5_observable(struct dg_h5 *h, const char *name, int nt, const double *time, int ncol,
                     const int *species, const double *value, const char *const *si_units);
int dg_h5_close(struct dg_h5 *h, int commit);
/* A file with only the program and version attributes (dg_h5_open adds command and scene),
 * and 1-D datasets at `path` ("columns/T_g_K"; groups are created as needed). */
int dg_h5_open_bare(struct dg_h5 **h, const char *path);
int dg_h5_column_double(struct dg_h5 *h, const char *path, long n, const double *v);
int dg_h5_column_string(struct dg_h5 *h, const char *path, long n, char *const *v);
/* A rows x cols dataset v[r * cols + c] at `path`, with `units` (NULL: from the name's
 * suffix, as a column's). */
int dg_h5_matrix_double(struct dg_h5 *h, const char *path, long rows, long cols,
                        const double *v, const char *units);
/* Datasets of rank 1..3 (dims[0] slowest) of doubles (units NULL: from the name's suffix)
 * or of ints; an int root attribute. */
int dg_h5_array_double(struct dg_h5 *h, const char *path, int rank, const long *dims,
                       const double *v, const char *units);
int dg_h5_array_int(struct dg_h5 *h, const char *path, int rank, const long *dims,
                    const int *v, const char *units);
int dg_h5_attr_int(struct dg_h5 *h, const char *name, int v);
/* Dimension scales (HDF5 high-level H5DS): make the dataset at `path` a scale named `name`;
 * attach the scale at `scale` to dimension `dim` of the dataset at `path`. */
int dg_h5_scale(struct dg_h5 *h, const char *path, const char *name);
int dg_h5_attach(struct dg_h5 *h, const char *path, int dim, const char *scale);

#endif
