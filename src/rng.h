/* rng.h: counter-based random numbers (Random123 Philox 4x32-10) and the conversions the DSMC
 * needs. There is no generator state: a block of four 32-bit words is a pure function of the
 * key (the run's seed) and a 128-bit counter, here (index lo, index hi, sub-block, purpose).
 * Each random decision of a run is given its own counter (candidate n, sub-block j; or grain g
 * of thermostat step s), so the numbers a run uses do not depend on how many threads drew them
 * or in what order, and a restarted run draws exactly what the uninterrupted one drew. */
#ifndef DG_RNG_H
#define DG_RNG_H
#include <math.h>
#include <stdint.h>

#include <Random123/philox.h>

/* What a counter block is for: the fourth counter word. Distinct purposes never share a
 * counter, so their numbers are independent. */
enum {
  DG_RNG_CAND = 1,   /* DSMC candidate n: pair, grains, acceptance, direction, OU noise */
  DG_RNG_INIT = 2,   /* initial Maxwellian velocity of grain g */
  DG_RNG_STEP = 3,   /* paper/gaussian thermostat step s, grain g */
  DG_RNG_SYNC = 4,   /* exact thermostat: bringing grain g to a common time, sync number s */
  DG_RNG_TEST = 5,   /* tests and benchmarks */
  DG_RNG_EXCHANGE = 6 /* DSMC exchange between sub-systems: exchange number, species, pair */
};

struct dg_rng { philox4x32_key_t key; };

static inline void dg_rng_init(struct dg_rng *r, unsigned long seed) {
  r->key.v[0] = (uint32_t)seed;
  r->key.v[1] = (uint32_t)((uint64_t)seed >> 32) ^ 0x9E3779B9u;
}

/* The block (index, sub, purpose): four independent uniform 32-bit words in w[0..3].
 * `sub` packs a sub-block number (low 16 bits) and, where needed, a step or sync count. */
static inline void dg_rng_block(const struct dg_rng *r, uint64_t index, uint32_t sub,
                                uint32_t purpose, uint32_t w[4]) {
  philox4x32_ctr_t c = {{(uint32_t)index, (uint32_t)(index >> 32), sub, purpose}};
  philox4x32_ctr_t o = philox4x32(c, r->key);
  w[0] = o.v[0]; w[1] = o.v[1]; w[2] = o.v[2]; w[3] = o.v[3];
}

/* Uniform in (0, 1): never 0 (safe for log) and, in float, at most 1. */
static inline float dg_u01f(uint32_t w) { return (float)w * 0x1p-32f + 0x1p-33f; }
static inline double dg_u01(uint32_t w) { return ((double)w + 0.5) * 0x1p-32; }
/* Uniform integer in [0, n) by multiply-shift (bias below n / 2^32, < 1e-1 ppm here). */
static inline uint32_t dg_uint_below(uint32_t w, uint32_t n) {
  return (uint32_t)(((uint64_t)w * n) >> 32);
}

/* Two independent N(0,1) from two words, Box-Muller. The radius uses the full 32 bits of the
 * first word, so the distribution is exact up to |z| = sqrt(2 ln 2^33) = 6.76 (probability
 * beyond 1e-10); the float angle has 24 bits. */
static inline void dg_normal2f(uint32_t w0, uint32_t w1, float *z0, float *z1) {
  float rad = sqrtf(-2.0f * logf(dg_u01f(w0)));
  float phi = 6.283185307179586f * (float)(w1 >> 8) * 0x1p-24f;
  *z0 = rad * cosf(phi);
  *z1 = rad * sinf(phi);
}
static inline void dg_normal2(uint32_t w0, uint32_t w1, double *z0, double *z1) {
  double rad = sqrt(-2.0 * log(dg_u01(w0)));
  double phi = 6.283185307179586 * dg_u01(w1);
  *z0 = rad * cos(phi);
  *z1 = rad * sin(phi);
}

/* The initial velocity of a grain from the four words of its block: the three components
 * (float)(sd z_c) of the normals z_0, z_1 (dg_normal2 of words 0, 1) and z_2 (the first of
 * words 2, 3), as libm computes them. */
