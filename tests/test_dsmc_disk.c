/* test_dsmc_disk.c: the DSMC on disk scenes (dsmc_run.h, docs/dsmc.md "Disk scenes").
 *
 * The scene D16: 16 size_power bins (q = 3.5) of 5 to 20 nm grains, constant epsilon = 0.5,
 * T_g = 100 K, n_g = 1e20 m^-3, dust-to-gas mass ratio 100, so that collisions cool the
 * grains to T_k/T_g = 0.82 .. 0.86; N1 = 4000 grains of bin 1 (155 of bin 16, 19890 in all);
 * the default [material] gives f_stick 0.24 .. 0.7 (T_eff ~ W_ad). One run takes a second.
 *  (a) DSMC T_K against `steady` on the same scene, every bin: |T - T_steady| <= 3 T_K_err
 *      + 5 % of the cooling T_g - T_steady. The error bars are issue 11's (test_dsmc_errors
 *      checks them over seeds); 5 % of the cooling is the Maxwellian theory's model error
 *      (test_dsmc allows 3 % of T_k at eps = 0.7, where the cooling is 72 % of T_g: 4 % of
 *      the cooling). N_k = floor(N1 n_k/n_1) changes n_k by < 1/N_k = 0.65 %, whose effect
 *      on T_k is far below that.
 *  (b) the dropped-bin rule: the bins below dsmc.min_grains are named (bins_dropped,
 *      dropped_bins, the note printed on stderr), the kept ones get N_k = floor(N1 n_k/n_1),
 *      for a contiguous tail, a non-contiguous pattern and a dropped bin 1; the theory column
 *      is the steady state of the kept bins alone (steady on a size_list of them, to the
 *      solver's tolerance 1e-12: 1e-9 relative); min_grains above every bin is DG_EINPUT
 *      naming dsmc.min_grains (exit status 2: tests/cli_dsmc.sh).
 *  (c) the measured sticking fraction. Elastic (epsilon = 1), the grains are Maxwellian at T_g
 *      exactly and the truth is 1 - exp(-W_ad/(k_B T_g)): over 16 seeds z = (f - truth) /
 *      sqrt(truth (1 - truth)/n) of every pair with >= 1000 collisions must have rms in the
 *      chi^2 band of probability 1 - 1e-3 (the binomial error is honest), and the largest
 *      |z| below 5 (P = 1e-3 for the ~1400 values of N(0, 1)). Inelastic D16: every
 *      compared pair within 4 sqrt(binomial^2 + the error of the formula from T_K_err) plus
 *      the model error max_k |a2_k| (the formula assumes Maxwellians; the Sonine
 *      coefficients measured, about 0.01, perturb the impact-energy distribution at that
 *      order); 4 sigma over ~90 pairs fails a correct run with probability 0.6 %.
 * Run from the repository root. */
#include <gsl/gsl_cdf.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "check.h"
#include "dsmc_run.h"
#include "engine.h"
#include "records.h"
#include "simd.h"
#include "sticking.h"
#include "constants.h"

static char dir[] = "/tmp/dg_test_dsmc_disk_XXXXXX";

static const char *D16 =
    "[mixture]\ndistribution = size_power\nsigma_min_m = 5e-9\nsigma_max_m = 2e-8\nbins = 16\n"
    "q = 3.5\n[collisions]\nmodel = constant\nepsilon = 0.5\n[disk]\nT_g_K = 100\n"
    "n_g_m3 = 1e20\ndust_to_gas = 100\ndust_to_gas_by = mass\n[dsmc]\nN1 = 4000\n"
    "t_end = 0.15\ntransient = 0.012\nthreads = 1\n";

static int fail_setup(const char *what) {
  printf("FAIL setup %s: %s\n", what, dg_error_message());
  check_failures++;
  return 1;
}

static int dsmc(const struct dg_scene *s, struct dg_dsmc_result *res) {
  struct dg_dsmc_run_opts o = {0};
  int st = dg_dsmc_run(s, &o, res);
  if (st) dg_dsmc_result_free(res);
  return st;
}

