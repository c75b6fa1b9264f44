/* test_sticking.c: the sticking matrix (sticking.c) and the steady engine's sticking output
 * (theory_engine.c; docs/sticking.md).
 * (a) T_eff = (m_i T_k + m_k T_i)/(m_k + m_i) against a Monte Carlo of collisions between
 *     Maxwellians (mass ratio 1e3, temperature ratio 10, both ways), and the pair collision
 *     rate against the sampled mean relative speed; the collision weighting of the summary
 *     (splitting a bin into two equal halves changes no collision-weighted fraction).
 * (b) W_ad, T_eff, f_stick symmetric; W_ad of equal sizes is estimate's monomer W_ad.
 * (c) steady on a one-bin disk scene: f_stick_self is estimate's f_stick; steady -o writes
 *     the datasets, units and attributes (read back with the HDF5 library).
 * (d) every rule of output.pairs.
 * Tolerances: Monte Carlo, 4 standard errors of the sample (mean: s/sqrt(N); probabilities:
 * binomial sqrt(p(1-p)/N)); same closed form with the same arguments: exact; sums in another
 * order: 1e-13 relative (tens of roundings of 1.1e-16); two solvers of one equation: see
 * test_one_bin. */
#include <hdf5.h>
#include <hdf5_hl.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "constants.h"
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>

#include "astro.h"
#include "check.h"
#include "si.h"
#include "engine.h"
#include "records.h"
#include "sticking.h"

static const double kB = DG_K_B;
static char dir[64], scene_path[96], bin[1024];

/* One bin, as estimate takes it (the smallest size of the 1 AU MMSN that sticks is near). */
static const char *ONE = "[disk]\nmodel = mmsn\nr_AU = 1\nsigma_m = 3e-8\ndust_to_gas = 0.01\n"
                         "dust_to_gas_by = mass\n[collisions]\nmodel = constant\nepsilon = 0.5\n";
/* Six MRN bins from 10 nm to 20 um: the small ones bounce, the large ones stick. */
static const char *SIX = "[mixture]\ndistribution = size_power\nsigma_min_m = 1e-8\n"
                         "sigma_max_m = 2e-5\nbins = 6\n[disk]\nmodel = mmsn\nr_AU = 1\n"
                         "dust_to_gas = 0.01\ndust_to_gas_by = mass\n"
                         "[collisions]\nmodel = constant\nepsilon = 0.5\n";
static const char *REDUCED = "[mixture]\nkmax = 3\n[gas]\nT_g = 1\n[collisions]\nepsilon = 0.5\n";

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
  return &s;
}

static double scalar(const struct dg_record *r, const char *name) {
  for (int i = 0; i < r->nscalar; i++)
    if (!strcmp(r->scalar[i].name, name)) return r->scalar[i].v;
  return -INFINITY; /* missing: fails every comparison below */
}

/* Column `name` of the record's first table, and a cell of it. */
static int column(const struct dg_record *r, const char *name) {
  for (int c = 0; r->ntable && c < r->table[0].ncol; c++)
    if (!strcmp(r->table[0].col[c].name, name)) return c;
  return -1;
}

static double cell(const struct dg_record *r, long row, const char *name) {
  int c = column(r, name);
  const struct dg_record_table *t = &r->table[0];
  return c < 0 || row >= t->nrow ? -INFINITY : t->cell[(size_t)row * t->ncol + c];
}

/* (a) Collisions between Maxwellians at (m_k, T_k) and (m_i, T_i): velocities Gaussian with
 * variance T/m per component, the normal e uniform on the sphere, each pair kept with
 * probability |g.e|/C (the collision rate's weight; C = 10 sqrt(s2), above which |g.e| lies
 * with probability 2e-23: counted, and must not happen). E = mu (g.e)^2/2. */
static void test_monte_carlo(double mk, double mi, double Tk, double Ti, unsigned long seed) {
  gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(rng, seed);
  double s2 = Tk / mk + Ti / mi, C = 10 * sqrt(s2), mu = mk * mi / (mk + mi);
  double Teff = dg_pair_T_eff(mk, mi, Tk, Ti);
  const double Wf[3] = {0.3, 1, 3}; /* W / T_eff */
  long N = 0, draws = 0, over = 0, below[3] = {0};
  double sE = 0, sE2 = 0, sg = 0, sg2 = 0;
  while (N < 200000) {
    double g[3], e[3];
    for (int c = 0; c < 3; c++)
      g[c] = gsl_ran_gaussian(rng, sqrt(Tk / mk)) - gsl_ran_gaussian(rng, sqrt(Ti / mi));
    gsl_ran_dir_3d(rng, &e[0], &e[1], &e[2]);
    double gn = fabs(g[0] * e[0] + g[1] * e[1] + g[2] * e[2]);
    double gm = sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
    draws++, sg += gm, sg2 += gm * gm, over += gn > C;
    if (gsl_rng_uniform(rng) * C >= gn) continue;
    double E = 0.5 * mu * gn * gn;
    N++, sE += E, sE2 += E * E;
    for (int j = 0; j < 3; j++) below[j] += E < Wf[j] * Teff;
  }
  gsl_rng_free(rng);
  char name[160];
  double mean = sE / N, se = sqrt((sE2 / N - mean * mean) / N);
  snprintf(name, sizeof name, "MC m_i/m_k = %g, T_k/T_i = %g: collision-weighted <E> = T_eff",
           mi / mk, Tk / Ti);
  CHECK(fabs(mean - Teff) < 4 * se && over == 0, name,
        "<E> %.6g T_eff %.6g (%.2f standard errors, N %ld); (T_k+T_i)/2 = %.4g, unweighted "
        "mean would be T_eff/2; |g.e| > C %ld times", mean, Teff, (mean - Teff) / se, N,
        0.5 * (Tk + Ti), over);
  for (int j = 0; j < 3; j++) {
    double p = -expm1(-Wf[j]), ph = (double)below[j] / N, sp = sqrt(p * (1 - p) / N);
    snprintf(name, sizeof name, "MC m_i/m_k = %g, T_k/T_i = %g: P(E < %g T_eff) = 1 - exp(-%g)",
             mi / mk, Tk / Ti, Wf[j], Wf[j]);
    CHECK(fabs(ph - p) < 4 * sp, name, "sampled %.5f formula %.5f (%.2f binomial errors)", ph, p,
          (ph - p) / sp);
  }
  /* the collision rate: n_k n_i pi sigma_ki^2 <|g|> with unit n and sigma */
  double gbar = sg / draws, sgse = sqrt((sg2 / draws - gbar * gbar) / draws);
  double rate = dg_pair_collision_rate(1, 1, 1, 1, mk, mi, Tk, Ti, 0) / M_PI;
  snprintf(name, sizeof name, "MC m_i/m_k = %g, T_k/T_i = %g: collision rate / (pi n n sigma^2) "
           "= <|g|>", mi / mk, Tk / Ti);
  CHECK(fabs(gbar - rate) < 4 * sgse, name, "<|g|> %.6g formula %.6g (%.2f standard errors)",
        gbar, rate, (gbar - rate) / sgse);
}

