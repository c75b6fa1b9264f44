/* dsmc_run.c: a whole DSMC run of a scene (dsmc_run.h). */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "dsmc_run.h"

#include "sticking.h"
#include "wall.h"
#include "steady.h"

#define SUBSTEPS 10 /* advance in tenths of a sample interval (checkpoint and stop granularity) */

/* Sample times: dsmc.samples, or by default one every 1/DG_DSMC_SAMPLES_PER_TAU of the
 * fastest relaxation time 1/(2 gamma_k) (101 without a gas), at most 10^7 values a series
 * set and at least 2. */
static int sample_count(const struct dg_scene *s, const struct dg_dsmc *d) {
  if (s->dsmc.samples) return s->dsmc.samples;
  double gmax = 0;
  for (int j = 0; j < d->K; j++) gmax = fmax(gmax, d->gamma[j]);
  if (!(gmax > 0)) return 101;
  double n = 1 + ceil(s->dsmc.t_end * 2 * gmax * DG_DSMC_SAMPLES_PER_TAU - 1e-9);
  double cap = fmax(1001, 1e7 / d->K);
  return n > cap ? (int)cap : n < 2 ? 2 : (int)n;
}

/* What a run can do in bounded time and memory (docs/input.md, limits): speeds whose squares
 * fit the float store with room for the fastest grains, a start at most DG_T0_MAX_RATIO
 * T_g (hotter starts cost candidates as sqrt(T0/T_g) while the speed classes catch up),
 * at most one sample interval per candidate pair expected until t_end, and at most
 * 1e8 sampled values. */
#define DG_T0_MAX_RATIO 1e8
#define DG_T_OVER_M_MAX 1e32 /* T/m1: thermal speed^2; FLT_MAX = 3.4e38 leaves 1e6 */
static int limits_before(const struct dg_scene *s) {
  double T = s->dsmc.T0 > s->gas.T_g ? s->dsmc.T0 : s->gas.T_g;
  if (T / s->mixture.m1 > DG_T_OVER_M_MAX)
    return dg_scene_fail(s, s->dsmc.T0 > s->gas.T_g ? "dsmc.T0" : "gas.T_g",
                         "T/m1 = %g: thermal speeds^2 above %g do not fit the float store of "
                         "the grains", T / s->mixture.m1, DG_T_OVER_M_MAX);
  if (s->dsmc.T0 > DG_T0_MAX_RATIO * s->gas.T_g)
    return dg_scene_fail(s, "dsmc.T0", "%g is above %g T_g (a hotter start costs candidate "
                         "pairs growing as sqrt(T0/T_g); docs/input.md)", s->dsmc.T0,
                         DG_T0_MAX_RATIO);
  return DG_OK;
}
/* The work until t_end, in grain updates: the candidate pairs, every grain at every epoch
 * (an epoch lasts at most an eighth of the fastest 1/gamma_k, so a gas much faster than the
 * collisions makes epochs, not collisions, the cost: 4 bins at disk.T_g_K = 1e7) and, for the
 * paper and gaussian thermostats, every grain at every step (one per N h collisions, at most
 * one per N h candidates). Said on stderr from DG_DSMC_NOTE_UPDATES; above dsmc.max_updates
 * the run is refused. */
#define DG_DSMC_NOTE_UPDATES 1e10
static int work_bound(const struct dg_scene *s, const struct dg_dsmc *d, double cand) {
  double epochs = ceil(s->dsmc.t_end / d->dt_epoch);
  double steps = s->dsmc.thermostat == DG_THERMO_EXACT ? 0 : cand / (d->N * s->dsmc.h);
  double work = cand + (epochs + steps) * d->N;
  if (work >= DG_DSMC_NOTE_UPDATES || work > s->dsmc.max_updates)
    fprintf(stderr, "dustgas dsmc: until t_end: about %.3g candidate pairs (collisions are a "
            "fraction of them), %.3g epochs and %.3g thermostat steps of %.0f grains: %.3g "
            "grain updates (dsmc.max_updates = %.3g)\n", cand, epochs, steps, (double)d->N,
            work, s->dsmc.max_updates);
  if (work > s->dsmc.max_updates)
    return dg_scene_fail(s, "dsmc.max_updates", "the run needs about %.3g grain updates, "
                         "more than %.3g (about %.3g candidate pairs and %.3g epochs of %.0f "
                         "grains); shorten dsmc.t_end, or raise dsmc.max_updates", work,
                         s->dsmc.max_updates, cand, epochs + steps, (double)d->N);
  return DG_OK;
}

