/* cmd_theory.c: the kinetic-theory engines steady and evolve with their commands' hooks
 * (dg_command_steady, dg_command_evolve: -o; the driver is command.c), and the eps subcommand. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "commands.h"
#include "disk.h"
#include "engine.h"
#include "sticking.h"

/* What a theory scene gives the solvers: the mixture and restitution model in reduced units,
 * the scene as they read it (disk units: times and temperatures converted, dg_disk_scene),
 * and for a disk scene its bins in SI. */
struct theory {
  struct dg_mixture mx;
  struct dg_restitution r;
  int disk;               /* 1: a disk scene, d holds its bins */
  struct dg_disk d;
  struct dg_scene rs;
};

static int build_parts(const struct dg_scene *s, struct theory *t) {
  int st;
  if ((t->disk = dg_disk_mode(s))) {
    if ((st = dg_disk_create(&t->d, s))) return st;
    if ((st = dg_disk_mixture(&t->d, s, &t->mx, &t->r))) {
      dg_disk_free(&t->d);
      return st;
    }
    dg_disk_scene(s, &t->d, &t->rs);
  } else {
    if ((st = dg_mixture_create(&t->mx, &s->mixture, &s->gas))) return st;
    if ((st = dg_restitution_create(&t->r, &s->collisions))) {
      dg_mixture_free(&t->mx);
      return st;
    }
    t->rs = *s;
  }
  if ((st = dg_scene_species_check(s, t->mx.K))) {
    dg_restitution_free(&t->r);
    dg_mixture_free(&t->mx);
    dg_disk_free(&t->d);
  }
  return st;
}

/* The theory of scene s, allocated (the scene it holds is large); NULL on failure. */
static int build(const struct dg_scene *s, struct theory **tp) {
  struct theory *t = *tp = calloc(1, sizeof *t);
  int st = t ? build_parts(s, t) : dg_error_set(DG_EFAIL, "out of memory");
  if (st) free(t), *tp = NULL;
  return st;
}

static void theory_free(struct theory *t) {
  if (!t) return;
  dg_restitution_free(&t->r);
  dg_mixture_free(&t->mx);
  dg_disk_free(&t->d);
  free(t);
}

/* Eq. epsx as a series holds for s <= r->s_valid. s at the thermal normal speed of a monomer
 * pair at temperature T1, |v_n| ~ sqrt(2 T1/m_eff) = sqrt(4 T1/m1) (the largest s of the
 * mixture: the monomer pair has the largest kappa and relative speed), as a scalar; past the
 * series' range the scalar warning_series_range = 1 and a note (stderr). */
static void warn_validity(struct dg_record *rec, const struct dg_mixture *mx,
                          const struct dg_restitution *r, double T1) {
  if (!r->varies || !isfinite(r->s_valid)) return;
  double sth = dg_restitution_s_thermal(r, T1, mx->m[0]);
  dg_record_num(rec, "s_thermal", sth);
  if (sth <= r->s_valid) return;
  dg_record_num(rec, "warning_series_range", 1);
  snprintf(rec->note, sizeof rec->note, "warning: s = %.3g of Eq. epsx at the monomers' "
           "thermal speed is beyond the series' range s <= %g: use collisions.viscoelastic = "
           "exact", sth, r->s_valid);
}

/* The version of steady's HDF5 layout (docs/outputs.md): raised when a dataset changes. */
#define DG_STEADY_LAYOUT 1
#define DG_STEADY_NOTE_K 2000 /* from here a Newton iteration takes seconds: say so first */

static void steady_progress(void *progress, int iterations, double residual, double wall_s) {
  dg_progress_say(progress, DG_PROGRESS_LINE, "dustgas steady: Newton iteration %d, "
                  "residual %.3g, %.1f s", iterations, residual, wall_s);
}
static void sonine_progress(void *progress, int iterations, double residual, double wall_s) {
  dg_progress_say(progress, DG_PROGRESS_LINE, "dustgas steady: Sonine Newton iteration "
                  "%d, residual %.3g, %.1f s", iterations, residual, wall_s);
}

/* steady -o: the sticking matrix and the bins, handed by the run to the command for the
 * HDF5 file. */
struct steady_kept {
  struct dg_sticking st; /* K = 0: no matrix (a reduced-unit scene, or output.full = 0) */
  struct dg_disk d;
  double *T_eff_K;       /* K x K, T_eff of each pair in K */
  double *T_K;           /* K, the bins' T_k in K (as the table's T_K) */
};
/* The output state of the steady command (io->out): -o asks the run for the matrices, one
 * steady_kept a radius of a radial profile (R radii), else one. */
struct steady_out {
  int h5;                   /* 1: -o was given */
  struct steady_kept *kept; /* filled by the run when h5 */
  int R;
};

/* T_eff of bins k, i in K (a bin with itself: T_k exactly) from the reduced T. */
static double T_eff_K(const struct dg_disk *d, const double *T, int k, int i) {
  return dg_pair_T_eff(d->m_kg[k], d->m_kg[i], T[k] * d->T_g_K, T[i] * d->T_g_K);
}