static double grain_mass(double sigma) { return M_PI / 6 * sigma * sigma * sigma * 2000; }

/* (a) The summary's weights are collision rates: bin A split into two bins of half its
 * density is the same dust, so the collision-weighted fractions must not change (a bin's
 * pairs with itself count half: n_k^2/2 pairs). (b) symmetry. */
static void test_matrix(void) {
  struct dg_material_params mt = {.rho_kg_m3 = 2000, .Y_Pa = 2e9, .nu = 0.25, .chi_J_m2 = 0.01,
                                 .W_ad_scale = 1};
  double sig[4] = {1e-8, 1e-8, 3e-8, 1e-6}, m[4], T[4], n[4] = {5e10, 5e10, 1e9, 1e4};
  double Tf[4] = {1, 1, 0.9, 0.5};
  for (int k = 0; k < 4; k++) m[k] = grain_mass(sig[k]), T[k] = kB * 280 * Tf[k];
  struct dg_sticking whole, split;
  double nw[3] = {n[0] + n[1], n[2], n[3]};
  if (dg_sticking_create(&whole, &mt, 3, sig + 1, m + 1, T + 1) ||
      dg_sticking_create(&split, &mt, 4, sig, m, T)) {
    printf("FAIL fixture: %s\n", dg_error_message());
    exit(1);
  }
  struct dg_sticking_summary a, b;
  dg_sticking_summarize(&whole, sig + 1, m + 1, nw, T + 1, &a);
  dg_sticking_summarize(&split, sig, m, n, T, &b);
  CHECK(fabs(a.bounce_collision_fraction - b.bounce_collision_fraction) <=
                1e-13 * a.bounce_collision_fraction &&
            fabs(a.f_stick_collisions - b.f_stick_collisions) <= 1e-13 * a.f_stick_collisions &&
            a.bounce_collision_fraction > 0 && a.bounce_collision_fraction < 1,
        "a bin split in two halves: the same collision-weighted fractions",
        "bounce %.17g / %.17g, f_stick %.17g / %.17g", a.bounce_collision_fraction,
        b.bounce_collision_fraction, a.f_stick_collisions, b.f_stick_collisions);
  int nb = 0;
  for (int k = 0; k < 3; k++)
    for (int i = k; i < 3; i++) nb += whole.bounce[k * 3 + i];
  double first = NAN;
  for (int k = 2; k >= 0; k--)
    if (!whole.bounce[k * 3 + k]) first = sig[1 + k];
  CHECK(a.bounce_pair_fraction == nb / 6.0 && a.sigma_stick_self_m == first && nb > 0 && nb < 6,
        "bounce_pair_fraction counts pairs k <= i; sigma_stick_self_m the smallest self-sticking",
        "%g (%d of 6), %g m (want %g)", a.bounce_pair_fraction, nb, a.sigma_stick_self_m, first);
  int sym = 1;
  for (int k = 0; k < 4; k++)
    for (int i = 0; i < 4; i++) {
      int e = k * 4 + i, f = i * 4 + k;
      sym &= split.W_ad_J[e] == split.W_ad_J[f] && split.T_eff_J[e] == split.T_eff_J[f] &&
             split.f_stick[e] == split.f_stick[f] && split.bounce[e] == split.bounce[f];
    }
  CHECK(sym, "W_ad, T_eff, f_stick, bounce symmetric in (k, i)", "4 x 4, exact");
  int same = 1;
  for (int k = 0; k < 4; k++) same &= split.T_eff_J[k * 4 + k] == T[k];
  CHECK(same, "T_eff of a bin with itself is T_k", "exact");
  /* (b) W_ad(k, k) is estimate's monomer W_ad at disk.sigma_m = sigma_k */
  for (int k = 2; k < 4; k++) {
    char ov[64], *o = ov;
    snprintf(ov, sizeof ov, "disk.sigma_m=%.17g", sig[k]);
    struct dg_scene *s = scene(ONE, 1, &o);
    struct dg_astro_result r;
    int st = dg_astro_estimate(s, &r);
    char name[96];
    snprintf(name, sizeof name, "W_ad(k, k) = estimate's monomer W_ad, sigma = %g m", sig[k]);
    CHECK(!st && r.W_ad_J == split.W_ad_J[k * 4 + k], name, "%.17g J / %.17g J", r.W_ad_J,
          split.W_ad_J[k * 4 + k]);
  }
  /* (b') the same with another adhesion model: matrix and estimate share the rule */
  struct dg_material_params tn = mt;
  tn.adhesion = DG_ADH_THORNTON_NING, tn.W_ad_scale = 3;
  struct dg_sticking tm;
  dg_sticking_create(&tm, &tn, 4, sig, m, T);
  for (int k = 2; k < 4; k++) {
    char ov[64], o2[] = "material.adhesion=thornton_ning", o3[] = "material.W_ad_scale=3";
    char *o[] = {ov, o2, o3};
    snprintf(ov, sizeof ov, "disk.sigma_m=%.17g", sig[k]);
    struct dg_astro_result r;
    int st = dg_astro_estimate(scene(ONE, 3, o), &r);
    char name[112];
    snprintf(name, sizeof name, "thornton_ning x 3: W_ad(k, k) = estimate's, sigma = %g m", sig[k]);
    CHECK(!st && r.W_ad_J == tm.W_ad_J[k * 4 + k] && r.W_ad_J != split.W_ad_J[k * 4 + k], name,
          "%.17g J / %.17g J", r.W_ad_J, tm.W_ad_J[k * 4 + k]);
  }
  dg_sticking_free(&tm);
  /* every pair bounces: no size sticks to itself */
  double hot[4];
  for (int k = 0; k < 4; k++) hot[k] = 1e6 * T[k];
  struct dg_sticking h;
  dg_sticking_create(&h, &mt, 4, sig, m, hot);
  dg_sticking_summarize(&h, sig, m, n, hot, &b);
  CHECK(isnan(b.sigma_stick_self_m) && b.bounce_pair_fraction == 1 &&
            b.bounce_collision_fraction == 1,
        "all bounce: sigma_stick_self_m = NaN, fractions 1", "%g %g %g", b.sigma_stick_self_m,
        b.bounce_pair_fraction, b.bounce_collision_fraction);
  dg_sticking_free(&h);
  dg_sticking_free(&whole);
  dg_sticking_free(&split);
}

