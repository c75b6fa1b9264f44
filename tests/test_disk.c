/* test_disk.c: disk units (src/disk.c, docs/disk.md): size bins in SI, the one-bin steady
 * state against `estimate`, a size_list of k-mer diameters against the k-mer mixture, the
 * bins of size_power against their integrals, and times and temperatures in SI in evolve.
 * Tolerances: steady.tol = 1e-12 (Newton residual) and evolve.rtol = 1e-10 bound the
 * solvers' own errors; 1e-9 relative leaves them a factor of 100 or more (numerics). */
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "check.h"
#include "disk.h"
#include "engine.h"
#include "records.h"

static char dir[] = "/tmp/dg_test_disk_XXXXXX";

static const char *ONE_SIZE =
    "[mixture]\nkmax = 1\n[disk]\nT_g_K = 150\nn_g_m3 = 1e20\nsigma_m = 2e-8\n"
    "dust_to_gas = 1e-2\nsigma_c_min_m = 1e-8\n[collisions]\nmodel = constant\nepsilon = 0.6\n";

/* One bin: the full system is EqT1, so steady's T_K equals estimate's T1_K. */
static void test_one_bin(void) {
  static struct dg_scene s;
  const char *models[][3] = {{"collisions.model=constant", "disk.r_AU=1", "constant"},
                             {"collisions.model=viscoelastic", "material.A_s=2e-11",
                              "viscoelastic"}};
  for (int m = 0; m < 2; m++) {
    struct dg_record a, b;
    int st = load_scene(&s, dir, "one", ONE_SIZE, models[m][0], models[m][1], NULL);
    int sa = st ? st : run_engine("estimate", &s, &a), sb = st ? st : run_engine("steady", &s, &b);
    double Te = record_scalar(&a, "T1_K"), Ts = record_cell(&b, 0, "T_K");
    char name[128];
    snprintf(name, sizeof name, "one-bin disk steady T_K = estimate T1_K (%s)", models[m][2]);
    CHECK(!sa && !sb && fabs(Ts / Te - 1) < 1e-9 && fabs(Te / 150 - 1) > 1e-3, name,
          "estimate %.15g K, steady %.15g K, rel %.2g (st %d %d: %s)", Te, Ts, Ts / Te - 1,
          sa, sb, sa || sb ? dg_error_message() : "");
    if (m == 1) { /* the pair constant it states: A kappa_11^(2/5) v_u^(1/5), corrected kappa */
      const struct dg_material_params *mt = &s.material;
      double sg = 2e-8, m1 = M_PI * sg * sg * sg * mt->rho_kg_m3 / 6;
      double kappa = pow(1.5, 1.5) * mt->Y_Pa * sqrt(sg / 4) / ((1 - mt->nu * mt->nu) * m1 / 2);
      double vu = sg / record_scalar(&b, "time_unit_s");
      CHECK_REL(record_scalar(&b, "akappa_11"), 2e-11 * pow(kappa, 0.4) * pow(vu, 0.2), 1e-13,
                "a viscoelastic disk scene states its pair constant akappa_11 (docs/corrections.md §2)");
    }
    dg_record_free(&a), dg_record_free(&b);
  }
}

/* A size_list of diameters sigma_1 k^(1/3) with densities n_1 k^-3 is the k-mer mixture of
 * disk.sigma_m = sigma_1: the same T_k (to the solver's tolerance), masses and sizes. */
static void test_list_is_kmers(void) {
  static struct dg_scene s;
  const int K = 30;
  const double sigma1 = 3e-8, n1 = 1e-3 * 1e20;
  char path[256];
  snprintf(path, sizeof path, "%s/kmers.txt", dir);
  FILE *f = fopen(path, "w");
  fprintf(f, "# sigma_m n_m3\n");
  for (int k = 1; k <= K; k++) fprintf(f, "%.17g %.17g\n", sigma1 * cbrt(k), n1 * pow(k, -3.0));
  fclose(f);
  const char *base = "[disk]\nT_g_K = 150\nn_g_m3 = 1e20\n[collisions]\nmodel = constant\n"
                     "epsilon = 0.5\n";
  char t1[512], t2[512];
  snprintf(t1, sizeof t1, "%s[mixture]\ndistribution = size_list\nlist = kmers.txt\n", base);
  snprintf(t2, sizeof t2, "%s[mixture]\nkmax = %d\n", base, K);
  struct dg_record a, b;
  int st = load_scene(&s, dir, "list", t1, NULL);
  int sa = st ? st : run_engine("steady", &s, &a);
  /* the k-mer scene of the same gas: n_1 = dust_to_gas n_g */
  st = load_scene(&s, dir, "kmer", t2, "disk.sigma_m=3e-8", "disk.dust_to_gas=1e-3", NULL);
  int sb = st ? st : run_engine("steady", &s, &b);
  double worst = 0, wm = 0;
  for (long r = 0; !sa && !sb && r < K; r++) {
    worst = fmax(worst, fabs(record_cell(&a, r, "T_K") / record_cell(&b, r, "T_K") - 1));
    wm = fmax(wm, fabs(record_cell(&a, r, "m_kg") / record_cell(&b, r, "m_kg") - 1));
  }
  double spread = !sa ? record_cell(&a, K - 1, "T_K") / record_cell(&a, 0, "T_K") - 1 : NAN;
  CHECK(!sa && !sb && a.nrow == K && b.nrow == K && worst < 1e-9 && wm < 1e-14 &&
            fabs(spread) > 1e-3,
        "size_list of diameters sigma_1 k^(1/3) = the k-mer mixture",
        "max |dT/T| %.2g, max |dm/m| %.2g, T_30/T_1 - 1 = %.3g (st %d %d %s)", worst, wm,
        spread, sa, sb, sa || sb ? dg_error_message() : "");
  dg_record_free(&a), dg_record_free(&b);
}

