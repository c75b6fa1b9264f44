/* test_astro.c: the SI estimator (astro.c) against hand computations written out here with
 * different code: closed forms for one grain size, a long-double Newton solve of the cubic,
 * explicit sums. Tolerances: where the test and the program evaluate the same closed form in a
 * different order, 1e-13 relative (a few tens of roundings of 1.1e-16 each); where a root
 * finder stops at 1e-13 in ln sigma, the residual T_1/W_ad - 1 is held to 1e-9 (the slope
 * d ln(T_1/W_ad)/d ln sigma is O(2), so 1e-13 in ln sigma gives ~2e-13; 1e-9 leaves room
 * for the cubic's 1e-14 and still fails at any real error). */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "constants.h"
#include <gsl/gsl_math.h>

#include "astro.h"
#include "check.h"
#include "si.h"
#include "sticking.h"
#include "sweep.h"

static const double kB = DG_K_B;
static char scene_path[64];

/* A scene from INI text plus overrides; exits on failure (a broken fixture, not a check). */
static struct dg_scene *scene(const char *text, int n, char **ov) {
  static struct dg_scene s;
  FILE *f = fopen(scene_path, "w");
  fputs(text, f);
  fclose(f);
  if (dg_scene_load(&s, scene_path, n, ov)) {
    printf("FAIL fixture: %s\n", dg_error_message());
    exit(1);
  }
  if (s.mixture.kmax < 1) s.mixture.kmax = 1;
  return &s;
}

static const char *BASE = "[disk]\nT_g_K = 287.5\nn_g_m3 = 3.7e13\nsigma_m = 2.385e-7\n"
                          "m_g_g_mol = 40\ndust_to_gas = 2.2e-3\n"
                          "[material]\nrho_kg_m3 = 2315\nY_Pa = 1.7e9\nnu = 0.25\nchi_J_m2 = 0.0137\n"
                          "[collisions]\nepsilon = 0.63\n";

/* The cubic x^3 + b x^2 - b = 0 by Newton's method in long double from x = 1 (the function
 * is convex on (0,1] and positive at 1, so Newton from the right converges monotonically). */
static double cubic_ld(double b) {
  long double x = 1, B = b;
  for (int i = 0; i < 200; i++) {
    long double f = x * x * x + B * x * x - B, d = 3 * x * x + 2 * B * x;
    long double nx = x - f / d;
    if (nx == x) break;
    x = nx;
  }
  return (double)x;
}

/* Hand formulas for grains of one size (K = 1), written from the paper directly:
 * gamma_01 = (4/3) n_g sigma^2 sqrt(2 pi m_g)/m1,
 * xi_01 = (8/3) sqrt(2 pi) n1 sigma^2 (1+eps) sqrt(1/(2 m1)) (1-eps)/2, so that
 * b = 2 gamma_01/xi_01 = (n_g/n1) sqrt(2 m_g/m1) 2/(1 - eps^2). */
struct hand { double m_g, m1, n1, b, B, T1, W, tau; };
static struct hand hand1(double Tg, double ng, double sigma, double Mg, double d2g, double rho,
                         double Y, double nu, double chi, double eps) {
  struct hand h;
  h.m_g = Mg / 1000.0 / DG_N_A;
  h.m1 = rho * (M_PI / 6.0) * pow(sigma, 3);
  h.n1 = d2g * ng;
  h.b = (ng / h.n1) * sqrt(2.0 * h.m_g / h.m1) * 2.0 / ((1.0 - eps) * (1.0 + eps));
  double x = cubic_ld(h.b);
  h.B = x * x;
  h.T1 = h.B * kB * Tg;
  double R = sigma / 4.0, D = 1.5 * (1 - nu * nu) / Y;
  h.W = 0.09 * pow(M_PI, 5.0 / 3.0) * pow(chi, 5.0 / 3.0) * pow(R, 4.0 / 3.0) * pow(D, 2.0 / 3.0);
  double gamma1 = (4.0 / 3.0) * ng * sigma * sigma * sqrt(2.0 * M_PI * h.m_g * kB * Tg) / h.m1;
  h.tau = 1.0 / (2.0 * gamma1);
  return h;
}

