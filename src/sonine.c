/* sonine.c: the first Sonine approximation for K species with constant eps (docs/theory.md,
 * "The Sonine closure"). Species k has the distribution n_k phi_k(v) [1 + A_k S_2(c^2)],
 * c^2 = m_k v^2 / (2 T_k), S_2(x) = x^2/2 - 5x/2 + 15/8; the unknowns are T_k and A_k = a2_k.
 *
 * A collision of k with i changes T_k and A_k at the rates (the half pair k <- i)
 *   D_ki = (m_k/3) w beta s^3 [P_0(r) + A_k P_k(r) + A_i P_i(r)],
 *   E_ki = w beta s [E_0(r) + A_k E_k(r) + A_i E_i(r)],
 * w = sqrt(2 pi) n_i sigma_ki^2, s^2 = T_k/m_k + T_i/m_i, r = (T_k/m_k)/s^2,
 * beta = (1 + eps) m_i/(m_k + m_i), with the polynomials in r below; the gas adds
 * 2 gamma_k (T_g - T_k) to dT_k/dt and -4 gamma_k (T_g/T_k) A_k to dA_k/dt (exact). */
#include <gsl/gsl_linalg.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "wall.h"
#include "sonine.h"
#include "simd.h" /* DG_SIMD_FORMS: the x86-64-v4 form of the pair rows */

#define SQRT_2PI 2.5066282746310002

/* c[0] + c[1] r + ... + c[n-1] r^(n-1) and its derivative */
static double poly(const double *c, int n, double r, double *d) {
  double p = c[n - 1], dp = 0;
  for (int j = n - 2; j >= 0; j--) dp = dp * r + p, p = p * r + c[j];
  *d = dp;
  return p;
}

void dg_sonine_coefficients(double beta, double r, double P[3], double E[3], double dP[3],
                            double dE[3]) {
  double b = beta, b2 = b * b, b3 = b2 * b, d, q;
  const double p0[] = {4 * b, -8}, pk[] = {0, 0, 1.5 * b - 4, 1},
               pi[] = {1.5 * b, -(3 * b - 1), 1.5 * b - 2, 1};
  /* 15 r^2 E_0, 15 r E_k, 5 r^2 E_i */
  const double e0[] = {16 * b3, -64 * b2, 72 * b, -16},
               ek[] = {-40 * b, 132 * b - 96 * b2 + 30 * b3, 72 * b - 24 * b2 - 88, 24 - 9 * b, -6},
               ei[] = {10 * b3, -4 * b2 * (5 * b + 2), b * (10 * b2 + 16 * b - 3),
                       -2 * (4 * b2 - 3 * b + 1), 4 - 3 * b, -2};
  P[0] = poly(p0, 2, r, &dP[0]);
  P[1] = poly(pk, 4, r, &dP[1]);
  P[2] = poly(pi, 4, r, &dP[2]);
  q = poly(e0, 4, r, &d) / 15;
  E[0] = q / (r * r), dE[0] = (d / 15 - 2 * q / r) / (r * r);
  q = poly(ek, 5, r, &d) / 15;
  E[1] = q / r, dE[1] = (d / 15 - q / r) / r;
  q = poly(ei, 6, r, &d) / 5;
  E[2] = q / (r * r), dE[2] = (d / 5 - 2 * q / r) / (r * r);
}

/* The half pair k <- i: adds D_ki to *fT and E_ki to *fA; with J (2K x 2K, row-major, rows
 * dT_k/dt then dA_k/dt, columns T then A) the derivatives with respect to T_k, T_i, A_k, A_i
 * to the rows of k. */
static void half(double *J, int K, int k, int i, double mk, double mi, double ak, double ai,
                 double w, double beta, double Ak, double Ai, double *fT, double *fA) {
  double s2 = ak + ai, s = sqrt(s2), r = ak / s2, P[3], E[3], dP[3], dE[3];
  dg_sonine_coefficients(beta, r, P, E, dP, dE);
  double cD = mk / 3 * w * beta * s2 * s, cE = w * beta * s;
  double Pt = P[0] + Ak * P[1] + Ai * P[2], dPt = dP[0] + Ak * dP[1] + Ai * dP[2];
  double Et = E[0] + Ak * E[1] + Ai * E[2], dEt = dE[0] + Ak * dE[1] + Ai * dE[2];
  *fT += cD * Pt;
  *fA += cE * Et;
  if (!J) return;
  size_t n2 = 2 * (size_t)K, rT = (size_t)k * n2, rA = (size_t)(K + k) * n2;
  /* d/da through s^n (n/(2 s^2)) and r (dr/da_k = (1 - r)/s^2, dr/da_i = -r/s^2), a = T/m */
  J[rT + k] += cD / s2 * (1.5 * Pt + (1 - r) * dPt) / mk;
  J[rT + i] += cD / s2 * (1.5 * Pt - r * dPt) / mi;
  J[rA + k] += cE / s2 * (0.5 * Et + (1 - r) * dEt) / mk;
  J[rA + i] += cE / s2 * (0.5 * Et - r * dEt) / mi;
  J[rT + K + k] += cD * P[1], J[rA + K + k] += cE * E[1];
  J[rT + K + i] += cD * P[2], J[rA + K + i] += cE * E[2];
}