static const char *text(const struct dg_record *r, const char *name) {
  for (int i = 0; i < r->nscalar; i++)
    if (!strcmp(r->scalar[i].name, name) && r->scalar[i].is_text) return r->scalar[i].text;
  return "";
}
/* (a) and the inelastic half of (c): one run of D16. */
static void test_d16(void) {
  static struct dg_scene s;
  struct dg_dsmc_result res;
  struct dg_record st;
  if (load_scene(&s, dir, "d16", D16, NULL)) { fail_setup("d16"); return; }
  if (run_engine("steady", &s, &st)) { fail_setup("steady"); return; }
  if (dsmc(&s, &res)) { fail_setup("dsmc d16"); dg_record_free(&st); return; }
  double Tg = res.disk->bins.T_g_K, worst = 0, cool = 1;
  int kw = 0, ok = res.K == 16 && st.table[0].nrow == 16, flagged = 0;
  for (int j = 0; ok && j < res.K; j++) {
    const struct dg_dsmc_row *w = &res.row[j];
    double T = w->T.mean * Tg, err = w->T.err * Tg, Ts = record_cell(&st, j, "T_K");
    double tol = 3 * err + 0.05 * (Tg - Ts), r = fabs(T - Ts) / tol;
    printf("  d16 bin %2d: N_k %4llu DSMC %.3f +- %.3f K (flag %d) steady %.3f K own theory %.3f"
           " K (%.2f of the tolerance)\n", j + 1, (unsigned long long)res.d->cnt[j], T, err,
           w->flag, Ts, w->T_theory * Tg, r);
    if (r > worst) worst = r, kw = j + 1;
    cool = fmin(cool, Ts / Tg > 0 ? 1 - Ts / Tg : 0);
    flagged += w->flag;
  }
  CHECK(ok && worst <= 1, "d16: DSMC T_K vs steady, 16 bins, <= 3 se + 5 % of the cooling",
        "worst %.2f of the tolerance at bin %d, %d of 16 errors flagged", worst, kw, flagged);
  CHECK(ok && cool > 0.1, "d16: collisions matter (T_k/T_g < 0.9 for some bin)",
        "largest cooling 1 - T_k/T_g = %.3f", cool);
  /* the sticking matrix against 1 - exp(-W_ad/T_eff) at the measured T_k */
  const struct dg_dsmc_disk *dd = res.disk;
  double a2max = 0, zw = 0, fmid = 0;
  for (int j = 0; j < res.K; j++) a2max = fmax(a2max, fabs(res.row[j].a2.mean));
  int K = res.K, n = 0, zk = 0, zi = 0;
  for (int k = 0; k < K; k++)
    for (int i = 0; i <= k; i++) {
      size_t e = (size_t)k * K + i;
      double N = dd->coll[e], f = dd->f_dsmc[e], ft = dd->f_theory[e];
      if (N < DG_DSMC_STICK_MIN) continue;
      /* the formula's error from T_K_err: df/dT_eff = -(W/T_eff^2) exp(-W/T_eff) */
      double mk = res.mx.m[k], mi = res.mx.m[i], W = dd->W[e];
      double Te = (mi * res.row[k].T.mean + mk * res.row[i].T.mean) / (mk + mi);
      double eTe = (mi * res.row[k].T.err + mk * res.row[i].T.err) / (mk + mi);
      double ef = W / (Te * Te) * exp(-W / Te) * eTe, eb = sqrt(ft * (1 - ft) / N);
      double z = (fabs(f - ft) - a2max) / sqrt(eb * eb + ef * ef);
      if (z > zw) zw = z, zk = k + 1, zi = i + 1;
      if (fabs(ft - 0.5) < fabs(fmid - 0.5)) fmid = ft;
      n++;
    }
  CHECK(n > 50 && zw <= 4 && fabs(fmid - 0.5) < 0.1,
        "d16: measured f_stick vs 1 - exp(-W_ad/T_eff), within 4 sigma + max|a2|",
        "%d pairs, worst %.2f sigma beyond max|a2| = %.4f at %d-%d; f closest to 0.5: %.3f; "
        "largest |dev| %.4f (%d-%d), %.2f binomial errors (%d-%d)", n, zw, a2max, zk, zi,
        fmid, dd->dev_abs, dd->abs_k, dd->abs_i, dd->dev_z, dd->z_k, dd->z_i);
  dg_dsmc_result_free(&res);
  dg_record_free(&st);
}