static int limits_after(const struct dg_scene *s, const struct dg_dsmc *d, int ns) {
  double rate = 0;
  for (int p = 0; p < d->P; p++) rate += d->sub[p].R;
  double cand = rate * s->dsmc.t_end;
  int st = work_bound(s, d, cand);
  if (st) return st;
  if (ns - 1 > cand)
    return dg_scene_fail(s, "dsmc.samples", "%d samples: more intervals than the %.3g "
                         "candidate pairs expected until t_end (at most %.0f)", ns, cand,
                         floor(cand) + 1);
  if ((double)ns * d->K > 1e8)
    return dg_scene_fail(s, "dsmc.samples", "%d samples of %d species: more than 1e8 values",
                         ns, d->K);
  return DG_OK;
}

/* The theory's steady state for the species and densities the DSMC actually has. */
static int theory(const struct dg_scene *s, const struct dg_dsmc_result *res, double *T) {
  const struct dg_dsmc *d = res->d;
  struct dg_mixture m = res->mx;
  m.K = d->K;
  m.n = malloc(d->K * sizeof *m.n);
  if (!m.n) return dg_error_set(DG_EFAIL, "out of memory");
  for (int j = 0; j < d->K; j++) m.n[j] = (double)d->cnt[j] / d->V;
  int it;
  double resid;
  int st = dg_steady_full(&m, &res->r, &s->steady, T, &it, &resid);
  free(m.n);
  return st;
}

/* Checkpoint extras: next substep, wall time so far, the T and a2 series, and in disk
 * scenes the sticking counts at the first averaged sample (2 K^2). */
static size_t stick_len(const struct dg_dsmc_result *res) {
  return res->disk ? 2 * (size_t)res->K * res->K : 0;
}
static int save(const char *ck, const struct dg_scene *s, const struct dg_dsmc_result *res,
                double wall) {
  size_t m = (size_t)res->ns * res->K, n = 2 + 2 * m + stick_len(res);
  double *x = malloc(n * sizeof *x);
  if (!x) return dg_error_set(DG_EFAIL, "out of memory");
  x[0] = res->next, x[1] = wall;
  memcpy(x + 2, res->T, m * sizeof *x);
  memcpy(x + 2 + m, res->a2, m * sizeof *x);
  for (size_t i = 0; i < stick_len(res); i++) x[2 + 2 * m + i] = (double)res->disk->stick0[i];
  int st = dg_dsmc_checkpoint_write(res->d, s, ck, x, n);
  free(x);
  return st;
}

