/* constants.h: the physical constants of dustgas, SI, each with its source.
 *
 * k_B and N_A are exact by the definition of the SI (2019 revision of the SI, BIPM SI
 * Brochure, 9th edition); m_p and G are CODATA 2018 (Tiesinga et al., Rev. Mod. Phys. 93,
 * 025010, 2021); the astronomical unit is exact (IAU 2012 Resolution B2) and GM_sun the
 * nominal solar mass parameter (IAU 2015 Resolution B3). GSL's gsl_const_mksa holds the
 * CODATA 2006 set (k_B = 1.3806504e-23 J/K), which dustgas does not use (docs/estimate.md:
 * the shift this makes). */
#ifndef DG_CONSTANTS_H
#define DG_CONSTANTS_H
#define DG_K_B 1.380649e-23          /* Boltzmann constant [J/K], exact */
#define DG_N_A 6.02214076e23         /* Avogadro constant [1/mol], exact */
#define DG_M_P 1.67262192369e-27     /* proton mass [kg], CODATA 2018 */
#define DG_AU 1.495978707e11         /* astronomical unit [m], exact (IAU 2012) */
#define DG_GM_SUN 1.3271244e20       /* nominal solar mass parameter [m^3 s^-2] (IAU 2015) */
#define DG_HOUR 3600.0               /* [s] */
#define DG_YEAR (365.25 * 86400.0)   /* Julian year [s] */
#endif