static void test_point(void) {
  struct dg_scene *s = scene(BASE, 0, NULL);
  struct dg_astro_result r;
  int st = dg_astro_estimate(s, &r);
  CHECK(st == 0, "estimate runs", "status %d %s", st, st ? dg_error_message() : "");
  struct hand h = hand1(287.5, 3.7e13, 2.385e-7, 40, 2.2e-3, 2315, 1.7e9, 0.25, 0.0137, 0.63);
  CHECK_REL(r.m1_kg, h.m1, 1e-13, "m1 = pi sigma^3 rho/6");
  CHECK_REL(r.b, h.b, 1e-13, "b = 2 gamma_01/xi_01 (one size, closed form)");
  CHECK_REL(r.B, h.B, 1e-13, "B from the cubic (long-double Newton)");
  CHECK_REL(r.T1_K, h.B * 287.5, 1e-13, "T_1 = B T_g [K]");
  CHECK_REL(r.W_ad_J, h.W, 1e-13, "W_ad, Eq. Wad, monomer pair");
  CHECK_REL(r.tau_s, h.tau, 1e-13, "tau = 1/(2 gamma_1)");
  CHECK_REL(r.f_stick, 1.0 - exp(-h.W / h.T1), 1e-12, "f_stick = 1 - exp(-W_ad/T_1)");
  CHECK(r.bounce == (h.T1 > h.W), "bounce flag is T_1 > W_ad", "bounce %d T1 %g W %g", r.bounce,
        h.T1, h.W);
  /* A literal check of W_ad, from python with a different formula layout:
   * 0.09*(pi**5 * 0.0137**5 * (2.385e-7/4)**4 * (1.5*(1-0.0625)/1.7e9)**2)**(1/3) */
  CHECK_REL(dg_si_wad(0.0137, 1.7e9, 0.25, 2.385e-7, 2.385e-7), 9.76502833865805e-20, 1e-13,
            "W_ad literal (python)");
  /* Unequal pair: R_eff = R_a R_b/(R_a + R_b). */
  double Ra = 0.5e-7, Rb = 2.5e-6, R = Ra * Rb / (Ra + Rb), D = 1.5 * (1 - 0.0625) / 1.7e9;
  CHECK_REL(dg_si_wad(0.0137, 1.7e9, 0.25, 2 * Ra, 2 * Rb),
            0.09 * cbrt(pow(M_PI * 0.0137, 5) * pow(R, 4) * D * D), 1e-13, "W_ad unequal pair");
}

static void test_drag(void) {
  char o1[] = "disk.drag=epstein_specular", o2[] = "disk.drag=epstein_diffuse";
  struct dg_astro_result p, sp, df;
  dg_astro_estimate(scene(BASE, 0, NULL), &p);
  char *a[] = {o1}, *b[] = {o2};
  dg_astro_estimate(scene(BASE, 1, a), &sp);
  dg_astro_estimate(scene(BASE, 1, b), &df);
  CHECK_REL(sp.tau_s / p.tau_s, 2.0, 1e-14, "Epstein specular drag is half the paper's");
  CHECK_REL(df.tau_s / p.tau_s, 2.0 / (1.0 + M_PI / 8.0), 1e-14,
            "Epstein diffuse drag is (1 + pi/8)/2 of the paper's (docs/corrections.md §9)");
  /* docs/corrections.md §9 gives the ratio to three digits, 1.44: up to 0.005/1.44 = 3.5e-3 off */
  CHECK_REL(df.tau_s / p.tau_s, 1.44, 3.5e-3, "paper drag = 1.44 x diffuse, as docs/corrections.md §9 rounds it");
}

static void test_mass_ratio_and_K(void) {
  char o1[] = "disk.dust_to_gas_by=mass", o2[] = "disk.dust_to_gas=0.01";
  char *a[] = {o1, o2};
  struct dg_astro_result r;
  dg_astro_estimate(scene(BASE, 2, a), &r);
  double m_g = 40e-3 / DG_N_A, m1 = 2315 * M_PI / 6 * pow(2.385e-7, 3);
  CHECK_REL(r.n1_m3, 0.01 * 3.7e13 * m_g / m1, 1e-13, "dust_to_gas by mass, one size");
  /* Three sizes, n_k = n1 k^-3: mass sum_k n_k k m1 = n1 m1 (1 + 2/8 + 3/27). */
  char o3[] = "mixture.kmax=3";
  char *c[] = {o1, o2, o3};
  dg_astro_estimate(scene(BASE, 3, c), &r);
  CHECK_REL(r.n1_m3, 0.01 * 3.7e13 * m_g / (m1 * (1 + 2.0 / 8 + 3.0 / 27)), 1e-13,
            "dust_to_gas by mass, three sizes");
  /* xi_01 for three sizes, each term written out (sigma_1i = sigma (1 + i^(1/3))/2). */
  double eps = 0.63, sg = 2.385e-7, xi = 0;
  for (int i = 1; i <= 3; i++) {
    double s1i = sg * (1 + cbrt(i)) / 2, ni = r.n1_m3 / (i * i * i), mi = i * m1;
    xi += (8.0 / 3) * sqrt(2 * M_PI) * ni * s1i * s1i * (1 + eps) * sqrt(mi / (m1 * (mi + m1))) *
          (1 - eps) / 2;
  }
  CHECK_REL(r.xi01, xi, 1e-13, "xi_01 summed over three sizes");
  /* sigma_c with the ratio by mass: n_1 = 0.01 n_g m_g/m_1 changes with sigma, so
   * b = (m_1/(0.01 m_g)) sqrt(2 m_g/m_1) 2/(1 - eps^2); T_1 = W_ad at the returned size */
  char *d[] = {o1, o2};
  dg_astro_estimate(scene(BASE, 2, d), &r);
  double sc = r.sigma_c_m, m1c = 2315 * M_PI / 6 * pow(sc, 3);
  double b = (m1c / (0.01 * m_g)) * sqrt(2 * m_g / m1c) * 2 / ((1 - eps) * (1 + eps));
  double x = cubic_ld(b), T1 = x * x * kB * 287.5;
  double W = 0.09 * pow(M_PI, 5.0 / 3) * pow(0.0137, 5.0 / 3) * pow(sc / 4, 4.0 / 3) *
             pow(1.5 * (1 - 0.0625) / 1.7e9, 2.0 / 3);
  CHECK(r.sigma_c_status == 0 && fabs(T1 / W - 1) < 1e-9,
        "sigma_c with dust_to_gas by mass: T_1 = W_ad there (hand)", "sigma_c %.6g m T1/W - 1 = %.3g",
        sc, T1 / W - 1);
}

