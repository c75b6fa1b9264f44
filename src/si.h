/* si.h: the SI physics of grains in a gas, below the disk scenes (disk.h) and the estimator
 * (astro.h), which both build on it (docs/disk.md, docs/estimate.md).
 *
 * Everything is SI: diameters sigma [m], masses [kg], number densities [m^-3], temperatures
 * [K] (energies k_B T [J] where the name says J); the constants are constants.h's. The module
 * knows the scene's [disk] and [material] parameters (dustgas.h) and nothing of the solvers,
 * but for the one writer of the restitution model's pair constant (dg_si_set_akappa).
 */
#ifndef DG_SI_H
#define DG_SI_H
#include "mixture.h"
#include "restitution.h"


#define DG_SI_Q0 0.09                /* pure number of Eq. Wad */
#define DG_SI_MMSN_T1AU 280.0        /* MMSN midplane temperature at 1 AU [K] */
#define DG_SI_MMSN_SIGMA1AU 1.7e4    /* MMSN gas surface density at 1 AU [kg m^-2] (1700 g cm^-2) */

/* The reduced radius R_eff = R_a R_b/(R_a + R_b) of two grains of diameters sigma_a, sigma_b
 * (R = sigma/2) [m]. */
double dg_si_pair_radius(double sigma_a, double sigma_b);

/* Eq. Wad: W_ad = q0 (pi^5 chi^5 R_eff^4 D^2)^(1/3), D = (3/2)(1 - nu^2)/Y. Diameters in m,
 * chi in J/m^2, Y in Pa; returns J. */
double dg_si_wad(double chi, double Y, double nu, double sigma_a, double sigma_b);

/* gamma_0 [kg^-1/2 m^-1] of a grain of diameter sigma and mass m in a gas of number density
 * n_g and molecule mass m_g, for drag law `drag` (docs/corrections.md §9): paper (4/3) n_g
 * sigma^2 sqrt(2 pi m_g)/m, Epstein specular half of it, Epstein diffuse (1 + pi/8)/2 of it.
 * The drag rate is gamma_0 sqrt(k_B T_g). */
double dg_si_gamma0(int drag, double n_g, double m_g, double sigma, double m);

/* The MMSN midplane at r [AU] (T = 280 K r^-1/2, Sigma_g = 1700 g cm^-2 r^-3/2,
 * H = c_s/Omega_K, c_s = sqrt(k_B T/(mu m_p)), n = Sigma_g/(sqrt(2 pi) H mu m_p)). */
void dg_si_mmsn(double r_AU, double mu, double *T_K, double *n_m3, double *H_m);

/* The gas molecule mass [kg]: disk.mu m_p for the MMSN (the mu of its n_mid and c_s),
 * disk.m_g_g_mol / N_A for a fixed disk. */
double dg_si_gas_molecule_kg(const struct dg_disk_params *d);

/* The gas of [disk]: T_g_K and n_g_m3 as given (disk.model = fixed, *H_m = NaN) or the MMSN
 * at disk.r_AU, and the molecule mass. */
void dg_si_gas(const struct dg_disk_params *d, double *T_K, double *n_m3, double *m_g_kg,
               double *H_m);

/* The mass of a grain of diameter sigma and density rho [kg/m^3]: pi sigma^3 rho/6 [kg]. */
double dg_si_grain_mass(double rho, double sigma);

/* The dust/gas normalisation of k-mers: the monomer density n_1 [m^-3] for the dust-to-gas
 * ratio of [disk] (by number n_1 = r n_g; by mass sum_k n_k m_k = r n_g m_g with
 * n_k = n_1 w_k, m_k = k m_1, sum_wk = sum_k w_k k). */
double dg_si_kmer_n1(const struct dg_disk_params *d, double n_g, double m_g, double m1,
                     double sum_wk);

/* The same for K size bins of masses m_kg and relative densities n_m3, scaled in place: by
 * number sum_k n_k = r n_g, by mass sum_k n_k m_k = r n_g m_g. */
void dg_si_normalise(const struct dg_disk_params *d, double n_g, double m_g, int K,
                     const double *m_kg, double *n_m3);

/* The viscoelastic pair constant: A kappa^(2/5) of two equal grains of diameter sigma and
 * mass m [SI], times v_u^(1/5) of a velocity unit v_u [m/s], the reduced akappa of Eq. epsx
 * (docs/corrections.md §2). */
double dg_si_akappa(const struct dg_material_params *mt, double sigma, double m, double v_u);

/* The one writer of the restitution model's akappa outside the model: for a viscoelastic
 * model (r->varies), akappa = dg_si_akappa of the monomer pair of diameter sigma and mass m of
 * material mt in the velocity unit v_u; a constant model is left as it is. */
void dg_si_set_akappa(struct dg_restitution *r, const struct dg_material_params *mt,
                      double sigma, double m, double v_u);
#endif
