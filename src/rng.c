/* rng.c: batch random numbers (rng.h) and the known-answer check of the Philox generator.
 * The loops are written for the vectoriser: no calls, no branches, no errno (sqrt by
 * Newton iterations), and compiled twice (x86-64-v4 and the build's target), the one taken
 * chosen at run time (simd.h). */
#include <string.h>

#include "rng.h"
#include "simd.h"

#define PHILOX_M0 0xD2511F53u
#define PHILOX_M1 0xCD9E8D57u
#define PHILOX_W0 0x9E3779B9u
#define PHILOX_W1 0xBB67AE85u

/* Philox 4x32-10 (Salmon et al., SC'11), as Random123's philox4x32: ten rounds of two
 * 32x32 -> 64 multiplications, the key bumped by the Weyl constants between rounds. */
static inline void philox_one(uint32_t key0, uint32_t key1, uint64_t idx, uint32_t sub,
                              uint32_t purpose, uint32_t o[4]) {
  uint32_t c0 = (uint32_t)idx, c1 = (uint32_t)(idx >> 32), c2 = sub, c3 = purpose;
  uint32_t k0 = key0, k1 = key1;
#pragma GCC unroll 10
  for (int round = 0; round < 10; round++) {
    uint64_t p0 = (uint64_t)PHILOX_M0 * c0, p1 = (uint64_t)PHILOX_M1 * c2;
    uint32_t n0 = (uint32_t)(p1 >> 32) ^ c1 ^ k0, n2 = (uint32_t)(p0 >> 32) ^ c3 ^ k1;
    c1 = (uint32_t)p1, c3 = (uint32_t)p0, c0 = n0, c2 = n2;
    k0 += PHILOX_W0, k1 += PHILOX_W1;
  }
  o[0] = c0, o[1] = c1, o[2] = c2, o[3] = c3;
}

#ifdef DG_AVX512
/* The high and low words of m a for 16 lanes: vpmuludq multiplies the even 32-bit lanes, so
 * the odd ones are shifted down first. (The vectoriser's own form of the loop below widens
 * every lane to 64 bits, and ran at half this speed.) */
__attribute__((target("avx512f"))) static inline void mulhilo16(__m512i a, __m512i m,
                                                                __m512i *hi, __m512i *lo) {
  __m512i pe = _mm512_mul_epu32(a, m), po = _mm512_mul_epu32(_mm512_srli_epi64(a, 32), m);
  *hi = _mm512_mask_blend_epi32(0xAAAA, _mm512_srli_epi64(pe, 32), po);
  *lo = _mm512_mask_blend_epi32(0xAAAA, pe, _mm512_slli_epi64(po, 32));
}
/* Blocks index0 .. index0 + 16 m - 1, 16 at a time (the counter's low word may wrap: the
 * carry goes to the high word, as in the scalar form). */
__attribute__((target("avx512f"))) static void fill16(uint32_t key0, uint32_t key1,
                                                      uint64_t index0, int m, uint32_t sub,
                                                      uint32_t purpose, uint32_t *o0,
                                                      uint32_t *o1, uint32_t *o2, uint32_t *o3) {
  const __m512i M0 = _mm512_set1_epi32((int)PHILOX_M0), M1 = _mm512_set1_epi32((int)PHILOX_M1);
  const __m512i lane = _mm512_set_epi32(15, 14, 13, 12, 11, 10, 9, 8, 7, 6, 5, 4, 3, 2, 1, 0);
  for (int b = 0; b < m; b++) {
    uint64_t idx = index0 + 16 * (uint64_t)b;
    __m512i base = _mm512_set1_epi32((int)(uint32_t)idx);
    __m512i c0 = _mm512_add_epi32(base, lane);
    __mmask16 carry = _mm512_cmplt_epu32_mask(c0, base);
    __m512i c1 = _mm512_set1_epi32((int)(uint32_t)(idx >> 32));
    c1 = _mm512_mask_add_epi32(c1, carry, c1, _mm512_set1_epi32(1));
    __m512i c2 = _mm512_set1_epi32((int)sub), c3 = _mm512_set1_epi32((int)purpose);
    uint32_t k0 = key0, k1 = key1;
    for (int round = 0; round < 10; round++) {
      __m512i h0, l0, h1, l1;
      mulhilo16(c0, M0, &h0, &l0);
      mulhilo16(c2, M1, &h1, &l1);
      c0 = _mm512_xor_si512(_mm512_xor_si512(h1, c1), _mm512_set1_epi32((int)k0));
      c2 = _mm512_xor_si512(_mm512_xor_si512(h0, c3), _mm512_set1_epi32((int)k1));
      c1 = l1, c3 = l0;
      k0 += PHILOX_W0, k1 += PHILOX_W1;
    }
    _mm512_storeu_si512(o0 + 16 * b, c0);
    _mm512_storeu_si512(o1 + 16 * b, c1);
    _mm512_storeu_si512(o2 + 16 * b, c2);
    _mm512_storeu_si512(o3 + 16 * b, c3);
  }
}
#endif

