/* disk.c: size bins and gas in SI, and their reduced units (disk.h, docs/disk.md). */
#include "disk.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "constants.h"

#include "record.h"
#include "si.h"
#include "sticking.h"

int dg_disk_mode(const struct dg_scene *s) {
  return s->mixture.distribution >= DG_DIST_SIZE_POWER || dg_scene_given(s, "disk.sigma_m");
}

int dg_disk_require(const struct dg_scene *s) {
  /* reduced-unit keys have no meaning here: the gas and the grains come from SI keys */
  static const char *const reduced[] = {"gas.T_g", "gas.gamma01", "gas.gamma01_Tg_power",
                                        "mixture.n1", "mixture.m1", "mixture.sigma1",
                                        "collisions.akappa"};
  for (size_t j = 0; j < sizeof reduced / sizeof *reduced; j++)
    if (dg_scene_given(s, reduced[j]))
      return dg_scene_fail(s, reduced[j], "a reduced-unit key in a disk scene (grain sizes in "
                           "metres): the gas is [disk], the grains [mixture] and [material] "
                           "(docs/disk.md)");
  int st, dist = s->mixture.distribution;
  if (s->disk.model == DG_DISK_FIXED &&
      ((st = dg_scene_require(s, "disk.T_g_K")) || (st = dg_scene_require(s, "disk.n_g_m3"))))
    return st;
  if (dist == DG_DIST_SIZE_POWER) {
    if ((st = dg_scene_require(s, "mixture.sigma_min_m")) ||
        (st = dg_scene_require(s, "mixture.sigma_max_m")) ||
        (st = dg_scene_require(s, "mixture.bins")))
      return st;
    if (dg_scene_given(s, "disk.sigma_m"))
      return dg_scene_fail(s, "disk.sigma_m", "not used with distribution = size_power (the "
                           "sizes are mixture.sigma_min_m .. sigma_max_m)");
  } else if (dist == DG_DIST_SIZE_LIST) {
    if (dg_scene_given(s, "disk.sigma_m"))
      return dg_scene_fail(s, "disk.sigma_m", "not used with distribution = size_list (the "
                           "sizes are in mixture.list)");
  } else if (dist == DG_DIST_MASS_GRID) {
    if ((st = dg_scene_require(s, "mixture.m_min_kg")) ||
        (st = dg_scene_require(s, "mixture.m_max_kg")) ||
        (st = dg_scene_require(s, "mixture.bins")))
      return st;
    if (dg_scene_given(s, "disk.sigma_m"))
      return dg_scene_fail(s, "disk.sigma_m", "not used with distribution = mass_grid (the "
                           "masses are mixture.m_min_kg .. m_max_kg)");
  }
  if (s->collisions.model == DG_EPS_CONSTANT) return dg_scene_require(s, "collisions.epsilon");
  if (!(s->material.A_s > 0))
    return dg_scene_fail(s, "material.A_s", "viscoelastic collisions need A > 0 [s]");
  return DG_OK;
}

void dg_disk_free(struct dg_disk *d) {
  free(d->sigma_m), free(d->m_kg), free(d->n_m3), free(d->sigma_edge_m);
  memset(d, 0, sizeof *d);
}

static int bins_alloc(struct dg_disk *d, int K) {
  d->K = K;
  d->sigma_m = malloc((size_t)K * sizeof(double));
  d->m_kg = malloc((size_t)K * sizeof(double));
  d->n_m3 = malloc((size_t)K * sizeof(double));
  if (!d->sigma_m || !d->m_kg || !d->n_m3)
    return dg_error_set(DG_EFAIL, "out of memory for %d bins", K);
  return DG_OK;
}

static double grain_mass(const struct dg_scene *s, double sigma) {
  return dg_si_grain_mass(s->material.rho_kg_m3, sigma);
}

