/* dsmc_engine.c: the dsmc engine (dg_engine_dsmc), its record schema and its command's hooks (dg_command_dsmc, run by
 * the driver of command.c). The run is the DSMC of the scene (dg_dsmc_run, dsmc_run.h); its
 * record is the summary: steady means of T_k and a2_k over the samples after dsmc.transient
 * with error bars from the correlated series, the effective number of independent samples
 * and a flag per species, beside the full K-species steady state of the theory (Eq.
 * Tsteady), the table "steady"; the whole record (-o FILE.h5) adds the sampled time series
 * (whole_tables). --checkpoint FILE resumes from FILE
 * when it exists and writes it every --checkpoint-every seconds (default 600) and on SIGINT. */
#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "commands.h"
#include "dsmc_run.h"
#include "engine.h"

/* SIGINT sets the flag the run polls (a signal handler reaches only static storage; the
 * command installs the handler for the run alone). */
static volatile sig_atomic_t stop_flag;
static void on_sigint(int sig) {
  (void)sig;
  stop_flag = 1;
}

/* Progress: on a terminal a status rewritten every half second (as the run calls); otherwise
 * (a log file) a line every PROGRESS_LOG_S seconds of wall time. */
#define PROGRESS_LOG_S 10
struct progress_to {
  const struct dg_progress *p;
  double logged; /* wall time of the last line in a log */
};
static void progress(void *user, const struct dg_dsmc *d, double t_end, double el) {
  struct progress_to *to = user;
  int tty = to->p->tty;
  if (!tty && el - to->logged < PROGRESS_LOG_S) return;
  to->logged = el;
  double frac = d->t / t_end;
  double eta = frac > 0 ? el * (1 - frac) / frac : 0;
  dg_progress_say(to->p, tty ? DG_PROGRESS_STATUS : DG_PROGRESS_LINE,
                  "dsmc: t = %.4g / %.4g (%4.1f%%), %.3g collisions, %.3g M/s, ETA %.0f s", d->t,
                  t_end, 100 * frac, (double)d->st.collisions,
                  el > 0 ? d->st.collisions / el * 1e-6 : 0.0, eta);
}

/* Disk scenes: the measured sticking matrix of the kept bins over the averaging window,
 * sticking/{f_stick_dsmc, collisions, f_stick_theory}[k][i], on the axis table "sticking" of
 * the bins' numbers, diameters and masses (docs/dsmc.md, Disk scenes). */
static void sticking_tables(struct dg_record *f, const struct dg_dsmc_result *res) {
  const struct dg_dsmc_disk *dd = res->disk;
  int K = res->K;
  dg_record_table(f, "sticking");
  dg_record_column(f, "bin", "%.17g", 0);
  dg_record_column_is(f, "1 (bin number)", DG_COLUMN_INT | DG_COLUMN_AXIS);
  dg_record_column(f, "sigma_m", "%.17g", 0);
  dg_record_column_is(f, "m (a grain's diameter; radius = sigma/2)", DG_COLUMN_AXIS);
  dg_record_column(f, "m_kg", "%.17g", 0);
  dg_record_column_is(f, NULL, DG_COLUMN_AXIS);
  for (int j = 0; j < K; j++)
    dg_record_row(f, (double[]){res->bin[j], dd->bins.sigma_m[res->bin[j] - 1],
                                dd->bins.m_kg[res->bin[j] - 1]});
  static const char *const paths[] = {"sticking/f_stick_dsmc", "sticking/collisions",
                                      "sticking/f_stick_theory"};
  static const char *const units[] = {"1 (fraction of the pair's collisions below W_ad)",
                                      "1 (collisions)",
                                      "1 (1 - exp(-W_ad/T_eff) at the measured T_k)"};
  static const char *const kk[] = {"sticking", "sticking"};
  const double *src[] = {dd->f_dsmc, dd->coll, dd->f_theory};
  for (int m = 0; m < 3; m++) {
    double *v = dg_record_matrix(f, paths[m], units[m], 2, (long[]){K, K}, kk);
    if (v) memcpy(v, src[m], (size_t)K * K * sizeof *v);
  }
}

/* The whole record beyond the summary (-o): the sampled time series as the tables
 * "temperature" (t_sample, then T_k of the selected species) and, with output.a2, "a2"; the
 * collisions by species pair at the end (table "collisions": i <= k, collisions); and disk
 * scenes' sticking matrices. Disk scenes: times in s, temperatures in K (names _s, _K). */
