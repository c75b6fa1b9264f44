/* scene.h: scenes: the parameters of a run, their keys, defaults and checks (scene.c;
 * docs/input.md). Part of the library whose umbrella is dustgas.h. */
#ifndef DG_SCENE_H
#define DG_SCENE_H
#include <stddef.h>
#include <stdio.h>
#include "error.h"
#include "lex.h"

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
#define DG_DRAGS(X)                                                                            \
  X(DG_DRAG_PAPER, "paper") X(DG_DRAG_EPSTEIN_SPECULAR, "epstein_specular")                    \
  X(DG_DRAG_EPSTEIN_DIFFUSE, "epstein_diffuse")
#define DG_D2G_BYS(X) X(DG_D2G_NUMBER, "number") X(DG_D2G_MASS, "mass")
#define DG_DISK_MODELS(X) X(DG_DISK_FIXED, "fixed") X(DG_DISK_MMSN, "mmsn")
enum dg_distribution { DG_DISTRIBUTIONS(DG_ENUM_ID) };
enum dg_list_size { DG_LIST_SIZES(DG_ENUM_ID) };
enum dg_eps_model { DG_EPS_MODELS(DG_ENUM_ID) };
enum dg_visco_form { DG_VISCO_FORMS(DG_ENUM_ID) };
enum dg_thermostat { DG_THERMOSTATS(DG_ENUM_ID) };
enum dg_spacing { DG_SPACINGS(DG_ENUM_ID) };
enum dg_closure { DG_CLOSURES(DG_ENUM_ID) };
enum dg_preset { DG_PRESETS(DG_ENUM_ID) };
enum dg_adhesion { DG_ADHESIONS(DG_ENUM_ID) };
enum dg_drag { DG_DRAGS(DG_ENUM_ID) };             /* disk.drag (si.c: the drag laws) */
enum dg_dust_to_gas_by { DG_D2G_BYS(DG_ENUM_ID) };  /* disk.dust_to_gas_by */
enum dg_disk_model { DG_DISK_MODELS(DG_ENUM_ID) };  /* disk.model */
/* The names of disk.drag and disk.dust_to_gas_by values, index = value (scene.c), for the
 * tables that print them. */
extern const char *const dg_drag_names[], *const dg_d2g_by_names[];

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
  /* not scene keys: called by dg_steady_full and dg_sonine_steady after every Newton
     iteration (NULL: nothing) with progress_user, the iterations done, the residual reached
     and the wall seconds so far */
  void (*progress)(void *progress_user, int iterations, double residual, double wall_s);
  void *progress_user;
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
  /* not scene keys: called by dg_evolve about once a second after the first 2 s of a run
     (NULL: nothing) with progress_user, t reached, t_end, steps taken, wall seconds so far */
  void (*progress)(void *progress_user, double t, double t_end, unsigned long steps,
                   double wall_s);
  void *progress_user;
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
#endif
