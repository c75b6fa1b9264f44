/* dsmc_run.h: a whole DSMC run of a scene (dsmc_run.c): build the system, advance it over
 * the sample grid, sample T_k and a2_k, checkpoint, and summarise: steady means over the
 * samples after dsmc.transient with error bars from the correlated series (stats.h), the
 * effective number of independent samples, reliability flags, and the theory's steady
 * state for the same species (Eq. Tsteady). The engine (dsmc_engine.c) parses, calls this and
 * prints; the tests call it directly. */
#ifndef DG_DSMC_RUN_H
#define DG_DSMC_RUN_H
#include <signal.h>

#include "disk.h"
#include "dsmc.h"
#include "stats.h"

/* An error bar is flagged when its series is not long enough for stats.h to trust it, or
 * when the averaging window is shorter than DG_DSMC_RELAX_WINDOWS relaxation times of the
 * species: tau_k = 1/(2 gamma_k), the thermostat's relaxation time of T_k (the slowest
 * single-species time scale; a window that short may not have seen the series' slowest
 * mode, which no estimate from the data itself can detect). */
#define DG_DSMC_RELAX_WINDOWS 20.0
/* Default sample spacing: a tenth of the fastest relaxation time min_k 1/(2 gamma_k), so
 * that the estimator of stats.h resolves the correlation of every species. */
#define DG_DSMC_SAMPLES_PER_TAU 10.0

struct dg_dsmc_run_opts {
  const char *checkpoint;      /* resume from it if it exists, write it; NULL: none */
  double checkpoint_every;     /* wall seconds between checkpoints */
  volatile sig_atomic_t *stop; /* the run stops (checkpointed) when *stop becomes nonzero */
  /* called about every half second of wall time when not NULL, with progress_user */
  void (*progress)(void *user, const struct dg_dsmc *d, double t_end, double elapsed_s);
  void *progress_user;
  const struct dg_dsmc_opts *engine; /* NULL: defaults, pair counts from output.pair_counts */
};

struct dg_dsmc_row {           /* one species (index j = k - 1) */
  struct dg_series_stats T, a2;
  double tau_relax;            /* 1/(2 gamma_k) */
  double T_theory, rel_dev;    /* Eq. Tsteady for the DSMC's species and densities (NaN: none) */
  int flag;                    /* 1: T_k_err or a2_err is not reliable */
};

/* Disk scenes (disk.h): the bins, and what the run made of them. Grains are equal-weight:
 * dsmc.N1 is the number of grains of bin 1, bin k gets N_k = floor(N1 n_k/n_1), and only the
 * bins with N_k >= dsmc.min_grains are simulated (any pattern; the others are named). */
struct dg_dsmc_disk {
  struct dg_disk bins;         /* all the scene's bins in SI, and the unit scales */
  struct dg_scene rs;          /* the scene in reduced units (dg_disk_scene) */
  int dropped;                 /* bins left out */
  char dropped_list[512];      /* their numbers as ranges, "17-48" or "1,30-31" ("" none) */
  double *W;                   /* K x K (kept bins): W_ad/(k_B T_g) of each pair (sticking.h) */
  uint64_t *stick0;            /* the engine's sticking counts at the first averaged sample */
  /* over the averaging window, per pair of kept bins (K x K, symmetric; summarise()): */
  double *coll;                /* collisions of the pair */
  double *f_dsmc;              /* the fraction of them with m_eff g_n^2/2 < W_ad */
  double *f_theory;            /* 1 - exp(-W_ad/T_eff) at the measured T_k (sticking.h) */
  int compared;                /* pairs with >= DG_DSMC_STICK_MIN collisions */
  double dev_abs, dev_z;       /* largest |f_dsmc - f_theory| of those, and largest
                                  |f_dsmc - f_theory| / sqrt(f (1 - f)/n) (binomial) */
  int abs_k, abs_i, z_k, z_i;  /* where (bin numbers) */
};
/* Pairs with fewer collisions in the window are not compared (f_stick_dsmc is still written). */
#define DG_DSMC_STICK_MIN 1000

struct dg_dsmc_result {
  struct dg_dsmc *d;           /* the system at the end (owned) */
  struct dg_mixture mx;        /* the species simulated (disk scenes: the bins kept) */
  struct dg_restitution r;
  int have_mx, have_r;
  const struct dg_scene *s;    /* the scene the engine read: the caller's, or disk->rs */
  struct dg_dsmc_disk *disk;   /* disk scenes (else NULL) */
  int *bin;                    /* species j is bin (or k-mer) bin[j], 1-based */
  int ns, K;                   /* sample times, species */
  double dt_sample;            /* t_end / (ns - 1) */
  double *T, *a2;              /* samples [ns][K] (the first `sampled` filled) */
  int sampled;                 /* samples taken (ns unless interrupted) */
  int first, n;                /* samples averaged: first .. first + n - 1 */
  int next;                    /* next substep (checkpoint state) */
  struct dg_dsmc_row *row;     /* K */
  double window;               /* time spanned by the averaged samples, n dt_sample */
  double tau_slow;             /* largest tau_relax of the selected species */
  int flagged, selected;       /* selected species with a flag, selected species */
  int theory_ok;
  double devmax;               /* largest |T_k_rel_dev|, k = 1..10, and where */
  int kdev;
  double setup_s, engine_s, sample_s, wall_s; /* wall_s: the whole run, restarts included */
  uint64_t collisions0;        /* collisions at the start of this process's part */
  int resumed, interrupted;
  double t_resumed;            /* simulated time of the checkpoint resumed from */
};

/* Run the scene's DSMC. Returns DG_OK (also when stopped: res->interrupted, the checkpoint
 * written) or an error with the message set; free res with dg_dsmc_result_free either way. */
int dg_dsmc_run(const struct dg_scene *s, const struct dg_dsmc_run_opts *o,
                struct dg_dsmc_result *res);
void dg_dsmc_result_free(struct dg_dsmc_result *res);
#endif
