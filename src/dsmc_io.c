/* dsmc_io.c: checkpoints of a DSMC run (dsmc.h). The file is a fixed header, the scene keys
 * that decide the trajectory (as text), the species counts, the per-species arrays, the
 * grains, the caller's doubles and a zlib crc32 of everything before it, in native byte
 * order; it is meant for restarting on the same machine, not for exchange (HDF5 is for that).
 * Reading checks the checksum, then the system and the scene keys, then every field, before
 * anything of it is used. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <zlib.h>

#include "disk.h"
#include "dsmc.h"
#include "output.h"

#define MAGIC "DGDSMC03"
#define SPEED_T_MAX 1e6 /* a grain with m v^2 / 3 above this many times max(T0, T_g) is refused */

struct header {
  char magic[8];
  uint64_t K, N, seed, thermostat, kernel, pair_counts, grain_size, P, levels; /* pair_counts:
                                          1 collisions by pair, 2 sticking counts (bits) */
  double t, t_base, tick, t_epoch, dt_epoch;
  uint64_t nsync, exchanges;
  uint64_t nextra;
  uint64_t scene_len; /* bytes of the scene text after the header */
};

/* The arrays of the state after the header, in this order (n elements of size each). */
#define STATE_ARRAYS(d, KL)                                                                 \
  {{d->cnt, 8, (size_t)d->K},                                                               \
   {d->sub, sizeof *d->sub, (size_t)d->P},                                                  \
   {d->pb, 4, (size_t)d->P * KL},                                                           \
   {d->pcap, 4, (size_t)d->P * KL},                                                         \
   {d->pU, 4, (size_t)d->P * KL},                                                           \
   {d->mu, 4, (size_t)d->K},                                                                \
   {d->coll_species, 8, (size_t)d->K},                                                      \
   {d->coll_pairs, 8, d->coll_pairs ? (size_t)d->K * d->K : 0},                              \
   {d->stick, 8, d->stick ? 2 * (size_t)d->K * d->K : 0},                                    \
   {d->g, sizeof *d->g, d->N}}
struct span {
  void *p;
  size_t size, n;
};

/* A stream with its running checksum. */
struct cfile {
  FILE *f;
  uLong crc;
};
static int wr(struct cfile *c, const void *p, size_t size, size_t n) {
  if (fwrite(p, size, n, c->f) != n) return 1;
  c->crc = crc32_z(c->crc, p, size * n);
  return 0;
}
static int rd(struct cfile *c, void *p, size_t size, size_t n) {
  if (fread(p, size, n, c->f) != n) return 1;
  c->crc = crc32_z(c->crc, p, size * n);
  return 0;
}

/* The scene keys that decide the trajectory and its sample grid: [mixture], [collisions],
 * [gas] and [dsmc] but for the thread count, the transient and the work bound (results do
 * not depend on them), and in disk units [disk] and [material] (disk.h), as "section.key = value" lines of
 * the resolved scene. */
static size_t scene_text(const struct dg_scene *s, char *out, size_t cap) {
  static const char *const sections[] = {"mixture", "collisions", "gas", "dsmc", "disk",
                                         "material", NULL};
  int nsec = dg_disk_mode(s) ? 6 : 4;
  static const char *const skip[] = {"dsmc.threads", "dsmc.transient", "dsmc.max_updates",
                                     NULL};
  char section[64] = "";
  size_t n = 0;
  out[0] = 0;
  for (const char *p = s->resolved; *p;) {
    const char *e = strchr(p, '\n');
    size_t len = e ? (size_t)(e - p) : strlen(p);
    if (*p == '[' && len < sizeof section) {
      snprintf(section, sizeof section, "%.*s", (int)len - 2, p + 1);
    } else if (len) {
      int keep = 0;
      for (int i = 0; i < nsec; i++) keep |= !strcmp(section, sections[i]);
      char key[160];
      const char *eq = memchr(p, ' ', len);
      snprintf(key, sizeof key, "%s.%.*s", section, eq ? (int)(eq - p) : (int)len, p);
      for (int i = 0; skip[i]; i++) keep &= strcmp(key, skip[i]) != 0;
      if (keep && n + strlen(section) + len + 3 < cap)
        n += (size_t)snprintf(out + n, cap - n, "%s.%.*s\n", section, (int)len, p);
    }
    p += len + (e != NULL);
  }
  return n;
}

/* The end of the line at p (its '\n', or the string's end). */
static const char *line_end(const char *p) {
  const char *e = strchr(p, '\n');
  return e ? e : p + strlen(p);
}