/* (c), elastic: an ensemble of seeds against the exact fraction. */
static void test_stick_elastic(void) {
  static struct dg_scene s;
  const int M = 16;
  double z2 = 0, zmax = 0;
  long nz = 0;
  for (int m = 0; m < M; m++) {
    char seed[32];
    snprintf(seed, sizeof seed, "dsmc.seed=%d", 100 + m);
    struct dg_dsmc_result res;
    if (load_scene(&s, dir, "elastic", D16, "collisions.epsilon=1", "dsmc.t_end=0.06", seed, NULL) ||
        dsmc(&s, &res)) {
      fail_setup("elastic");
      return;
    }
    const struct dg_dsmc_disk *dd = res.disk;
    for (int k = 0; k < res.K; k++)
      for (int i = 0; i <= k; i++) {
        size_t e = (size_t)k * res.K + i;
        double N = dd->coll[e], truth = -expm1(-dd->W[e]); /* W_ad / (k_B T_g) */
        if (N < DG_DSMC_STICK_MIN) continue;
        double z = (dd->f_dsmc[e] - truth) / sqrt(truth * (1 - truth) / N);
        z2 += z * z, zmax = fmax(zmax, fabs(z)), nz++;
      }
    dg_dsmc_result_free(&res);
  }
  double lo = sqrt(gsl_cdf_chisq_Pinv(5e-4, nz) / nz), hi = sqrt(gsl_cdf_chisq_Qinv(5e-4, nz) / nz);
  double rms = nz ? sqrt(z2 / nz) : NAN;
  CHECK(nz > 500 && rms >= lo && rms <= hi && zmax < 5,
        "elastic: measured f_stick vs 1 - exp(-W_ad/T_g), binomial errors over 16 seeds",
        "%ld pair values, rms z %.3f band [%.3f, %.3f], max |z| %.2f", nz, rms, lo, hi, zmax);
}

/* The DSMC's sticking follows the scene's adhesion model: elastic D16 under thornton_ning
 * with W_ad_scale = 0.3 (f_stick again 0.2 .. 0.7), one seed; every pair with >= 1000
 * collisions against 1 - exp(-E_th/(k_B T_g)) with E_th written from the scene's material
 * here, |z| < 5 (~90 N(0, 1) values: a correct run fails with probability 5e-5). */
static void test_stick_model(void) {
  static struct dg_scene s;
  struct dg_dsmc_result res;
  if (load_scene(&s, dir, "model", D16, "collisions.epsilon=1", "dsmc.t_end=0.06",
                 "material.adhesion=thornton_ning", "material.W_ad_scale=0.3", NULL) ||
      dsmc(&s, &res)) {
    fail_setup("thornton_ning");
    return;
  }
  const struct dg_dsmc_disk *dd = res.disk;
  double zmax = 0, kT = DG_K_B * 100;
  long nz = 0;
  for (int k = 0; k < res.K; k++)
    for (int i = 0; i <= k; i++) {
      size_t e = (size_t)k * res.K + i;
      double sk = dd->bins.sigma_m[res.bin[k] - 1], si = dd->bins.sigma_m[res.bin[i] - 1];
      double Rr = 0.25 * sk * si / (0.5 * (sk + si)), Es = 2e9 / (2 * (1 - 0.0625));
      double E = 0.3 * 0.5 * 1.84 * 1.84 * cbrt(pow(0.01, 5) * pow(Rr, 4) / (Es * Es));
      double N = dd->coll[e], truth = -expm1(-E / kT);
      if (N < DG_DSMC_STICK_MIN) continue;
      zmax = fmax(zmax, fabs(dd->f_dsmc[e] - truth) / sqrt(truth * (1 - truth) / N)), nz++;
    }
  dg_dsmc_result_free(&res);
  CHECK(nz > 30 && zmax < 5, "DSMC sticking under thornton_ning x 0.3: 1 - exp(-E_th/k_B T_g)",
        "%ld pairs, max |z| %.2f", nz, zmax);
}