/* (c) One bin: the full system is the single equation, so steady's T_1 is estimate's, and
 * f_stick_self is estimate's f_stick. Both solve that equation to the double precision
 * root (estimate: the cubic's closed form; steady: Newton to steady.tol = 1e-12 relative
 * residual, quadratic, so the last step leaves ~1e-24); |d ln f/d ln T| =
 * (W/T) e^(-W/T)/(1 - e^(-W/T)) < 1, so 1e-12 relative in T bounds f_stick's difference. */
static void test_one_bin(void) {
  struct dg_scene *s = scene(ONE, 0, NULL);
  struct dg_record es, st;
  int a = run_engine("estimate", s, &es), b = run_engine("steady", s, &st);
  double fe = scalar(&es, "f_stick"), fs = cell(&st, 0, "f_stick_self");
  CHECK(!a && !b && st.table[0].nrow == 1 && fe > 0.05 && fe < 0.95 && fabs(fs - fe) <= 1e-12 * fe,
        "one bin: steady's f_stick_self = estimate's f_stick", "%.17g / %.17g (T_1 %.17g K / "
        "%.17g K)", fs, fe, cell(&st, 0, "T_K"), scalar(&es, "T1_K"));
  CHECK(cell(&st, 0, "W_ad_self_J") == scalar(&es, "W_ad_J") &&
            cell(&st, 0, "bounce_self") == scalar(&es, "bounce"),
        "one bin: W_ad_self_J and bounce_self are estimate's W_ad_J and bounce", "%.17g / %.17g, %g / %g",
        cell(&st, 0, "W_ad_self_J"), scalar(&es, "W_ad_J"), cell(&st, 0, "bounce_self"),
        scalar(&es, "bounce"));
  double sig = cell(&st, 0, "sigma_m"), bounce = cell(&st, 0, "bounce_self");
  CHECK(scalar(&st, "f_stick_collisions") == fs && scalar(&st, "bounce_pair_fraction") == bounce &&
            scalar(&st, "bounce_collision_fraction") == bounce &&
            (bounce ? isnan(scalar(&st, "sigma_stick_self_m"))
                    : scalar(&st, "sigma_stick_self_m") == sig),
        "one bin: the summary scalars are the bin's own pair", "f %.17g bounce %g sigma %g",
        scalar(&st, "f_stick_collisions"), scalar(&st, "bounce_collision_fraction"),
        scalar(&st, "sigma_stick_self_m"));
  dg_record_free(&es);
  dg_record_free(&st);
}

/* A string attribute of `loc`, which must be variable-length UTF-8, into v; 0 on success. */
static int h5_string(hid_t loc, const char *name, char *v, size_t len) {
  hid_t a = H5Aopen(loc, name, H5P_DEFAULT);
  v[0] = 0;
  if (a < 0) return -1;
  hid_t t = H5Aget_type(a);
  char *s = NULL;
  int bad = H5Tget_class(t) != H5T_STRING || !H5Tis_variable_str(t) ||
            H5Tget_cset(t) != H5T_CSET_UTF8 || H5Aread(a, t, &s) < 0 || !s;
  if (!bad) snprintf(v, len, "%s", s);
  H5free_memory(s);
  H5Tclose(t);
  H5Aclose(a);
  return bad ? -1 : 0;
}

/* Read a dataset of doubles (at most cap) with its dimensions and units; 0 on success. */
static int h5_read(hid_t f, const char *path, double *v, size_t cap, hsize_t dim[2], int *rank,
                   char *units, size_t ulen) {
  hid_t d = H5Dopen2(f, path, H5P_DEFAULT);
  if (d < 0) return -1;
  hid_t sp = H5Dget_space(d);
  *rank = H5Sget_simple_extent_ndims(sp);
  dim[1] = 1;
  int bad = *rank < 1 || *rank > 2 || H5Sget_simple_extent_dims(sp, dim, NULL) < 0 ||
            dim[0] * (*rank == 2 ? dim[1] : 1) > cap ||
            H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v) < 0;
  bad |= !bad && h5_string(d, "units", units, ulen);
  H5Sclose(sp);
  H5Dclose(d);
  return bad ? -1 : 0;
}

