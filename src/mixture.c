/* mixture.c: the species of a scene in reduced units. For the k-mer distributions (power,
 * flat, list) species k = 1..K has mass m_k = k m1, diameter sigma_k = sigma1 k^(1/3)
 * (uniform spheres of one material) and number density n_k from the size distribution. The
 * gas drag is gamma_k = gamma_0k sqrt(T_g) with gamma_0k = gamma_01 (sigma_k/sigma1)^2 m1/m_k
 * (Sec. II, after Eq. sys), where gamma_01 = gamma01 T_g^p (p = gas.gamma01_Tg_power).
 * Size bins in SI (size_power, size_list) are built by disk.c on dg_mixture_alloc. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "mixture.h"

int dg_list_rows(const char *path, const char *where, const char *fields,
                 int (*row)(void *user, double a, double b, int line), void *user) {
  FILE *f = dg_text_open(path, "list file");
  if (!f) {
    char why[2 * DG_PATH_MAX + 64];
    snprintf(why, sizeof why, "%s", dg_error_message());
    return dg_error_set(DG_EINPUT, "%s: %s", where, why);
  }
  char *line = NULL;
  size_t lcap = 0;
  int lineno = 0, st = DG_OK, eof = 0;
  while (!(st = dg_text_line(f, path, ++lineno, &line, &lcap, &eof)) && !eof) {
    char *p = line + strspn(line, " \t");
    if (*p == '#' || !*p) continue;
    /* two fields, in the number grammar of scenes */
    char *q = p + strcspn(p, " \t"), why[256];
    double a, b;
    if (!*q) {
      st = dg_error_set(DG_EINPUT, "%s:%d: mixture.list: expected two fields '%s'", path,
                        lineno, fields);
      break;
    }
    *q++ = 0;
    int bad = dg_number_parse(p, &a, why, sizeof why) ? 1
              : dg_number_parse(q, &b, why, sizeof why) ? 2 : 0;
    if (bad) { /* name the field: "k n_k" -> k or n_k */
      size_t n1 = strcspn(fields, " ");
      st = dg_error_set(DG_EINPUT, "%s:%d: mixture.list: %.*s must be a decimal number: %s",
                        path, lineno, bad == 1 ? (int)n1 : (int)strlen(fields + n1 + 1),
                        bad == 1 ? fields : fields + n1 + 1, why);
      break;
    }
    if ((st = row(user, a, b, lineno))) break;
  }
  free(line);
  fclose(f);
  return st;
}

/* The k-mer list file: "k n_k" rows; k a positive integer, n_k a number >= 0 (docs/input.md).
 * p->list_path is mixture.list resolved by the scene (relative to the scene's folder unless
 * absolute). */
struct kmer_list { const char *path; int K, cap; double *n; int *at; /* line of each k, 0 */ };

static int kmer_row(void *user, double k, double v, int lineno) {
  struct kmer_list *l = user;
  if (k < 1 || k > DG_MAX_SPECIES || k != floor(k))
    return dg_error_set(DG_EINPUT, "%s:%d: mixture.list: k must be an integer in 1..%d",
                        l->path, lineno, DG_MAX_SPECIES);
  if (v < 0)
    return dg_error_set(DG_EINPUT, "%s:%d: mixture.list: n_k must be a decimal number >= 0",
                        l->path, lineno);
  int ki = (int)k;
  if (ki > l->cap) {
    int nc = ki > 2 * l->cap ? ki : 2 * l->cap;
    double *nn = realloc(l->n, nc * sizeof *l->n);
    if (nn) l->n = nn;
    int *na = nn ? realloc(l->at, nc * sizeof *l->at) : NULL;
    if (!na) return dg_error_set(DG_EFAIL, "out of memory reading %s", l->path);
    memset(nn + l->cap, 0, (nc - l->cap) * sizeof *l->n);
    memset(na + l->cap, 0, (nc - l->cap) * sizeof *l->at);
    l->at = na, l->cap = nc;
  }
  if (l->at[ki - 1])
    return dg_error_set(DG_EINPUT, "%s:%d: mixture.list: species %d given twice (first at "
                        "line %d)", l->path, lineno, ki, l->at[ki - 1]);
  l->n[ki - 1] = v;
  l->at[ki - 1] = lineno;
  if (ki > l->K) l->K = ki;
  return DG_OK;
}