/* Blocks index0 + i, i in [i0, n), for the vectoriser (CPUs without AVX-512, the rest). */
static inline __attribute__((always_inline)) void
fill_loop_body(uint32_t key0, uint32_t key1, uint64_t index0, int i0, int n, uint32_t sub,
               uint32_t purpose, uint32_t *restrict o0, uint32_t *restrict o1,
               uint32_t *restrict o2, uint32_t *restrict o3) {
#pragma omp simd
  for (int i = i0; i < n; i++) {
    uint32_t o[4];
    philox_one(key0, key1, index0 + (uint64_t)i, sub, purpose, o);
    o0[i] = o[0], o1[i] = o[1], o2[i] = o[2], o3[i] = o[3];
  }
}
DG_SIMD_FORMS(fill_loop,
              (uint32_t key0, uint32_t key1, uint64_t index0, int i0, int n, uint32_t sub,
               uint32_t purpose, uint32_t *restrict o0, uint32_t *restrict o1,
               uint32_t *restrict o2, uint32_t *restrict o3),
              (key0, key1, index0, i0, n, sub, purpose, o0, o1, o2, o3))

void dg_rng_fill(const struct dg_rng *r, uint64_t index0, int n, uint32_t sub, uint32_t purpose,
                 uint32_t *restrict o0, uint32_t *restrict o1, uint32_t *restrict o2,
                 uint32_t *restrict o3) {
  const uint32_t key0 = r->key.v[0], key1 = r->key.v[1];
  int i0 = 0;
#ifdef DG_AVX512
  if (dg_simd_avx512()) {
    fill16(key0, key1, index0, n / 16, sub, purpose, o0, o1, o2, o3);
    i0 = n / 16 * 16;
  }
#endif
  DG_SIMD_CALL(fill_loop, (key0, key1, index0, i0, n, sub, purpose, o0, o1, o2, o3));
}

/* The bits of a float or double as an integer of the same size, and back. */
#define BIT_CAST(name, from, to)                                                            \
  static inline to name(from x) {                                                           \
    to y;                                                                                   \
    memcpy(&y, &x, sizeof y);                                                               \
    return y;                                                                               \
  }
BIT_CAST(as_float, uint32_t, float)
BIT_CAST(as_uint, float, uint32_t)
BIT_CAST(as_double, uint64_t, double)
BIT_CAST(as_u64, double, uint64_t)
#undef BIT_CAST
/* m with x = 2^e m, m in [sqrt(1/2), sqrt 2), for a positive normal x of type T (bits U,
 * mantissa of MB bits, exponent bias BIAS), without branches. */
#define SPLIT_SQRT2(name, T, U, as_U, as_T, MB, BIAS, SQRT2)                                \
  static inline T name(T x, int *e) {                                                       \
    U b = as_U(x);                                                                          \
    T m = as_T((b & (((U)1 << MB) - 1)) | ((U)BIAS << MB));                                 \
    int big = m > SQRT2;                                                                    \
    *e = (int)((b >> MB) & (2 * BIAS + 1)) - BIAS + big;                                    \
    return big ? (T)0.5 * m : m;                                                            \
  }