static double h5_attr(hid_t f, const char *name) {
  double v = -INFINITY;
  hid_t a = H5Aopen(f, name, H5P_DEFAULT);
  if (a >= 0) H5Aread(a, H5T_NATIVE_DOUBLE, &v), H5Aclose(a);
  return v;
}

/* (c) steady -o through the program: sticking/ holds the K x K matrices and the bins with
 * their units, the same numbers as the pair table of the same scene (exact: one
 * computation); the scalars are root attributes; the table goes to pairs/ (bins/ without
 * output.pairs). */
static void test_h5(void) {
  char cmd[4096], h5p[128], h5b[128];
  snprintf(h5p, sizeof h5p, "%s/p.h5", dir);
  snprintf(h5b, sizeof h5b, "%s/b.h5", dir);
  struct dg_scene *s = scene(SIX, 0, NULL);
  snprintf(cmd, sizeof cmd, "%s steady %s output.pairs=1 -o %s >/dev/null && %s steady %s -o %s "
           ">/dev/null", bin, scene_path, h5p, bin, scene_path, h5b);
  int rc = system(cmd);
  CHECK(rc == 0, "steady -o runs (with and without output.pairs)", "system() %d", rc);
  if (rc) return;
  char *ov = "output.pairs=1";
  s = scene(SIX, 1, &ov);
  struct dg_record pr;
  int st = run_engine("steady", s, &pr);
  hid_t f = H5Fopen(h5p, H5F_ACC_RDONLY, H5P_DEFAULT);
  CHECK(!st && f >= 0, "the pair table and the file", "%s", st ? dg_error_message() : h5p);
  if (st || f < 0) return;
  enum { K = 6 };
  static const char *const mats[][3] = {{"/sticking/f_stick", "f_stick", "1"},
                                        {"/sticking/W_ad_J", "W_ad_J", "J"},
                                        {"/sticking/T_eff_K", "T_eff_K", "K"}};
  for (int j = 0; j < 3; j++) {
    double v[K * K];
    hsize_t dim[2];
    int rank, ok;
    char units[64], name[128];
    ok = !h5_read(f, mats[j][0], v, K * K, dim, &rank, units, sizeof units) && rank == 2 &&
         dim[0] == K && dim[1] == K && !strcmp(units, mats[j][2]);
    for (long r = 0; ok && r < pr.table[0].nrow; r++) {
      int k = (int)cell(&pr, r, "k") - 1, i = (int)cell(&pr, r, "i") - 1;
      ok = v[k * K + i] == cell(&pr, r, mats[j][1]) && v[i * K + k] == v[k * K + i];
    }
    snprintf(name, sizeof name, "-o %s: %d x %d, units \"%s\", the pair table's values [k][i] "
             "and [i][k]", mats[j][0], K, K, mats[j][2]);
    CHECK(ok, name, "rank %d dims %llu x %llu units \"%s\"", rank, (unsigned long long)dim[0],
          (unsigned long long)dim[1], units);
  }
  static const char *const vecs[][3] = {{"/sticking/sigma_m", "sigma_k_m",
                                         "m (a grain's diameter; radius = sigma/2)"},
                                        {"/sticking/m_kg", NULL, "kg"}};
  for (int j = 0; j < 2; j++) {
    double v[K];
    hsize_t dim[2];
    int rank, ok;
    char units[64], name[128];
    ok = !h5_read(f, vecs[j][0], v, K, dim, &rank, units, sizeof units) && rank == 1 &&
         dim[0] == K && !strcmp(units, vecs[j][2]);
    for (long r = 0; ok && r < pr.table[0].nrow; r++) {
      int k = (int)cell(&pr, r, "k") - 1, i = (int)cell(&pr, r, "i") - 1;
      if (vecs[j][1]) ok = v[k] == cell(&pr, r, "sigma_k_m") && v[i] == cell(&pr, r, "sigma_i_m");
      else ok = fabs(v[k] / grain_mass(cell(&pr, r, "sigma_k_m")) - 1) < 1e-13;
    }
    snprintf(name, sizeof name, "-o %s: %d bins, units \"%s\"", vecs[j][0], K, vecs[j][2]);
    CHECK(ok, name, "rank %d dim %llu units \"%s\"", rank, (unsigned long long)dim[0], units);
  }
  static const char *const sc[] = {"bounce_pair_fraction", "bounce_collision_fraction",
                                   "f_stick_collisions", "sigma_stick_self_m", "T1_K"};
  int ok = 1;
  for (size_t j = 0; j < sizeof sc / sizeof *sc; j++) ok &= h5_attr(f, sc[j]) == scalar(&pr, sc[j]);
  CHECK(ok, "-o: the scalars are root attributes", "%s = %g", sc[0], h5_attr(f, sc[0]));
  CHECK(H5Lexists(f, "/pairs", H5P_DEFAULT) > 0 && H5Lexists(f, "/pairs/f_stick", H5P_DEFAULT) > 0 &&
            H5Lexists(f, "/bins", H5P_DEFAULT) == 0,
        "-o with output.pairs = 1: the table in pairs/, no bins/", "%s", h5p);
  H5Fclose(f);
  /* without output.pairs: bins/, whose f_stick_self is the matrix' diagonal */
  f = H5Fopen(h5b, H5F_ACC_RDONLY, H5P_DEFAULT);
  double m[K * K], d[K];
  hsize_t dim[2];
  int rank;
  char units[64];
  ok = f >= 0 && !h5_read(f, "/sticking/f_stick", m, K * K, dim, &rank, units, sizeof units) &&
       !h5_read(f, "/bins/f_stick_self", d, K, dim, &rank, units, sizeof units) && dim[0] == K &&
       H5Lexists(f, "/pairs", H5P_DEFAULT) == 0;
  for (int k = 0; ok && k < K; k++) ok = d[k] == m[k * K + k];
  CHECK(ok, "-o without output.pairs: bins/ with f_stick_self = diag sticking/f_stick", "%s", h5b);
  if (f >= 0) H5Fclose(f);
  dg_record_free(&pr);
}

