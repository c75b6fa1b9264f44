/* astro.h: the SI estimator behind `dustgas estimate` (paper Sec. IV).
 *
 * For a gas of temperature T_g [K], number density n_g [m^-3] and molecule mass m_g, and dust
 * grains of diameter sigma_1 [m] (species k = 1..K with sigma_k = sigma_1 k^(1/3), m_k = k m_1,
 * m_1 = pi sigma_1^3 rho / 6), the estimator gives the steady granular temperature T_1 (Eqs.
 * x, EqT1), the adhesion work W_ad (Eq. Wad), the bouncing criterion T_1 > W_ad (Eq. cond),
 * the fraction of collisions that stick, the relaxation time tau = 1/(2 gamma_1) (docs/corrections.md §1)
 * and the critical diameter sigma_c at which T_1(sigma) = W_ad(sigma).
 *
 * Everything is SI with temperatures as energies k_B T [J] inside; constants come from
 * constants.h (exact SI k_B, N_A; CODATA 2018), the SI physics from si.h. The library's
 * cooling rates and steady solvers are unit-agnostic: the estimator calls them on the
 * k-mers of each diameter in their reduced units (m_1, sigma_1, k_B T_g), built by the disk
 * code (dg_disk_kmers, dg_disk_reduce in disk.h).
 */
#ifndef DG_ASTRO_H
#define DG_ASTRO_H
#include "scene.h"

/* Everything one estimate computes. Units in the names; "J" temperatures are k_B T. */
struct dg_astro_result {
  double T_g_K, n_g_m3;     /* the gas (from the scene, or from the MMSN at r_AU) */
  int K;                    /* species of the size distribution (mixture.kmax, default 1) */
  double epsilon;           /* the constant restitution coefficient (NaN: viscoelastic) */
  double m_g_kg;            /* gas molecule mass */
  double m1_kg;             /* monomer mass pi sigma^3 rho / 6 */
  double n1_m3;             /* monomer number density */
  double dust_to_gas_number;/* n_1/n_g */
  double dust_to_gas_mass;  /* sum_k n_k m_k / (n_g m_g) */
  double gamma01;           /* gamma_01 [kg^-1/2 m^-1]: gamma_1 = gamma_01 sqrt(k_B T_g) */
  double gamma1_s;          /* gamma_1 [s^-1] */
  double xi01;              /* xi_01 [kg^-1/2 m^-1]: sum_i xi_1i = sqrt(T_1) xi_01 */
  double b, B;              /* b = 2 gamma_01/xi_01 (at T_1), B = T_1/T_g */
  double T1_J, T1_K;        /* steady granular temperature of the monomers */
  double W_ad_J;            /* Eq. Wad for the monomer pair */
  double W_ad_over_T1;
  int bounce;               /* T_1 > W_ad (Eq. cond) */
  double f_stick;           /* 1 - exp(-W_ad/T_1) (docs/corrections.md §15) */
  double tau_s;             /* 1/(2 gamma_1) */
  double W_ad_pair_J;       /* W_ad for (sigma_1, disk.pair_sigma2_m) if asked, else NaN */
  double f_stick_pair;
  double sigma_c_m;         /* critical diameter, NaN when none lies in the range */
  int sigma_c_status;       /* 0 found, -1 all bounce in the range, +1 all stick, 2 several,
                               3 none where T_1 can be computed (sigma_c_outside > 0) */
  int sigma_c_outside;      /* sizes of the search grid (49) where T_1 cannot be computed
                               (a viscoelastic series beyond its range): outside the model */
  char sigma_c_why[300];    /* why the first of them failed */
  double sigma_c_model_m[3];/* sigma_c under each adhesion model (enum dg_adhesion), the
                               scene's material, W_ad_scale = 1 (NaN: none in the range) */
  double sigma_c_band_min_m, sigma_c_band_max_m; /* over the models and the materials {the
                               scene's, silica, water_ice}; NaN if none was found */
  int sigma_c_band_found;   /* of the 9 combinations, those with a critical size in the band
                               (found, or below the range: sigma_c_band_below) */
  int sigma_c_band_below;   /* combinations under which every searched size sticks; each
                               enters the band as disk.sigma_c_min_m, an upper bound */
  int band_min_at[2], band_max_at[2]; /* adhesion model and material (0 the scene's, else
                               the preset) of the band's ends */
  double s_thermal;         /* viscoelastic: s of Eq. epsx at the monomers' thermal normal
                               speed (NaN for a constant eps) */
  double s_valid;           /* the restitution model holds for s <= s_valid */
  double H_m, r_AU;         /* MMSN: scale height and radius (NaN for a fixed disk) */
};

/* Check that a scene has what the estimator needs: disk.T_g_K and disk.n_g_m3 (unless
 * disk.model = mmsn), disk.sigma_m, collisions.epsilon (constant) or material.A_s > 0
 * (viscoelastic). DG_EINPUT with "file:line: key: reason" otherwise. */
int dg_astro_require(const struct dg_scene *s);

/* The whole estimate for a loaded scene. DG_EINPUT with a message for inconsistent input
 * (e.g. a viscoelastic scene with material.A_s unset), DG_EFAIL when a solver fails. */
int dg_astro_estimate(const struct dg_scene *s, struct dg_astro_result *r);

#endif