/* sigma_c: at the root T_1 = W_ad, checked with the hand formulas at the returned size. */
static void test_critical(void) {
  struct dg_astro_result r;
  dg_astro_estimate(scene(BASE, 0, NULL), &r);
  CHECK(r.sigma_c_status == 0, "critical size found", "status %d sigma_c %g", r.sigma_c_status,
        r.sigma_c_m);
  struct hand h = hand1(287.5, 3.7e13, r.sigma_c_m, 40, 2.2e-3, 2315, 1.7e9, 0.25, 0.0137, 0.63);
  CHECK(fabs(h.T1 / h.W - 1) < 1e-9, "T_1(sigma_c) = W_ad(sigma_c) (hand formulas)",
        "sigma_c %.10g m T1/W - 1 = %.3g", r.sigma_c_m, h.T1 / h.W - 1);
  struct hand below = hand1(287.5, 3.7e13, 0.9 * r.sigma_c_m, 40, 2.2e-3, 2315, 1.7e9, 0.25,
                            0.0137, 0.63);
  CHECK(below.T1 > below.W, "grains below sigma_c bounce", "T1/W %g", below.T1 / below.W);
  /* at sigma_c itself the sticking fraction is 1 - 1/e (docs/corrections.md §15: 63 %), just below it the
   * monomers bounce */
  char sc[64], sb[64];
  snprintf(sc, sizeof sc, "disk.sigma_m=%.17g", r.sigma_c_m);
  snprintf(sb, sizeof sb, "disk.sigma_m=%.17g", 0.9 * r.sigma_c_m);
  char *at[] = {sc}, *bl[] = {sb};
  struct dg_astro_result q;
  dg_astro_estimate(scene(BASE, 1, at), &q);
  CHECK_REL(q.f_stick, 1 - exp(-1.0), 1e-9, "f_stick at sigma_c is 1 - 1/e");
  dg_astro_estimate(scene(BASE, 1, bl), &q);
  CHECK(q.bounce == 1 && q.f_stick < 1 - exp(-1.0), "0.9 sigma_c: bounce = 1, f_stick < 0.63",
        "bounce %d f_stick %.6f", q.bounce, q.f_stick);
  CHECK_REL(q.f_stick, 1 - exp(-below.W / below.T1), 1e-12, "f_stick at 0.9 sigma_c (hand)");
  /* a range that holds no crossing is said to hold none */
  char o1[] = "disk.sigma_c_min_m=1e-5", o2[] = "disk.sigma_c_max_m=1e-4";
  char *a[] = {o1, o2};
  dg_astro_estimate(scene(BASE, 2, a), &r);
  CHECK(r.sigma_c_status == 1 && isnan(r.sigma_c_m), "no crossing in 10-100 um: every size sticks",
        "status %d sigma_c %g", r.sigma_c_status, r.sigma_c_m);
  char o3[] = "disk.sigma_c_min_m=1e-10", o4[] = "disk.sigma_c_max_m=2e-10";
  char *b[] = {o3, o4};
  dg_astro_estimate(scene(BASE, 2, b), &r);
  CHECK(r.sigma_c_status == -1 && isnan(r.sigma_c_m), "no crossing in 0.1-0.2 nm: every size bounces",
        "status %d sigma_c %g", r.sigma_c_status, r.sigma_c_m);
}