static int restore(const char *ck, const struct dg_scene *s, struct dg_dsmc_result *res,
                   double *wall) {
  double *x;
  uint64_t n;
  size_t m = (size_t)res->ns * res->K;
  int st = dg_dsmc_checkpoint_read(res->d, s, ck, &x, &n);
  if (st) return st;
  if (n != 2 + 2 * (uint64_t)m + stick_len(res)) {
    free(x);
    return dg_error_set(DG_EINPUT, "dsmc: checkpoint %s has another sample grid", ck);
  }
  /* the next substep (a whole number in 1..nsub + 1), the wall time, finite samples */
  int bad = !(x[0] >= 1 && x[0] <= (res->ns - 1) * SUBSTEPS + 1 && x[0] == floor(x[0]) &&
              isfinite(x[1]) && x[1] >= 0);
  for (size_t i = 0; !bad && i < 2 * m; i++) bad = !isfinite(x[2 + i]);
  for (size_t i = 0; !bad && i < stick_len(res); i++) /* counts below 2^53 */
    bad = !(x[2 + 2 * m + i] >= 0 && x[2 + 2 * m + i] < 9007199254740992.0 &&
            x[2 + 2 * m + i] == floor(x[2 + 2 * m + i]));
  if (bad) {
    free(x);
    return dg_error_set(DG_EINPUT, "dsmc: checkpoint %s is corrupt (sample record)", ck);
  }
  res->next = (int)x[0], *wall = x[1];
  memcpy(res->T, x + 2, m * sizeof *x);
  memcpy(res->a2, x + 2 + m, m * sizeof *x);
  for (size_t i = 0; i < stick_len(res); i++) res->disk->stick0[i] = (uint64_t)x[2 + 2 * m + i];
  free(x);
  return DG_OK;
}

/* The sticking matrix of the averaging window (dg_dsmc_disk): per unordered pair of kept
 * bins, the collisions since the first averaged sample (both carrier orders), the fraction
 * below W_ad, and the formula at the measured T_k; the largest deviations. */
static int sticking_summary(const struct dg_scene *s, struct dg_dsmc_result *res) {
  struct dg_dsmc_disk *dd = res->disk;
  const struct dg_dsmc *d = res->d;
  const struct dg_disk *b = &dd->bins;
  int K = res->K;
  size_t KK = (size_t)K * K;
  double *sig = malloc(3 * K * sizeof *sig), *mk = sig + K, *TJ = sig + 2 * K;
  if (!sig) return dg_error_set(DG_EFAIL, "out of memory");
  for (int j = 0; j < K; j++)
    sig[j] = b->sigma_m[res->bin[j] - 1], mk[j] = b->m_kg[res->bin[j] - 1],
    TJ[j] = res->row[j].T.mean * b->energy_J;
  struct dg_sticking st;
  int e = dg_sticking_create(&st, &s->material, K, sig, mk, TJ);
  free(sig);
  if (e) return e;
  dd->compared = 0, dd->dev_abs = 0, dd->dev_z = 0;
  for (int k = 0; k < K; k++)
    for (int i = 0; i < K; i++) {
      size_t ki = (size_t)k * K + i, ik = (size_t)i * K + k;
      uint64_t n = d->stick[ki] - dd->stick0[ki], lo = d->stick[KK + ki] - dd->stick0[KK + ki];
      if (i != k) /* the other carrier order of the same pair */
        n += d->stick[ik] - dd->stick0[ik], lo += d->stick[KK + ik] - dd->stick0[KK + ik];
      double f = n ? (double)lo / n : NAN, ft = st.f_stick[ki];
      dd->coll[ki] = (double)n, dd->f_dsmc[ki] = f, dd->f_theory[ki] = ft;
      if (n < DG_DSMC_STICK_MIN || i > k) continue;
      dd->compared++;
      double dev = fabs(f - ft), err = sqrt(f * (1 - f) / n);
      double z = dev > 0 ? dev / err : 0; /* f = 0 or 1 with ft elsewhere: z = inf */
      if (dev > dd->dev_abs) dd->dev_abs = dev, dd->abs_k = res->bin[k], dd->abs_i = res->bin[i];
      if (z > dd->dev_z) dd->dev_z = z, dd->z_k = res->bin[k], dd->z_i = res->bin[i];
    }
  dg_sticking_free(&st);
  return DG_OK;
}