/* Disk units: the table of bins in SI, k sigma_m m_kg n_m3 T_K T_over_T_g tau_s, with
 * tau_k = 1/(2 gamma_k) the relaxation time of bin k in the gas alone, and the bin's pair
 * with itself from the sticking matrix: W_ad_self_J f_stick_self bounce_self. */
static void disk_table(struct dg_record *rec, const struct theory *t, const double *T,
                       const struct dg_sticking *sm) {
  static const char *const cols[] = {"k",     "sigma_m",    "m_kg",         "n_m3",
                                     "T_K",   "T_over_T_g", "tau_s",        "W_ad_self_J",
                                     "f_stick_self", "bounce_self"};
  for (size_t c = 0; c < sizeof cols / sizeof *cols; c++) dg_record_column(rec, cols[c], "%.17g", 0);
  const struct dg_disk *d = &t->d;
  int K = t->mx.K;
  for (int k = 0; k < K; k++) {
    size_t e = (size_t)k * K + k;
    if (dg_scene_species_selected(rec->scene, k + 1))
      dg_record_row(rec, (double[]){k + 1, d->sigma_m[k], d->m_kg[k], d->n_m3[k],
                                    T[k] * d->T_g_K, T[k], 0.5 / t->mx.gamma[k] * d->time_s,
                                    sm->W_ad_J[e], sm->f_stick[e], sm->bounce[e]});
  }
}

/* output.pairs = 1: the table of pairs k <= i of the selected bins instead (a record has one
 * table), k i sigma_k_m sigma_i_m T_k_K T_i_K W_ad_J T_eff_K f_stick bounce. */
static void pair_table(struct dg_record *rec, const struct theory *t, const double *T,
                       const struct dg_sticking *sm) {
  static const char *const cols[] = {"k",      "i",     "sigma_k_m", "sigma_i_m", "T_k_K",
                                     "T_i_K",  "W_ad_J", "T_eff_K",  "f_stick",   "bounce"};
  for (size_t c = 0; c < sizeof cols / sizeof *cols; c++) dg_record_column(rec, cols[c], "%.17g", 0);
  const struct dg_disk *d = &t->d;
  int K = t->mx.K;
  for (int k = 0; k < K; k++)
    for (int i = k; i < K; i++) {
      size_t e = (size_t)k * K + i;
      if (dg_scene_species_selected(rec->scene, k + 1) && dg_scene_species_selected(rec->scene, i + 1))
        dg_record_row(rec, (double[]){k + 1, i + 1, d->sigma_m[k], d->sigma_m[i],
                                      T[k] * d->T_g_K, T[i] * d->T_g_K, sm->W_ad_J[e],
                                      T_eff_K(d, T, k, i), sm->f_stick[e], sm->bounce[e]});
    }
}

/* Disk units: the sticking matrix of the bins at the steady T_k (sticking.h), its summary as
 * scalars and the table (of bins, or of pairs with output.pairs = 1). With `keep`, the matrix
 * and the bins move there. */
static int disk_sticking(struct dg_record *rec, struct theory *t, const double *T,
                         struct steady_kept *keep) {
  const struct dg_disk *d = &t->d;
  int K = t->mx.K;
  double *TJ = malloc(K * sizeof *TJ);
  if (!TJ) return dg_error_set(DG_EFAIL, "out of memory");
  for (int k = 0; k < K; k++) TJ[k] = T[k] * d->energy_J;
  struct dg_sticking sm;
  int st = dg_sticking_create(&sm, &t->rs.material, K, d->sigma_m, d->m_kg, TJ);
  if (!st) {
    struct dg_sticking_summary sum;
    dg_sticking_summarize(&sm, d->sigma_m, d->m_kg, d->n_m3, TJ, &sum);
    dg_record_num(rec, "bounce_pair_fraction", sum.bounce_pair_fraction);
    dg_record_num(rec, "bounce_collision_fraction", sum.bounce_collision_fraction);
    dg_record_num(rec, "f_stick_collisions", sum.f_stick_collisions);
    dg_record_num(rec, "sigma_stick_self_m", sum.sigma_stick_self_m);
    (t->rs.output.pairs ? pair_table : disk_table)(rec, t, T, &sm);
    if (keep && (!(keep->T_eff_K = malloc((size_t)K * K * sizeof(double))) ||
                 !(keep->T_K = malloc((size_t)K * sizeof(double)))))
      st = dg_error_set(DG_EFAIL, "out of memory");
    if (keep && !st) {
      for (int k = 0; k < K; k++) keep->T_K[k] = T[k] * d->T_g_K;
      for (int k = 0; k < K; k++)
        for (int i = 0; i < K; i++) keep->T_eff_K[(size_t)k * K + i] = T_eff_K(d, T, k, i);
      keep->st = sm, keep->d = t->d;
      memset(&t->d, 0, sizeof t->d);
    } else {
      dg_sticking_free(&sm);
    }
  }
  free(TJ);
  return st;
}

