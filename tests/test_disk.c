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

/* The estimator's k-mers (dg_disk_kmers, refilled at each diameter of its search) and a disk
 * scene's (dg_disk_create) go through the one conversion dg_disk_reduce: after a refill at
 * another diameter, the k-mers of disk.sigma_m give the disk scene's reduced mixture and pair
 * constant bit for bit. */
static void test_kmers_one_conversion(void) {
  static struct dg_scene s;
  int st = load_scene(&s, dir, "kmers", ONE_SIZE, "mixture.kmax=6", "disk.dust_to_gas_by=mass",
                      "collisions.model=viscoelastic", "material.A_s=2e-11", NULL);
  struct dg_disk a, b = {0};
  struct dg_mixture ma, mb;
  struct dg_restitution ra = {0}, rb = {0};
  int K = 0, same = 0;
  double *w = NULL, sum_wk;
  if (!st) st = dg_disk_create(&a, &s);
  if (!st && !(st = dg_disk_mixture(&a, &s, &ma, &ra))) {
    if (!(st = dg_kmer_weights(&s, &K, &w, &sum_wk)) &&
        !(st = dg_disk_kmers(&b, &s, &s.material, 7e-8, K, w, sum_wk)) &&
        !(st = dg_disk_kmers(&b, &s, &s.material, s.disk.sigma_m, K, w, sum_wk)) &&
        !(st = dg_mixture_alloc(&mb, K))) {
      if (!(st = dg_restitution_create(&rb, &s.collisions))) {
        dg_disk_reduce(&b, &s, &mb, &rb);
        same = K == ma.K && ra.akappa == rb.akappa && ra.akappa > 0;
        for (int j = 0; same && j < K; j++)
          same = ma.n[j] == mb.n[j] && ma.m[j] == mb.m[j] && ma.sigma[j] == mb.sigma[j] &&
                 ma.gamma[j] == mb.gamma[j] && ma.x[j] == mb.x[j] && ma.c[j] == mb.c[j] &&
                 ma.p[j] == mb.p[j] && a.n_m3[j] == b.n_m3[j] && a.m_kg[j] == b.m_kg[j];
        dg_restitution_free(&rb);
      }
      dg_mixture_free(&mb);
    }
    dg_restitution_free(&ra), dg_mixture_free(&ma), dg_disk_free(&a);
  }
  free(w), dg_disk_free(&b);
  CHECK(!st && same, "estimator k-mers refilled = disk scene k-mers, bit for bit (one conversion)",
        "st %d (%s), K %d, akappa %.17g %.17g", st, st ? dg_error_message() : "", K, ra.akappa,
        rb.akappa);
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
  CHECK(!sa && !sb && a.table[0].nrow == K && b.table[0].nrow == K && worst < 1e-9 && wm < 1e-14 &&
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
  for (long r = 0; !sa && r < a.table[0].nrow; r++) {
    double t = record_cell(&a, r, "t_s"), T = record_cell(&a, r, "T_1_K");
    worst = fmax(worst, fabs(T / (150 + 450 * exp(-t / tau)) - 1));
  }
  CHECK(!sa && !sb && a.table[0].nrow == 11 && worst < 1e-8 && tau > 0 && isfinite(tau),
        "evolve in SI: T_K(t_s) = T_g + (T0 - T_g) exp(-t/tau_s)",
        "max rel dev %.2g, tau = %.3g s (st %d %d %s)", worst, tau, sa, sb,
        sa || sb ? dg_error_message() : "");
  dg_record_free(&a), dg_record_free(&b);
}

/* A text scalar of a record ("" when missing). */
static const char *record_text(const struct dg_record *r, const char *name) {
  for (int i = 0; i < r->nscalar; i++)
    if (!strcmp(r->scalar[i].name, name) && r->scalar[i].is_text) return r->scalar[i].text;
  return "";
}

/* The user's grids against a hand computation (docs/disk.md, "Size bins"): mass_grid of 3
 * points 1e-18 .. 1e-14 kg is m = 1e-18, 1e-16, 1e-14 kg, sigma = (6 m/(pi rho))^(1/3), log
 * bins around each point (mass edges 1e-19, 1e-17, 1e-15, 1e-13), n_j ~ sigma_j^(1 - q):
 * n_2/n_1 = 100^(-2.5/3) = 10^(-5/3), n_3/n_1 = 10^(-10/3); radii give the diameter scene's
 * bins bit for bit (2 r is exact); a list of radii or of masses the bins of those sizes. The
 * outputs say how the sizes were given; a diameter scene's do not (its outputs unchanged).
 * Tolerance: 4e-15 relative, the rounding of exp(j ln(r)) (|j ln r| <= 9.2, 1.1e-16 each) and
 * of cbrt and pow; dust-to-gas 1e-14 (sums of 3 products). */
static void test_user_grids(void) {
  static struct dg_scene s;
  const char *base = "[disk]\nmodel = mmsn\nr_AU = 1\ndust_to_gas = 0.01\ndust_to_gas_by = mass\n"
                     "[collisions]\nmodel = constant\nepsilon = 0.5\n";
  char text[1024];
  snprintf(text, sizeof text, "%s[mixture]\ndistribution = mass_grid\nm_min_kg = 1e-18\n"
           "m_max_kg = 1e-14\nbins = 3\n", base);
  struct dg_disk d;
  int st = load_scene(&s, dir, "grid", text, NULL);
  if (!st) st = dg_disk_create(&d, &s);
  double rho = s.material.rho_kg_m3, worst = 0, mass = 0;
  const double m[] = {1e-18, 1e-16, 1e-14}, ratio[] = {1, pow(10, -5.0 / 3), pow(10, -10.0 / 3)};
  const double edge[] = {1e-19, 1e-17, 1e-15, 1e-13};
  for (int j = 0; !st && j < 3; j++) {
    worst = fmax(worst, fabs(d.m_kg[j] / m[j] - 1));
    worst = fmax(worst, fabs(d.sigma_m[j] / cbrt(6 * m[j] / (M_PI * rho)) - 1));
    worst = fmax(worst, fabs(d.n_m3[j] / d.n_m3[0] / ratio[j] - 1));
    mass += d.n_m3[j] * d.m_kg[j];
  }
  for (int j = 0; !st && j < 4; j++)
    worst = fmax(worst, fabs(d.sigma_edge_m[j] / cbrt(6 * edge[j] / (M_PI * rho)) - 1));
  double d2g = st ? NAN : mass / (d.n_g_m3 * d.m_g_kg);
  CHECK(!st && d.K == 3 && worst < 4e-15 && fabs(d2g / 0.01 - 1) < 1e-14,
        "mass_grid 1e-18..1e-14 kg, 3 points: the masses, diameters, edges and abundances by hand",
        "max rel dev %.2g, dust-to-gas %.15g (st %d %s)", worst, d2g, st, st ? dg_error_message() : "");
  if (!st) dg_disk_free(&d);
  struct dg_record a, b;
  int sa = st ? st : run_engine("steady", &s, &a);
  CHECK(!sa && !strcmp(record_text(&a, "size_convention"), "diameter") &&
            !strcmp(record_text(&a, "sizes_given_as"), "mass") && a.table[0].nrow == 3 &&
            record_cell(&a, 2, "m_kg") == 1e-14,
        "mass_grid: steady says size_convention = diameter, sizes_given_as = mass",
        "'%s' '%s' (st %d)", record_text(&a, "size_convention"), record_text(&a, "sizes_given_as"), sa);
  if (!sa) dg_record_free(&a);

  /* radii: the diameter scene's bins bit for bit */
  snprintf(text, sizeof text, "%s[mixture]\ndistribution = size_power\nbins = 5\n", base);
  struct dg_disk dr, dd;
  int s1 = load_scene(&s, dir, "rad", text, "mixture.radius_min_m=5e-9", "mixture.radius_max_m=1e-5", NULL);
  if (!s1) s1 = dg_disk_create(&dr, &s);
  sa = s1 ? s1 : run_engine("steady", &s, &a);
  /* the resolved scene (HDF5's `scene`) loads again: the radius keys, not their diameters */
  int resolved = !s1 && strstr(s.resolved, "radius_min_m = 5") && !strstr(s.resolved, "sigma_min_m");
  int s2 = load_scene(&s, dir, "dia", text, "mixture.sigma_min_m=1e-8", "mixture.sigma_max_m=2e-5", NULL);
  if (!s2) s2 = dg_disk_create(&dd, &s);
  int sb = s2 ? s2 : run_engine("steady", &s, &b);
  int same = !s1 && !s2 && dr.K == 5 && dd.K == 5;
  for (int j = 0; same && j < 5; j++)
    same = dr.sigma_m[j] == dd.sigma_m[j] && dr.m_kg[j] == dd.m_kg[j] && dr.n_m3[j] == dd.n_m3[j];
  CHECK(same && !sa && !sb && !strcmp(record_text(&a, "sizes_given_as"), "radius") &&
            !strcmp(record_text(&a, "size_convention"), "diameter") &&
            !strcmp(record_text(&b, "size_convention"), "diameter") &&
            !record_text(&b, "sizes_given_as")[0] && resolved,
        "size_power from radii 5e-9..1e-5 m: the bins of diameters 1e-8..2e-5 m bit for bit; "
        "both outputs say size_convention = diameter, only the radius scene's sizes_given_as = "
        "radius; the resolved scene keeps the radii", "same %d resolved %d (st %d %d %d %d)", same, resolved, s1, s2, sa, sb);
  if (!s1) dg_disk_free(&dr);
  if (!s2) dg_disk_free(&dd);
  if (!sa) dg_record_free(&a);
  if (!sb) dg_record_free(&b);

  /* lists of radii and of masses */
  const double sig[] = {2e-8, 5e-8, 3e-7};
  for (int u = 1; u <= 2; u++) {
    char path[256];
    snprintf(path, sizeof path, "%s/l%d.txt", dir, u);
    FILE *f = fopen(path, "w");
    for (int j = 0; j < 3; j++)
      fprintf(f, "%.17g %g\n", u == 1 ? sig[j] / 2 : M_PI / 6 * 2000 * pow(sig[j], 3), 1.0 + j);
    fclose(f);
    snprintf(text, sizeof text, "%s[mixture]\ndistribution = size_list\nlist = l%d.txt\n"
             "list_size = %s\n", base, u, u == 1 ? "radius" : "mass");
    st = load_scene(&s, dir, "list", text, NULL);
    if (!st) st = dg_disk_create(&d, &s);
    worst = 0;
    for (int j = 0; !st && j < 3; j++) {
      double mj = M_PI / 6 * 2000 * pow(sig[j], 3);
      worst = fmax(worst, fabs(d.sigma_m[j] / sig[j] - 1));
      worst = fmax(worst, fabs(d.m_kg[j] / mj - 1));
      worst = fmax(worst, fabs(d.n_m3[j] / d.n_m3[0] / (1.0 + j) - 1));
    }
    CHECK(!st && d.K == 3 && worst < 4e-15 && !d.sigma_edge_m,
          u == 1 ? "size_list of radii (list_size = radius): diameters 2 a, masses by hand"
                 : "size_list of masses (list_size = mass): the masses, diameters by hand",
          "max rel dev %.2g (st %d %s)", worst, st, st ? dg_error_message() : "");
    if (!st) dg_disk_free(&d);
  }

  /* estimate from a radius */
  static const char *ONE_R =
      "[mixture]\nkmax = 1\n[disk]\nT_g_K = 150\nn_g_m3 = 1e20\nradius_m = 1e-8\n"
      "dust_to_gas = 1e-2\nsigma_c_min_m = 1e-8\n[collisions]\nmodel = constant\nepsilon = 0.6\n";
  st = load_scene(&s, dir, "estr", ONE_R, NULL);
  sa = st ? st : run_engine("estimate", &s, &a);
  st = load_scene(&s, dir, "estd", ONE_SIZE, NULL);
  sb = st ? st : run_engine("estimate", &s, &b);
  CHECK(!sa && !sb && record_scalar(&a, "sigma_m") == 2e-8 &&
            record_scalar(&a, "T1_K") == record_scalar(&b, "T1_K") &&
            !strcmp(record_text(&a, "sizes_given_as"), "radius"),
        "estimate with disk.radius_m = 1e-8: sigma_m = 2e-8 and the same T1_K as disk.sigma_m = 2e-8",
        "sigma_m %g, T1_K %.17g vs %.17g (st %d %d)", record_scalar(&a, "sigma_m"),
        record_scalar(&a, "T1_K"), record_scalar(&b, "T1_K"), sa, sb);
  if (!sa) dg_record_free(&a);
  if (!sb) dg_record_free(&b);

  /* refused, naming the key */
  static const char *const bad[][3] = {
      {"mixture.radius_min_m=5e-9", "mixture.sigma_min_m=1e-8", "mixture.radius_min_m"},
      {"mixture.m_max_kg=1e-18", NULL, "mixture.m_max_kg"},
      {"mixture.bins=1", NULL, "mixture.bins"},
      {"mixture.sigma_min_m=1e-8", NULL, "mixture.sigma_min_m"},
      {"mixture.list_size=radius", NULL, "mixture.list_size"}};
  snprintf(text, sizeof text, "%s[mixture]\ndistribution = mass_grid\nm_min_kg = 1e-18\n"
           "m_max_kg = 1e-14\nbins = 3\n", base);
  for (size_t j = 0; j < sizeof bad / sizeof *bad; j++) {
    char ptext[1024];
    snprintf(ptext, sizeof ptext, "%s[mixture]\ndistribution = size_power\nsigma_max_m = 2e-5\n"
             "bins = 3\n", base);
    st = load_scene(&s, dir, "bad", j == 0 ? ptext : text, bad[j][0], bad[j][1], NULL);
    char name[160];
    snprintf(name, sizeof name, "%s%s%s: refused naming %s", bad[j][0], bad[j][1] ? " " : "",
             bad[j][1] ? bad[j][1] : "", bad[j][2]);
    CHECK(st == DG_EINPUT && strstr(dg_error_message(), bad[j][2]), name, "%s", dg_error_message());
  }
}

int main(void) {
  if (!mkdtemp(dir)) return 1;
  test_one_bin();
  test_kmers_one_conversion();
  test_list_is_kmers();
  test_power_bins();
  test_evolve_si();
  test_user_grids();
  char cmd[300];
  snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
  if (system(cmd)) return 1;
  CHECK_DONE();
}
