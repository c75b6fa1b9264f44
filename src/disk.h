/* disk.h: grains and gas in SI for the theory and DSMC solvers (disk units; docs/disk.md).
 *
 * A scene is in disk units when it gives grain sizes in metres: mixture.distribution =
 * size_power or size_list, or disk.sigma_m with a k-mer distribution (as `estimate` takes it).
 * The gas comes from [disk] (fixed T_g_K, n_g_m3, or the MMSN at r_AU), the grains' material
 * from [material]. The solvers run in reduced units whose scales are the first bin's mass
 * and diameter and k_B T_g: mass m_u = m_1, length l_u = sigma_1, energy k_B T_g, time
 * t_u = sigma_1 sqrt(m_1/(k_B T_g)), number density 1/sigma_1^3. The SI physics (drag, the
 * MMSN, grain masses, the dust/gas normalisation, the pair constant) is si.h's; the
 * SI-to-reduced conversion is dg_disk_reduce, for the solvers and the estimator (astro.h)
 * alike. In SI a rate such as 2 gamma_1 k_B T_g ~ 1e-25 J/s sits too close to the double
 * range's ends for a solver that brackets in ln T: the solvers always run reduced.
 */
#ifndef DG_DISK_H
#define DG_DISK_H
#include "mixture.h"
#include "restitution.h"

/* One scene's bins and gas in SI, and the unit scales. */
struct dg_disk {
  int K;
  double *sigma_m, *m_kg, *n_m3; /* bins k = 1..K (index k-1), diameters increasing */
  double *sigma_edge_m;          /* K + 1 diameter edges of the bins, NULL without edges */
  const char *sizes_given_as;    /* "radius", "mass" or NULL (diameters): how the scene gave them */
  double T_g_K, n_g_m3, m_g_kg;  /* the gas */
  double r_AU, H_m;              /* MMSN radius and scale height (NaN for a fixed disk) */
  double dust_to_gas_mass;       /* sum_k n_k m_k / (n_g m_g) */
  double dust_to_gas_number;     /* sum_k n_k / n_g */
  double mass_kg, length_m, energy_J, time_s; /* the reduced units */
  struct dg_material_params material;        /* the grains' (preset resolved) */
};

/* Is the scene in disk units? */
int dg_disk_mode(const struct dg_scene *s);
/* The keys a disk scene needs (and the reduced-unit keys it must not set). DG_EINPUT naming
 * the key otherwise. */
int dg_disk_require(const struct dg_scene *s);
/* The bins and the gas of a disk scene. DG_EINPUT for a distribution that cannot be built
 * (an empty bin, a list with non-increasing sizes). */
int dg_disk_create(struct dg_disk *d, const struct dg_scene *s);
void dg_disk_free(struct dg_disk *d);
/* The estimator's k-mers (astro.h): monomer diameter sigma, material mt, K weights
 * w_k = n_k/n_1 with sum_wk = sum_k w_k k (dg_kmer_weights), the gas of s's [disk], and the
 * reduced units. d is zeroed before the first call; later calls with the same K refill it
 * (no allocation). The bins are not checked (the estimator checks its results). DG_EFAIL
 * without memory. */
int dg_disk_kmers(struct dg_disk *d, const struct dg_scene *s,
                  const struct dg_material_params *mt, double sigma, int K, const double *w,
                  double sum_wk);
/* The SI-to-reduced conversion: mx (allocated for d->K species) gets the bins of d in the
 * reduced units (n sigma_1^3, gamma_0 sqrt(k_B T_g) t_u, x = m/m_1, c = sigma/sigma_1, gas
 * T_g = 1), and a viscoelastic r A kappa_11^(2/5) of the first bin's pair of d's material
 * (dg_si_set_akappa; docs/corrections.md §2). */
void dg_disk_reduce(const struct dg_disk *d, const struct dg_scene *s, struct dg_mixture *mx,
                    struct dg_restitution *r);
/* The reduced mixture of the bins and the restitution model of [collisions], through
 * dg_disk_reduce. */
int dg_disk_mixture(const struct dg_disk *d, const struct dg_scene *s, struct dg_mixture *mx,
                    struct dg_restitution *r);
/* The scene `s` with its evolve and dsmc times [s] and temperatures [K] in the reduced units
 * of d, gas.T_g = 1: what the solvers read (evolve.T0, dsmc.T0 default to T_g). */
void dg_disk_scene(const struct dg_scene *s, const struct dg_disk *d, struct dg_scene *r);
/* The unit scales and the gas as scalars (time_unit_s, ...), the sticking rule's names
 * (preset, adhesion, W_ad_scale: sticking.h), and for viscoelastic grains the
 * pair constant akappa_11 = A kappa_11^(2/5) of the first bin's pair in reduced units (the
 * pair (k, i) has akappa_11 G^(1/10), docs/disk.md). */
struct dg_record;
void dg_disk_record_units(struct dg_record *rec, const struct dg_disk *d,
                          const struct dg_restitution *r);
/* Sizes given otherwise than as diameters (radius keys, mixture.list_size, mass_grid): the
 * text scalars size_convention = diameter (every sigma of the output is a diameter) and
 * sizes_given_as = radius | mass; nothing for diameters (the outputs as they were). */
void dg_disk_record_sizes(struct dg_record *rec, const struct dg_scene *s);

/* The k-mer weights w_k = n_k/n_1 of [mixture] (power, flat, list; kmax defaults to 1 here)
 * and sum_k w_k k; *w malloc'd. */
int dg_kmer_weights(const struct dg_scene *s, int *K, double **w, double *sum_wk);
#endif