/* The MMSN gas: T, n_mid and the molecule mass mu m_p of one mu (disk.mu), so that the gas
 * mass density n_g m_g is the midplane's Sigma_g/(sqrt(2 pi) H); disk.m_g_g_mol is refused
 * there (it contradicts mu), disk.mu on a fixed disk likewise. */
static const char *MMSN = "[disk]\nmodel = mmsn\nsigma_m = 2.385e-7\ndust_to_gas = 2.2e-3\n"
                          "[material]\nrho_kg_m3 = 2315\nY_Pa = 1.7e9\nnu = 0.25\n"
                          "chi_J_m2 = 0.0137\n[collisions]\nepsilon = 0.63\n";
static void test_mmsn(void) {
  char o2[] = "disk.r_AU=2.7";
  char *a[] = {o2};
  struct dg_astro_result r;
  dg_astro_estimate(scene(MMSN, 1, a), &r);
  double T = 280 / sqrt(2.7), mp = DG_M_P;
  double cs = sqrt(kB * T / (2.34 * mp));
  double rr = 2.7 * DG_AU;
  double Om = sqrt(DG_GM_SUN / (rr * rr * rr));
  double Sigma = 1700 * 10 / pow(2.7, 1.5); /* g/cm^2 -> kg/m^2 */
  double n = Sigma / (sqrt(2 * M_PI) * (cs / Om) * 2.34 * mp);
  CHECK_REL(r.T_g_K, T, 1e-14, "MMSN T at 2.7 AU");
  CHECK_REL(r.n_g_m3, n, 1e-13, "MMSN n_mid at 2.7 AU");
  CHECK_REL(r.m_g_kg, 2.34 * mp, 1e-15, "MMSN gas molecule mass = mu m_p (not disk.m_g_g_mol)");
  CHECK_REL(r.n_g_m3 * r.m_g_kg, Sigma / (sqrt(2 * M_PI) * cs / Om), 1e-13,
            "MMSN gas mass density n_g m_g = Sigma_g/(sqrt(2 pi) H)");
  /* order of magnitude at 1 AU: rho_mid = Sigma/(sqrt(2 pi) H) ~ 1.4e-6 kg/m^3 (Hayashi) */
  char o4[] = "disk.r_AU=1";
  char *b[] = {o4};
  dg_astro_estimate(scene(MMSN, 1, b), &r);
  double rho = r.n_g_m3 * r.m_g_kg;
  CHECK(rho > 1e-6 && rho < 2e-6, "MMSN midplane density at 1 AU ~ 1.4e-6 kg/m^3",
        "rho %.4g kg/m^3, H %.4g AU", rho, r.H_m / DG_AU);
  static struct dg_scene sc;
  FILE *f = fopen(scene_path, "w");
  fprintf(f, "%.7sm_g_g_mol = 40\n%s", MMSN, MMSN + 7); /* line 2, in [disk] */
  fclose(f);
  int st = dg_scene_load(&sc, scene_path, 0, NULL);
  char want[128];
  snprintf(want, sizeof want, "%s:2: disk.m_g_g_mol: not used with disk.model = mmsn", scene_path);
  CHECK(st == DG_EINPUT && strstr(dg_error_message(), want),
        "mmsn with disk.m_g_g_mol: refused with file:line: key: reason", "%s", dg_error_message());
  char o5[] = "disk.mu=2.34";
  char *c[] = {o5};
  st = dg_scene_load(&sc, "/dev/null", 1, c);
  CHECK(st == DG_EINPUT && strstr(dg_error_message(), "disk.mu: only for disk.model = mmsn"),
        "a fixed disk with disk.mu: refused", "%s", dg_error_message());
}

static void test_visco(void) {
  char o1[] = "collisions.model=viscoelastic", o2[] = "material.A_s=3e-11",
       o3[] = "collisions.viscoelastic=exact";
  char *a[] = {o1, o2, o3};
  struct dg_astro_result r;
  int st = dg_astro_estimate(scene(BASE, 3, a), &r);
  CHECK(st == 0, "viscoelastic estimate runs", "status %d %s", st, st ? dg_error_message() : "");
  /* EqT1 with the returned b: T1^(3/2) + b sqrt(Tg) T1 - b Tg^(3/2) = 0, in units of T_g */
  double x = r.B;
  double res = pow(x, 1.5) + r.b * x - r.b;
  CHECK(fabs(res) < 1e-10 * r.b, "EqT1 holds at the viscoelastic T_1", "residual %.3g b %g B %g",
        res, r.b, r.B);
  CHECK(r.B > 0 && r.B < 1, "viscoelastic 0 < B < 1", "B %g", r.B);
  char o4[] = "material.A_s=1e-16";
  char *b[] = {o1, o4, o3};
  dg_astro_estimate(scene(BASE, 3, b), &r);
  CHECK(r.B > 0.9999, "A -> 0: nearly elastic, T_1 -> T_g", "B %.8f", r.B);
  char *c[] = {o1};
  struct dg_scene *s = scene(BASE, 1, c);
  st = dg_astro_require(s);
  CHECK(st == DG_EINPUT && strstr(dg_error_message(), "material.A_s"),
        "viscoelastic without A is rejected", "%s", dg_error_message());
}