/* Every dataset of a steady -o file, visited: either a dimension scale, or every dimension
 * has one attached; each has a variable-length UTF-8 units attribute. */
struct h5_walk { int datasets, scales, bare, no_units; char first_bad[128]; };

static herr_t walk(hid_t root, const char *name, const H5O_info_t *info, void *user) {
  struct h5_walk *w = user;
  if (info->type != H5O_TYPE_DATASET) return 0;
  hid_t d = H5Dopen2(root, name, H5P_DEFAULT);
  hid_t sp = H5Dget_space(d);
  int rank = H5Sget_simple_extent_ndims(sp), bad = 0;
  char units[128];
  w->datasets++;
  if (H5DSis_scale(d) > 0) w->scales++;
  else
    for (int j = 0; j < rank; j++) bad |= H5DSget_num_scales(d, (unsigned)j) < 1;
  if (h5_string(d, "units", units, sizeof units)) w->no_units++, bad = 1;
  if (bad && !w->first_bad[0]) snprintf(w->first_bad, sizeof w->first_bad, "%s", name);
  w->bare += bad;
  H5Sclose(sp);
  H5Dclose(d);
  return 0;
}

static int h5_is_int(hid_t f, const char *path) {
  hid_t d = H5Dopen2(f, path, H5P_DEFAULT);
  if (d < 0) return 0;
  hid_t t = H5Dget_type(d);
  int ok = H5Tget_class(t) == H5T_INTEGER;
  H5Tclose(t);
  H5Dclose(d);
  return ok;
}

/* (c) the file describes itself: the layout and its version at the root; every dataset of
 * sticking/, bins/ and pairs/ a dimension scale or with scales on every axis and its units
 * in UTF-8; the matrices' axes are the bins (k, sigma_m, m_kg and the edges); k, i, bounce are
 * ints; the edges are those of size_power's log bins; v_stick = sqrt(2 E_th/m_eff) with E_th of
 * the sticking rule (the same closed form with the same arguments: exact). */
static void test_h5_axes(void) {
  enum { K = 6 };
  char h5b[128], h5p[128], text[256];
  snprintf(h5p, sizeof h5p, "%s/p.h5", dir);
  snprintf(h5b, sizeof h5b, "%s/b.h5", dir);
  for (int pass = 0; pass < 2; pass++) {
    const char *path = pass ? h5p : h5b;
    hid_t f = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
    struct h5_walk w = {0};
    if (f >= 0) H5Ovisit2(f, H5_INDEX_NAME, H5_ITER_NATIVE, walk, &w, H5O_INFO_BASIC);
    /* bins/ (10 columns, k a scale) or pairs/ (10 columns, k and i), 4 matrices, 3 + 4 axes */
    int want = 10 + 4 + 7, want_scales = (pass ? 2 : 1) + 7;
    CHECK(f >= 0 && w.datasets == want && w.scales == want_scales && !w.bare,
          pass ? "-o, output.pairs = 1: every dataset has units (UTF-8) and a scale on every axis"
               : "-o: every dataset has units (UTF-8) and a scale on every axis",
          "%d datasets (want %d), %d scales (want %d), %d without (%d without units; first %s)",
          w.datasets, want, w.scales, want_scales, w.bare, w.no_units, w.first_bad);
    int ok = f >= 0 && !h5_string(f, "layout", text, sizeof text) &&
             !strcmp(text, "dustgas record") && !h5_string(f, "command", text, sizeof text) &&
             !strcmp(text, "steady");
    int version = 0;
    hid_t a = f >= 0 ? H5Aopen(f, "layout_version", H5P_DEFAULT) : -1;
    if (a >= 0) {
      hid_t t = H5Aget_type(a);
      ok &= H5Tget_class(t) == H5T_INTEGER && H5Aread(a, H5T_NATIVE_INT, &version) >= 0;
      H5Tclose(t), H5Aclose(a);
    }
    CHECK(ok && version == 2, "-o: layout = \"dustgas record\", layout_version = 2 (an int), "
          "command = steady", "version %d", version);
    ok = pass ? h5_is_int(f, "/pairs/k") && h5_is_int(f, "/pairs/i") && h5_is_int(f, "/pairs/bounce")
              : h5_is_int(f, "/bins/k") && h5_is_int(f, "/bins/bounce_self");
    ok &= h5_is_int(f, "/sticking/k") && !h5_is_int(f, "/sticking/f_stick");
    CHECK(ok, "-o: k, i, bounce are integers", "%s", path);
    if (f >= 0) H5Fclose(f);
  }
  hid_t f = H5Fopen(h5b, H5F_ACC_RDONLY, H5P_DEFAULT);
  double v[K * K], W[K * K], sg[K], m[K], e[4][K];
  hsize_t dim[2];
  int rank;
  char units[64];
  int ok = f >= 0 && !h5_read(f, "/sticking/v_stick_m_s", v, K * K, dim, &rank, units, sizeof units) &&
           !strcmp(units, "m s^-1") &&
           !h5_read(f, "/sticking/W_ad_J", W, K * K, dim, &rank, units, sizeof units) &&
           !h5_read(f, "/sticking/sigma_m", sg, K, dim, &rank, units, sizeof units) &&
           !h5_read(f, "/sticking/m_kg", m, K, dim, &rank, units, sizeof units);
  static const char *const edges[] = {"/sticking/sigma_lo_m", "/sticking/sigma_hi_m",
                                      "/sticking/m_lo_kg", "/sticking/m_hi_kg"};
  for (int j = 0; j < 4; j++) ok = ok && !h5_read(f, edges[j], e[j], K, dim, &rank, units, sizeof units);
  CHECK(ok, "-o: sticking/v_stick_m_s, W_ad_J, the bins and their edges read back", "%s", h5b);
  if (!ok) {
    if (f >= 0) H5Fclose(f);
    return;
  }
  const struct dg_scene *s = scene(SIX, 0, NULL);
  int okv = 1, oke = 1;
  for (int k = 0; k < K; k++)
    for (int i = 0; i < K; i++) {
      double E = dg_stick_threshold(&s->material, sg[k], sg[i]), meff = m[k] * m[i] / (m[k] + m[i]);
      okv &= W[k * K + i] == E && v[k * K + i] == sqrt(2 * E / meff);
    }
  /* log bins of 1e-8 .. 2e-5 m: edge j = 1e-8 2000^(j/6), computed there as exp(j ln(r)):
   * relative 1e-14 (the rounding of ln r, 7.6, times j <= 6, then exp and pow: tens of ulps);
   * the mean diameter and mass of a bin lie inside it */
  for (int k = 0; k < K; k++) {
    double lo = 1e-8 * pow(2e-5 / 1e-8, k / 6.0), hi = 1e-8 * pow(2e-5 / 1e-8, (k + 1) / 6.0);
    oke &= fabs(e[0][k] / lo - 1) < 1e-14 && fabs(e[1][k] / hi - 1) < 1e-14 &&
           e[0][k] < sg[k] && sg[k] < e[1][k] && e[2][k] < m[k] && m[k] < e[3][k] &&
           fabs(e[2][k] / grain_mass(e[0][k]) - 1) < 1e-14 && (k == 0 || e[0][k] == e[1][k - 1]);
  }
  CHECK(okv, "-o: v_stick_m_s = sqrt(2 E_th/m_eff) with E_th of dg_stick_threshold, exact",
        "v[0][1] %.17g W %.17g", v[1], W[1]);
  CHECK(oke, "-o: the bin edges are size_power's log edges, each bin's sigma and m inside",
        "lo %.17g hi %.17g sigma %.17g", e[0][0], e[1][0], sg[0]);
  H5Fclose(f);
}