/* The steady state of one scene; `keep`: the sticking matrix moves there (steady -o). */
static int steady_one(const struct dg_scene *s0, struct dg_record *rec, struct steady_kept *keep,
                      const struct dg_progress *progress) {
  struct theory *t;
  int st = build(s0, &t);
  if (st) return st;
  const struct dg_scene *s = &t->rs;
  struct dg_mixture mx = t->mx;
  struct dg_restitution r = t->r;
  double *T = NULL, *y = NULL, residual = NAN, t0 = dg_wall_seconds(), T1s = NAN, son_res = NAN;
  int iterations = 0, son_it = 0, sonine = s->theory.closure == DG_CLOSURE_SONINE;
  /* viscoelastic: b depends on T1, so the cubic is evaluated with b(T1) of EqT1's root */
  int need_single = s->output.single || (s->output.cubic && r.varies);
  if (need_single && (st = dg_steady_single(&mx, &r, &T1s))) goto done;
  double b = dg_b_of_T1(&mx, &r, r.varies ? T1s : mx.T_g), x = dg_cubic_root(b);
  double t1 = dg_wall_seconds();
  if (s->output.full && mx.K >= DG_STEADY_NOTE_K)
    dg_progress_say(progress, DG_PROGRESS_LINE, "dustgas steady: the full system of K = %d "
                    "species: a dense %.3g GB Jacobian, about %.3g Gflop a Newton iteration "
                    "(LU), up to steady.max_iter = %d iterations (docs/input.md, limits)",
                    mx.K, 8e-9 * mx.K * mx.K, 2.0 / 3 * 1e-9 * mx.K * mx.K * (double)mx.K,
                    s->steady.max_iter);
  if (sonine && mx.K >= DG_STEADY_NOTE_K)
    dg_progress_say(progress, DG_PROGRESS_LINE, "dustgas steady: then the Sonine system of 2K = "
                    "%d unknowns: a dense %.3g GB Jacobian, about %.3g Gflop a Newton iteration "
                    "(LU)", 2 * mx.K, 32e-9 * mx.K * mx.K,
                    16.0 / 3 * 1e-9 * mx.K * mx.K * (double)mx.K);
  if (s->output.full) {
    if (!(T = malloc(mx.K * sizeof *T))) {
      st = dg_error_set(DG_EFAIL, "out of memory");
      goto done;
    }
    struct dg_steady_params sp = s->steady;
    if (progress && mx.K >= DG_STEADY_NOTE_K) sp.progress = steady_progress;
    sp.progress_user = (void *)progress;
    st = dg_steady_full(&mx, &r, &sp, T, &iterations, &residual);
    if (st) goto done;
  }
  double t2 = dg_wall_seconds();
  if (sonine) { /* from the Maxwellian T_k */
    if (!(y = malloc(2 * (size_t)mx.K * sizeof *y))) {
      st = dg_error_set(DG_EFAIL, "out of memory");
      goto done;
    }
    memcpy(y, T, mx.K * sizeof *T);
    struct dg_steady_params sp = s->steady;
    sp.progress = progress && mx.K >= DG_STEADY_NOTE_K ? sonine_progress : NULL;
    sp.progress_user = (void *)progress;
    st = dg_sonine_steady(&mx, &r, &sp, y, &son_it, &son_res);
    if (st) goto done;
  }
  double t3 = dg_wall_seconds();
  dg_record_text(rec, "restitution", r.name);
  dg_record_num(rec, "K", mx.K);
  if (t->disk) dg_disk_record_units(rec, &t->d, &r);
  dg_record_num(rec, "T_g", mx.T_g);
  dg_record_num(rec, "gamma_1", mx.gamma[0]);
  warn_validity(rec, &mx, &r, s->output.full ? T[0] : T1s);
  if (s->output.cubic) {
    dg_record_num(rec, "b", b);
    dg_record_num(rec, "x", x);
    dg_record_num(rec, "B", x * x);
    dg_record_num(rec, "T1_cubic", x * x * mx.T_g);
  }
  if (s->output.single) {
    dg_record_num(rec, "B_single", T1s / mx.T_g);
    dg_record_num(rec, "T1_single", T1s);
    dg_record_num(rec, "wall_single_s", t1 - t0);
  }
  if (s->output.full) {
    dg_record_num(rec, "iterations", iterations);
    dg_record_num(rec, "residual", residual);
    dg_record_num(rec, "T1_full", T[0]);
    dg_record_num(rec, "wall_full_s", t2 - t1);
    if (sonine) {
      dg_record_num(rec, "sonine_iterations", son_it);
      dg_record_num(rec, "sonine_residual", son_res);
      dg_record_num(rec, "T1_sonine", y[0]);
      dg_record_num(rec, "a2_1_sonine", y[mx.K]);
      dg_record_num(rec, "wall_sonine_s", t3 - t2);
    }
    if (t->disk) {
      dg_record_num(rec, "T1_K", T[0] * t->d.T_g_K);
      st = disk_sticking(rec, t, T, keep);
      goto done;
    }
    dg_record_column(rec, "k", "%.17g", 0);
    dg_record_column(rec, "n_k", "%.17g", 0);
    dg_record_column(rec, "T_k", "%.17g", 0);
    dg_record_column(rec, "T_k_over_T_g", "%.17g", 0);
    if (sonine) { /* the closure's T_k, its a2_k, and the Maxwellian T_k beside them */
      dg_record_column(rec, "a2", "%.17g", 0);
      dg_record_column(rec, "T_k_maxwell", "%.17g", 0);
    }
    for (int k = 0; k < mx.K; k++)
      if (dg_scene_species_selected(s, k + 1)) {
        if (sonine)
          dg_record_row(rec, (double[]){k + 1, mx.n[k], y[k], y[k] / mx.T_g, y[mx.K + k], T[k]});
        else
          dg_record_row(rec, (double[]){k + 1, mx.n[k], T[k], T[k] / mx.T_g});
      }
  }
done:
  free(T), free(y);
  theory_free(t);
  return st;
}