/* A size_list scene of (sigma_m, n_m3) rows, absolute densities. */
static int list_scene(struct dg_scene *s, const char *name, int n, const double *sig,
                      const double *dens, const char *N1) {
  char path[256], txt[1024];
  snprintf(path, sizeof path, "%s/%s.txt", dir, name);
  FILE *f = fopen(path, "w");
  for (int j = 0; j < n; j++) fprintf(f, "%.17g %.17g\n", sig[j], dens[j]);
  fclose(f);
  snprintf(txt, sizeof txt, "[mixture]\ndistribution = size_list\nlist = %s.txt\n"
           "[collisions]\nmodel = constant\nepsilon = 0.5\n[disk]\nT_g_K = 100\n"
           "n_g_m3 = 1e20\n[dsmc]\nN1 = %s\nt_end = 0.002\ntransient = 0.001\nthreads = 1\n",
           name, N1);
  return load_scene(s, dir, name, txt, NULL);
}

/* (b): which bins are kept, their grains, the names of the others, the theory column. */
static void test_dropped(void) {
  static struct dg_scene s;
  struct dg_record r;
  /* a contiguous tail: N1 = 2000 leaves bins 15 (96 grains) and 16 (77) out */
  if (load_scene(&s, dir, "tail", D16, "dsmc.N1=2000", "dsmc.t_end=0.02", NULL)) { fail_setup("tail"); return; }
  int st = run_engine("dsmc", &s, &r);
  CHECK(!st && record_scalar(&r, "bins_dropped") == 2 && record_scalar(&r, "bins_kept") == 14 &&
            !strcmp(text(&r, "dropped_bins"), "15-16") && strstr(r.note, "15-16") &&
            r.table[0].nrow == 14 && record_cell(&r, 13, "k") == 14,
        "dropped tail: bins 15-16 named in the output and the note (stderr)",
        "status %d, kept %g dropped %g '%s', %ld rows; note '%.80s'", st,
        record_scalar(&r, "bins_kept"), record_scalar(&r, "bins_dropped"), text(&r, "dropped_bins"), r.table[0].nrow,
        r.note);
  dg_record_free(&r);
  /* patterns: N1 n_k/n_1 whole numbers, so that the DSMC's densities are the bins' own */
  const double sig[5] = {5e-9, 6e-9, 7e-9, 8e-9, 9e-9};
  struct {
    const char *name, *N1, *dropped;
    double n[5];
    int K, kept[5];
  } c[] = {{"gaps", "2000", "3,5", {1e17, 1e17, 1e15, 5e16, 1e14}, 5, {1, 2, 4}},
           {"first", "2", "1", {1e14, 1e17, 1e17}, 3, {2, 3}}};
  for (int t = 0; t < 2; t++) {
    struct dg_dsmc_result res;
    if (list_scene(&s, c[t].name, c[t].K, sig, c[t].n, c[t].N1) || dsmc(&s, &res)) {
      fail_setup(c[t].name);
      continue;
    }
    /* the steady state of the kept bins alone */
    double ks[5], kn[5];
    int nk = res.K;
    for (int j = 0; j < nk; j++) ks[j] = sig[c[t].kept[j] - 1], kn[j] = c[t].n[c[t].kept[j] - 1];
    char nm[32];
    snprintf(nm, sizeof nm, "%s_kept", c[t].name);
    struct dg_record sr;
    int ss = list_scene(&s, nm, nk, ks, kn, "1000") || run_engine("steady", &s, &sr);
    int ok = !ss && !strcmp(res.disk->dropped_list, c[t].dropped) && sr.table[0].nrow == nk;
    double worst = 0, N1 = atof(c[t].N1);
    for (int j = 0; ok && j < nk; j++) {
      int b = c[t].kept[j];
      ok = res.bin[j] == b &&
           res.d->cnt[j] == (uint64_t)floor(N1 * c[t].n[b - 1] / c[t].n[0] * (1 + 1e-12));
      worst = fmax(worst, fabs(res.row[j].T_theory * 100 / record_cell(&sr, j, "T_K") - 1));
    }
    char name[160];
    snprintf(name, sizeof name, "dropped %s: bins %s out, N_k = floor(N1 n_k/n_1), theory = "
             "steady of the kept bins", c[t].name, c[t].dropped);
    double T1 = res.row[0].T_theory * 100;
    CHECK(ok && worst < 1e-9 && T1 < 99, name, "dropped '%s', K %d, theory vs steady rel %.2g "
          "(first kept bin %.6f K)", res.disk->dropped_list, res.K, worst, T1);
    if (!ss) dg_record_free(&sr);
    dg_dsmc_result_free(&res);
  }
  /* a list the bins cannot be built from: refused before anything runs */
  const double bad[2] = {6e-9, 5e-9}, bn[2] = {1e17, 1e17};
  struct dg_dsmc_result br;
  st = list_scene(&s, "bad", 2, bad, bn, "1000") ? -1 : dsmc(&s, &br);
  CHECK(st == DG_EINPUT && strstr(dg_error_message(), "sizes must increase"),
        "disk scene with decreasing sizes: DG_EINPUT", "status %d: %s", st, dg_error_message());
  /* min_grains above every bin */
  struct dg_dsmc_result res;
  if (load_scene(&s, dir, "none", D16, "dsmc.min_grains=5000", NULL)) { fail_setup("none"); return; }
  st = dsmc(&s, &res);
  CHECK(st == DG_EINPUT && strstr(dg_error_message(), "dsmc.min_grains") &&
            strstr(dg_error_message(), "no bin"),
        "min_grains above every bin: DG_EINPUT naming dsmc.min_grains", "status %d: %s", st,
        dg_error_message());
}