static void whole_tables(struct dg_record *f, const struct dg_scene *s,
                         const struct dg_dsmc_result *res) {
  const struct dg_dsmc *d = res->d;
  const struct dg_dsmc_disk *dd = res->disk;
  double tu = dd ? dd->bins.time_s : 1, Tu = dd ? dd->bins.T_g_K : 1;
  int ncol = 0, *col = malloc((d->K ? d->K : 1) * sizeof *col); /* species of each column */
  double *row = malloc((d->K + 1) * sizeof *row);
  if (!col || !row) f->failed = 1;
  for (int j = 0; col && j < d->K; j++)
    if (dg_scene_species_selected(s, res->bin[j])) col[ncol++] = j;
  for (int which = 0; col && row && which < 1 + !!s->output.a2; which++) {
    const double *src = which ? res->a2 : res->T;
    double u = which ? 1 : Tu;
    dg_record_table(f, which ? "a2" : "temperature");
    dg_record_column(f, dd ? "t_sample_s" : "t_sample", "%.17g", 0);
    dg_record_column_is(f, dd ? NULL : DG_UNITS_TIME, DG_COLUMN_AXIS);
    for (int c = 0; c < ncol; c++) {
      char name[40];
      snprintf(name, sizeof name, which ? "a2_%d" : dd ? "T_%d_K" : "T_%d", res->bin[col[c]]);
      dg_record_column(f, name, "%.17g", res->bin[col[c]]);
      dg_record_column_is(f, which ? DG_UNITS_A2 : dd ? NULL : DG_UNITS_ENERGY, 0);
    }
    for (int i = 0; i < res->sampled; i++) {
      row[0] = s->dsmc.t_end * i / (res->ns - 1) * tu;
      for (int c = 0; c < ncol; c++) row[1 + c] = src[(size_t)i * res->K + col[c]] * u;
      dg_record_row(f, row);
    }
  }
  free(col), free(row);
  if (d->coll_pairs) {
    dg_record_table(f, "collisions");
    static const char *const cn[] = {"i", "k", "collisions"};
    for (int c = 0; c < 3; c++) {
      dg_record_column(f, cn[c], "%.17g", 0);
      dg_record_column_is(f, c < 2 ? "1 (species or bin)" : "1 (collisions up to t)", DG_COLUMN_INT);
    }
    for (int i = 0; i < d->K; i++)
      for (int k = i; k < d->K; k++)
        dg_record_row(f, (double[]){res->bin[i], res->bin[k],
                                    (double)d->coll_pairs[(size_t)i * d->K + k]});
  }
  if (dd) sticking_tables(f, res);
}

/* The summary's table "steady": n columns, the first (k) an int axis of the rows. */
static void steady_table(struct dg_record *f, const char *const *col, const char *const *fmt,
                         int n) {
  dg_record_table(f, "steady");
  for (int c = 0; c < n; c++) {
    dg_record_column(f, col[c], fmt[c], 0);
    if (c == 0) dg_record_column_is(f, NULL, DG_COLUMN_INT | DG_COLUMN_AXIS);
  }
}

/* The summary into the record: scalars, then one row per selected species. Disk scenes:
 * times in s (names _s), temperatures in K (_K), the unit scales, the bins kept and dropped,
 * the sticking deviations, and the bins' SI columns. */