int dg_kmer_weights(const struct dg_scene *s, int *K, double **w, double *sum_wk) {
  const struct dg_mixture_params *mp = &s->mixture;
  *w = NULL;
  if (mp->distribution == DG_DIST_LIST) {
    struct dg_mixture mx; /* only the densities are used: any gas will do */
    int st = dg_mixture_create(&mx, mp, &(const struct dg_gas_params){.T_g = 1.0});
    if (st) return st;
    if (!(mx.n[0] > 0)) {
      dg_mixture_free(&mx);
      return dg_error_set(DG_EINPUT, "%s: mixture.list: needs n_1 > 0 (k = 1 row)", s->path);
    }
    *K = mx.K;
    if (!(*w = malloc((size_t)*K * sizeof **w))) {
      dg_mixture_free(&mx);
      return dg_error_set(DG_EFAIL, "out of memory");
    }
    for (int j = 0; j < *K; j++) (*w)[j] = mx.n[j] / mx.n[0];
    dg_mixture_free(&mx);
  } else {
    *K = mp->kmax > 0 ? mp->kmax : 1; /* not given: grains of one size, as Sec. IV */
    if (!(*w = malloc((size_t)*K * sizeof **w))) return dg_error_set(DG_EFAIL, "out of memory");
    for (int j = 0; j < *K; j++)
      (*w)[j] = mp->distribution == DG_DIST_FLAT ? 1.0 : pow(j + 1.0, -mp->theta);
  }
  *sum_wk = 0;
  for (int j = 0; j < *K; j++) *sum_wk += (*w)[j] * (j + 1.0);
  return DG_OK;
}

/* k-mers of monomer diameter sigma and material mt: sigma_k = sigma_1 k^(1/3), m_k = k m_1,
 * n_k = n_1 w_k, n_1 from the dust-to-gas ratio (the gas of d already set). */
static void kmer_fill(struct dg_disk *d, const struct dg_scene *s,
                      const struct dg_material_params *mt, double sigma, const double *w,
                      double sum_wk) {
  double m1 = dg_si_grain_mass(mt->rho_kg_m3, sigma);
  double n1 = dg_si_kmer_n1(&s->disk, d->n_g_m3, d->m_g_kg, m1, sum_wk);
  for (int j = 0; j < d->K; j++) {
    double k = j + 1.0;
    d->sigma_m[j] = sigma * cbrt(k);
    d->m_kg[j] = k * m1;
    d->n_m3[j] = n1 * w[j];
  }
}

/* k-mers of disk.sigma_m as `estimate` takes them (w_k of the power, flat or list law). */
static int kmer_bins(struct dg_disk *d, const struct dg_scene *s) {
  int K;
  double *w, sum_wk;
  int st = dg_kmer_weights(s, &K, &w, &sum_wk);
  if (st) return st;
  if (!(st = bins_alloc(d, K))) kmer_fill(d, s, &s->material, s->disk.sigma_m, w, sum_wk);
  free(w);
  return st;
}

/* int over one bin [e, e r] of sigma^(a-1) d sigma, divided by e^a: (r^a - 1)/a, or ln r. */
static double bin_moment(double a, double lnr) {
  return a == 0 ? lnr : expm1(a * lnr) / a;
}

/* size_power: dn/dsigma = A sigma^-q in `bins` logarithmic bins [e_j, e_j r] of [sigma_min,
 * sigma_max]. A bin's grains get its mean mass M_j/N_j (mass over number in the bin), so that
 * the bin keeps both its number and its mass density, and sigma_j is the diameter of that
 * mass. N_j ~ e_j^(1-q) I(1-q), M_j ~ (pi rho/6) e_j^(4-q) I(4-q). Relative abundances;
 * dg_si_normalise scales them. */
static int power_bins(struct dg_disk *d, const struct dg_scene *s) {
  const struct dg_mixture_params *p = &s->mixture;
  int st = bins_alloc(d, p->bins);
  if (st) return st;
  double lnr = log(p->sigma_max_m / p->sigma_min_m) / p->bins, q = p->q;
  double n0 = bin_moment(1 - q, lnr), m0 = bin_moment(4 - q, lnr) / n0;
  if (!(d->sigma_edge_m = malloc(((size_t)p->bins + 1) * sizeof(double))))
    return dg_error_set(DG_EFAIL, "out of memory for %d bins", p->bins);
  for (int j = 0; j < p->bins; j++) d->sigma_edge_m[j] = p->sigma_min_m * exp(j * lnr);
  d->sigma_edge_m[p->bins] = p->sigma_max_m;
  for (int j = 0; j < p->bins; j++) {
    double e = p->sigma_min_m * exp(j * lnr);
    d->m_kg[j] = grain_mass(s, e) * m0;
    d->sigma_m[j] = e * cbrt(m0);
    d->n_m3[j] = exp((1 - q) * (log(e) - log(p->sigma_min_m))); /* relative to bin 1 */
  }
  return DG_OK;
}