/* A radial profile (disk.radii_AU): the steady state at each radius, the scene's at
 * disk.r_AU = r, the same computation as one run there. The record: scalars radii, K and the
 * first radius' words (restitution, preset, adhesion, ...), and a row a radius of r_AU T_g_K
 * n_g_m3 T1_K and the sticking summary. With `keep` (an array of radii), each radius'
 * matrices move to its element. */
static int steady_profile(const struct dg_scene *s0, struct dg_record *rec,
                          struct steady_kept *keep, const struct dg_progress *progress) {
  static const char *const cols[] = {"r_AU", "T_g_K", "n_g_m3", "T1_K", "bounce_pair_fraction",
                                     "bounce_collision_fraction", "f_stick_collisions",
                                     "sigma_stick_self_m"};
  enum { NC = sizeof cols / sizeof *cols };
  int R = s0->disk.nradii, st = DG_OK;
  struct dg_scene *sr = malloc(sizeof *sr);
  if (!sr) return dg_error_set(DG_EFAIL, "out of memory");
  dg_record_num(rec, "radii", R);
  for (int c = 0; c < NC; c++) dg_record_column(rec, cols[c], "%.17g", 0);
  for (int j = 0; j < R && !st; j++) {
    *sr = *s0;
    sr->disk.r_AU = s0->disk.radii[j], sr->disk.nradii = 0;
    struct dg_record one;
    dg_record_init(&one, rec->command, s0);
    st = steady_one(sr, &one, keep ? &keep[j] : NULL, progress);
    double row[NC] = {s0->disk.radii[j]};
    for (int i = 0; !st && i < one.nscalar; i++) {
      const struct dg_record_scalar *x = &one.scalar[i];
      for (int c = 1; c < NC; c++)
        if (!x->is_text && !strcmp(x->name, cols[c])) row[c] = x->v;
      if (j == 0 && x->is_text) dg_record_text(rec, x->name, x->text);
      if (j == 0 && !strcmp(x->name, "K")) dg_record_num(rec, "K", x->v);
    }
    if (!st) dg_record_row(rec, row);
    dg_record_free(&one);
  }
  free(sr);
  return st;
}

/* With io->out (steady -o: struct steady_out), the matrices are kept there for the file. */
int dg_engine_steady(const struct dg_scene *s0, struct dg_record *rec,
                     const struct dg_engine_io *io) {
  const struct dg_progress *progress = io ? io->progress : NULL;
  struct steady_out *out = io && io->out && ((struct steady_out *)io->out)->h5 ? io->out : NULL;
  int R = s0->disk.nradii;
  if (out && !(out->kept = calloc(R ? R : 1, sizeof *out->kept)))
    return dg_error_set(DG_EFAIL, "out of memory");
  if (out) out->R = R;
  struct steady_kept *keep = out ? out->kept : NULL;
  return R ? steady_profile(s0, rec, keep, progress) : steady_one(s0, rec, keep, progress);
}

/* A status after each second of a run over 2 s (the evolve command; not a sweep's points). */
static void evolve_progress(void *progress, double t, double t_end, unsigned long steps,
                            double wall_s) {
  dg_progress_say(progress, DG_PROGRESS_STATUS, "evolve: t = %.4g / %.4g (%4.1f%%), %lu "
                  "steps, %.0f s", t, t_end, 100 * t / t_end, steps, wall_s);
}

