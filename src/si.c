/* si.c: the SI physics of grains in a gas (si.h). */
#include "si.h"

#include <math.h>

#include "constants.h"

double dg_si_pair_radius(double sigma_a, double sigma_b) {
  double Ra = 0.5 * sigma_a, Rb = 0.5 * sigma_b;
  return Ra * Rb / (Ra + Rb);
}

double dg_si_wad(double chi, double Y, double nu, double sigma_a, double sigma_b) {
  double R = dg_si_pair_radius(sigma_a, sigma_b);
  double D = 1.5 * (1.0 - nu * nu) / Y;
  double p5 = M_PI * M_PI * M_PI * M_PI * M_PI;
  /* Eq. Wad: W_ad = q0 (pi^5 chi^5 R_eff^4 D^2)^(1/3) */
  return DG_SI_Q0 * cbrt(p5 * pow(chi, 5) * pow(R, 4) * D * D);
}

double dg_si_gamma0(int drag, double n_g, double m_g, double sigma, double m) {
  /* Sec. II: gamma_0k = (4/3) n_g sigma_k^2 sqrt(2 pi m_g)/m_k. Read as a velocity damping
   * rate it is twice the Epstein rate for specular reflection and 2/(1 + pi/8) times the
   * diffuse one (docs/corrections.md §9). */
  double g = (4.0 / 3.0) * n_g * sigma * sigma * sqrt(2.0 * M_PI * m_g) / m;
  if (drag == DG_DRAG_EPSTEIN_SPECULAR) return 0.5 * g;
  if (drag == DG_DRAG_EPSTEIN_DIFFUSE) return 0.5 * (1.0 + M_PI / 8.0) * g;
  return g;
}

void dg_si_mmsn(double r_AU, double mu, double *T_K, double *n_m3, double *H_m) {
  const double kB = DG_K_B, mp = DG_M_P;
  const double GM = DG_GM_SUN;
  double T = DG_SI_MMSN_T1AU / sqrt(r_AU);
  double Sigma = DG_SI_MMSN_SIGMA1AU * pow(r_AU, -1.5);
  double r = r_AU * DG_AU;
  double cs = sqrt(kB * T / (mu * mp));
  double Omega = sqrt(GM / (r * r * r));
  double H = cs / Omega;
  *T_K = T;
  *H_m = H;
  *n_m3 = Sigma / (sqrt(2.0 * M_PI) * H * mu * mp);
}

double dg_si_gas_molecule_kg(const struct dg_disk_params *d) {
  return d->model == DG_DISK_MMSN ? d->mu * DG_M_P : d->m_g_g_mol * 1e-3 / DG_N_A;
}

void dg_si_gas(const struct dg_disk_params *d, double *T_K, double *n_m3, double *m_g_kg,
               double *H_m) {
  *H_m = NAN;
  if (d->model == DG_DISK_MMSN) {
    dg_si_mmsn(d->r_AU, d->mu, T_K, n_m3, H_m);
  } else {
    *T_K = d->T_g_K;
    *n_m3 = d->n_g_m3;
  }
  *m_g_kg = dg_si_gas_molecule_kg(d);
}

double dg_si_grain_mass(double rho, double sigma) {
  return M_PI * sigma * sigma * sigma * rho / 6.0;
}

double dg_si_kmer_n1(const struct dg_disk_params *d, double n_g, double m_g, double m1,
                     double sum_wk) {
  if (d->dust_to_gas_by == DG_D2G_MASS) return d->dust_to_gas * n_g * m_g / (m1 * sum_wk);
  return d->dust_to_gas * n_g;
}

void dg_si_normalise(const struct dg_disk_params *d, double n_g, double m_g, int K,
                     const double *m_kg, double *n_m3) {
  double sum = 0;
  int mass = d->dust_to_gas_by == DG_D2G_MASS;
  for (int j = 0; j < K; j++) sum += n_m3[j] * (mass ? m_kg[j] : 1);
  double f = d->dust_to_gas * n_g * (mass ? m_g : 1) / sum;
  for (int j = 0; j < K; j++) n_m3[j] *= f;
}

double dg_si_akappa(const struct dg_material_params *mt, double sigma, double m, double v_u) {
  /* kappa_11 = (3/2)^(3/2) Y sqrt(R_eff)/((1 - nu^2) m_eff), R_eff = sigma/4, m_eff = m/2
   * (docs/corrections.md §2); A kappa^(2/5) carries units (s/m)^(1/5), v_u^(1/5) makes it
   * a pure number */
  double kappa = pow(1.5, 1.5) * mt->Y_Pa * sqrt(0.25 * sigma) / ((1.0 - mt->nu * mt->nu) * 0.5 * m);
  return mt->A_s * pow(kappa, 0.4) * pow(v_u, 0.2);
}

void dg_si_set_akappa(struct dg_restitution *r, const struct dg_material_params *mt,
                      double sigma, double m, double v_u) {
  if (r->varies) r->akappa = dg_si_akappa(mt, sigma, m, v_u);
}