/* Means, errors and flags over the samples after the transient; the theory column. */
static int summarise(const struct dg_scene *s, struct dg_dsmc_result *res) {
  const struct dg_dsmc *d = res->d;
  int K = res->K, first = 0;
  while (first < res->sampled && first * res->dt_sample <= s->dsmc.transient) first++;
  res->first = first, res->n = res->sampled - first;
  res->window = res->n * res->dt_sample;
  double *Tth = s->output.full ? malloc(K * sizeof *Tth) : NULL;
  if (s->output.full && !Tth) return dg_error_set(DG_EFAIL, "out of memory");
  res->theory_ok = Tth && !theory(s, res, Tth);
  res->tau_slow = 0, res->flagged = 0, res->selected = 0, res->devmax = 0, res->kdev = 0;
  for (int j = 0; j < K; j++) {
    struct dg_dsmc_row *w = &res->row[j];
    if (dg_series_stats(res->T + (size_t)first * K + j, res->n, K, &w->T) ||
        dg_series_stats(res->a2 + (size_t)first * K + j, res->n, K, &w->a2)) {
      free(Tth);
      return dg_error_set(DG_EFAIL, "out of memory");
    }
    /* times in samples to times in reduced units */
    w->T.tau *= res->dt_sample, w->a2.tau *= res->dt_sample;
    w->tau_relax = d->gamma[j] > 0 ? 1 / (2 * d->gamma[j]) : INFINITY;
    w->T_theory = res->theory_ok ? Tth[j] : NAN;
    w->rel_dev = w->T.mean / w->T_theory - 1;
    w->flag = !w->T.reliable || (s->output.a2 && !w->a2.reliable) ||
              !(res->window >= DG_DSMC_RELAX_WINDOWS * w->tau_relax);
    if (res->bin[j] <= 10 && res->theory_ok && fabs(w->rel_dev) > fabs(res->devmax))
      res->devmax = w->rel_dev, res->kdev = res->bin[j];
    if (!dg_scene_species_selected(s, res->bin[j])) continue;
    res->selected++;
    res->flagged += w->flag;
    res->tau_slow = fmax(res->tau_slow, w->tau_relax);
  }
  free(Tth);
  return res->disk ? sticking_summary(s, res) : DG_OK;
}

/* The ranges of the bins not kept, "17-48" or "1,30-31". */
static void dropped_list(char *out, size_t cap, const char *keep, int K) {
  size_t n = 0;
  out[0] = 0;
  for (int j = 0; j < K && n < cap; j++) {
    if (keep[j] || (j > 0 && !keep[j - 1])) continue;
    int e = j;
    while (e + 1 < K && !keep[e + 1]) e++;
    n += e > j ? snprintf(out + n, cap - n, "%s%d-%d", n ? "," : "", j + 1, e + 1)
               : snprintf(out + n, cap - n, "%s%d", n ? "," : "", j + 1);
  }
}

/* A disk scene (dg_dsmc_disk): the bins in SI and the reduced scene; the mixture of the
 * bins with N_k = floor(N1 n_k/n_1) >= dsmc.min_grains, *p the [dsmc] parameters for it
 * (N1 the grains of its first species), the W_ad of its pairs. */