static inline void dg_maxwell_one(uint32_t w0, uint32_t w1, uint32_t w2, uint32_t w3, double sd,
                                  float v[3]) {
  double z[4];
  dg_normal2(w0, w1, &z[0], &z[1]);
  dg_normal2(w2, w3, &z[2], &z[3]);
  for (int c = 0; c < 3; c++) v[c] = (float)(sd * z[c]);
}

/* cos and sin of the angle 2 pi v / 2^32, branch-free (the vectoriser's form): quadrant q
 * from the top two bits, the angle q pi/2 + pi/4 + t with t in [-pi/4, pi/4) from the
 * other 30; Taylor series to t^9 and t^8 (error 2e-8). */
static inline void dg_sincos_turn(uint32_t v, float *cs, float *sn) {
  uint32_t q = v >> 30;
  float t = ((float)(v & 0x3fffffffu) * 0x1p-30f - 0.5f) * 1.57079632679f, t2 = t * t;
  float s = t * (1 + t2 * (-1.f / 6 + t2 * (1.f / 120 + t2 * (-1.f / 5040 + t2 * (1.f / 362880)))));
  float c = 1 + t2 * (-0.5f + t2 * (1.f / 24 + t2 * (-1.f / 720 + t2 * (1.f / 40320))));
  float cr = (c - s) * 0.707106781f, sr = (s + c) * 0.707106781f; /* rotated by pi/4 */
  *cs = q == 0 ? cr : q == 1 ? -sr : q == 2 ? -cr : sr;
  *sn = q == 0 ? sr : q == 1 ? cr : q == 2 ? -sr : -cr;
}

/* A uniform random unit vector from two words (Archimedes: z uniform in [-1,1]). */
static inline void dg_unit_vector(uint32_t w0, uint32_t w1, float e[3]) {
  float z = 2.0f * dg_u01f(w0) - 1.0f, r2 = 1.0f - z * z;
  float rho = sqrtf(r2 > 0 ? r2 : 0), c, s;
  dg_sincos_turn(w1, &c, &s);
  e[0] = rho * c;
  e[1] = rho * s;
  e[2] = z;
}

/* Batch versions (rng.c), vectorised (AVX-512 where the CPU has it, chosen at run time:
 * simd.h):
 * dg_rng_fill: blocks (index0 + i, sub, purpose), i = 0..n-1, word c of block i in o_c[i],
 * identical to dg_rng_block. dg_normals_fill: z0[i], z1[i] = Box-Muller of (u[i], v[i]) with
 * polynomial log, sqrt and sincos accurate to 1e-6 absolute (4e-5 for |z| < 0.01, where the
 * float uniform's 24 bits limit the radius). */
void dg_rng_fill(const struct dg_rng *r, uint64_t index0, int n, uint32_t sub, uint32_t purpose,
                 uint32_t *restrict o0, uint32_t *restrict o1, uint32_t *restrict o2,
                 uint32_t *restrict o3);
void dg_normals_fill(int n, const uint32_t *restrict u, const uint32_t *restrict v,
                     float *restrict z0, float *restrict z1);
/* dg_maxwell_fill: v_c[i] = dg_maxwell_one(w0[i], w1[i], w2[i], w3[i], sd) bit for bit where
 * ok[i] = 1, sd > 0. Vectorised: log, sin and cos by double-precision polynomials, whose
 * result x differs from libm's by far less than the margin h = 2^-40 |x| + 2^-46 sd rad
 * (rad the Box-Muller radius); a component is taken when x - h and x + h round to the same
 * float, which then is libm's float too (rounding is monotone). ok[i] = 0 (8 grains in 10^5):
 * the caller computes that grain with dg_maxwell_one. */
void dg_maxwell_fill(int n, double sd, const uint32_t *restrict w0, const uint32_t *restrict w1,
                     const uint32_t *restrict w2, const uint32_t *restrict w3,
                     float *restrict v0, float *restrict v1, float *restrict v2,
                     uint8_t *restrict ok);

/* Self-check of the Philox implementation against Random123's known-answer vector (kat):
 * returns 0 when it matches. */
int dg_rng_selftest(void);
#endif