int dg_engine_evolve(const struct dg_scene *s0, struct dg_record *rec,
                     const struct dg_engine_io *io) {
  if (dg_stepper_implicit(s0->evolve.stepper) < 0)
    return dg_error_set(DG_EINPUT, "%s: unknown stepper '%s' (auto rk8pd rkf45 rkck rk4 "
                        "msadams rk2imp rk4imp bsimp msbdf)", dg_scene_where(s0, "evolve.stepper"),
                        s0->evolve.stepper);
  const struct dg_progress *progress = io ? io->progress : NULL;
  struct theory *th;
  int st = build(s0, &th);
  if (st) return st;
  const struct dg_scene *s = &th->rs;
  struct dg_mixture mx = th->mx;
  struct dg_restitution r = th->r;
  double tu = th->disk ? th->d.time_s : 1, Tu = th->disk ? th->d.T_g_K : 1; /* SI columns */
  int nt = s->evolve.samples, done = 0, nsel = 0, *sel = NULL;
  unsigned long steps = 0;
  int sonine = s->theory.closure == DG_CLOSURE_SONINE, ny = sonine ? 2 * mx.K : mx.K;
  double *t = malloc(nt * sizeof *t), *T = malloc((size_t)nt * ny * sizeof *T);
  double *row = malloc((size_t)(ny + 1) * sizeof *row);
  sel = malloc(mx.K * sizeof *sel);
  if (!t || !T || !sel || !row) {
    st = dg_error_set(DG_EFAIL, "out of memory for %d samples of %d species", nt, mx.K);
    goto done;
  }
  for (int j = 0; j < nt; j++) {
    double f = (double)j / (nt - 1);
    t[j] = s->evolve.spacing == DG_SPACING_LOG && j > 0 ? s->evolve.t_end * pow(10, -6 * (1 - f))
                                                        : s->evolve.t_end * f;
  }
  for (int k = 0; k < mx.K; k++)
    if (dg_scene_species_selected(s, k + 1)) sel[nsel++] = k;
  struct dg_evolve_params ep = s->evolve;
  ep.progress = progress ? evolve_progress : NULL;
  ep.progress_user = (void *)progress;
  ep.sonine = sonine;
  const char *stepper = dg_stepper_choose(&mx, &r, &ep);
  double t0 = dg_wall_seconds();
  st = dg_evolve(&mx, &r, &ep, nt, t, T, &done, &steps);
  double t1 = dg_wall_seconds();
  dg_progress_say(progress, DG_PROGRESS_END, "%s", "");
  if (st && r.varies && isfinite(r.s_valid)) { /* the likeliest cause: the series' range */
    double sth = dg_restitution_s_thermal(&r, fmax(ep.T0, mx.T_g), mx.m[0]);
    if (sth > r.s_valid) {
      char why[1024];
      snprintf(why, sizeof why, "%s", dg_error_message());
      st = dg_error_set(st, "%s; s = %.3g of Eq. epsx at the monomers' thermal speed is "
                        "beyond the series' range s <= %g: use collisions.viscoelastic = exact",
                        why, sth, r.s_valid);
    }
  }
  if (st) goto done;
  dg_record_text(rec, "restitution", r.name);
  dg_record_text(rec, "stepper", stepper);
  dg_record_num(rec, "steps", (double)steps);
  if (th->disk) {
    dg_disk_record_units(rec, &th->d, &r);
    dg_record_num(rec, "t_stop_s", t[done - 1] * tu);
  } else {
    dg_record_num(rec, "t_stop", t[done - 1]);
  }
  dg_record_num(rec, "wall_s", t1 - t0);
  double T1max = 0;
  for (int j = 0; j < done; j++) T1max = fmax(T1max, T[(size_t)j * ny]);
  warn_validity(rec, &mx, &r, T1max);
  dg_record_column(rec, th->disk ? "t_s" : "t", "%.17g", 0);
  for (int c = 0; c < nsel; c++) {
    char name[32];
    snprintf(name, sizeof name, th->disk ? "T_%d_K" : "T_%d", sel[c] + 1);
    dg_record_column(rec, name, "%.17g", sel[c] + 1);
  }
  for (int c = 0; sonine && c < nsel; c++) {
    char name[32];
    snprintf(name, sizeof name, "a2_%d", sel[c] + 1);
    dg_record_column(rec, name, "%.17g", sel[c] + 1);
  }
  for (int j = 0; j < done; j++) {
    row[0] = t[j] * tu;
    for (int c = 0; c < nsel; c++) row[1 + c] = T[(size_t)j * ny + sel[c]] * Tu;
    for (int c = 0; sonine && c < nsel; c++) row[1 + nsel + c] = T[(size_t)j * ny + mx.K + sel[c]];
    dg_record_row(rec, row);
  }
done:
  free(t), free(T), free(sel), free(row);
  theory_free(th);
  return st;
}

/* The species columns of the record's table whose names start with `prefix` as the
 * observable `name` of an HDF5 file: time = column 0, value[t][c] = those columns. */