static int disk_setup(const struct dg_scene *s, struct dg_dsmc_result *res,
                      struct dg_dsmc_params *p) {
  struct dg_dsmc_disk *dd = res->disk = calloc(1, sizeof *res->disk);
  if (!dd) return dg_error_set(DG_EFAIL, "out of memory");
  struct dg_disk *b = &dd->bins;
  int st = dg_disk_create(b, s);
  if (st) return st;
  struct dg_mixture all;
  if ((st = dg_disk_mixture(b, s, &all, &res->r))) return st;
  res->have_r = 1;
  dg_disk_scene(s, b, &dd->rs);
  res->s = &dd->rs;
  *p = dd->rs.dsmc;
  int K = 0, most = 0;
  double N1 = s->dsmc.N1, nmax = 0;
  char *keep = calloc(all.K, 1);
  if (!keep || (st = dg_scene_species_check(s, all.K))) {
    free(keep), dg_mixture_free(&all);
    return st ? st : dg_error_set(DG_EFAIL, "out of memory");
  }
  for (int j = 0; j < all.K; j++) {
    /* as dg_dsmc_new counts them */
    double nk = dg_dsmc_grains(N1, all.n[j], all.n[0]);
    keep[j] = nk >= s->dsmc.min_grains;
    K += keep[j];
    if (nk > nmax) nmax = nk, most = j + 1;
  }
  if (K == 0) {
    free(keep), dg_mixture_free(&all);
    return dg_scene_fail(s, "dsmc.min_grains", "%g: no bin gets that many grains (the most: "
                         "%.0f, bin %d, at dsmc.N1 = %g grains of bin 1); raise dsmc.N1 or "
                         "lower dsmc.min_grains", s->dsmc.min_grains, nmax, most, N1);
  }
  dd->dropped = all.K - K;
  dropped_list(dd->dropped_list, sizeof dd->dropped_list, keep, all.K);
  res->bin = malloc(K * sizeof *res->bin);
  dd->W = malloc((size_t)K * K * sizeof *dd->W);
  dd->stick0 = calloc(2 * (size_t)K * K, sizeof *dd->stick0);
  dd->coll = malloc(3 * (size_t)K * K * sizeof *dd->coll);
  if (!res->bin || !dd->W || !dd->stick0 || !dd->coll || (st = dg_mixture_alloc(&res->mx, K))) {
    free(keep), dg_mixture_free(&all);
    return st ? st : dg_error_set(DG_EFAIL, "out of memory for %d bins", K);
  }
  res->have_mx = 1;
  dd->f_dsmc = dd->coll + (size_t)K * K, dd->f_theory = dd->coll + 2 * (size_t)K * K;
  struct dg_mixture *m = &res->mx;
  m->T_g = all.T_g;
  for (int j = 0, c = 0; j < all.K; j++) {
    if (!keep[j]) continue;
    res->bin[c] = j + 1;
    m->n[c] = all.n[j], m->m[c] = all.m[j], m->sigma[c] = all.sigma[j];
    m->gamma[c] = all.gamma[j], m->x[c] = all.x[j], m->c[c] = all.c[j], m->p[c] = all.p[j];
    c++;
  }
  p->N1 = N1 * m->n[0] / all.n[0];
  const struct dg_material_params *mt = &s->material;
  for (int k = 0; k < K; k++)
    for (int i = 0; i < K; i++)
      dd->W[(size_t)k * K + i] = dg_stick_threshold(mt, b->sigma_m[res->bin[k] - 1],
                                                    b->sigma_m[res->bin[i] - 1]) / b->energy_J;
  free(keep), dg_mixture_free(&all);
  return DG_OK;
}

/* A scene in reduced units: its mixture and restitution model as given. */
static int reduced_setup(const struct dg_scene *s, struct dg_dsmc_result *res) {
  int st = dg_mixture_create(&res->mx, &s->mixture, &s->gas);
  res->have_mx = !st;
  if (!st) st = dg_restitution_create(&res->r, &s->collisions), res->have_r = !st;
  if (!st) st = dg_scene_species_check(s, res->mx.K);
  if (!st && !(res->bin = malloc(res->mx.K * sizeof *res->bin)))
    st = dg_error_set(DG_EFAIL, "out of memory");
  for (int j = 0; !st && j < res->mx.K; j++) res->bin[j] = j + 1;
  return st;
}