/* mass_grid: grains of the masses of a log grid, m_j = m_min (m_max/m_min)^(j/(bins - 1)),
 * j = 0..bins-1 (a coagulation code's mass points), each of the diameter of its mass. Bin j
 * is the log bin around its point, masses m_j r^(-1/2) .. m_j r^(1/2) (r the grid's ratio),
 * and holds n_j ~ sigma_j^(1 - q): dn/dsigma ~ sigma^-q over bins of equal log width (the
 * same law as size_power's N_j). Relative abundances; normalise() scales them. */
static int grid_bins(struct dg_disk *d, const struct dg_scene *s) {
  const struct dg_mixture_params *p = &s->mixture;
  int st = bins_alloc(d, p->bins);
  if (st) return st;
  if (!(d->sigma_edge_m = malloc(((size_t)p->bins + 1) * sizeof(double))))
    return dg_error_set(DG_EFAIL, "out of memory for %d bins", p->bins);
  double lnr = log(p->m_max_kg / p->m_min_kg) / (p->bins - 1), rho6 = M_PI * s->material.rho_kg_m3 / 6;
  for (int j = 0; j < p->bins; j++) {
    d->m_kg[j] = j == p->bins - 1 ? p->m_max_kg : p->m_min_kg * exp(j * lnr);
    d->sigma_m[j] = cbrt(d->m_kg[j] / rho6);
    d->n_m3[j] = exp((1 - p->q) / 3 * j * lnr); /* (sigma_j/sigma_1)^(1 - q), relative */
  }
  for (int j = 0; j <= p->bins; j++)
    d->sigma_edge_m[j] = cbrt(p->m_min_kg * exp((j - 0.5) * lnr) / rho6);
  return DG_OK;
}

/* size_list: "sigma_m n" rows (mixture.list_size: "a_m n" of radii, "m_kg n" of masses), the
 * size strictly increasing, n > 0 (an absolute density in m^-3, or a relative abundance when
 * disk.dust_to_gas is given). The rows' first column is read into sigma_m, converted after. */
static const char *const list_column[] = {"sigma_m", "a_m", "m_kg"};
struct size_list { const char *path; struct dg_disk *d; int cap; const struct dg_scene *s; };

static int size_row(void *user, double sigma, double n, int line) {
  struct size_list *l = user;
  struct dg_disk *d = l->d;
  int u = l->s->mixture.list_size;
  const char *col = list_column[u];
  if (!(sigma > 0))
    return dg_error_set(DG_EINPUT, "%s:%d: mixture.list: %s must be > 0 [%s]", l->path, line,
                        col, u == DG_LIST_MASS ? "kg" : "m");
  if (d->K > 0 && !(sigma > d->sigma_m[d->K - 1]))
    return dg_error_set(DG_EINPUT, "%s:%d: mixture.list: sizes must increase (%s %g "
                        "after %g)", l->path, line, col, sigma, d->sigma_m[d->K - 1]);
  if (!(n > 0))
    return dg_error_set(DG_EINPUT, "%s:%d: mixture.list: n must be > 0 (an empty bin)",
                        l->path, line);
  if (d->K == DG_MAX_SPECIES)
    return dg_error_set(DG_EINPUT, "%s:%d: mixture.list: more than %d bins", l->path, line,
                        DG_MAX_SPECIES);
  if (d->K == l->cap) {
    int nc = l->cap ? 2 * l->cap : 64;
    double *a = realloc(d->sigma_m, nc * sizeof(double)), *b = a ? realloc(d->n_m3, nc * sizeof(double)) : NULL;
    if (a) d->sigma_m = a;
    if (b) d->n_m3 = b;
    if (!a || !b) return dg_error_set(DG_EFAIL, "out of memory reading %s", l->path);
    l->cap = nc;
  }
  d->sigma_m[d->K] = sigma, d->n_m3[d->K] = n;
  d->K++;
  return DG_OK;
}

static int list_bins(struct dg_disk *d, const struct dg_scene *s) {
  const struct dg_mixture_params *p = &s->mixture;
  struct size_list l = {p->list_path, d, 0, s};
  char fields[16];
  snprintf(fields, sizeof fields, "%s n", list_column[p->list_size]);
  int st = dg_list_rows(p->list_path, p->list_where, fields, size_row, &l);
  if (!st && d->K == 0)
    st = dg_error_set(DG_EINPUT, "%s: mixture.list: no bins in the file", p->list_path);
  if (!st && !(d->m_kg = malloc((size_t)d->K * sizeof(double))))
    st = dg_error_set(DG_EFAIL, "out of memory for %d bins", d->K);
  for (int j = 0; !st && j < d->K; j++) {
    if (p->list_size == DG_LIST_MASS) { /* the masses as given, the diameters from them */
      d->m_kg[j] = d->sigma_m[j];
      d->sigma_m[j] = cbrt(6 * d->m_kg[j] / (M_PI * s->material.rho_kg_m3));
      continue;
    }
    if (p->list_size == DG_LIST_RADIUS) d->sigma_m[j] *= 2;
    d->m_kg[j] = grain_mass(s, d->sigma_m[j]);
  }
  return st;
}