/* Name the keys whose values differ between the stored text `a` and the scene's `b`. */
static void scene_diff(const char *a, const char *b, char *why, size_t nwhy) {
  size_t n = 0;
  why[0] = 0;
  for (int pass = 0; pass < 2; pass++) /* keys of b, then keys only in a */
    for (const char *p = pass ? a : b, *e; *p && n < nwhy; p = *e ? e + 1 : e) {
      e = line_end(p);
      const char *eq = strstr(p, " = ");
      size_t len = (size_t)(e - p), klen = eq && eq < e ? (size_t)(eq - p) : len;
      const char *found = NULL, *fe = NULL;
      for (const char *q = pass ? b : a, *qe; *q && !found; q = *qe ? qe + 1 : qe) {
        qe = line_end(q);
        if ((size_t)(qe - q) >= klen + 3 && !strncmp(q, p, klen) && !strncmp(q + klen, " = ", 3))
          found = q, fe = qe;
      }
      if (!found)
        n += snprintf(why + n, nwhy - n, "%s%.*s (%s)", n ? ", " : "", (int)len, p,
                      pass ? "checkpoint only" : "not in the checkpoint");
      else if (pass == 0 && klen < len &&
               ((size_t)(fe - found) != len || strncmp(found, p, len)))
        n += snprintf(why + n, nwhy - n, "%s%.*s: checkpoint %.*s, scene %.*s", n ? ", " : "",
                      (int)klen, p, (int)(fe - found - klen - 3), found + klen + 3,
                      (int)(len - klen - 3), p + klen + 3);
    }
  if (!why[0]) snprintf(why, nwhy, "the stored scene text differs");
}

/* The fields that say which system a checkpoint is of. */
static void header_fill(struct header *h, const struct dg_dsmc *d) {
  memcpy(h->magic, MAGIC, 8);
  h->K = (uint64_t)d->K, h->N = d->N, h->seed = d->seed, h->thermostat = (uint64_t)d->thermostat;
  h->kernel = (uint64_t)d->opt.kernel, h->pair_counts = (d->coll_pairs != NULL) | (d->stick != NULL) << 1;
  h->grain_size = sizeof *d->g, h->P = (uint64_t)d->P, h->levels = DG_DSMC_LEVELS;
}

int dg_dsmc_checkpoint_write(const struct dg_dsmc *d, const struct dg_scene *s, const char *path,
                             const double *extra, uint64_t nextra) {
  struct dg_atomic a;
  int st = dg_atomic_open(&a, path);
  if (st) return st;
  struct header h;
  memset(&h, 0, sizeof h);
  header_fill(&h, d);
  h.t = d->t, h.t_base = d->t_base, h.tick = d->tick;
  h.t_epoch = d->t_epoch, h.dt_epoch = d->dt_epoch;
  h.nsync = d->nsync, h.exchanges = d->st.exchanges;
  h.nextra = nextra;
  static _Thread_local char text[sizeof s->resolved];
  h.scene_len = scene_text(s, text, sizeof text);
  size_t KL = (size_t)d->K * DG_DSMC_LEVELS;
  const struct span sp[] = STATE_ARRAYS(d, KL);
  struct cfile c = {a.f, crc32_z(0, NULL, 0)};
  int e = wr(&c, &h, sizeof h, 1) || wr(&c, text, 1, h.scene_len);
  for (size_t i = 0; i < sizeof sp / sizeof *sp && !e; i++)
    e = sp[i].n && wr(&c, sp[i].p, sp[i].size, sp[i].n);
  e = e || (nextra && wr(&c, extra, 8, nextra));
  uint32_t crc = (uint32_t)c.crc;
  e = e || fwrite(&crc, 4, 1, a.f) != 1;
  if (e || fflush(a.f)) {
    dg_atomic_abort(&a);
    return dg_error_set(DG_EFAIL, "dsmc: writing checkpoint %s failed", path);
  }
  return dg_atomic_commit(&a);
}

/* Every field of a state just read, against the system d was built as: 0 when sound, else
 * the length of the reason written to why. */