/* The constants are the SI's exact k_B and N_A and CODATA 2018's m_p, written here as
 * literals (not constants.h): GSL's CODATA 2006 set (k_B = 1.3806504e-23, N_A =
 * 6.02214179e23) fails these by 1e-6 and 3e-7. The quotients are exact up to one rounding. */
static void test_constants(void) {
  struct dg_astro_result r;
  dg_astro_estimate(scene(BASE, 0, NULL), &r);
  CHECK_REL(r.T1_J / r.T1_K, 1.380649e-23, 2.3e-16, "k_B = 1.380649e-23 J/K (exact SI)");
  CHECK_REL(r.m_g_kg, 40e-3 / 6.02214076e23, 2.3e-16, "m_g = M/N_A, N_A = 6.02214076e23 (exact SI)");
  CHECK_REL(DG_M_P, 1.67262192369e-27, 0, "m_p (CODATA 2018)");
}

/* The adhesion models (sticking.h) against the sources' velocity forms, written out here:
 * chokshi: v_cr = 1.07 chi^(5/6)/(E*^(1/3) R^(5/6) rho^(1/2)) (Chokshi et al. 1993, the
 * prefactor of Dominik & Tielens 1997) for two equal spheres, E_th = m_eff v_cr^2/2 with the
 * pair's reduced mass m_eff = m/2; thornton_ning: v_s = 1.84 (chi^5 R^4/(m*^3 E*^2))^(1/6)
 * for an unequal pair, E_th = m* v_s^2/2. E* = Y/(2 (1 - nu^2)), R the reduced radius.
 * Tolerance 1e-13: the same closed form in another order (pow against cbrt, a few tens of
 * roundings). */
static void test_adhesion_models(void) {
  struct dg_material_params mt = {.rho_kg_m3 = 2650, .Y_Pa = 5.4e10, .nu = 0.17,
                                  .chi_J_m2 = 0.025, .W_ad_scale = 1};
  double sg = 1e-8, Es = 5.4e10 / (2 * (1 - 0.17 * 0.17)), R = sg / 4;
  double m = 2650 * M_PI / 6 * pow(sg, 3);
  double v = 1.07 * pow(0.025, 5.0 / 6) / (pow(Es, 1.0 / 3) * pow(R, 5.0 / 6) * sqrt(2650.0));
  mt.adhesion = DG_ADH_CHOKSHI;
  CHECK_REL(dg_stick_threshold(&mt, sg, sg), 0.5 * (m / 2) * v * v, 1e-13,
            "chokshi: m_eff v_cr^2/2 of Chokshi/Dominik-Tielens, equal 10 nm silicate spheres");
  /* Thornton & Ning for an unequal pair: 10 nm on 1 um, masses and reduced mass explicit */
  double sb = 1e-6, Ra = sg / 2, Rb = sb / 2, Rr = Ra * Rb / (Ra + Rb);
  double ma = m, mb = 2650 * M_PI / 6 * pow(sb, 3), ms = ma * mb / (ma + mb);
  double vs = 1.84 * pow(pow(0.025, 5) * pow(Rr, 4) / (pow(ms, 3) * Es * Es), 1.0 / 6);
  mt.adhesion = DG_ADH_THORNTON_NING;
  CHECK_REL(dg_stick_threshold(&mt, sg, sb), 0.5 * ms * vs * vs, 1e-13,
            "thornton_ning: m* v_s^2/2 of Thornton & Ning, 10 nm on 1 um");
  mt.adhesion = DG_ADH_PAPER;
  CHECK(dg_stick_threshold(&mt, sg, sb) == dg_si_wad(0.025, 5.4e10, 0.17, sg, sb),
        "paper: Eq. Wad itself, bit for bit", "%.17g", dg_stick_threshold(&mt, sg, sb));
  mt.W_ad_scale = 2.5;
  CHECK_REL(dg_stick_threshold(&mt, sg, sb), 2.5 * dg_si_wad(0.025, 5.4e10, 0.17, sg, sb),
            2.3e-16, "W_ad_scale multiplies the threshold (one rounding)");
  /* The ratio to Eq. Wad does not depend on the size or the temperature: chokshi
   * (8 pi/3) 1.07^2 / (0.09 pi^(5/3) (9/16)^(1/3)) = 19.158 (with Chokshi et al.'s own
   * 3.86 it would be 249.3), thornton_ning (1.84^2/2)/(...) = 3.3812 (python, 5 digits) */
  mt.W_ad_scale = 1;
  double W0 = dg_si_wad(0.025, 5.4e10, 0.17, 5e-9, 5e-9);
  mt.adhesion = DG_ADH_CHOKSHI;
  CHECK_REL(dg_stick_threshold(&mt, 5e-9, 5e-9) / W0, 19.158, 5e-5,
            "chokshi / paper = 19.158 for 5 nm silicate (5 digits)");
  mt.adhesion = DG_ADH_THORNTON_NING;
  CHECK_REL(dg_stick_threshold(&mt, 5e-9, 5e-9) / W0, 3.3812, 5e-5,
            "thornton_ning / paper = 3.3812 (5 digits)");
}

