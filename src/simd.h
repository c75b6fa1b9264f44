/* simd.h (private to src/): which vectorised forms of the hot loops are built, and the
 * run-time choice between them.
 *
 * Two kinds of vectorised code:
 *  - loops written for the compiler's vectoriser (`#pragma omp simd`), each the body of an
 *    always-inline function `f_body`; DG_SIMD_FORMS compiles it twice, as f_v4 for x86-64-v4
 *    (AVX-512) and as f_base for the build's own target (the portable form), and
 *    DG_SIMD_CALL calls one of them. The DSMC's: rng.c (fill_loop, normals, maxwell),
 *    dsmc_epoch.c (class_counts), dsmc_stage.c (stage_pass, draw_times, draw_pairs); the
 *    theory's: kinetics.c (row_table, row_constant), sonine.c (row);
 *  - hand-written AVX-512 intrinsics (rng.c: fill16; dsmc_stage.c: load16; dsmc_sample.c:
 *    chunk_moments16), under `#ifdef DG_AVX512`, each with a portable loop that does the same
 *    work.
 * Both are taken only when dg_simd_avx512() is 1: the CPU has x86-64-v4 (AVX-512F where
 * only the hand-written forms are built: clang) and dg_simd_portable(1) has not been called.
 * Builds for other CPUs or compilers, and the sanitizer build, have only the portable
 * forms.
 *
 * Bit-identity, for the DSMC's loops. (The theory's rows sum doubles in a reduction that the
 * vectoriser reorders, so that their two forms agree to rounding, not bit for bit.) The two
 * forms of each of the DSMC's loops do the same IEEE-754 float and integer operations
 * in the same order (sums over lanes only of integers, maxima; no calls to libm), so a run
 * is the same bit for bit whichever is taken (test_dsmc.c: "portable = vectorised"), on the
 * condition that the compiler contracts no a * b + c into a fused multiply-add: x86-64-v4 has
 * FMA and the portable x86-64-v2 target does not, and a fused form rounds once where the
 * other rounds twice. GCC contracts by default in its GNU C modes (-ffp-contract=fast) and
 * also with -ffast-math; it does not under -std=c11. The Makefile passes -ffp-contract=off
 * explicitly (so that a -march=native build, whose portable form has FMA, gives the same
 * numbers too), and the test above fails on a build that contracts. */
#ifndef DG_SIMD_H
#define DG_SIMD_H

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__SANITIZE_ADDRESS__)
#include <immintrin.h>
#define DG_AVX512 1      /* the hand-written AVX-512 forms are built */
#if !defined(__clang__)
#define DG_SIMD_V4 1     /* the x86-64-v4 forms of the vectoriser's loops are built */
#endif
#endif

/* 1 when the AVX-512 forms are to be taken (the CPU has x86-64-v4, nothing forced). */
int dg_simd_avx512(void);
/* on = 1: take the portable forms even on an AVX-512 machine (0: back to the default). Call
 * it between runs, never while one is running. */
void dg_simd_portable(int on);

/* The two forms of a void function name(params) from name##_body(args). */
#ifdef DG_SIMD_V4
#define DG_SIMD_FORMS(name, params, args)                                                   \
  __attribute__((target("arch=x86-64-v4"))) static void name##_v4 params { name##_body args; } \
  static void name##_base params { name##_body args; }
#define DG_SIMD_CALL(name, args) (dg_simd_avx512() ? name##_v4 args : name##_base args)
#else
#define DG_SIMD_FORMS(name, params, args) static void name##_base params { name##_body args; }
#define DG_SIMD_CALL(name, args) name##_base args
#endif
#endif