/* The sticking counts are taken in the commit pass, after the stage pass: the vectorised
 * forms (simd.h), the portable ones and the unstaged reference give the same counts. */
static void test_forms(void) {
  static struct dg_scene s;
  if (load_scene(&s, dir, "forms", D16, "dsmc.t_end=0.02", "dsmc.threads=2", NULL)) { fail_setup("forms"); return; }
  uint64_t h[3] = {0, 0, 0}, coll[3] = {0, 0, 0};
  for (int u = 0; u < 3; u++) {
    struct dg_dsmc_opts eo = {.unstaged = u == 2};
    struct dg_dsmc_run_opts o = {.engine = &eo};
    struct dg_dsmc_result res;
    dg_simd_portable(u == 1);
    int st = dg_dsmc_run(&s, &o, &res);
    dg_simd_portable(0);
    if (st) {
      fail_setup("forms run");
      return;
    }
    size_t KK = (size_t)res.K * res.K;
    for (size_t e = 0; e < 2 * KK; e++) h[u] = h[u] * 1000003u + res.d->stick[e];
    coll[u] = res.d->st.collisions;
    dg_dsmc_result_free(&res);
  }
  CHECK(h[0] == h[1] && h[1] == h[2] && coll[0] == coll[2] && coll[0] > 0,
        "sticking counts: vectorised = portable = unstaged (bit for bit)",
        "%s; hashes %llx %llx %llx, collisions %llu %llu %llu",
        dg_simd_avx512() ? "AVX-512 forms here" : "no AVX-512 forms here",
        (unsigned long long)h[0], (unsigned long long)h[1], (unsigned long long)h[2],
        (unsigned long long)coll[0], (unsigned long long)coll[1], (unsigned long long)coll[2]);
}

int main(void) {
  if (!mkdtemp(dir)) {
    printf("FAIL setup: mkdtemp\n");
    return 1;
  }
  test_dropped();
  test_d16();
  test_stick_elastic();
  test_stick_model();
  test_forms();
  char cmd[300];
  snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
  if (system(cmd)) printf("note: could not remove %s\n", dir);
  CHECK_DONE();
}