static int state_check(const struct dg_dsmc *d, const struct header *h, const uint64_t *cnt,
                        double T0, char *why, size_t nwhy) {
  const int K = d->K, L = DG_DSMC_LEVELS;
  /* the tick is the scene's (dsmc.c sets it from t_end), the stamps since t_base fit 32 bits */
  if (!(isfinite(h->t) && h->t >= 0 && h->tick == d->tick &&
        (h->t - h->t_base) / h->tick < 4294967296.0 &&
        isfinite(h->t_base) && h->t_base <= h->t && isfinite(h->dt_epoch) && h->dt_epoch > 0 &&
        isfinite(h->t_epoch) && h->t_epoch >= h->t && h->t_epoch <= h->t + h->dt_epoch))
    return snprintf(why, nwhy, "bad clock (t %g, t_base %g, tick %g, next epoch %g, "
                          "epoch %g)", h->t, h->t_base, h->tick, h->t_epoch, h->dt_epoch);
  for (int j = 0; j < K; j++)
    if (cnt[j] != d->cnt[j])
      return snprintf(why, nwhy, "species %d has %llu grains, the scene gives %llu "
                            "(another size distribution or list file)", j + 1,
                            (unsigned long long)cnt[j], (unsigned long long)d->cnt[j]);
  for (int p = 0; p < d->P; p++) {
    const struct dg_dsmc_sub *P = &d->sub[p];
    uint64_t n = 0;
    for (int j = 0; j < K; j++) n += d->phi[(size_t)p * K + j] - d->plo[(size_t)p * K + j];
    /* the sub-system ran its candidates up to t: (t - t0) R - (n - n0) is in [0, 1) up to the
     * rounding of (t - t0) R; only a value outside (-2, 2) is taken for a corrupt record */
    double room = (h->t - P->t0) * P->R - (double)(P->n - P->n0);
    if (P->N != n || !isfinite(P->t0) || !isfinite(P->R) || P->R < 0 || P->n0 > P->n ||
        !(room > -2 && room < 2) || !isfinite(P->t_step) || P->t_step > h->t)
      return snprintf(why, nwhy, "bad record of sub-system %d", p);
  }
  for (size_t pi = 0; pi < (size_t)d->P * K; pi++) {
    const uint32_t *b = d->pb + pi * L, *cap = d->pcap + pi * L;
    const float *U = d->pU + pi * L;
    uint32_t lo = d->plo[pi], hi = d->phi[pi];
    int ok = b[0] == lo && cap[0] == hi - lo;
    for (int l = 0; l < L; l++)
      ok &= b[l] >= lo && b[l] <= hi && (l == 0 || b[l] >= b[l - 1]) && cap[l] <= hi - lo &&
            isfinite(U[l]) && U[l] > 0 && (l == 0 || U[l] >= U[l - 1]);
    if (!ok)
      return snprintf(why, nwhy, "bad speed classes of species %d in sub-system %d",
                            (int)(pi % K) + 1, (int)(pi / K));
  }
  double Tmax = SPEED_T_MAX * (T0 > d->T_g ? T0 : d->T_g);
  /* class bounds at most twice the largest speed allowed below (they set the candidate rate) */
  for (size_t pi = 0; pi < (size_t)d->P * K; pi++) {
    double umax = 2 * sqrt(3 * Tmax / d->m[pi % K]) + d->mu[pi % K];
    if (!(d->pU[pi * L + L - 1] <= umax))
      return snprintf(why, nwhy, "class bound %g of species %d above %g", d->pU[pi * L + L - 1],
                      (int)(pi % K) + 1, umax);
  }
  double stamps = (h->t - h->t_base) / h->tick + 1;
  for (int j = 0; j < K; j++) {
    if (!isfinite(d->mu[j]) || d->mu[j] < 0)
      return snprintf(why, nwhy, "bad thermostat margin of species %d", j + 1);
    double v2max = 3 * Tmax / d->m[j];
    for (uint64_t x = d->off[j]; x < d->off[j] + d->cnt[j]; x++) {
      const struct dg_grain *g = &d->g[x];
      double v2 = (double)g->v[0] * g->v[0] + (double)g->v[1] * g->v[1] +
                  (double)g->v[2] * g->v[2];
      if (!(v2 <= v2max))
        return snprintf(why, nwhy, "grain %llu of species %d: speed %g is not finite or "
                              "its m v^2/3 is above %g max(T0, T_g)", (unsigned long long)x,
                              j + 1, sqrt(v2), SPEED_T_MAX);
      if (d->thermostat == DG_THERMO_EXACT && g->tick > stamps)
        return snprintf(why, nwhy, "grain %llu: time stamp %u after the time %g",
                              (unsigned long long)x, g->tick, h->t);
    }
  }
  return 0;
}