/* The values alone of a half pair (no derivatives), written out for the vectoriser: the
 * same polynomials as dg_sonine_coefficients, the sums P_0 + A_k P_k + A_i P_i into *P and
 * E_0 + A_k E_k + A_i E_i into *E. */
#define DG_INLINE static inline __attribute__((always_inline))
DG_INLINE void half_sums(double b, double r, double Ak, double Ai, double *P, double *E) {
  double b2 = b * b, b3 = b2 * b, ir = 1 / r;
  double p0 = 4 * b - 8 * r, pk = r * r * (1.5 * b - 4 + r);
  double pi = 1.5 * b + r * (1 - 3 * b + r * (1.5 * b - 2 + r));
  double e0 = (16 * b3 + r * (-64 * b2 + r * (72 * b - 16 * r))) * (ir * ir / 15);
  double ek = (-40 * b + r * (132 * b - 96 * b2 + 30 * b3 +
                              r * (72 * b - 24 * b2 - 88 + r * (24 - 9 * b - 6 * r)))) * (ir / 15);
  double ei = (10 * b3 + r * (-4 * b2 * (5 * b + 2) +
                              r * (b * (10 * b2 + 16 * b - 3) +
                                   r * (-2 * (4 * b2 - 3 * b + 1) + r * (4 - 3 * b - 2 * r))))) *
              (ir * ir / 5);
  *P = p0 + Ak * pk + Ai * pi;
  *E = e0 + Ak * ek + Ai * ei;
}

/* Row k of the pairs (k, i > k) without the Jacobian: both halves of each pair; the sums over
 * i into out[0..1], the halves i <- k into f[i], f[K + i]. */
DG_INLINE void row_body(const struct dg_mixture *mx, double e1, const double *y, double *f,
                        int k, double *out) {
  const int K = mx->K;
  const double *restrict T = y, *restrict A = y + K, *restrict m = mx->m, *restrict n = mx->n,
               *restrict sg = mx->sigma;
  double *restrict fT = f, *restrict fA = f + K, accT = 0, accA = 0;
  const double ak = T[k] / m[k], mk = m[k], Ak = A[k], nk = n[k], sk = sg[k];
#pragma omp simd reduction(+ : accT, accA)
  for (int i = k + 1; i < K; i++) {
    double ai = T[i] / m[i], s2 = ak + ai, s = sqrt(s2), is2 = 1 / s2, sig = 0.5 * (sk + sg[i]);
    double w = SQRT_2PI * sig * sig * s, mu = m[i] / (mk + m[i]), b = e1 * mu, c = e1 - b;
    double P, E, Q, F;
    half_sums(b, ak * is2, Ak, A[i], &P, &E);
    half_sums(c, ai * is2, A[i], Ak, &Q, &F);
    accT += mk / 3 * w * n[i] * b * s2 * P, accA += w * n[i] * b * E;
    fT[i] += m[i] / 3 * w * nk * c * s2 * Q, fA[i] += w * nk * c * F;
  }
  out[0] = accT, out[1] = accA;
}
DG_SIMD_FORMS(row, (const struct dg_mixture *mx, double e1, const double *y, double *f, int k,
                    double *out), (mx, e1, y, f, k, out))

void dg_sonine_rhs(const struct dg_mixture *mx, const struct dg_restitution *r,
                   const double *y, double *f, double *J) {
  int K = mx->K;
  double F[2];
  dg_restitution_constant_F(r, F);
  const double e1 = F[0]; /* 1 + eps */
  const double *T = y, *A = y + K, *m = mx->m, *n = mx->n, *sg = mx->sigma;
  if (J) memset(J, 0, 4 * (size_t)K * K * sizeof *J);
  for (int k = 0; k < K; k++) f[k] = f[K + k] = 0;
  for (int k = 0; k < K; k++) {
    double ak = T[k] / m[k];
    if (!J) { /* the pair with itself, then the vectorised row */
      double w = SQRT_2PI * sg[k] * sg[k] * n[k], out[2];
      half(NULL, K, k, k, m[k], m[k], ak, ak, w, e1 / 2, A[k], A[k], &f[k], &f[K + k]);
      DG_SIMD_CALL(row, (mx, e1, y, f, k, out));
      f[k] += out[0], f[K + k] += out[1];
      continue;
    }
    for (int i = k; i < K; i++) {
      double ai = T[i] / m[i], sig = 0.5 * (sg[k] + sg[i]), w = SQRT_2PI * sig * sig;
      double mu = m[i] / (m[k] + m[i]);
      half(J, K, k, i, m[k], m[i], ak, ai, w * n[i], e1 * mu, A[k], A[i], &f[k],
           &f[K + k]);
      if (i > k)
        half(J, K, i, k, m[i], m[k], ai, ak, w * n[k], e1 * (1 - mu), A[i], A[k],
             &f[i], &f[K + i]);
    }
  }
  size_t n2 = 2 * (size_t)K;
  for (int k = 0; k < K; k++) {
    double g = mx->gamma[k];
    f[k] += 2 * g * (mx->T_g - T[k]);
    f[K + k] -= 4 * g * mx->T_g * A[k] / T[k];
    if (J) {
      J[k * n2 + k] -= 2 * g;
      J[(K + k) * n2 + k] += 4 * g * mx->T_g * A[k] / (T[k] * T[k]);
      J[(K + k) * n2 + K + k] -= 4 * g * mx->T_g / T[k];
    }
  }
}