int dg_dsmc_run(const struct dg_scene *s0, const struct dg_dsmc_run_opts *o,
                struct dg_dsmc_result *res) {
  memset(res, 0, sizeof *res);
  double w0 = dg_wall_seconds(), wall_before = 0;
  struct dg_dsmc_params p = s0->dsmc;
  res->s = s0; /* disk_setup replaces it by the reduced scene */
  int st = dg_disk_mode(s0) ? disk_setup(s0, res, &p) : reduced_setup(s0, res);
  const struct dg_scene *s = res->s;
  struct dg_dsmc_opts eo = {0};
  if (o->engine) eo = *o->engine;
  else eo.pair_counts = s->output.pair_counts;
  if (!st) st = limits_before(s);
  /* its refusals are of the grain counts N_k = floor(N1 n_k/n1) */
  if (!st) st = dg_scene_blame(s, "dsmc.N1", dg_dsmc_new(&res->d, &res->mx, &res->r, &p, &eo));
  if (!st && res->disk) st = dg_dsmc_stick_counts(res->d, res->disk->W);
  if (st) return st;
  struct dg_dsmc *d = res->d;
  if (res->disk && d->K != res->mx.K) /* disk scenes keep only bins with grains: none is cut */
    return dg_error_set(DG_EFAIL, "dsmc: %d of %d species have grains", d->K, res->mx.K);
  res->K = d->K;
  res->ns = sample_count(s, d);
  if ((st = limits_after(s, d, res->ns))) return st;
  res->dt_sample = s->dsmc.t_end / (res->ns - 1);
  res->T = calloc((size_t)res->ns * res->K, sizeof *res->T);
  res->a2 = calloc((size_t)res->ns * res->K, sizeof *res->a2);
  res->row = calloc(res->K, sizeof *res->row);
  if (!res->T || !res->a2 || !res->row) return dg_error_set(DG_EFAIL, "out of memory");
  const char *ck = o->checkpoint;
  if (ck && access(ck, F_OK) == 0) {
    if ((st = restore(ck, s, res, &wall_before))) return st;
    res->resumed = 1, res->t_resumed = d->t;
  }
  res->collisions0 = d->st.collisions;
  double w1 = dg_wall_seconds(), last_ck = w1, last_pr = 0;
  res->setup_s = w1 - w0;
  double dsub = s->dsmc.t_end / ((res->ns - 1) * (double)SUBSTEPS);
  int nsub = (res->ns - 1) * SUBSTEPS;
  volatile sig_atomic_t *stop = o->stop;
  int first = 0; /* the first averaged sample (summarise) starts the sticking window */
  while (first < res->ns - 1 && first * res->dt_sample <= s->dsmc.transient) first++;
  for (; res->next <= nsub; res->next++) {
    double a = dg_wall_seconds();
    dg_dsmc_advance(d, res->next == nsub ? s->dsmc.t_end : res->next * dsub, stop);
    double b = dg_wall_seconds();
    res->engine_s += b - a;
    if (stop && *stop) break;
    if (res->next % SUBSTEPS == 0) {
      size_t i = (size_t)(res->next / SUBSTEPS) * res->K;
      dg_dsmc_measure(d, res->T + i, res->a2 + i);
      if (res->disk && res->next == first * SUBSTEPS)
        memcpy(res->disk->stick0, d->stick, 2 * (size_t)d->K * d->K * sizeof *d->stick);
      double c = dg_wall_seconds();
      res->sample_s += c - b, b = c;
    }
    if (o->progress && b - last_pr > 0.5) {
      o->progress(o->progress_user, d, s->dsmc.t_end, wall_before + b - w0);
      last_pr = b;
    }
    if (ck && b - last_ck > o->checkpoint_every && res->next < nsub) {
      res->next++;
      st = save(ck, s, res, wall_before + b - w0);
      res->next--;
      if (st) return st;
      last_ck = b;
    }
  }
  res->interrupted = stop && *stop;
  res->sampled = res->interrupted ? res->next / SUBSTEPS + (res->next % SUBSTEPS != 0) : res->ns;
  st = summarise(s, res);
  res->wall_s = wall_before + dg_wall_seconds() - w0;
  if (!st && ck) st = save(ck, s, res, res->wall_s);
  return st;
}

void dg_dsmc_result_free(struct dg_dsmc_result *res) {
  dg_dsmc_free(res->d);
  free(res->T), free(res->a2), free(res->row), free(res->bin);
  if (res->disk) {
    dg_disk_free(&res->disk->bins);
    free(res->disk->W), free(res->disk->stick0), free(res->disk->coll), free(res->disk);
  }
  if (res->have_r) dg_restitution_free(&res->r);
  if (res->have_mx) dg_mixture_free(&res->mx);
  memset(res, 0, sizeof *res);
}