static void fill_record(struct dg_record *f, const struct dg_scene *s,
                        const struct dg_dsmc_result *res) {
  const struct dg_dsmc *d = res->d;
  const struct dg_dsmc_disk *dd = res->disk;
  double wall = res->wall_s, eng = res->engine_s, tu = dd ? dd->bins.time_s : 1;
  uint64_t coll = d->st.collisions;
#define TIME(name, v) dg_record_num(f, dd ? name "_s" : name, (v) * tu)
  dg_record_num(f, "seed", (double)s->dsmc.seed);
  dg_record_num(f, "threads", d->threads);
  static const char *const thermostat[] = {DG_THERMOSTATS(DG_ENUM_NAME)};
  dg_record_text(f, "thermostat", thermostat[d->thermostat]);
  dg_record_num(f, "N", (double)d->N);
  dg_record_num(f, "K", d->K);
  if (dd) {
    dg_disk_record_units(f, &dd->bins, &res->r);
    dg_record_num(f, "bins", dd->bins.K);
    dg_record_num(f, "bins_kept", d->K);
    dg_record_num(f, "bins_dropped", dd->dropped);
    /* the record's text holds DG_RECORD_NAME - 1 characters: longer lists end in ",..." */
    char t[DG_RECORD_NAME];
    size_t n = strlen(dd->dropped_list), cut = sizeof t - 5;
    if (n < sizeof t) {
      snprintf(t, sizeof t, "%s", n ? dd->dropped_list : "none");
    } else {
      while (cut > 0 && dd->dropped_list[cut] != ',') cut--;
      snprintf(t, sizeof t, "%.*s,...", (int)cut, dd->dropped_list);
    }
    dg_record_text(f, "dropped_bins", t);
    dg_record_num(f, "min_grains", s->dsmc.min_grains);
  } else {
    dg_record_num(f, "T_g", d->T_g);
  }
  TIME("t", d->t);
  TIME("transient", s->dsmc.transient);
  dg_record_num(f, "samples", res->ns);
  TIME("sample_interval", res->dt_sample);
  dg_record_num(f, "samples_averaged", res->n);
  TIME("window", res->window);
  TIME("tau_slow", res->tau_slow);
#undef TIME
  dg_record_num(f, "window_over_tau_slow", res->window / res->tau_slow);
  dg_record_num(f, "errors_flagged", res->flagged);
  dg_record_num(f, "errors_reliable", res->flagged == 0);
  dg_record_num(f, "collisions", (double)coll);
  dg_record_num(f, "candidates", (double)d->st.candidates);
  dg_record_num(f, "acceptance", d->st.candidates ? (double)coll / d->st.candidates : 0);
  dg_record_num(f, "wall_s", wall);
  dg_record_num(f, "setup_s", res->setup_s);
  dg_record_num(f, "engine_s", eng);
  dg_record_num(f, "sample_s", res->sample_s);
  dg_record_num(f, "collisions_per_s", wall > 0 ? coll / wall : 0);
  dg_record_num(f, "engine_collisions_per_s",
                eng > 0 ? (double)(coll - res->collisions0) / eng : 0);
  dg_record_num(f, "candidates_per_s", wall > 0 ? d->st.candidates / wall : 0);
  dg_record_num(f, "bytes_per_particle", dg_dsmc_bytes(d) / d->N);
  dg_record_num(f, "bound_raises", (double)d->st.raises);
  dg_record_num(f, "overshoots", (double)d->st.overshoots);
  dg_record_num(f, "overshoot_fraction",
                d->st.candidates ? (double)d->st.overshoots / d->st.candidates : 0);
  dg_record_num(f, "thermostat_steps", (double)d->st.steps);
  if (d->thermostat != DG_THERMO_EXACT && d->st.steps > 0) {
    /* gamma_1 times a sub-system's thermostat step (report/REPORT.md, stability) */
    double gdt = d->gamma[0] * d->t * d->P / (double)d->st.steps;
    dg_record_num(f, "thermostat_gamma_dt", gdt);
    if (gdt > DG_THERMO_GDT_MAX) {
      dg_record_num(f, "warning_thermostat_step", 1);
      dg_record_note(f, "warning: thermostat step gamma_1 dt = %.3g > %g biases T_k: use "
                     "dsmc.thermostat = exact or a smaller dsmc.h", gdt, DG_THERMO_GDT_MAX);
    }
  }
  dg_record_num(f, "nulls", (double)d->st.nulls);
  dg_record_num(f, "subsystems", d->P);
  dg_record_num(f, "exchanges", (double)d->st.exchanges);
  if (res->theory_ok) {
    dg_record_num(f, "theory_max_rel_dev_k1_10", res->devmax);
    dg_record_num(f, "theory_max_rel_dev_k", res->kdev);
  }
  if (dd && !res->interrupted) {
    /* measured sticking against 1 - exp(-W_ad/T_eff), pairs with >= DG_DSMC_STICK_MIN
     * collisions in the window */
    char where[32];
    dg_record_num(f, "stick_pairs_compared", dd->compared);
    dg_record_num(f, "stick_max_abs_dev", dd->dev_abs);
    snprintf(where, sizeof where, "%d-%d", dd->abs_k, dd->abs_i);
    dg_record_text(f, "stick_max_abs_dev_pair", dd->compared ? where : "none");
    dg_record_num(f, "stick_max_dev_binomial", dd->dev_z);
    snprintf(where, sizeof where, "%d-%d", dd->z_k, dd->z_i);
    dg_record_text(f, "stick_max_dev_binomial_pair", dd->compared ? where : "none");
  }
  int a2 = s->output.a2;
  if (dd) {
    static const char *const col[] = {"k",          "sigma_m", "m_kg",       "n_m3",
                                       "N_k",        "T_K",     "T_K_err",    "T_k_neff",
                                       "T_over_T_g", "a2",      "a2_err",     "T_K_theory",
                                       "T_k_rel_dev", "err_flag", "tau_s"};
    static const char *const fmt[] = {"%.17g", "%.9g", "%.9g", "%.9g", "%.17g",
                                       "%.9g",  "%.3g", "%.3g", "%.9g", "%.6g",
                                       "%.3g",  "%.9g", "%.4g", "%.17g", "%.6g"};
    steady_table(f, col, fmt, 15);
    double Tu = dd->bins.T_g_K;
    for (int j = 0; j < d->K; j++) {
      int k = res->bin[j];
      if (!dg_scene_species_selected(s, k)) continue;
      const struct dg_dsmc_row *w = &res->row[j];
      const struct dg_disk *b = &dd->bins;
      dg_record_row(f, (double[]){k, b->sigma_m[k - 1], b->m_kg[k - 1], b->n_m3[k - 1],
                                  (double)d->cnt[j], w->T.mean * Tu, w->T.err * Tu, w->T.neff,
                                  w->T.mean / d->T_g, a2 ? w->a2.mean : NAN,
                                  a2 ? w->a2.err : NAN, w->T_theory * Tu, w->rel_dev, w->flag,
                                  w->tau_relax * tu});
    }
    return;
  }
  static const char *const col[] = {"k",      "N_k",        "T_k",         "T_k_err",
                                     "T_k_neff", "T_k_over_T_g", "a2",        "a2_err",
                                     "T_k_theory", "T_k_rel_dev", "err_flag"};
  static const char *const fmt[] = {"%.17g", "%.17g", "%.9g", "%.3g", "%.3g", "%.9g",
                                     "%.6g",  "%.3g",  "%.9g", "%.4g", "%.17g"};
  steady_table(f, col, fmt, 11);
  for (int j = 0; j < d->K; j++) {
    if (!dg_scene_species_selected(s, j + 1)) continue;
    const struct dg_dsmc_row *w = &res->row[j];
    dg_record_row(f, (double[]){j + 1, (double)d->cnt[j], w->T.mean, w->T.err, w->T.neff,
                                w->T.mean / d->T_g, a2 ? w->a2.mean : NAN, a2 ? w->a2.err : NAN,
                                w->T_theory, w->rel_dev, w->flag});
  }
}

