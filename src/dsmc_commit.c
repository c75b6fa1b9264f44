/* dsmc_commit.c: the candidate loop of one sub-system (dsmc.h): a draw at a time, staged
 * (dsmc_stage.c) and then committed in order, each accepted candidate a collision
 * (Eq. v1v2), each grain touched moved to its new speed class; the paper/gaussian
 * thermostat steps of a sub-system, and the synchronisation of every grain to a common time
 * for the exact thermostat. */
#include <omp.h>

#include "dsmc_priv.h"
#include "restitution.h"

/* The Ornstein-Uhlenbeck factors over dt for species j: v <- f v + s z, z ~ N(0, I),
 * f = exp(-gamma dt), s^2 = (T_g/m)(1 - f^2). 1 - f^2 comes from expm1 so that it keeps its
 * relative precision when gamma dt is small. */
static inline void ou_factors(const struct dg_dsmc *d, int j, double dt, float *f, float *s2) {
  double em = expm1(-d->gamma[j] * dt);
  *f = (float)(1 + em);
  *s2 = (float)(d->T_g / d->m[j] * (-em * (2 + em)));
}
/* v <- f v + s z: the thermostat steps and synchronisation (the stage pass has its own
 * vectorised form of the exact step, dsmc_stage.c). */
static inline void ou_apply(float v[3], float f, float s, const float z[3]) {
  for (int c = 0; c < 3; c++) v[c] = f * v[c] + s * z[c];
}