static int h5_observable(struct dg_h5 *h, const struct dg_record *rec, const char *name,
                         const char *prefix, const char *const *si) {
  int ncol = 0;
  size_t lp = strlen(prefix);
#define PICK(c) (rec->col[c].species > 0 && !strncmp(rec->col[c].name, prefix, lp))
  for (int c = 0; c < rec->ncol; c++) ncol += PICK(c);
  long nt = rec->nrow;
  double *time = malloc((size_t)(nt ? nt : 1) * sizeof *time);
  double *v = malloc((size_t)(nt ? nt : 1) * (ncol ? ncol : 1) * sizeof *v);
  int *ks = malloc((ncol ? ncol : 1) * sizeof *ks), st = DG_OK;
  if (!time || !v || !ks) st = dg_error_set(DG_EFAIL, "out of memory");
  for (long j = 0; !st && j < nt; j++) {
    time[j] = rec->cell[(size_t)j * rec->ncol];
    for (int c = 0, q = 0; c < rec->ncol; c++)
      if (PICK(c)) v[(size_t)j * ncol + q++] = rec->cell[(size_t)j * rec->ncol + c];
  }
  for (int c = 0, q = 0; !st && c < rec->ncol; c++)
    if (PICK(c)) ks[q++] = rec->col[c].species;
#undef PICK
  if (!st) st = dg_h5_observable(h, name, (int)nt, time, ncol, ks, v, si);
  free(time), free(v), free(ks);
  return st;
}

/* evolve -o: the observable "temperature" (columns T_k), with the Sonine closure also "a2"
 * (columns a2_k, dimensionless), and the attribute steps. */
static int write_temperature_h5(const char *path, const struct dg_record *rec) {
  struct dg_h5 *h;
  int st = dg_h5_open(&h, path, rec->command, rec->scene);
  if (!st) {
    static const char *const si[] = {"s", "K"}, *const si_a2[] = {"s", "1"};
    int disk = rec->ncol > 0 && !strcmp(rec->col[0].name, "t_s");
    st = h5_observable(h, rec, "temperature", "T_", disk ? si : NULL);
    if (!st && rec->scene->theory.closure == DG_CLOSURE_SONINE)
      st = h5_observable(h, rec, "a2", "a2_", disk ? si_a2 : NULL);
    for (int i = 0; !st && i < rec->nscalar; i++)
      if (!strcmp(rec->scalar[i].name, "steps"))
        st = dg_h5_attr_double(h, "steps", rec->scalar[i].v);
    int st2 = dg_h5_close(h, st == DG_OK);
    if (!st) st = st2;
  }
  return st;
}

/* The sticking matrices of the bins, sticking/{f_stick,W_ad_J,T_eff_K,v_stick_m_s}[k][i],
 * with v_stick = sqrt(2 W_ad/m_eff) the normal impact speed below which a pair sticks; the bin
 * axis sticking/{k,sigma_m,m_kg}[k] (and the bin edges sigma_lo_m, sigma_hi_m, m_lo_kg,
 * m_hi_kg where the distribution has edges) as dimension scales of every bin axis. R > 0: a
 * radial profile, kept[0..R-1] at the radii of profile/r_AU (written before, the scale of
 * axis r): f_stick and T_eff_K are [r][k][i], and bins/{T_K,n_m3}[r][k] are added (W_ad and
 * v_stick do not depend on the radius: kept[0]'s). */
