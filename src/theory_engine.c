/* theory_engine.c: the kinetic-theory engines steady (steady.c, sonine.c) and evolve
 * (kinetics.c), their record schemas and their commands (dg_command_steady,
 * dg_command_evolve; the driver is command.c). */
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

#define DG_STEADY_NOTE_K 2000 /* from here a Newton iteration takes seconds: say so first */

static void steady_progress(void *progress, int iterations, double residual, double wall_s) {
  dg_progress_say(progress, DG_PROGRESS_LINE, "dustgas steady: Newton iteration %d, "
                  "residual %.3g, %.1f s", iterations, residual, wall_s);
}
static void sonine_progress(void *progress, int iterations, double residual, double wall_s) {
  dg_progress_say(progress, DG_PROGRESS_LINE, "dustgas steady: Sonine Newton iteration "
                  "%d, residual %.3g, %.1f s", iterations, residual, wall_s);
}

/* T_eff of bins k, i in K (a bin with itself: T_k exactly) from the reduced T. */
static double T_eff_K(const struct dg_disk *d, const double *T, int k, int i) {
  return dg_pair_T_eff(d->m_kg[k], d->m_kg[i], T[k] * d->T_g_K, T[i] * d->T_g_K);
}

/* The newest table's k and i as int axes of its rows, bounce and bounce_self as ints (in
 * HDF5). */
static void mark_ints(struct dg_record *rec) {
  struct dg_record_table *t = &rec->table[rec->ntable - 1];
  for (int c = 0; !rec->failed && c < t->ncol; c++) {
    const char *n = t->col[c].name;
    int axis = !strcmp(n, "k") || !strcmp(n, "i"), flag = !strncmp(n, "bounce", 6);
    if (axis || flag) t->col[c].flags = DG_COLUMN_INT | (axis ? DG_COLUMN_AXIS : 0);
  }
}

/* Disk units: the table of bins in SI, k sigma_m m_kg n_m3 T_K T_over_T_g tau_s, with
 * tau_k = 1/(2 gamma_k) the relaxation time of bin k in the gas alone, and the bin's pair
 * with itself from the sticking matrix: W_ad_self_J f_stick_self bounce_self. */