static int read_list(struct dg_mixture *mx, const struct dg_mixture_params *p) {
  struct kmer_list l = {p->list_path, 0, 0, NULL, NULL};
  int st = dg_list_rows(p->list_path, p->list_where, "k n_k", kmer_row, &l);
  free(l.at);
  if (!st && l.K == 0)
    st = dg_error_set(DG_EINPUT, "%s: mixture.list: no species in the file", l.path);
  if (!st && l.n[0] <= 0)
    st = dg_error_set(DG_EINPUT, "%s: mixture.list: the monomers (k = 1) need n_1 > 0", l.path);
  if (st) {
    free(l.n);
    return st;
  }
  mx->K = l.K;
  mx->n = l.n;
  return DG_OK;
}

static int alloc_rest(struct dg_mixture *mx) {
  size_t K = (size_t)mx->K;
  double **a[] = {&mx->m, &mx->sigma, &mx->gamma, &mx->x, &mx->c, &mx->p};
  for (size_t j = 0; j < sizeof a / sizeof *a; j++)
    if (!(*a[j] = malloc(K * sizeof(double)))) {
      dg_mixture_free(mx);
      return dg_error_set(DG_EFAIL, "out of memory for %d species", mx->K);
    }
  return DG_OK;
}

int dg_mixture_alloc(struct dg_mixture *mx, int K) {
  memset(mx, 0, sizeof *mx);
  mx->K = K;
  if (!(mx->n = malloc((size_t)K * sizeof *mx->n)))
    return dg_error_set(DG_EFAIL, "out of memory for %d species", K);
  return alloc_rest(mx);
}

void dg_mixture_kmer_shape(struct dg_mixture *mx) {
  for (int j = 0; j < mx->K; j++) {
    double k = j + 1.0, c = cbrt(k);
    mx->x[j] = k, mx->c[j] = c, mx->p[j] = pow(c, 10);
  }
}

int dg_mixture_create(struct dg_mixture *mx, const struct dg_mixture_params *p,
                      const struct dg_gas_params *g) {
  memset(mx, 0, sizeof *mx);
  int st;
  if (p->distribution >= DG_DIST_SIZE_POWER) /* size_power, size_list, mass_grid */
    return dg_error_set(DG_EFAIL, "internal: size bins are built by dg_disk_mixture");
  if (p->distribution == DG_DIST_LIST) {
    if ((st = read_list(mx, p))) return st;
    if ((st = alloc_rest(mx))) return st;
  } else {
    if ((st = dg_mixture_alloc(mx, p->kmax))) return st;
    for (int j = 0; j < mx->K; j++)
      mx->n[j] = p->distribution == DG_DIST_FLAT ? p->n1 : p->n1 * pow(j + 1.0, -p->theta);
  }
  dg_mixture_kmer_shape(mx);
  mx->T_g = g->T_g;
  double gamma01 = g->gamma01 * pow(g->T_g, g->gamma01_Tg_power);
  for (int j = 0; j < mx->K; j++) {
    double k = mx->x[j], c = mx->c[j];
    mx->m[j] = k * p->m1;
    mx->sigma[j] = p->sigma1 * c;
    mx->gamma[j] = gamma01 * c * c / k * sqrt(g->T_g); /* gamma_0k sqrt(T_g) */
  }
  return DG_OK;
}

void dg_mixture_free(struct dg_mixture *mx) {
  free(mx->n), free(mx->m), free(mx->sigma), free(mx->gamma);
  free(mx->x), free(mx->c), free(mx->p);
  memset(mx, 0, sizeof *mx);
}
