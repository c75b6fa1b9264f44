/* mixture.h: the species of a mixture (mixture.c). Part of the library whose umbrella is
 * dustgas.h. */
#ifndef DG_MIXTURE_H
#define DG_MIXTURE_H
#include "scene.h"

/* Species arrays, index 0..K-1 for k = 1..K. For k-mers m[j] = k m1 with k = j+1; for size
 * bins (disk.h) any masses and diameters, in units of the first bin's. */
struct dg_mixture {
  int K;                 /* number of species */
  double *n;             /* number densities n_k */
  double *m;             /* masses m_k (k-mers: k m1) */
  double *sigma;         /* diameters sigma_k (k-mers: sigma1 k^(1/3)) */
  double *gamma;         /* drag rates gamma_k = gamma_0k sqrt(T_g) */
  /* Shape of species k against species 1, for the pair constant of Eq. kappa: x = m_k/m_1,
   * c = sigma_k/sigma_1, p = x^4/c^2 (k-mers: k, k^(1/3), k^(10/3) = pow(c, 10)). */
  double *x, *c, *p;
  double T_g;            /* gas temperature */
};
/* The species of [mixture] in the gas of [gas] (T_g and the drag; list files are read from
 * p->list_path). */
int dg_mixture_create(struct dg_mixture *mx, const struct dg_mixture_params *p,
                      const struct dg_gas_params *g);
/* K species with every array allocated (n, m, sigma, gamma, x, c, p; contents unset). */
int dg_mixture_alloc(struct dg_mixture *mx, int K);
void dg_mixture_free(struct dg_mixture *mx);
/* The pair constant of Eq. kappa (docs/corrections.md §2): kappa_ki/kappa_11 = G^(1/4) with
 * G = (x_k + x_i)^4 / (4 p_k p_i (c_k + c_i)^2), species indices a = k-1, b = i-1. */
static inline double dg_mixture_pair_G(const struct dg_mixture *mx, int a, int b) {
  double u = (mx->x[a] + mx->x[b]) * (mx->x[a] + mx->x[b]), cs = mx->c[a] + mx->c[b];
  return u * u / (4 * mx->p[a] * mx->p[b] * cs * cs);
}
/* Two-column list files ("a b" rows, '#' comments; docs/input.md; mixture.c): row() for
 * each, whose nonzero status stops the reading. `where` names mixture.list for messages,
 * `fields` the columns ("k n_k"; disk.c reads its size lists with it too). */
int dg_list_rows(const char *path, const char *where, const char *fields,
                 int (*row)(void *user, double a, double b, int line), void *user);
/* x, c, p of k-mers (struct dg_mixture): k, k^(1/3), k^(10/3). */
void dg_mixture_kmer_shape(struct dg_mixture *mx);
#endif