/* How the scene gave its sizes, NULL for diameters (dg_disk_record_sizes). */
static const char *sizes_given_as(const struct dg_scene *s) {
  int dist = s->mixture.distribution, u = s->mixture.list_size;
  if (dist == DG_DIST_MASS_GRID || (dist == DG_DIST_SIZE_LIST && u == DG_LIST_MASS)) return "mass";
  if ((dist == DG_DIST_SIZE_LIST && u == DG_LIST_RADIUS) ||
      dg_scene_given(s, "mixture.radius_min_m") || dg_scene_given(s, "disk.radius_m"))
    return "radius";
  return NULL;
}

/* The gas of [disk] (fixed or the MMSN). */
static void disk_gas(struct dg_disk *d, const struct dg_scene *s) {
  d->r_AU = s->disk.model == DG_DISK_MMSN ? s->disk.r_AU : NAN;
  dg_si_gas(&s->disk, &d->T_g_K, &d->n_g_m3, &d->m_g_kg, &d->H_m);
}

/* The dust-to-gas ratios of the bins and the reduced units: the first bin's mass and
 * diameter, k_B T_g, t_u = sigma_1 sqrt(m_1/(k_B T_g)). */
static void disk_units(struct dg_disk *d) {
  double nsum = 0, msum = 0;
  for (int j = 0; j < d->K; j++) nsum += d->n_m3[j], msum += d->n_m3[j] * d->m_kg[j];
  d->dust_to_gas_number = nsum / d->n_g_m3;
  d->dust_to_gas_mass = msum / (d->n_g_m3 * d->m_g_kg);
  d->mass_kg = d->m_kg[0], d->length_m = d->sigma_m[0];
  d->energy_J = DG_K_B * d->T_g_K;
  d->time_s = d->length_m * sqrt(d->mass_kg / d->energy_J);
}

int dg_disk_create(struct dg_disk *d, const struct dg_scene *s) {
  memset(d, 0, sizeof *d);
  d->material = s->material;
  d->sizes_given_as = sizes_given_as(s);
  disk_gas(d, s);
  int dist = s->mixture.distribution, st;
  if (dist == DG_DIST_SIZE_POWER) st = power_bins(d, s);
  else if (dist == DG_DIST_SIZE_LIST) st = list_bins(d, s);
  else if (dist == DG_DIST_MASS_GRID) st = grid_bins(d, s);
  else st = kmer_bins(d, s);
  if (!st && (dist == DG_DIST_SIZE_POWER || dist == DG_DIST_MASS_GRID ||
              (dist == DG_DIST_SIZE_LIST && dg_scene_given(s, "disk.dust_to_gas"))))
    dg_si_normalise(&s->disk, d->n_g_m3, d->m_g_kg, d->K, d->m_kg, d->n_m3);
  for (int j = 0; !st && j < d->K; j++)
    if (!(d->n_m3[j] > 0 && isfinite(d->n_m3[j]) && d->m_kg[j] > 0 && isfinite(d->m_kg[j])))
      st = dg_scene_fail(s, "mixture.distribution", "bin %d (sigma = %g m) gets n = %g m^-3, "
                         "m = %g kg: an empty or unrepresentable bin (narrow the sizes or "
                         "change mixture.q)", j + 1, d->sigma_m[j], d->n_m3[j], d->m_kg[j]);
  if (st) {
    dg_disk_free(d);
    return st;
  }
  disk_units(d);
  return DG_OK;
}

int dg_disk_kmers(struct dg_disk *d, const struct dg_scene *s,
                  const struct dg_material_params *mt, double sigma, int K, const double *w,
                  double sum_wk) {
  int st;
  if (!d->sigma_m && (st = bins_alloc(d, K))) {
    dg_disk_free(d);
    return st;
  }
  d->material = *mt;
  d->sizes_given_as = sizes_given_as(s);
  disk_gas(d, s);
  kmer_fill(d, s, mt, sigma, w, sum_wk);
  disk_units(d);
  return DG_OK;
}