static inline float speed(const float v[3]) {
  return sqrtf(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
}

/* Eq. v1v2 with m_eff = m_a m_b/(m_a + m_b): v_a -= (m_eff/m_a)(1+eps)(g.e)e,
 * v_b += (m_eff/m_b)(1+eps)(g.e)e. The kinetic energy drops by (1-eps^2) m_eff (g.e)^2/2. */
static inline __attribute__((always_inline)) void collide(float va[3], float vb[3], double ma,
                                                         double mb, const float e[3],
                                                         double eps) {
  float ge = (va[0] - vb[0]) * e[0] + (va[1] - vb[1]) * e[1] + (va[2] - vb[2]) * e[2];
  float p = (float)((1 + eps) * ge);
  float ca = (float)(mb / (ma + mb)) * p, cb = (float)(ma / (ma + mb)) * p;
#pragma GCC unroll 3
  for (int c = 0; c < 3; c++) {
    va[c] -= ca * e[c];
    vb[c] += cb * e[c];
  }
}
void dg_dsmc_collide(float va[3], float vb[3], double ma, double mb, const float e[3],
                     double eps) {
  collide(va, vb, ma, mb, e, eps);
}

/* The class of a grain with |v|^2 = q, or -1 above the top bound: the number of bounds U_l
 * with U_l < |v| + mu, counted as T_l = (U_l - mu)^2 < q (U_l > mu; no square root on the
 * commit's path) without branches. T is kept with U (thresholds()). */
static inline int class_for(const float *T, float q) {
  int c = 0;
  for (int l = 0; l < L; l++) c += T[l] < q;
  return c < L ? c : -1;
}
static inline float speed2(const float v[3]) { return v[0] * v[0] + v[1] * v[1] + v[2] * v[2]; }

static inline void dirty_mark(uint64_t *dirty, uint32_t x) {
  x &= DIRTY_BITS - 1;
  dirty[x >> 6] |= (uint64_t)1 << (x & 63);
}
static inline int dirty_test(const uint64_t *dirty, uint32_t x) {
  x &= DIRTY_BITS - 1;
  return (int)(dirty[x >> 6] >> (x & 63) & 1);
}

/* Move the grain at *x (species j of sub-system p) from class c to class e, by swaps with the
 * grains at the class boundaries (which stay in their classes); *y, a position to follow,
 * is updated if the grain there is moved; the positions swapped are marked in `dirty`.
 * Returns 1 when a level outgrew its slots. */
static inline __attribute__((always_inline)) int move_class(struct dg_dsmc *d, size_t pi,
                                                            uint32_t *x, int c, int e, uint32_t *y,
                                                            uint64_t *dirty) {
  uint32_t *b = d->pb + pi * L, pos = *x;
  int over = 0;
  while (c < e) { /* up: swap with the last of class c, which then starts class c + 1 */
    uint32_t t = --b[c + 1];
    if (t != pos) {
      grain_swap(d->g, pos, t);
      dirty_mark(dirty, t);
      if (y && *y == t) *y = pos;
      pos = t;
    }
    c++;
    over |= d->phi[pi] - b[c] > d->pcap[pi * L + c];
  }
  while (c > e) { /* down: swap with the first of class c, which then ends class c - 1 */
    uint32_t t = b[c]++;
    if (t != pos) {
      grain_swap(d->g, pos, t);
      dirty_mark(dirty, t);
      if (y && *y == t) *y = pos;
      pos = t;
    }
    c--;
  }
  *x = pos;
  return over;
}

/* The time of candidate number n (counted from 1) of a sub-system. */
static inline double cand_time(const struct dg_dsmc_sub *sub, uint64_t n) {
  return sub->t0 + (double)(n - sub->n0) / sub->R;
}

/* The class of a grain of velocity v (species margin mu), raising the top bound when it is
 * faster than that; *raised is set then. */
static inline int reclass(struct dg_dsmc *d, size_t pi, int j, const float v[3],
                          struct dg_dsmc_sub *sub, int *raised) {
  int e = class_for(d->pT + pi * L, speed2(v));
  if (e >= 0) return e;
  d->pU[pi * L + L - 1] = (speed(v) + d->mu[j]) * RAISE_MARGIN;
  thresholds(d, pi, j);
  sub->st.raises++;
  *raised = 1;
  return L - 1;
}

/* Commit staged candidate c of sub-system p; `stick` (a constant of each form of the loop,
 * sub_run): count the sticking test (th->stick). Returns 1 when the table must be rebuilt
 * (a bound was raised or a level outgrew its slots). */
static inline __attribute__((always_inline)) int commit(struct dg_dsmc *d, int p,
                                                        struct dg_dsmc_thread *th, int c,
                                                        int stick) {
  struct dg_dsmc_sub *sub = &d->sub[p];
  int f = th->sf[c];
  if (f & ST_NULL) {
    sub->st.nulls++;
    return 0;
  }
  uint32_t code = th->pr.code[c], x = th->pr.cx[c], y = th->pr.cy[c];
  int i = (int)(code / L), k = (int)th->pr.ck[c], ca = th->sca[c], cb = th->scb[c];
  size_t pi = pk_index(d, p, i), pk = pk_index(d, p, k);
  float va[3], vb[3], e[3]; /* kept in registers: the loops are unrolled, collide inlined */
#pragma GCC unroll 3
  for (int q = 0; q < 3; q++) va[q] = th->sv[q][c], vb[q] = th->sv[3 + q][c], e[q] = th->sv[6 + q][c];
  if (f & ST_OVER) sub->st.overshoots++;
  if (f & ST_ACCEPT) {
    sub->st.collisions++;
    sub->coll_since_step++;
    if (!d->opt.no_collisions) {
      if (stick) { /* disk scenes: would it stick? m_eff (g.e)^2/2 < W_ad (Eq. Wad) */
        float gn = (va[0] - vb[0]) * e[0] + (va[1] - vb[1]) * e[1] + (va[2] - vb[2]) * e[2];
        size_t ik = (size_t)i * d->K + k;
        th->stick[ik]++;
        th->stick[(size_t)d->K * d->K + ik] += gn * gn < d->stick_g2[ik];
      }
      const struct dg_restitution *r = d->r;
      double eps = r->epsilon;
      if (r->varies) {
        float ge = fabsf((va[0] - vb[0]) * e[0] + (va[1] - vb[1]) * e[1] + (va[2] - vb[2]) * e[2]);
        eps = dg_restitution_eps_clamped(r, d->sqrt_akappa[(size_t)i * d->K + k] * powf(ge, 0.1f));
      }
      collide(va, vb, d->m[i], d->m[k], e, eps);
      th->coll_species[i]++;
      th->coll_species[k]++;
      if (th->coll_pairs) th->coll_pairs[(size_t)i * d->K + k]++;
    }
  }
  struct dg_grain *A = d->g + x, *B = d->g + y;
#pragma GCC unroll 3
  for (int q = 0; q < 3; q++) A->v[q] = va[q], B->v[q] = vb[q];
  if (d->thermostat == DG_THERMO_EXACT) A->tick = B->tick = th->now[c];
  dirty_mark(th->dirty, x);
  dirty_mark(th->dirty, y);
  int raised = 0, over = 0;
  int ea = reclass(d, pi, i, va, sub, &raised);
  if (ea != ca) over |= move_class(d, pi, &x, ca, ea, &y, th->dirty);
  int eb = reclass(d, pk, k, vb, sub, &raised);
  if (eb != cb) over |= move_class(d, pk, &y, cb, eb, NULL, th->dirty);
  return raised | over;
}

/* A thermostat step of sub-system p at time t, over the time since its last one:
 * paper: v <- f v + xi e sqrt(3 (T_g/m)(1 - f^2)) (Eq. vthch, e a random unit vector);
 * gaussian: v <- f v + sqrt((T_g/m)(1 - f^2)) z, z three normals; f = exp(-gamma dt); then
 * its ranges are sorted again. */
static void thermostat_step(struct dg_dsmc *d, int p, double t, struct dg_dsmc_thread *th) {
  struct dg_rng rng = rng_of(d);
  struct dg_dsmc_sub *sub = &d->sub[p];
  int paper = d->thermostat == DG_THERMO_PAPER;
  uint32_t step = (uint32_t)sub->steps;
  for (int j = 0; j < d->K; j++) {
    size_t pi = pk_index(d, p, j);
    float f, s2;
    ou_factors(d, j, t - sub->t_step, &f, &s2);
    float s = sqrtf(paper ? 3 * s2 : s2);
    for (uint32_t a = d->plo[pi]; a < d->phi[pi]; a++) {
      uint32_t w[4];
      float z[4];
      dg_rng_block(&rng, a, step, DG_RNG_STEP, w);
      if (paper) {
        float e[3];
        dg_normal2f(w[0], w[1], &z[0], &z[3]); /* xi = z[0]; z[3] unused */
        dg_unit_vector(w[2], w[3], e);
        z[1] = z[0] * e[1], z[2] = z[0] * e[2], z[0] *= e[0];
      } else {
        dg_normal2f(w[0], w[1], &z[0], &z[1]);
        dg_normal2f(w[2], w[3], &z[2], &z[3]);
      }
      ou_apply(d->g[a].v, f, s, z);
    }
    sub->st.raises += (uint64_t)dg_dsmc_sort_range(d, p, j, th->cls);
  }
  sub->t_step = t;
  sub->steps++;
  sub->st.steps++;
  sub->coll_since_step = 0;
  dg_dsmc_sub_rebuild(d, p, th);
}

/* Sub-system p runs its candidates up to time t_stop, a draw at a time: stage, then commit
 * in order, staging again a candidate whose grains an earlier one of the draw wrote. Two
 * forms: with the sticking counts and without (which then costs nothing). */
static inline __attribute__((always_inline)) void sub_run(struct dg_dsmc *d, int p,
                                                          struct dg_dsmc_thread *th,
                                                          double t_stop, int stick) {
  struct dg_dsmc_sub *sub = &d->sub[p];
  int stepping = d->thermostat != DG_THERMO_EXACT && !d->opt.no_gas;
  int exact = d->thermostat == DG_THERMO_EXACT;
  int staged = !d->opt.unstaged;
  double tk = ceil((double)sub->N * d->h);
  uint64_t target = tk < 1 ? 1 : (uint64_t)tk;
  int ahead = 0; /* th->ahead holds the front of the draw from candidate sub->n on */
  while (sub->R > 0) {
    double room = floor((t_stop - sub->t0) * sub->R) - (double)(sub->n - sub->n0);
    if (room < 1) break;
    int len = room < CH ? (int)room : CH;
    if (ahead) {
      struct pair_bufs t = th->pr;
      th->pr = th->ahead, th->ahead = t;
    } else {
      dg_dsmc_draw_front(d, p, &th->pr, sub->n, len, 1);
    }
    dg_dsmc_draw_back(d, p, th, sub->n, len);
    if (exact)
      dg_dsmc_draw_times(sub->t0, sub->R, sub->n + 1 - sub->n0, d->t_base, d->inv_tick, th->now,
                         len);
    if (staged) dg_dsmc_stage(d, p, th, len);
    /* the front of the next draw, so that its grains arrive while this one is committed; it
     * holds unless the commit stops early (a new table or clock anchor, a thermostat step) */
    ahead = staged && room - len >= 1; /* (the reference, unstaged, draws no front ahead) */
    int alen = !ahead ? 0 : room - len < CH ? (int)(room - len) : CH;
    if (ahead) dg_dsmc_draw_front(d, p, &th->ahead, sub->n + (uint64_t)len, alen, 0);
    memset(th->dirty, 0, DIRTY_BITS / 8);
    for (int c = 0; c < len; c++) {
      /* the next draw's grains, one candidate per commit: a burst of prefetches overflows
       * the miss queue, which drops them */
      if (c < alen) {
        __builtin_prefetch(d->g + th->ahead.cx[c]);
        __builtin_prefetch(d->g + th->ahead.cy[c]);
      }
      sub->n++;
      sub->st.candidates++;
      if (!staged || dirty_test(th->dirty, th->pr.cx[c]) || dirty_test(th->dirty, th->pr.cy[c]))
        dg_dsmc_stage_alone(d, p, th, c);
      int rebuild = commit(d, p, th, c, stick);
      if (stepping && sub->coll_since_step >= target) {
        thermostat_step(d, p, cand_time(sub, sub->n), th);
        ahead = 0;
        break;
      }
      if (rebuild) {
        dg_dsmc_sub_rebuild(d, p, th);
        ahead = 0;
        break;
      }
    }
  }
}

void dg_dsmc_sub_run(struct dg_dsmc *d, int p, struct dg_dsmc_thread *th, double t_stop) {
  if (th->stick) sub_run(d, p, th, t_stop, 1);
  else sub_run(d, p, th, t_stop, 0);
}

void dg_dsmc_sync(struct dg_dsmc *d) {
  if (d->thermostat != DG_THERMO_EXACT) return;
  struct dg_rng rng = rng_of(d);
  uint32_t now = tick_of(d, d->t), s = (uint32_t)d->nsync;
#pragma omp parallel for schedule(dynamic, 4) num_threads(d->threads)
  for (uint64_t ch = 0; ch < d->nchunk; ch++) {
    int j = d->ch_sp[ch];
    for (uint64_t a = d->ch_lo[ch], hi = chunk_end(d, ch); a < hi; a++) {
      struct dg_grain *G = d->g + a;
      if (G->tick != now && d->gamma[j] > 0) {
        uint32_t w[4];
        float z[4], f, s2;
        dg_rng_block(&rng, a, s, DG_RNG_SYNC, w);
        dg_normal2f(w[0], w[1], &z[0], &z[1]);
        dg_normal2f(w[2], w[3], &z[2], &z[3]);
        ou_factors(d, j, (double)(now - G->tick) * d->tick, &f, &s2);
        ou_apply(G->v, f, sqrtf(s2), z);
      }
      G->tick = 0;
    }
  }
  d->t_base = d->t;
  d->nsync++;
}