/* The notes for the reader (stderr, or a sweep point's message): a failed theory column and
 * flagged error bars. */
static void fill_note(struct dg_record *f, const struct dg_scene *s,
                      const struct dg_dsmc_result *res, const char *theory_msg) {
  if (res->disk && res->disk->dropped)
    dg_record_note(f, "dropped %d of %d bins with fewer than dsmc.min_grains = %g grains: %s "
                   "(the theory column is the system of the bins kept)", res->disk->dropped,
                   res->disk->bins.K, s->dsmc.min_grains, res->disk->dropped_list);
  if (s->output.full && !res->theory_ok)
    dg_record_note(f, "theory: %s (column T_k_theory is NaN)", theory_msg);
  if (!res->flagged) return;
  double nmin = INFINITY;
  for (int j = 0; j < res->K; j++)
    if (res->row[j].flag && dg_scene_species_selected(s, res->bin[j]))
      nmin = fmin(nmin, res->row[j].T.neff);
  dg_record_note(f,
                 "warning: the errors of %d of %d printed species are not reliable (column "
                 "err_flag): the window %.4g%s is %.3g slowest relaxation times 1/(2 gamma_k) "
                 "(need %g), smallest T_k_neff of them %.3g; lengthen dsmc.t_end - "
                 "dsmc.transient",
                 res->flagged, res->selected,
                 res->window * (res->disk ? res->disk->bins.time_s : 1), res->disk ? " s" : "",
                 res->window / res->tau_slow,
                 DG_DSMC_RELAX_WINDOWS, nmin);
}