/* The residual max over the 2K scaled equations; sc[] gets the row scales. */
static double resid(const struct dg_mixture *mx, const double *y, const double *f, double *sc) {
  int K = mx->K;
  double rn = 0;
  for (int k = 0; k < K; k++) {
    sc[k] = 1 / (2 * mx->gamma[k] * mx->T_g), sc[K + k] = y[k] / (4 * mx->gamma[k] * mx->T_g);
    rn = fmax(rn, fmax(fabs(f[k] * sc[k]), fabs(f[K + k] * sc[K + k])));
  }
  return rn;
}

/* Newton's method on (ln T_k, A_k) with residuals dT_k/dt / (2 gamma_k T_g) and
 * (dA_k/dt) T_k / (4 gamma_k T_g), from the Maxwellian T_k in T[] and A_k = 0, a halving
 * line search, the dense 2K x 2K LU of GSL. */
int dg_sonine_steady(const struct dg_mixture *mx, const struct dg_restitution *r,
                     const struct dg_steady_params *p, double *y, int *iterations,
                     double *residual) {
  int K = mx->K, n2 = 2 * K, st = DG_OK, it = 0;
  if (4.0 * 8 * K * K > DG_MAX_JACOBIAN_BYTES)
    return dg_error_set(DG_EINPUT, "the Sonine steady state of K = %d species needs a %.3g GB "
                        "Jacobian (limit %.3g GB); use fewer species", K, 32e-9 * K * K,
                        1e-9 * DG_MAX_JACOBIAN_BYTES);
  double *J = malloc((size_t)n2 * n2 * sizeof *J), *f = malloc(n2 * sizeof *f),
         *yn = malloc(n2 * sizeof *yn), *sc = malloc(n2 * sizeof *sc), rn = 0;
  gsl_permutation *perm = gsl_permutation_alloc(n2);
  gsl_vector *dx = gsl_vector_alloc(n2), *rhs = gsl_vector_alloc(n2);
  if (!J || !f || !yn || !sc || !perm || !dx || !rhs) {
    st = dg_error_set(DG_EFAIL, "out of memory for the %d x %d Jacobian", n2, n2);
    goto done;
  }
  double t_start = dg_wall_seconds();
  for (int k = 0; k < K; k++) y[K + k] = 0;
  dg_sonine_rhs(mx, r, y, f, J);
  rn = resid(mx, y, f, sc);
  for (it = 0; it < p->max_iter && rn > p->tol; it++) {
    /* rows scaled by sc, the T columns by T (d/d ln T) */
    for (int a = 0; a < n2; a++) {
      for (int b = 0; b < n2; b++) J[(size_t)a * n2 + b] *= sc[a] * (b < K ? y[b] : 1);
      gsl_vector_set(rhs, a, -f[a] * sc[a]);
    }
    gsl_matrix_view M = gsl_matrix_view_array(J, n2, n2);
    int sign;
    if (gsl_linalg_LU_decomp(&M.matrix, perm, &sign) ||
        gsl_linalg_LU_solve(&M.matrix, perm, rhs, dx)) {
      st = dg_error_set(DG_EFAIL, "Sonine Newton: singular Jacobian at iteration %d", it);
      goto done;
    }
    double lambda = 1, r0 = rn;
    for (; lambda > 1e-12; lambda *= 0.5) {
      for (int k = 0; k < K; k++) {
        yn[k] = y[k] * exp(lambda * gsl_vector_get(dx, k));
        yn[K + k] = y[K + k] + lambda * gsl_vector_get(dx, K + k);
      }
      dg_sonine_rhs(mx, r, yn, f, NULL);
      rn = resid(mx, yn, f, sc);
      if (rn < r0 || rn <= p->tol) break;
    }
    if (!(rn < r0) && rn > p->tol) {
      st = dg_error_set(DG_EFAIL, "Sonine Newton: line search failed at iteration %d "
                        "(residual %g)", it, r0);
      goto done;
    }
    memcpy(y, yn, n2 * sizeof *y);
    if (p->progress) p->progress(p->progress_user, it + 1, rn, dg_wall_seconds() - t_start);
    if (rn > p->tol) dg_sonine_rhs(mx, r, y, f, J);
  }
  if (rn > p->tol)
    st = dg_error_set(DG_EFAIL, "Sonine Newton: residual %g above steady.tol %g after %d "
                      "iterations", rn, p->tol, it);
done:
  *iterations = it, *residual = rn;
  free(J), free(f), free(yn), free(sc);
  if (perm) gsl_permutation_free(perm);
  if (dx) gsl_vector_free(dx);
  if (rhs) gsl_vector_free(rhs);
  return st;
}