/* Presets: keys not given take the preset's values, keys given keep theirs; the resolved
 * scene shows them. */
static void test_presets(void) {
  char o1[] = "material.preset=water_ice";
  char *a[] = {o1};
  struct dg_scene *s = scene("[disk]\nT_g_K = 100\nn_g_m3 = 1e14\nsigma_m = 1e-7\n"
                             "[material]\nchi_J_m2 = 0.37\n[collisions]\nepsilon = 0.5\n", 1, a);
  struct dg_material_params *m = &s->material;
  CHECK(m->rho_kg_m3 == 1000 && m->Y_Pa == 7e9 && m->nu == 0.25 && m->chi_J_m2 == 0.37,
        "water_ice preset, chi given: rho 1000, Y 7e9, nu 0.25, chi 0.37 kept",
        "rho %g Y %g nu %g chi %g", m->rho_kg_m3, m->Y_Pa, m->nu, m->chi_J_m2);
  CHECK(strstr(s->resolved, "rho_kg_m3 = 1000\n") && strstr(s->resolved, "preset = water_ice\n"),
        "the resolved scene shows the preset's values", "%.200s", s->resolved);
  char o2[] = "material.preset=silica";
  char *b[] = {o2};
  s = scene(BASE, 1, b); /* BASE gives every material key: nothing changes */
  CHECK(s->material.rho_kg_m3 == 2315 && s->material.chi_J_m2 == 0.0137,
        "explicit keys override the preset", "rho %g chi %g", s->material.rho_kg_m3,
        s->material.chi_J_m2);
  s = scene("[disk]\nT_g_K = 100\nn_g_m3 = 1e14\nsigma_m = 1e-7\n[collisions]\nepsilon = 0.5\n",
            1, b);
  CHECK(s->material.rho_kg_m3 == 2000 && s->material.Y_Pa == 5.4e10 &&
            s->material.nu == 0.17 && s->material.chi_J_m2 == 0.2,
        "silica preset: rho 2000, Y 5.4e10, nu 0.17, chi 0.2", "rho %g Y %g nu %g chi %g",
        s->material.rho_kg_m3, s->material.Y_Pa, s->material.nu, s->material.chi_J_m2);
  s = scene("[disk]\nT_g_K = 100\nn_g_m3 = 1e14\nsigma_m = 1e-7\n[collisions]\nepsilon = 0.5\n",
            0, NULL);
  CHECK(s->material.rho_kg_m3 == 2000 && s->material.Y_Pa == 2e9 && s->material.nu == 0.25 &&
            s->material.chi_J_m2 == 0.01 && s->material.adhesion == DG_ADH_PAPER,
        "default: preset paper, adhesion paper (rho 2000, Y 2e9, nu 0.25, chi 0.01)",
        "rho %g chi %g", s->material.rho_kg_m3, s->material.chi_J_m2);
}

/* The band: with epsilon = 1 the grains keep T_1 = T_g exactly, so the critical size of a
 * threshold E_th = p sigma^(4/3) is sigma_c = (k_B T_g/p)^(3/4), in closed form
 * for every model and material; the band is their smallest and largest of 9. Tolerance: the
 * root is found to 1e-13 in ln sigma (1e-12 leaves room for the closed form's roundings). */