int dg_dsmc_checkpoint_read(struct dg_dsmc *d, const struct dg_scene *s, const char *path,
                            double **extra, uint64_t *nextra) {
  *extra = NULL, *nextra = 0;
  FILE *f = fopen(path, "rb");
  if (!f) return dg_error_set(DG_EINPUT, "dsmc: cannot open checkpoint %s", path);
  struct cfile c = {f, crc32_z(0, NULL, 0)};
  struct header h;
  if (rd(&c, &h, sizeof h, 1) || memcmp(h.magic, MAGIC, 8)) {
    fclose(f);
    return dg_error_set(DG_EINPUT, "dsmc: %s is not a dustgas DSMC checkpoint (of this "
                        "version)", path);
  }
  struct header want;
  memset(&want, 0, sizeof want);
  header_fill(&want, d);
  if (h.K != want.K || h.N != want.N || h.seed != want.seed || h.thermostat != want.thermostat ||
      h.kernel != want.kernel || h.pair_counts != want.pair_counts ||
      h.grain_size != want.grain_size || h.P != want.P || h.levels != want.levels) {
    fclose(f);
    return dg_error_set(DG_EINPUT,
                        "dsmc: checkpoint %s is of another system (K %llu N %llu seed %llu; "
                        "this scene: K %d N %llu seed %lu)",
                        path, (unsigned long long)h.K, (unsigned long long)h.N,
                        (unsigned long long)h.seed, d->K, (unsigned long long)d->N, d->seed);
  }
  static _Thread_local char text[sizeof s->resolved], mine[sizeof s->resolved];
  size_t KL = (size_t)d->K * DG_DSMC_LEVELS;
  /* the caller's doubles: at most what the grid of the scene needs (the caller compares);
   * with the sample count left to the run (dsmc.samples = 0), at most what the file holds */
  struct stat fs;
  uint64_t fbytes = fstat(fileno(f), &fs) ? 0 : (uint64_t)fs.st_size;
  uint64_t xmax = s->dsmc.samples > 0 ? 2 + 2 * (uint64_t)s->dsmc.samples * (uint64_t)d->K +
                                            2 * (uint64_t)d->K * (uint64_t)d->K
                                      : fbytes / sizeof(double);
  if (h.scene_len >= sizeof text || h.nextra > xmax) {
    fclose(f);
    return dg_error_set(DG_EINPUT, "dsmc: checkpoint %s is corrupt (sizes)", path);
  }
  uint64_t *cnt = malloc((size_t)d->K * sizeof *cnt);
  double *x = h.nextra ? malloc(h.nextra * 8) : NULL;
  const struct span sp0[] = STATE_ARRAYS(d, KL);
  struct span sp[sizeof sp0 / sizeof *sp0];
  memcpy(sp, sp0, sizeof sp);
  sp[0].p = cnt; /* the stored counts are compared with the scene's, not taken */
  int e = !cnt || (h.nextra && !x) || rd(&c, text, 1, h.scene_len);
  text[e ? 0 : h.scene_len] = 0;
  for (size_t i = 0; i < sizeof sp / sizeof *sp && !e; i++)
    e = sp[i].n && rd(&c, sp[i].p, sp[i].size, sp[i].n);
  e = e || (h.nextra && rd(&c, x, 8, h.nextra));
  uint32_t crc = 0;
  int tail = !e && fread(&crc, 4, 1, f) == 1 && fgetc(f) == EOF;
  fclose(f);
  char why[1024] = "";
  int st = DG_OK;
  if (e || !tail) st = dg_error_set(DG_EINPUT, "dsmc: checkpoint %s is truncated", path);
  else if (crc != (uint32_t)c.crc)
    st = dg_error_set(DG_EINPUT, "dsmc: checkpoint %s is corrupt (checksum %08x, stored %08x)",
                      path, (unsigned)c.crc, crc);
  else if (scene_text(s, mine, sizeof mine), strcmp(mine, text))
    scene_diff(text, mine, why, sizeof why),
        st = dg_error_set(DG_EINPUT, "dsmc: checkpoint %s is of another scene: %s", path, why);
  else if (state_check(d, &h, cnt, s->dsmc.T0, why, sizeof why))
    st = dg_error_set(DG_EINPUT, "dsmc: checkpoint %s is corrupt: %s", path, why);
  free(cnt);
  if (st) {
    free(x);
    return st;
  }
  d->t = h.t, d->t_base = h.t_base, d->tick = h.tick;
  d->t_epoch = h.t_epoch, d->dt_epoch = h.dt_epoch;
  d->inv_tick = 1 / d->tick;
  for (int j = 0; j < d->K; j++) d->gtick[j] = (float)(d->gamma[j] * d->tick);
  d->nsync = h.nsync, d->st.exchanges = h.exchanges;
  st = dg_dsmc_rebuild(d);
  /* the candidate rates rebuilt from the bounds and slots are the stored ones, so each
   * sub-system's clock is where its candidates left it: (t - t0) R - (n - n0) in [0, 1) up to
   * rounding; a value outside (-2, 2) is a corrupt checkpoint */
  for (int p = 0; !st && p < d->P; p++) {
    const struct dg_dsmc_sub *P = &d->sub[p];
    double room = (d->t - P->t0) * P->R - (double)(P->n - P->n0);
    if (!(room > -2 && room < 2))
      st = dg_error_set(DG_EINPUT, "dsmc: checkpoint %s is corrupt: the candidate clock of "
                        "sub-system %d", path, p);
  }
  if (st) {
    free(x);
    return st;
  }
  *extra = x, *nextra = h.nextra;
  return DG_OK;
}