/* (c) a radial profile (disk.radii_AU = 0.5, 1, 5) against three runs at disk.r_AU = each:
 * sticking/f_stick[r], T_eff_K[r], bins/T_K[r], bins/n_m3[r] and profile/T_g_K[r] equal the
 * single runs' entry for entry (exact: the same computation), W_ad_J and v_stick_m_s theirs;
 * profile/r_AU is the scale of every axis r; every dataset has its scales and units. */
static const char *PROF = "[mixture]\ndistribution = size_power\nsigma_min_m = 1e-8\n"
                          "sigma_max_m = 2e-5\nbins = 6\n[disk]\nmodel = mmsn\n"
                          "dust_to_gas = 0.01\ndust_to_gas_by = mass\n"
                          "[collisions]\nmodel = constant\nepsilon = 0.5\n";

static void test_profile(void) {
  enum { K = 6, R = 3 };
  static const char *const radii[R] = {"0.5", "1", "5"};
  char cmd[4096], path[160];
  scene(PROF, 0, NULL);
  int n = snprintf(cmd, sizeof cmd, "%s steady %s 'disk.radii_AU=0.5, 1, 5' -o %s/prof.h5 >/dev/null",
                   bin, scene_path, dir);
  for (int r = 0; r < R; r++)
    n += snprintf(cmd + n, sizeof cmd - n, " && %s steady %s disk.r_AU=%s -o %s/r%d.h5 >/dev/null",
                  bin, scene_path, radii[r], dir, r);
  int rc = system(cmd);
  CHECK(rc == 0, "steady with disk.radii_AU = 0.5, 1, 5 and at each radius alone", "system() %d", rc);
  if (rc) return;
  snprintf(path, sizeof path, "%s/prof.h5", dir);
  hid_t f = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
  static const char *const per_r[][2] = {{"/sticking/f_stick", "/sticking/f_stick"},
                                         {"/sticking/T_eff_K", "/sticking/T_eff_K"},
                                         {"/bins/T_K", "/bins/T_K"},
                                         {"/bins/n_m3", "/bins/n_m3"}};
  static double pv[R * K * K], sv[K * K];
  hsize_t dim[3];
  char units[64], text[64];
  int ok = f >= 0, entries = 0;
  for (int j = 0; ok && j < 4; j++) {
    hid_t d = H5Dopen2(f, per_r[j][0], H5P_DEFAULT), sp = d >= 0 ? H5Dget_space(d) : -1;
    int rank = sp >= 0 ? H5Sget_simple_extent_ndims(sp) : -1;
    ok = rank == (j < 2 ? 3 : 2) && H5Sget_simple_extent_dims(sp, dim, NULL) >= 0 && dim[0] == R &&
         dim[1] == K && H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, pv) >= 0;
    hid_t rs = ok ? H5Dopen2(f, "/profile/r_AU", H5P_DEFAULT) : -1;
    ok = ok && rs >= 0 && H5DSis_attached(d, rs, 0) > 0;
    if (rs >= 0) H5Dclose(rs);
    if (sp >= 0) H5Sclose(sp);
    if (d >= 0) H5Dclose(d);
    size_t m = j < 2 ? K * K : K;
    for (int r = 0; ok && r < R; r++) {
      snprintf(path, sizeof path, "%s/r%d.h5", dir, r);
      hid_t g = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
      int rk;
      ok = g >= 0 && !h5_read(g, per_r[j][1], sv, K * K, dim, &rk, units, sizeof units);
      for (size_t e = 0; ok && e < m; e++, entries++) ok = pv[r * m + e] == sv[e];
      if (ok && j == 0) { /* the gas: profile/T_g_K[r] is the single run's T_g_K */
        double T[R];
        ok = !h5_read(f, "/profile/T_g_K", T, R, dim, &rk, units, sizeof units) &&
             T[r] == h5_attr(g, "T_g_K") && T[r] > 0;
      }
      if (g >= 0) H5Fclose(g);
    }
  }
  for (int j = 0; ok && j < 2; j++) { /* W_ad and v_stick: one matrix, the runs' */
    const char *name = j ? "/sticking/v_stick_m_s" : "/sticking/W_ad_J";
    int rk;
    ok = !h5_read(f, name, pv, K * K, dim, &rk, units, sizeof units) && rk == 2;
    snprintf(path, sizeof path, "%s/r2.h5", dir);
    hid_t g = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
    ok = ok && g >= 0 && !h5_read(g, name, sv, K * K, dim, &rk, units, sizeof units);
    for (int e = 0; ok && e < K * K; e++, entries++) ok = pv[e] == sv[e];
    if (g >= 0) H5Fclose(g);
  }
  CHECK(ok && entries == 3 * (2 * K * K + 2 * K) + 2 * K * K,
        "a 3-radius profile = three single-radius runs, entry for entry (f_stick, T_eff_K, T_K, "
        "n_m3 [r], T_g_K; W_ad_J, v_stick_m_s), r_AU the scale of axis r",
        "%d entries equal before the first difference", entries);
  struct h5_walk w = {0};
  if (f >= 0) H5Ovisit2(f, H5_INDEX_NAME, H5_ITER_NATIVE, walk, &w, H5O_INFO_BASIC);
  ok = f >= 0 && !h5_string(f, "layout", text, sizeof text) && !strcmp(text, "dustgas record") &&
       H5Lexists(f, "/profile/r_AU", H5P_DEFAULT) > 0;
  CHECK(ok && !w.bare && w.scales == 8, "the profile: layout \"dustgas record\" with profile/; every dataset "
        "a scale (r_AU and the 7 bin axes) or with scales on every axis, and its units",
        "%d datasets, %d scales, %d without (first %s)", w.datasets, w.scales, w.bare, w.first_bad);
  if (f >= 0) H5Fclose(f);
  /* steady's alone, mmsn's alone, increasing */
  static const char *const bad[] = {"disk.radii_AU=1,1", "disk.radii_AU=1,x", "disk.radii_AU=0,1"};
  for (int j = 0; j < 3; j++) {
    char *ov = (char *)bad[j];
    static struct dg_scene sb;
    FILE *fp = fopen(scene_path, "w");
    fputs(PROF, fp), fclose(fp);
    int st = dg_scene_load(&sb, scene_path, 1, &ov);
    CHECK(st == DG_EINPUT && strstr(dg_error_message(), "disk.radii_AU"), bad[j], "%s", dg_error_message());
  }
  snprintf(cmd, sizeof cmd, "%s evolve %s disk.radii_AU=1,2 evolve.t_end=1 >/dev/null 2>%s/e.err; "
           "[ $? = 2 ] && grep -q 'radii_AU' %s/e.err", bin, scene_path, dir, dir);
  CHECK(system(cmd) == 0, "evolve with disk.radii_AU: refused (exit 2), naming the key", "%s", cmd);
}