static void disk_table(struct dg_record *rec, const struct theory *t, const double *T,
                       const struct dg_sticking *sm) {
  static const char *const cols[] = {"k",     "sigma_m",    "m_kg",         "n_m3",
                                     "T_K",   "T_over_T_g", "tau_s",        "W_ad_self_J",
                                     "f_stick_self", "bounce_self"};
  dg_record_table(rec, "bins");
  for (size_t c = 0; c < sizeof cols / sizeof *cols; c++) dg_record_column(rec, cols[c], "%.17g", 0);
  mark_ints(rec);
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

/* output.pairs = 1: the table of pairs k <= i of the selected bins instead, k i sigma_k_m
 * sigma_i_m T_k_K T_i_K W_ad_J T_eff_K f_stick bounce. */
static void pair_table(struct dg_record *rec, const struct theory *t, const double *T,
                       const struct dg_sticking *sm) {
  static const char *const cols[] = {"k",      "i",     "sigma_k_m", "sigma_i_m", "T_k_K",
                                     "T_i_K",  "W_ad_J", "T_eff_K",  "f_stick",   "bounce"};
  dg_record_table(rec, "pairs");
  for (size_t c = 0; c < sizeof cols / sizeof *cols; c++) dg_record_column(rec, cols[c], "%.17g", 0);
  mark_ints(rec);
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

/* The bin axis of the sticking matrices, the table "sticking": k, sigma_m, m_kg and, where
 * the distribution has edges, sigma_lo_m sigma_hi_m m_lo_kg m_hi_kg, every one an axis. */
static void bin_axis(struct dg_record *rec, const struct dg_disk *d) {
  static const char *const cols[] = {"k", "sigma_m", "m_kg", "sigma_lo_m", "sigma_hi_m",
                                     "m_lo_kg", "m_hi_kg"};
  static const char *const units[] = {"1 (bin number)", "m (a grain's diameter; radius = sigma/2)",
                                      "kg", "m (lower diameter edge of the bin)",
                                      "m (upper diameter edge of the bin)",
                                      "kg (lower mass edge of the bin)",
                                      "kg (upper mass edge of the bin)"};
  int nc = d->sigma_edge_m ? 7 : 3;
  dg_record_table(rec, "sticking");
  for (int c = 0; c < nc; c++) {
    dg_record_column(rec, cols[c], "%.17g", 0);
    dg_record_column_is(rec, units[c], DG_COLUMN_AXIS | (c ? 0 : DG_COLUMN_INT));
  }
  double rho6 = M_PI * d->material.rho_kg_m3 / 6;
  for (int k = 0; k < d->K; k++) {
    double lo = d->sigma_edge_m ? d->sigma_edge_m[k] : NAN;
    double hi = d->sigma_edge_m ? d->sigma_edge_m[k + 1] : NAN;
    dg_record_row(rec, (double[]){k + 1, d->sigma_m[k], d->m_kg[k], lo, hi, rho6 * lo * lo * lo,
                                  rho6 * hi * hi * hi});
  }
}

/* The whole record of a disk scene's full system (-o): the bin axis and the matrices
 * sticking/{f_stick,T_eff_K,W_ad_J,v_stick_m_s}[k][i], with v_stick = sqrt(2 W_ad/m_eff) the
 * normal impact speed below which a pair sticks; `profile`: also the bins' T_K and n_m3 as
 * bins/T_K[k], bins/n_m3[k] (a radial profile stacks them by radius, steady_profile). */
static int sticking_matrices(struct dg_record *rec, const struct theory *t, const double *T,
                             const struct dg_sticking *sm, int profile) {
  const struct dg_disk *d = &t->d;
  int K = t->mx.K;
  static const char *const kk[] = {"sticking", "sticking"};
  bin_axis(rec, d);
  long dim[2] = {K, K};
  double *f = dg_record_matrix(rec, "sticking/f_stick", "1", 2, dim, kk);
  double *Te = dg_record_matrix(rec, "sticking/T_eff_K", "K", 2, dim, kk);
  double *W = dg_record_matrix(rec, "sticking/W_ad_J", "J", 2, dim, kk);
  double *v = dg_record_matrix(rec, "sticking/v_stick_m_s", "m s^-1", 2, dim, kk);
  double *Tk = profile ? dg_record_matrix(rec, "bins/T_K", "K", 1, dim, kk) : NULL;
  double *nk = profile ? dg_record_matrix(rec, "bins/n_m3", "m^-3", 1, dim, kk) : NULL;
  if (!f || !Te || !W || !v || (profile && (!Tk || !nk)))
    return dg_error_set(DG_EFAIL, "out of memory for the %d x %d sticking matrices", K, K);
  for (int k = 0; k < K; k++) {
    if (profile) Tk[k] = T[k] * d->T_g_K, nk[k] = d->n_m3[k];
    for (int i = 0; i < K; i++) {
      size_t e = (size_t)k * K + i;
      double m_eff = d->m_kg[k] * d->m_kg[i] / (d->m_kg[k] + d->m_kg[i]);
      f[e] = sm->f_stick[e], W[e] = sm->W_ad_J[e], Te[e] = T_eff_K(d, T, k, i);
      v[e] = sqrt(2 * sm->W_ad_J[e] / m_eff);
    }
  }
  return DG_OK;
}

/* Disk units: the sticking matrix of the bins at the steady T_k (sticking.h), its summary as
 * scalars and the table (of bins, or of pairs with output.pairs = 1); `whole` (-o): the
 * matrices too (1; 2: with the bins' T_K and n_m3, for a radial profile). */
static int disk_sticking(struct dg_record *rec, struct theory *t, const double *T, int whole) {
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
    if (whole) st = sticking_matrices(rec, t, T, &sm, whole == 2);
    dg_sticking_free(&sm);
  }
  free(TJ);
  return st;
}

/* The steady state of one scene; `whole` as for disk_sticking. */
static int steady_one(const struct dg_scene *s0, struct dg_record *rec, int whole,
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
      st = disk_sticking(rec, t, T, whole);
      goto done;
    }
    dg_record_table(rec, "species");
    dg_record_column(rec, "k", "%.17g", 0);
    dg_record_column(rec, "n_k", "%.17g", 0);
    dg_record_column(rec, "T_k", "%.17g", 0);
    dg_record_column(rec, "T_k_over_T_g", "%.17g", 0);
    if (sonine) { /* the closure's T_k, its a2_k, and the Maxwellian T_k beside them */
      dg_record_column(rec, "a2", "%.17g", 0);
      dg_record_column(rec, "T_k_maxwell", "%.17g", 0);
    }
    mark_ints(rec);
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

/* The matrix at `path` of record r, or NULL. */
static struct dg_record_matrix *matrix_at(struct dg_record *r, const char *path) {
  for (int m = 0; m < r->nmatrix; m++)
    if (!strcmp(r->matrix[m].path, path)) return &r->matrix[m];
  return NULL;
}

/* Radius j's matrices (its record `one`) into the profile's: those named in `stacked` as the
 * slice j of an [r]... matrix (added at j = 0), the others (the same at every radius) once. */
static int stack_matrices(struct dg_record *rec, const struct dg_record *one, int j, int R) {
  static const char *const stacked[] = {"sticking/f_stick", "sticking/T_eff_K", "bins/T_K",
                                        "bins/n_m3"};
  for (int m = 0; m < one->nmatrix; m++) {
    const struct dg_record_matrix *x = &one->matrix[m];
    int stack = 0;
    for (size_t q = 0; q < sizeof stacked / sizeof *stacked; q++) stack |= !strcmp(x->path, stacked[q]);
    if (!stack && j) continue;
    size_t n = (size_t)x->dim[0] * (x->rank > 1 ? x->dim[1] : 1);
    long dim[3] = {R, x->dim[0], x->dim[1]};
    const char *axis[3] = {"profile", x->axis[0], x->axis[1]};
    double *v = j ? matrix_at(rec, x->path)->v
                  : stack ? dg_record_matrix(rec, x->path, x->units, x->rank + 1, dim, axis)
                          : dg_record_matrix(rec, x->path, x->units, x->rank, x->dim, x->axis);
    if (!v) return dg_error_set(DG_EFAIL, "out of memory for %s of %d radii", x->path, R);
    memcpy(v + (stack ? j * n : 0), x->v, n * sizeof *v);
  }
  return DG_OK;
}

/* The table t of another record as a table of rec. */
static void copy_table(struct dg_record *rec, const struct dg_record_table *t) {
  dg_record_table(rec, t->name);
  for (int c = 0; c < t->ncol; c++) {
    dg_record_column(rec, t->col[c].name, t->col[c].format, t->col[c].species);
    dg_record_column_is(rec, t->col[c].units, t->col[c].flags);
  }
  for (long r = 0; r < t->nrow; r++) dg_record_row(rec, t->cell + (size_t)r * t->ncol);
}

/* A radial profile (disk.radii_AU): the steady state at each radius, the scene's at
 * disk.r_AU = r, the same computation as one run there. The record: scalars radii, K and the
 * first radius' words (restitution, preset, adhesion, ...), and the table "profile", a row a
 * radius of r_AU T_g_K n_g_m3 T1_K and the sticking summary. `whole` (-o): the bin axis and
 * the matrices, f_stick and T_eff_K as [r][k][i], the bins' T_K and n_m3 as [r][k] (W_ad and
 * v_stick do not depend on the radius: the first radius'). */
static int steady_profile(const struct dg_scene *s0, struct dg_record *rec, int whole,
                          const struct dg_progress *progress) {
  static const char *const cols[] = {"r_AU", "T_g_K", "n_g_m3", "T1_K", "bounce_pair_fraction",
                                     "bounce_collision_fraction", "f_stick_collisions",
                                     "sigma_stick_self_m"};
  enum { NC = sizeof cols / sizeof *cols };
  int R = s0->disk.nradii, st = DG_OK;
  struct dg_scene *sr = malloc(sizeof *sr);
  struct dg_record first;
  if (!sr) return dg_error_set(DG_EFAIL, "out of memory");
  dg_record_init(&first, rec->command, s0);
  dg_record_num(rec, "radii", R);
  dg_record_table(rec, "profile");
  for (int c = 0; c < NC; c++) {
    dg_record_column(rec, cols[c], "%.17g", 0);
    if (c == 0) dg_record_column_is(rec, NULL, DG_COLUMN_AXIS);
  }
  for (int j = 0; j < R && !st; j++) {
    *sr = *s0;
    sr->disk.r_AU = s0->disk.radii[j], sr->disk.nradii = 0;
    struct dg_record one;
    dg_record_init(&one, rec->command, s0);
    st = steady_one(sr, &one, whole ? 2 : 0, progress);
    double row[NC] = {s0->disk.radii[j]};
    for (int i = 0; !st && i < one.nscalar; i++) {
      const struct dg_record_scalar *x = &one.scalar[i];
      for (int c = 1; c < NC; c++)
        if (!x->is_text && !strcmp(x->name, cols[c])) row[c] = x->v;
      if (j == 0 && x->is_text) dg_record_text(rec, x->name, x->text);
      if (j == 0 && !strcmp(x->name, "K")) dg_record_num(rec, "K", x->v);
    }
    if (!st) dg_record_row(rec, row);
    if (!st && whole) st = stack_matrices(rec, &one, j, R);
    if (j == 0) first = one;
    else dg_record_free(&one);
  }
  const struct dg_record_table *axis = dg_record_find(&first, "sticking");
  if (!st && axis) copy_table(rec, axis); /* after the profile's rows: a new table */
  dg_record_free(&first);
  free(sr);
  return st;
}

/* io->whole (steady -o): the whole record, matrices and all. */
int dg_engine_steady(const struct dg_scene *s0, struct dg_record *rec,
                     const struct dg_engine_io *io) {
  const struct dg_progress *progress = io ? io->progress : NULL;
  int whole = io && io->whole;
  return s0->disk.nradii ? steady_profile(s0, rec, whole, progress)
                         : steady_one(s0, rec, whole, progress);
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
  dg_record_table(rec, "temperature");
  dg_record_column(rec, th->disk ? "t_s" : "t", "%.17g", 0);
  dg_record_column_is(rec, th->disk ? NULL : DG_UNITS_TIME, DG_COLUMN_AXIS);
  for (int c = 0; c < nsel; c++) {
    char name[32];
    snprintf(name, sizeof name, th->disk ? "T_%d_K" : "T_%d", sel[c] + 1);
    dg_record_column(rec, name, "%.17g", sel[c] + 1);
    dg_record_column_is(rec, th->disk ? NULL : DG_UNITS_ENERGY, 0);
  }
  for (int c = 0; sonine && c < nsel; c++) {
    char name[32];
    snprintf(name, sizeof name, "a2_%d", sel[c] + 1);
    dg_record_column(rec, name, "%.17g", sel[c] + 1);
    dg_record_column_is(rec, DG_UNITS_A2, 0);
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
            "and\nsticking/{f_stick,W_ad_J,T_eff_K,v_stick_m_s}[k][i], sticking/{k,sigma_m,m_kg}.",
    .options = dg_args_h5,
    .outputs = 1,
    .prefix = "dustgas steady",
    .out_prefix = "dustgas steady",
};

const struct dg_command dg_command_evolve = {
    .help = "Integrate the temperature equations, Eq. sys, from T_k(0) = evolve.T0 "
            "with a\nGSL odeiv2 stepper (implicit ones get the analytic Jacobian). "
            "Writes a table\nt T_k... at the sample times (stdout) and, with -o, an "
            "HDF5 file with the\nscalars as attributes and the table as "
            "temperature/{t,T_1,...}.",
    .options = dg_args_h5,
    .outputs = 1,
    .prefix = "dustgas evolve",
    .out_prefix = "dustgas evolve",
};