/* size_power: bin j of [e_j, e_j r] holds N_j = A int s^-q ds grains of mass
 * M_j/N_j = (pi rho/6) int s^(3-q) ds / int s^-q ds (integrals by Simpson's rule here), and
 * the total is the dust-to-gas ratio. */
static double simpson(double a, double b, double p) {
  int n = 2000;
  double h = (b - a) / n, sum = pow(a, p) + pow(b, p);
  for (int i = 1; i < n; i++) sum += (i % 2 ? 4 : 2) * pow(a + i * h, p);
  return sum * h / 3;
}

static void test_power_bins(void) {
  static struct dg_scene s;
  const char *qs[] = {"mixture.q=3.5", "mixture.q=1", "mixture.q=4"}; /* 1, 4: the log forms */
  for (int iq = 0; iq < 3; iq++) {
    int st = load_scene(&s, dir, "pow",
                  "[mixture]\ndistribution = size_power\nsigma_min_m = 1e-8\nsigma_max_m = "
                  "2e-5\nbins = 12\n[disk]\nT_g_K = 100\nn_g_m3 = 1e18\ndust_to_gas = 0.01\n"
                  "dust_to_gas_by = mass\n[collisions]\nepsilon = 0.8\n",
                  qs[iq], NULL);
    struct dg_disk d;
    if (!st) st = dg_disk_create(&d, &s);
    double q = s.mixture.q, rho = s.material.rho_kg_m3, r = pow(2e3, 1.0 / 12), worst = 0;
    double N0 = simpson(1e-8, 1e-8 * r, -q), mass = 0;
    for (int j = 0; !st && j < 12; j++) {
      double e = 1e-8 * pow(r, j), N = simpson(e, e * r, -q);
      double m = M_PI * rho / 6 * simpson(e, e * r, 3 - q) / N;
      worst = fmax(worst, fabs(d.m_kg[j] / m - 1));
      worst = fmax(worst, fabs((d.n_m3[j] / d.n_m3[0]) / (N / N0) - 1));
      worst = fmax(worst, fabs(M_PI * rho / 6 * pow(d.sigma_m[j], 3) / d.m_kg[j] - 1));
      if (!(d.sigma_m[j] > e && d.sigma_m[j] < e * r)) worst = INFINITY;
      mass += d.n_m3[j] * d.m_kg[j];
    }
    double d2g = st ? NAN : mass / (1e18 * d.m_g_kg);
    char name[128];
    snprintf(name, sizeof name, "size_power bins against their integrals (%s)", qs[iq]);
    /* Simpson with 2000 panels over a bin: error ~1e-13 relative */
    CHECK(!st && worst < 1e-9 && fabs(d2g / 0.01 - 1) < 1e-12, name,
          "max rel dev %.2g, dust-to-gas by mass %.15g (st %d)", worst, d2g, st);
    if (!st) dg_disk_free(&d);
  }
}

/* evolve in SI: one bin, elastic grains (no cooling): T(t) = T_g + (T0 - T_g) e^(-t/tau)
 * with tau = tau_s of steady's table, t in s and T in K. */
static void test_evolve_si(void) {
  static struct dg_scene s, s2;
  struct dg_record a, b;
  int st = load_scene(&s2, dir, "ev2", ONE_SIZE, "collisions.epsilon=1", NULL);
  int sb = st ? st : run_engine("steady", &s2, &b);
  double tau = sb ? NAN : record_cell(&b, 0, "tau_s"), worst = 0;
  char te[64];
  snprintf(te, sizeof te, "evolve.t_end=%.17g", 3 * tau);
  st = load_scene(&s, dir, "ev", ONE_SIZE, "collisions.epsilon=1", "evolve.T0=600", te,
            "evolve.samples=11", NULL);
  int sa = st ? st : run_engine("evolve", &s, &a);
  for (long r = 0; !sa && r < a.nrow; r++) {
    double t = record_cell(&a, r, "t_s"), T = record_cell(&a, r, "T_1_K");
    worst = fmax(worst, fabs(T / (150 + 450 * exp(-t / tau)) - 1));
  }
  CHECK(!sa && !sb && a.nrow == 11 && worst < 1e-8 && tau > 0 && isfinite(tau),
        "evolve in SI: T_K(t_s) = T_g + (T0 - T_g) exp(-t/tau_s)",
        "max rel dev %.2g, tau = %.3g s (st %d %d %s)", worst, tau, sa, sb,
        sa || sb ? dg_error_message() : "");
  dg_record_free(&a), dg_record_free(&b);
}

int main(void) {
  if (!mkdtemp(dir)) return 1;
  test_one_bin();
  test_list_is_kmers();
  test_power_bins();
  test_evolve_si();
  char cmd[300];
  snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
  if (system(cmd)) return 1;
  CHECK_DONE();
}