/* (d) The rules of output.pairs. */
static void test_pairs_rules(void) {
  static const char *const pcols[] = {"k", "i", "sigma_k_m", "sigma_i_m", "T_k_K", "T_i_K",
                                      "W_ad_J", "T_eff_K", "f_stick", "bounce"};
  static const char *const bcols[] = {"k",     "sigma_m",    "m_kg",        "n_m3",
                                      "T_K",   "T_over_T_g", "tau_s",       "W_ad_self_J",
                                      "f_stick_self", "bounce_self"};
  char *ov[3] = {"output.pairs=1", "output.species=2,4-5", "output.full=0"};
  struct dg_record pr, br, sr;
  int a = run_engine("steady", scene(SIX, 1, ov), &pr);
  int b = run_engine("steady", scene(SIX, 0, NULL), &br);
  int ok = !a && !b && pr.table[0].ncol == 10 && br.table[0].ncol == 10;
  for (int c = 0; ok && c < 10; c++)
    ok = !strcmp(pr.table[0].col[c].name, pcols[c]) && !strcmp(br.table[0].col[c].name, bcols[c]);
  CHECK(ok, "output.pairs = 1: columns k i sigma_k_m sigma_i_m T_k_K T_i_K W_ad_J T_eff_K "
        "f_stick bounce; 0: the bin table with W_ad_self_J f_stick_self bounce_self",
        "%d and %d columns", pr.table[0].ncol, br.table[0].ncol);
  if (!ok) return;
  /* one row per pair k <= i, in order; each pair's values from its bins' rows */
  long r = 0;
  ok = pr.table[0].nrow == 21 && br.table[0].nrow == 6;
  for (int k = 1; ok && k <= 6; k++)
    for (int i = k; ok && i <= 6; i++, r++) {
      double sk = cell(&br, k - 1, "sigma_m"), si = cell(&br, i - 1, "sigma_m");
      double Tk = cell(&br, k - 1, "T_K"), Ti = cell(&br, i - 1, "T_K");
      double mk = cell(&br, k - 1, "m_kg"), mi = cell(&br, i - 1, "m_kg");
      double W = dg_si_wad(0.01, 2e9, 0.25, sk, si), Te = (mi * Tk + mk * Ti) / (mk + mi);
      ok = cell(&pr, r, "k") == k && cell(&pr, r, "i") == i && cell(&pr, r, "sigma_k_m") == sk &&
           cell(&pr, r, "sigma_i_m") == si && cell(&pr, r, "T_k_K") == Tk &&
           cell(&pr, r, "T_i_K") == Ti && cell(&pr, r, "W_ad_J") == W &&
           fabs(cell(&pr, r, "T_eff_K") / Te - 1) < 1e-15 &&
           fabs(cell(&pr, r, "f_stick") / -expm1(-W / (kB * Te)) - 1) < 1e-13 &&
           cell(&pr, r, "bounce") == (kB * Te > W);
      if (k == i)
        ok &= cell(&pr, r, "f_stick") == cell(&br, k - 1, "f_stick_self") &&
              cell(&pr, r, "W_ad_J") == cell(&br, k - 1, "W_ad_self_J") &&
              cell(&pr, r, "bounce") == cell(&br, k - 1, "bounce_self") &&
              cell(&pr, r, "T_eff_K") == Tk;
    }
  CHECK(ok, "output.pairs = 1: K(K+1)/2 = 21 rows k <= i in order, each its bins' W_ad, T_eff, "
        "f_stick, bounce; (k, k) rows are the bin table's self columns", "%ld rows, stopped "
        "at row %ld", pr.table[0].nrow, r);
  int mixed = 0;
  for (long j = 0; j < pr.table[0].nrow; j++) mixed += cell(&pr, j, "bounce") == 1;
  static const char *const sc[] = {"bounce_pair_fraction", "bounce_collision_fraction",
                                   "f_stick_collisions", "sigma_stick_self_m"};
  ok = mixed > 0 && mixed < pr.table[0].nrow && scalar(&pr, sc[0]) == mixed / 21.0;
  for (int j = 0; j < 4; j++) ok &= scalar(&pr, sc[j]) == scalar(&br, sc[j]);
  CHECK(ok, "the scalars do not depend on output.pairs; bounce_pair_fraction = bouncing rows / "
        "21", "%d of 21 bounce, %g", mixed, scalar(&pr, sc[0]));
  int first = -1, sticky = 0;
  for (int k = 0; k < 6; k++)
    if (cell(&br, k, "bounce_self") == 0) sticky++, first = first < 0 ? k : first;
  CHECK(sticky >= 2 && sticky < 6 && scalar(&br, "sigma_stick_self_m") == cell(&br, first, "sigma_m"),
        "sigma_stick_self_m: the smallest bin with bounce_self = 0", "%d of 6 stick to "
        "themselves, the first is bin %d, %g m", sticky, first + 1, scalar(&br, "sigma_stick_self_m"));
  dg_record_free(&pr);
  /* output.species: the pairs of selected bins only; the scalars still over all bins */
  a = run_engine("steady", scene(SIX, 2, ov), &sr);
  static const int want[][2] = {{2, 2}, {2, 4}, {2, 5}, {4, 4}, {4, 5}, {5, 5}};
  ok = !a && sr.table[0].nrow == 6;
  for (int j = 0; ok && j < 6; j++)
    ok = cell(&sr, j, "k") == want[j][0] && cell(&sr, j, "i") == want[j][1];
  for (int j = 0; ok && j < 4; j++) ok = scalar(&sr, sc[j]) == scalar(&br, sc[j]);
  CHECK(ok, "output.species = 2,4-5: pair rows (2,2) (2,4) (2,5) (4,4) (4,5) (5,5), scalars "
        "over every bin", "%ld rows", sr.table[0].nrow);
  dg_record_free(&sr);
  dg_record_free(&br);
  /* refused: a reduced-unit scene, output.full = 0; both name output.pairs, exit status 2 */
  const char *reason, *key;
  a = run_engine("steady", scene(REDUCED, 1, ov), &sr);
  key = dg_scene_failed_key(&reason);
  CHECK(a == DG_EINPUT && key && !strcmp(key, "output.pairs") && strstr(reason, "metres"),
        "output.pairs = 1 in a reduced-unit scene: refused, naming the key", "%s",
        dg_error_message());
  dg_record_free(&sr);
  char *ov2[2] = {"output.pairs=1", "output.full=0"};
  a = run_engine("steady", scene(SIX, 2, ov2), &sr);
  key = dg_scene_failed_key(&reason);
  CHECK(a == DG_EINPUT && key && !strcmp(key, "output.pairs") && strstr(reason, "output.full"),
        "output.pairs = 1 with output.full = 0: refused, naming the key", "%s",
        dg_error_message());
  dg_record_free(&sr);
  char cmd[2048];
  scene(REDUCED, 0, NULL);
  snprintf(cmd, sizeof cmd, "%s steady %s output.pairs=1 -o %s/r.h5 >%s/r.out 2>%s/r.err; "
           "[ $? = 2 ] && [ ! -s %s/r.out ] && [ ! -e %s/r.h5 ] && grep -q 'output.pairs' %s/r.err",
           bin, scene_path, dir, dir, dir, dir, dir, dir);
  CHECK(system(cmd) == 0, "the program: exit status 2, the key on stderr, no output", "%s",
        cmd);
}

int main(int argc, char **argv) {
  (void)argc;
  snprintf(dir, sizeof dir, "/tmp/dg_test_sticking_XXXXXX");
  if (!mkdtemp(dir)) return 1;
  snprintf(scene_path, sizeof scene_path, "%s/scene.ini", dir);
  const char *slash = strrchr(argv[0], '/');
  snprintf(bin, sizeof bin, "%.*s/../dustgas", slash ? (int)(slash - argv[0]) : 1,
           slash ? argv[0] : ".");
  H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
  test_monte_carlo(1, 1e3, 10, 1, 1);
  test_monte_carlo(1, 1e3, 1, 10, 2);
  test_matrix();
  test_one_bin();
  test_h5();
  test_h5_axes();
  test_profile();
  test_pairs_rules();
  char cmd[128];
  snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
  if (system(cmd)) return 1;
  CHECK_DONE();
}