void dg_disk_reduce(const struct dg_disk *d, const struct dg_scene *s, struct dg_mixture *mx,
                    struct dg_restitution *r) {
  int kmer = s->mixture.distribution < DG_DIST_SIZE_POWER;
  double l = d->length_m;
  if (kmer) dg_mixture_kmer_shape(mx); /* x = k, c = k^(1/3), p = k^(10/3) */
  for (int j = 0; j < d->K; j++) {
    if (!kmer) {
      mx->x[j] = d->m_kg[j] / d->mass_kg, mx->c[j] = d->sigma_m[j] / d->length_m;
      mx->p[j] = pow(mx->x[j], 4) / (mx->c[j] * mx->c[j]);
    }
    mx->m[j] = mx->x[j], mx->sigma[j] = mx->c[j];
    mx->n[j] = d->n_m3[j] * l * l * l;
    mx->gamma[j] = dg_si_gamma0(s->disk.drag, d->n_g_m3, d->m_g_kg, d->sigma_m[j],
                                d->m_kg[j]) * sqrt(d->energy_J) * d->time_s;
  }
  mx->T_g = 1.0;
  dg_si_set_akappa(r, &d->material, d->length_m, d->mass_kg, d->length_m / d->time_s);
}

int dg_disk_mixture(const struct dg_disk *d, const struct dg_scene *s, struct dg_mixture *mx,
                    struct dg_restitution *r) {
  int st = dg_mixture_alloc(mx, d->K);
  if (st) return st;
  if ((st = dg_restitution_create(r, &s->collisions))) {
    dg_mixture_free(mx);
    return st;
  }
  dg_disk_reduce(d, s, mx, r);
  return DG_OK;
}

void dg_disk_scene(const struct dg_scene *s, const struct dg_disk *d, struct dg_scene *r) {
  *r = *s;
  double t = d->time_s;
  r->gas.T_g = 1, r->gas.gamma01 = 0, r->gas.gamma01_Tg_power = 0;
  r->evolve.t_end = s->evolve.t_end / t;
  r->evolve.stop_tol = s->evolve.stop_tol * t; /* a rate: 1/s */
  r->evolve.T0 = dg_scene_given(s, "evolve.T0") ? s->evolve.T0 / d->T_g_K : 1;
  r->dsmc.t_end = s->dsmc.t_end / t;
  r->dsmc.transient = s->dsmc.transient / t;
  r->dsmc.T0 = dg_scene_given(s, "dsmc.T0") ? s->dsmc.T0 / d->T_g_K : 1;
}

/* Every SI record says that its sigma columns are diameters, and how the scene gave the sizes
 * when not as diameters (radii or masses: docs/disk.md). */
static void record_sizes(struct dg_record *rec, const char *as) {
  dg_record_text(rec, "size_convention", "diameter");
  if (as) dg_record_text(rec, "sizes_given_as", as);
}

void dg_disk_record_units(struct dg_record *rec, const struct dg_disk *d,
                          const struct dg_restitution *r) {
  dg_record_num(rec, "time_unit_s", d->time_s);
  dg_record_num(rec, "temperature_unit_K", d->T_g_K);
  dg_record_num(rec, "mass_unit_kg", d->mass_kg);
  dg_record_num(rec, "length_unit_m", d->length_m);
  dg_record_num(rec, "T_g_K", d->T_g_K);
  dg_record_num(rec, "n_g_m3", d->n_g_m3);
  if (isfinite(d->r_AU)) dg_record_num(rec, "r_AU", d->r_AU);
  dg_record_num(rec, "dust_to_gas_mass", d->dust_to_gas_mass);
  dg_record_num(rec, "dust_to_gas_number", d->dust_to_gas_number);
  dg_record_text(rec, "preset", dg_preset_name[d->material.preset]);
  dg_record_text(rec, "adhesion", dg_adhesion_name[d->material.adhesion]);
  dg_record_num(rec, "W_ad_scale", d->material.W_ad_scale);
  if (r->varies) dg_record_num(rec, "akappa_11", r->akappa);
  record_sizes(rec, d->sizes_given_as);
}

void dg_disk_record_sizes(struct dg_record *rec, const struct dg_scene *s) {
  record_sizes(rec, sizes_given_as(s));
}