SPLIT_SQRT2(split_f, float, uint32_t, as_uint, as_float, 23, 127, 1.41421356f)
SPLIT_SQRT2(split_d, double, uint64_t, as_u64, as_double, 52, 1023, 1.4142135623730951)
#undef SPLIT_SQRT2

/* ln x for a positive normal float: x = 2^e m, m in [sqrt(1/2), sqrt 2), and
 * ln m = 2 atanh z = 2 (z + z^3/3 + ... + z^9/9), z = (m-1)/(m+1), |z| < 0.172 (error 1e-9). */
static inline float ln_poly(float x) {
  int e;
  float m = split_f(x, &e);
  float z = (m - 1) / (m + 1), z2 = z * z;
  float p = 2 * z * (1 + z2 * (1.f / 3 + z2 * (1.f / 5 + z2 * (1.f / 7 + z2 * (1.f / 9)))));
  return (float)e * 0.693147181f + p;
}

static inline __attribute__((always_inline)) void
normals_body(int n, const uint32_t *restrict u, const uint32_t *restrict v, float *restrict z0,
             float *restrict z1) {
#pragma omp simd
  for (int i = 0; i < n; i++) {
    float x = (float)u[i] * 0x1p-32f + 0x1p-33f;
    float r2 = -2.0f * ln_poly(x);
    /* r = sqrt(r2) = r2 / sqrt(r2): the bit-trick estimate of 1/sqrt and three Newton steps */
    float y = as_float(0x5f3759dfu - (as_uint(r2) >> 1));
    y = y * (1.5f - 0.5f * r2 * y * y);
    y = y * (1.5f - 0.5f * r2 * y * y);
    y = y * (1.5f - 0.5f * r2 * y * y);
    float rad = r2 * y;
    float cc, ss;
    dg_sincos_turn(v[i], &cc, &ss);
    z0[i] = rad * cc, z1[i] = rad * ss;
  }
}

DG_SIMD_FORMS(normals, (int n, const uint32_t *restrict u, const uint32_t *restrict v,
                        float *restrict z0, float *restrict z1),
              (n, u, v, z0, z1))
void dg_normals_fill(int n, const uint32_t *restrict u, const uint32_t *restrict v,
                     float *restrict z0, float *restrict z1) {
  DG_SIMD_CALL(normals, (n, u, v, z0, z1));
}

/* ln x for x in (2^-33, 1), relative error below 1e-15: x = 2^e m, m in [sqrt(1/2), sqrt 2),
 * f = m - 1 (exact), ln m = 2 atanh s = 2 (s + s^3/3 + ... + s^21/21), s = f / (2 + f),
 * |s| < 0.172 (the next term is below 1e-18 of the sum); e ln 2 in two parts (the first
 * exact for |e| < 2^11). */
static inline double ln_poly_d(double x) {
  int e;
  double m = split_d(x, &e);
  double f = m - 1, s = f / (2 + f), s2 = s * s;
  double p = s2 * (1. / 3 + s2 * (1. / 5 + s2 * (1. / 7 + s2 * (1. / 9 + s2 * (1. / 11 + s2 *
             (1. / 13 + s2 * (1. / 15 + s2 * (1. / 17 + s2 * (1. / 19 + s2 * (1. / 21))))))))));
  double de = (double)e;
  return de * 6.93147180369123816490e-01 + (de * 1.90821492927058770002e-10 + (2 * s + 2 * s * p));
}
/* cos and sin of phi in [0, 2 pi], absolute error below 1e-15: phi = q pi/2 + r, |r| <= pi/4
 * (pi/2 in three parts, the first two with 33 bits: q times them is exact, and so is
 * phi - q pio2_1), Taylor series to r^17 and r^16 (the next terms are below 1e-18). */