static double p_of(int model, double Y, double nu, double chi) {
  double Es = Y / (2 * (1 - nu * nu)), base = pow(chi, 5.0 / 3) / pow(Es, 2.0 / 3);
  double c[3] = {0.09 * pow(M_PI, 5.0 / 3) * pow(9.0 / 16, 1.0 / 3), 8 * M_PI / 3 * 1.07 * 1.07,
                 1.84 * 1.84 / 2};
  return c[model] * base * pow(0.25, 4.0 / 3); /* R = sigma/4: p sigma^(4/3) */
}
static void test_band(void) {
  char o1[] = "collisions.epsilon=1", o2[] = "disk.sigma_c_min_m=1e-11";
  char *a[] = {o1, o2}; /* chokshi on silica: sigma_c = 0.18 nm */
  struct dg_astro_result r;
  int st = dg_astro_estimate(scene(BASE, 2, a), &r);
  CHECK(st == 0 && r.B == 1, "epsilon = 1: T_1 = T_g", "st %d B %g", st, r.B);
  double kT = kB * 287.5, lo = INFINITY, hi = 0;
  int lo_at[2] = {-1, -1}, hi_at[2] = {-1, -1};
  const double mat[3][4] = {{2315, 1.7e9, 0.25, 0.0137}, {2000, 5.4e10, 0.17, 0.2},
                            {1000, 7e9, 0.25, 0.19}};
  for (int j = 0; j < 3; j++)
    for (int mo = 0; mo < 3; mo++) {
      double sc = pow(kT / p_of(mo, mat[j][1], mat[j][2], mat[j][3]), 0.75);
      if (j == 0) {
        char name[96];
        snprintf(name, sizeof name, "sigma_c under model %s = (k_B T_g/p)^(3/4)",
                 dg_adhesion_name[mo]);
        CHECK_REL(r.sigma_c_model_m[mo], sc, 1e-12, name);
      }
      if (sc < lo) lo = sc, lo_at[0] = mo, lo_at[1] = j;
      if (sc > hi) hi = sc, hi_at[0] = mo, hi_at[1] = j;
    }
  CHECK_REL(r.sigma_c_band_min_m, lo, 1e-12, "band: smallest of the 9 closed forms");
  CHECK_REL(r.sigma_c_band_max_m, hi, 1e-12, "band: largest of the 9 closed forms");
  CHECK(r.sigma_c_band_found == 9 && r.band_max_at[0] == hi_at[0] && r.band_max_at[1] == hi_at[1] &&
            r.band_min_at[0] == lo_at[0] && r.band_min_at[1] == lo_at[1],
        "band ends: where the closed forms put them",
        "found %d max %d/%d min %d/%d", r.sigma_c_band_found, r.band_max_at[0], r.band_max_at[1],
        r.band_min_at[0], r.band_min_at[1]);
  CHECK(r.sigma_c_m == r.sigma_c_model_m[DG_ADH_PAPER], "sigma_c_m is the paper model's",
        "%g %g", r.sigma_c_m, r.sigma_c_model_m[0]);
}

/* A viscoelastic point whose own T_1 is fine (0.1 um, A = 1e-10 s, 300 K) while the series
 * fails at the small end of the critical-size search (1 nm): the point's results, the failed
 * sizes counted as outside the model's range, and the crossing where the model holds. */
static void test_visco_outside(void) {
  struct dg_scene *s = scene("[disk]\nT_g_K = 300\nn_g_m3 = 1e14\nsigma_m = 1e-7\n"
                             "[collisions]\nmodel = viscoelastic\n[material]\nA_s = 1e-10\n",
                             0, NULL);
  struct dg_astro_result r;
  int st = dg_astro_estimate(s, &r);
  CHECK(st == 0, "viscoelastic 0.1 um, A = 1e-10 s, 300 K: the estimate runs", "status %d %s",
        st, st ? dg_error_message() : "");
  CHECK(r.sigma_c_outside > 0 && r.sigma_c_outside < 49 && strstr(r.sigma_c_why, "sigma = 1e-09"),
        "the sizes where the series fails are counted, the first named", "%d: %s",
        r.sigma_c_outside, r.sigma_c_why);
  CHECK(r.sigma_c_status == 0 && r.B > 0 && r.B < 1, "a crossing where the model holds",
        "status %d sigma_c %g B %g", r.sigma_c_status, r.sigma_c_m, r.B);
  char o1[] = "disk.sigma_c_max_m=3e-9";
  char *a[] = {o1};
  st = dg_astro_estimate(scene("[disk]\nT_g_K = 300\nn_g_m3 = 1e14\nsigma_m = 1e-7\n"
                               "[collisions]\nmodel = viscoelastic\n[material]\nA_s = 1e-10\n",
                               1, a), &r);
  CHECK(st == 0 && r.sigma_c_status == 3 && isnan(r.sigma_c_m) && r.sigma_c_outside == 49,
        "searched only where the series fails: status 3, no sigma_c", "st %d status %d out %d",
        st, r.sigma_c_status, r.sigma_c_outside);
}

static void test_required(void) {
  struct dg_scene *s =
      scene("[disk]\nT_g_K = 300\nn_g_m3 = 1e14\n[collisions]\nepsilon = 0.5\n", 0, NULL);
  int st = dg_astro_require(s);
  CHECK(st == DG_EINPUT && strstr(dg_error_message(), "disk.sigma_m"),
        "estimate needs disk.sigma_m", "%s", dg_error_message());
}