/* The command's option state (io->out): its options and the SIGINT handler it replaced. */
struct dsmc_out {
  struct dg_dsmc_run_opts o;
  struct sigaction old;
};

/* --checkpoint FILE, --checkpoint-every SEC (default 600), -o OUT.h5. */
static int dsmc_setup(void *out, const struct dg_args *a) {
  struct dsmc_out *x = out;
  x->o = (struct dg_dsmc_run_opts){.checkpoint = a->extra_value[1], .checkpoint_every = 600};
  if (a->extra_value[2]) {
    char *end;
    x->o.checkpoint_every = strtod(a->extra_value[2], &end);
    if (*end || !(x->o.checkpoint_every > 0))
      return dg_error_set(DG_EINPUT, "--checkpoint-every needs a positive number of seconds");
  }
  return DG_OK;
}

static void dsmc_interrupt(void *out, int on) {
  struct dsmc_out *x = out;
  if (!on) {
    sigaction(SIGINT, &x->old, NULL);
    return;
  }
  struct sigaction sa;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_sigint;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, &x->old);
  stop_flag = 0;
  x->o.stop = &stop_flag;
}

const struct dg_command dg_command_dsmc = {
    .help = "Direct Simulation Monte Carlo of the mixture in the gas (Sec. III). Prints\n"
            "steady means of T_k over the samples after dsmc.transient with error bars\n"
            "from the correlated series (flagged when the window is too short), the\n"
            "Sonine a2, and the theory's full steady state (Eq. Tsteady). Disk scenes\n"
            "(sizes in m): SI columns, the bins with >= dsmc.min_grains grains, and the\n"
            "measured sticking fraction per pair of bins (docs/dsmc.md, Disk scenes).\n"
            "  -o FILE.h5               the record with the time series T_k(t), a2_k(t)\n"
            "  --checkpoint FILE        resume from FILE if it exists; write it\n"
            "                           periodically and on SIGINT\n"
            "  --checkpoint-every SEC   checkpoint interval, wall seconds (default 600)",
    .options = (const char *const[]){"-o OUT.h5", "--checkpoint FILE", "--checkpoint-every SEC",
                                     NULL},
    .outputs = 3,
    .prefix = "dustgas",
    .out_prefix = "dustgas: dsmc",
    .print_failed = 1,
    .out_size = sizeof(struct dsmc_out),
    .setup = dsmc_setup,
    .interrupt = dsmc_interrupt,
};

/* The run: with the command's state (io->out) its checkpoint and SIGINT's stop (a sweep's
 * point runs without); io->whole: the time series and matrices too (whole_tables). */
int dg_engine_dsmc(const struct dg_scene *s, struct dg_record *rec,
                   const struct dg_engine_io *io) {
  struct dsmc_out *x = io ? io->out : NULL;
  struct dg_dsmc_run_opts none = {0}, *o = x ? &x->o : &none;
  struct progress_to to = {io ? io->progress : NULL, 0};
  o->progress = to.p ? progress : NULL;
  o->progress_user = &to;
  struct dg_dsmc_result res;
  int st = dg_dsmc_run(s, o, &res);
  if (to.p && res.d) dg_progress_say(to.p, DG_PROGRESS_END, "%s", "");
  if (!st && res.resumed)
    dg_progress_say(to.p, DG_PROGRESS_LINE, "dustgas dsmc: resumed from %s at t = %g",
                    o->checkpoint, res.t_resumed);
  if (!st) {
    char msg[256];
    snprintf(msg, sizeof msg, "%s", dg_error_message());
    fill_record(rec, res.s, &res);
    if (io && io->whole) whole_tables(rec, res.s, &res);
    fill_note(rec, res.s, &res, msg);
    if (res.interrupted)
      st = dg_error_set(DG_EFAIL, "dsmc: interrupted at t = %g%s%s", res.d->t,
                        o->checkpoint ? "; checkpoint written to " : "",
                        o->checkpoint ? o->checkpoint : "");
  }
  o->progress = NULL, o->progress_user = NULL; /* `to` ends here */
  dg_dsmc_result_free(&res);
  return st;
}