static inline void sincos_d(double phi, double *cs, double *sn) {
  int q = (int)(phi * 0.63661977236758134308 + 0.5);
  double dq = (double)q;
  double r = ((phi - dq * 1.57079632673412561417e+00) - dq * 6.07710050630396597660e-11) -
             dq * 2.02226624879595063154e-21;
  double r2 = r * r;
  double s = r + r * r2 * (-1. / 6 + r2 * (1. / 120 + r2 * (-1. / 5040 + r2 * (1. / 362880 + r2 *
             (-1. / 39916800 + r2 * (1. / 6227020800. + r2 * (-1. / 1307674368000. + r2 *
             (1. / 355687428096000.))))))));
  double c = 1 - 0.5 * r2 + r2 * r2 * (1. / 24 + r2 * (-1. / 720 + r2 * (1. / 40320 + r2 *
             (-1. / 3628800 + r2 * (1. / 479001600 + r2 * (-1. / 87178291200. + r2 *
             (1. / 20922789888000.)))))));
  int k = q & 3;
  *cs = k == 0 ? c : k == 1 ? -s : k == 2 ? -c : s;
  *sn = k == 0 ? s : k == 1 ? c : k == 2 ? -s : -c;
}
/* (float) x where every value within h of x rounds to the same float; else ok = 0. */
static inline float certain_float(double x, double h, int *ok) {
  float lo = (float)(x - h), hi = (float)(x + h);
  *ok &= as_uint(lo) == as_uint(hi);
  return lo;
}

static inline __attribute__((always_inline)) void
maxwell_body(int n, double sd, const uint32_t *restrict w0, const uint32_t *restrict w1,
             const uint32_t *restrict w2, const uint32_t *restrict w3, float *restrict v0,
             float *restrict v1, float *restrict v2, uint8_t *restrict ok) {
#pragma omp simd
  for (int i = 0; i < n; i++) {
    /* as dg_normal2: rad = sqrt(-2 ln u), phi = 2 pi u' with the uniforms of dg_u01 */
    double ra = sqrt(-2.0 * ln_poly_d(dg_u01(w0[i]))), rb = sqrt(-2.0 * ln_poly_d(dg_u01(w2[i])));
    double ca, sa, cb, sb;
    sincos_d(6.283185307179586 * dg_u01(w1[i]), &ca, &sa);
    sincos_d(6.283185307179586 * dg_u01(w3[i]), &cb, &sb);
    double xa = sd * ra, xb = sd * rb, x0 = sd * (ra * ca), x1 = sd * (ra * sa), x2 = sd * (rb * cb);
    int good = 1;
    v0[i] = certain_float(x0, 0x1p-40 * fabs(x0) + 0x1p-46 * xa, &good);
    v1[i] = certain_float(x1, 0x1p-40 * fabs(x1) + 0x1p-46 * xa, &good);
    v2[i] = certain_float(x2, 0x1p-40 * fabs(x2) + 0x1p-46 * xb, &good);
    ok[i] = (uint8_t)good;
  }
}
DG_SIMD_FORMS(maxwell,
              (int n, double sd, const uint32_t *restrict w0, const uint32_t *restrict w1,
               const uint32_t *restrict w2, const uint32_t *restrict w3, float *restrict v0,
               float *restrict v1, float *restrict v2, uint8_t *restrict ok),
              (n, sd, w0, w1, w2, w3, v0, v1, v2, ok))
void dg_maxwell_fill(int n, double sd, const uint32_t *restrict w0, const uint32_t *restrict w1,
                     const uint32_t *restrict w2, const uint32_t *restrict w3,
                     float *restrict v0, float *restrict v1, float *restrict v2,
                     uint8_t *restrict ok) {
  DG_SIMD_CALL(maxwell, (n, sd, w0, w1, w2, w3, v0, v1, v2, ok));
}

/* Random123's kat_vectors: philox4x32-10 of counter 0, key 0. */
int dg_rng_selftest(void) {
  static const uint32_t want[4] = {0x6627e8d5u, 0xe169c58du, 0xbc57ac4cu, 0x9b00dbd8u};
  philox4x32_ctr_t c = {{0, 0, 0, 0}};
  philox4x32_key_t k = {{0, 0}};
  philox4x32_ctr_t o = philox4x32(c, k);
  for (int i = 0; i < 4; i++)
    if (o.v[i] != want[i]) return 1;
  struct dg_rng r = {k};
  uint32_t w[4];
  dg_rng_fill(&r, 0, 1, 0, 0, &w[0], &w[1], &w[2], &w[3]);
  for (int i = 0; i < 4; i++)
    if (w[i] != want[i]) return 1;
  return 0;
}