/* The corners of sweeps/paper-relaxation.ini: tau over the manifest's points, with the
 * extremes at the corners the scaling tau ~ sigma rho / (n_g sqrt(T_g)) predicts, values from
 * the hand formula. Printed for the comparison in docs/estimate.md with the paper's 0.2 h - 100 yr (1 um)
 * and 1.5 h - 450 yr (5 um) (docs/corrections.md §14). */
static void test_relaxation_corners(void) {
  struct dg_manifest m;
  int st = dg_manifest_load(&m, "sweeps/paper-relaxation.ini");
  CHECK(st == 0, "paper-relaxation manifest loads", "%s", st ? dg_error_message() : "ok");
  if (st) return;
  int *ch = malloc(m.nkeys * sizeof *ch);
  char **ov = malloc(m.nkeys * sizeof *ov);
  for (int i = 0; i < m.nkeys; i++) ov[i] = malloc(256);
  double lo[2] = {INFINITY, INFINITY}, hi[2] = {0, 0};
  double lo_at[2][4], hi_at[2][4];
  for (long p = 0; p < m.npoints; p++) {
    dg_manifest_choice(&m, p, ch);
    for (int i = 0; i < m.nkeys; i++)
      snprintf(ov[i], 256, "%s=%s", m.keys[i].key, m.keys[i].value[ch[i]]);
    static struct dg_scene s;
    if (dg_scene_load(&s, "/dev/null", m.nkeys, ov)) continue;
    s.mixture.kmax = 1;
    struct dg_astro_result r;
    if (dg_astro_estimate(&s, &r)) continue;
    int k = s.disk.sigma_m > 2e-6;
    double at[4] = {s.disk.n_g_m3, s.disk.T_g_K, s.material.rho_kg_m3, r.tau_s};
    if (r.tau_s < lo[k]) lo[k] = r.tau_s, memcpy(lo_at[k], at, sizeof at);
    if (r.tau_s > hi[k]) hi[k] = r.tau_s, memcpy(hi_at[k], at, sizeof at);
  }
  const char *paper[2] = {"0.2 h to 100 yr", "1.5 h to 450 yr"};
  for (int k = 0; k < 2; k++) {
    double sg = k ? 5e-6 : 1e-6;
    struct hand a = hand1(400, 1e16, sg, 40, 1e-3, 1000, 2e9, 0.25, 0.01, 0.5);
    struct hand b = hand1(50, 1e10, sg, 40, 1e-3, 3000, 2e9, 0.25, 0.01, 0.5);
    char name[96];
    snprintf(name, sizeof name, "tau min for %g um at n_g 1e16, 400 K, 1000 kg/m^3", sg * 1e6);
    CHECK(lo_at[k][0] == 1e16 && lo_at[k][1] == 400 && lo_at[k][2] == 1000 &&
              fabs(lo[k] / a.tau - 1) < 1e-13,
          name, "tau = %.6g s = %.6g h at n_g %g, T_g %g, rho %g (paper: %s)", lo[k], lo[k] / 3600,
          lo_at[k][0], lo_at[k][1], lo_at[k][2], paper[k]);
    snprintf(name, sizeof name, "tau max for %g um at n_g 1e10, 50 K, 3000 kg/m^3", sg * 1e6);
    CHECK(hi_at[k][0] == 1e10 && hi_at[k][1] == 50 && hi_at[k][2] == 3000 &&
              fabs(hi[k] / b.tau - 1) < 1e-13,
          name, "tau = %.6g s = %.6g yr at n_g %g, T_g %g, rho %g (paper: %s)", hi[k],
          hi[k] / (365.25 * 86400), hi_at[k][0], hi_at[k][1], hi_at[k][2], paper[k]);
  }
  /* tau ~ sigma: the 5 um range is exactly 5 times the 1 um range (the paper's is 7.5 and 4.5) */
  CHECK_REL(lo[1] / lo[0], 5.0, 1e-13, "tau(5 um)/tau(1 um) = 5 at the lower corner");
  CHECK_REL(hi[1] / hi[0], 5.0, 1e-13, "tau(5 um)/tau(1 um) = 5 at the upper corner");
  for (int i = 0; i < m.nkeys; i++) free(ov[i]);
  free(ov);
  free(ch);
  dg_manifest_free(&m);
}

int main(void) {
  snprintf(scene_path, sizeof scene_path, "/tmp/test_astro.%ld.ini", (long)getpid());
  test_point();
  test_drag();
  test_mass_ratio_and_K();
  test_critical();
  test_mmsn();
  test_visco();
  test_constants();
  test_adhesion_models();
  test_presets();
  test_band();
  test_visco_outside();
  test_required();
  test_relaxation_corners();
  remove(scene_path);
  CHECK_DONE();
}