static int write_sticking_h5(struct dg_h5 *h, const struct steady_kept *kept, int R) {
  const struct dg_sticking *sm = &kept->st;
  const struct dg_disk *d = &kept->d;
  int K = sm->K, nr = R ? R : 1;
  size_t n = (size_t)K * K;
  double *v = malloc(n * sizeof *v), *e = malloc(4 * (size_t)K * sizeof *e);
  double *f = malloc(nr * n * sizeof *f), *T = malloc(nr * n * sizeof *T);
  double *Tk = malloc((size_t)nr * K * sizeof *Tk), *nk = malloc((size_t)nr * K * sizeof *nk);
  int *k1 = malloc((size_t)K * sizeof *k1);
  int st = v && e && f && T && Tk && nk && k1 ? DG_OK : dg_error_set(DG_EFAIL, "out of memory");
  for (int k = 0; !st && k < K; k++) {
    k1[k] = k + 1;
    for (int i = 0; i < K; i++) {
      double m_eff = d->m_kg[k] * d->m_kg[i] / (d->m_kg[k] + d->m_kg[i]);
      v[(size_t)k * K + i] = sqrt(2 * sm->W_ad_J[(size_t)k * K + i] / m_eff);
    }
  }
  for (int r = 0; !st && r < nr; r++) {
    memcpy(f + r * n, kept[r].st.f_stick, n * sizeof *f);
    memcpy(T + r * n, kept[r].T_eff_K, n * sizeof *T);
    for (int k = 0; k < K; k++)
      Tk[(size_t)r * K + k] = kept[r].T_K[k], nk[(size_t)r * K + k] = kept[r].d.n_m3[k];
  }
  static const char *const mats[] = {"sticking/f_stick", "sticking/T_eff_K", "sticking/W_ad_J",
                                     "sticking/v_stick_m_s", "bins/T_K", "bins/n_m3"};
  const double *mv[] = {f, T, sm->W_ad_J, v, Tk, nk};
  const char *mu[] = {"1", "K", "J", "m s^-1", "K", "m^-3"};
  int nmat = R ? 6 : 4, lead[6]; /* lead: 1 if the matrix has the axis r first */
  for (int j = 0; !st && j < nmat; j++) {
    lead[j] = R && j != 2 && j != 3;
    int bins = j < 4 ? 2 : 1;
    long dims[3] = {R, K, K};
    st = dg_h5_array_double(h, mats[j], lead[j] + bins, dims + !lead[j], mv[j], mu[j]);
  }
  if (!st) st = dg_h5_array_int(h, "sticking/k", 1, (long[]){K}, k1, "1 (bin number)");
  if (!st) st = dg_h5_column_double(h, "sticking/sigma_m", K, d->sigma_m);
  if (!st) st = dg_h5_column_double(h, "sticking/m_kg", K, d->m_kg);
  static const char *const axes[][2] = {
      {"sticking/k", "bin k"},
      {"sticking/sigma_m", "diameter of bin k [m]"},
      {"sticking/m_kg", "mass of bin k [kg]"},
      {"sticking/sigma_lo_m", "lower diameter edge of bin k [m]"},
      {"sticking/sigma_hi_m", "upper diameter edge of bin k [m]"},
      {"sticking/m_lo_kg", "lower mass edge of bin k [kg]"},
      {"sticking/m_hi_kg", "upper mass edge of bin k [kg]"}};
  int naxes = d->sigma_edge_m ? 7 : 3;
  if (!st && d->sigma_edge_m) {
    double rho6 = M_PI * d->material.rho_kg_m3 / 6;
    for (int k = 0; k < K; k++) {
      double lo = d->sigma_edge_m[k], hi = d->sigma_edge_m[k + 1];
      e[k] = lo, e[K + k] = hi, e[2 * K + k] = rho6 * lo * lo * lo, e[3 * K + k] = rho6 * hi * hi * hi;
    }
    for (int j = 0; !st && j < 4; j++) st = dg_h5_column_double(h, axes[3 + j][0], K, e + j * K);
  }
  for (int a = 0; !st && a < naxes; a++) st = dg_h5_scale(h, axes[a][0], axes[a][1]);
  for (int j = 0; !st && j < nmat; j++) {
    int bins = j < 4 ? 2 : 1;
    for (int a = 0; !st && a < bins * naxes; a++)
      st = dg_h5_attach(h, mats[j], lead[j] + a % bins, axes[a / bins][0]);
    if (!st && lead[j]) st = dg_h5_attach(h, mats[j], 0, "profile/r_AU");
  }
  free(v), free(e), free(f), free(T), free(Tk), free(nk), free(k1);
  return st;
}

/* steady -o: the scalars as root attributes, the layout (layout = "dustgas steady", or
 * "dustgas steady profile" for R > 0 radii of kept[0..R-1] with the table in profile/,
 * layout_version) and the size convention, the table as one dataset a column (bins/, pairs/
 * with output.pairs = 1, species/ in reduced units; k, i, bounce as ints, k and i its row
 * scales) and for a disk scene's full system the sticking matrices (write_sticking_h5). */
static int write_steady_h5(const char *path, const struct dg_record *rec,
                           const struct steady_kept *kept, int R) {
  const struct dg_sticking *sm = &kept->st;
  struct dg_h5 *h;
  int st = dg_h5_open(&h, path, rec->command, rec->scene);
  if (!st) {
    static const char *const ints[] = {"k", "i", "bounce", "bounce_self", NULL};
    static const char *const rows[] = {"k", "i", NULL}, *const radii[] = {"r_AU", NULL};
    st = dg_record_h5_attrs(h, rec);
    if (!st) st = dg_h5_attr_string(h, "layout", R ? "dustgas steady profile" : "dustgas steady");
    if (!st) st = dg_h5_attr_int(h, "layout_version", DG_STEADY_LAYOUT);
    if (!st && sm->K)
      st = dg_h5_attr_string(h, "convention", "sigma is a grain's diameter (radius = "
                             "sigma/2); axes [k][i] are bins k, i = 1..K by increasing size");
    const char *group = R ? "profile" : rec->scene->output.pairs ? "pairs" : sm->K ? "bins" : "species";
    if (!st && rec->ncol) st = dg_record_h5_table_axes(h, rec, group, ints, R ? radii : rows);
    if (!st && sm->K) st = write_sticking_h5(h, kept, R);
    int st2 = dg_h5_close(h, st == DG_OK);
    if (!st) st = st2;
  }
  return st;
}

/* steady: -o asks the run for the matrices (struct steady_out). */
static int steady_setup(void *out, const struct dg_args *a) {
  ((struct steady_out *)out)->h5 = a->out != NULL;
  return DG_OK;
}

static int steady_write(void *out, const struct dg_args *a, const struct dg_record *rec) {
  const struct steady_out *o = out;
  return a->out ? write_steady_h5(a->out, rec, o->kept, o->R) : DG_OK;
}

static void steady_release(void *out) {
  struct steady_out *o = out;
  for (int j = 0; o->kept && j < (o->R ? o->R : 1); j++) {
    dg_sticking_free(&o->kept[j].st);
    dg_disk_free(&o->kept[j].d);
    free(o->kept[j].T_eff_K), free(o->kept[j].T_K);
  }
  free(o->kept);
}

static int evolve_write(void *out, const struct dg_args *a, const struct dg_record *rec) {
  (void)out;
  return a->out ? write_temperature_h5(a->out, rec) : DG_OK;
}

const struct dg_command dg_command_steady = {
    .help = "Steady states of the temperature equations: the cubic (Eq. x) with b "
            "at\nequipartition, the single equation EqT1 with b = b(T_1), and the "
            "full\nK-species system (Eq. Tsteady) by Newton's method. Writes '# name "
            "= value'\nscalars (b, B = T1/T_g, T1_cubic, T1_single, iterations, "
            "residual, wall_s)\nand a table k n_k T_k T_k_over_T_g for the full "
            "system. A disk scene (grain\nsizes in metres) writes the bins in SI and "
            "the sticking matrix at the full\nsystem's T_k (docs/sticking.md): "
            "columns W_ad_self_J f_stick_self bounce_self,\nscalars "
            "bounce_pair_fraction bounce_collision_fraction f_stick_collisions\n"
            "sigma_stick_self_m; output.pairs = 1: a table of the pairs k <= i "
            "instead.\nWith -o, an HDF5 file: the scalars as attributes, the table, "
            "and\nsticking/{f_stick,W_ad_J,T_eff_K}[k][i], sticking/{sigma_m,m_kg}.",
    .options = dg_args_h5,
    .outputs = 1,
    .prefix = "dustgas steady",
    .out_prefix = "dustgas steady",
    .out_size = sizeof(struct steady_out),
    .setup = steady_setup,
    .write = steady_write,
    .release = steady_release,
};

const struct dg_command dg_command_evolve = {
    .help = "Integrate the temperature equations, Eq. sys, from T_k(0) = evolve.T0 "
            "with a\nGSL odeiv2 stepper (implicit ones get the analytic Jacobian). "
            "Writes a table\nt T_k... at the sample times (stdout) and, with -o, an "
            "HDF5 file with\nobservables/temperature/{time,value,species}, "
            "value[t][k].",
    .options = dg_args_h5,
    .outputs = 1,
    .prefix = "dustgas evolve",
    .out_prefix = "dustgas evolve",
    .write = evolve_write,
};

/* eps against the normal impact speed v_n of the monomer pair, s = sqrt(akappa) v_n^(1/10):
 * the series (Eq. epsx) beside the exact contact solution, and where the series is valid. */
int dg_cmd_eps(int argc, char **argv) {
  struct dg_args a;
  struct dg_scene s;
  int st = dg_args_parse(&a, argc, argv, NULL);
  if (!st && a.help) {
    dg_args_help("eps", NULL,
                 "Restitution coefficient of viscoelastic monomers against the normal impact\n"
                 "speed v_n (reduced units), s = sqrt(collisions.akappa) v_n^(1/10): columns\n"
                 "v_n s eps_series eps_exact series_valid (1 where s <= 0.7, where the 20-term\n"
                 "series errs by under 1.5e-6). Uses collisions.akappa only.",
                 "collisions");
    return 0;
  }
  if (!st && (st = dg_args_scene(&a, &s))) return st;
  if (st || (st = dg_scene_require(&s, "collisions.akappa"))) {
    fprintf(stderr, "dustgas eps: %s\n", dg_error_message());
    return st;
  }
  if (!(s.collisions.akappa > 0)) {
    fprintf(stderr, "dustgas eps: %s: must be > 0 to depend on speed\n",
            dg_scene_where(&s, "collisions.akappa"));
    return DG_EINPUT;
  }
  /* the two viscoelastic models of this akappa, whatever the scene's model */
  struct dg_collision_params cp = {.model = DG_EPS_VISCOELASTIC, .akappa = s.collisions.akappa};
  struct dg_restitution se, ex;
  cp.visco = DG_VISCO_SERIES;
  dg_restitution_create(&se, &cp); /* the series builds nothing: it cannot fail */
  cp.visco = DG_VISCO_EXACT;
  if ((st = dg_restitution_create(&ex, &cp))) {
    fprintf(stderr, "dustgas eps: %s\n", dg_error_message());
    return st;
  }
  double ak = se.akappa, sval = se.s_valid, vlim = pow(sval * sval / ak, 5);
  dg_tsv_preamble(stdout, "eps", &s);
  dg_tsv_scalar(stdout, "akappa", ak);
  dg_tsv_scalar(stdout, "s_series_valid", sval);
  dg_tsv_scalar(stdout, "v_series_valid", vlim);
  printf("v_n\ts\teps_series\teps_exact\tseries_valid\n");
  for (int j = 0; j <= 120; j++) {
    double sv = 0.02 * j, v = pow(sv * sv / ak, 5);
    printf("%.10g\t%.6g\t%.15g\t%.15g\t%d\n", v, sv, se.eps(&se, sv), ex.eps(&ex, sv),
           sv <= sval);
  }
  dg_restitution_free(&ex);
  return DG_OK;
}
