/* dsmc.h: Direct Simulation Monte Carlo of a spatially homogeneous size-polydisperse granular
 * mixture in a molecular gas (paper Sec. III), with three gas thermostats.
 *
 * The process simulated. N = sum_k N_k grains in a volume V = N1/n1, N_k = floor(N1 n_k/n1).
 * A pair (a in species i, b in species k) collides at rate pi sigma_ik^2 |g| / V,
 * g = v_a - v_b, sigma_ik = (sigma_i + sigma_k)/2, with a collision direction e distributed as
 * |g.e| on the unit sphere (the Boltzmann collision integral, Eq. II; docs/corrections.md §13), and the
 * velocities change by Eq. v1v2. Between collisions every grain feels the gas: the
 * Ornstein-Uhlenbeck process dv = -gamma_k v dt + sqrt(2 gamma_k T_g/m_k) dW (Eq. eq:Lang with
 * the noise of docs/corrections.md §6), either exactly (thermostat exact) or in steps of Delta t = the
 * time of N h collisions (paper: Eq. vthch as printed; gaussian: three normals).
 *
 * How it is sampled (docs/dsmc.md has the full argument).
 *  - Speed classes. The grains of a species are kept sorted into DG_DSMC_LEVELS speed
 *    classes with bounds U_0 < U_1 < ... (multiples of the species' thermal speed, the top
 *    one above its fastest grain); class c holds the grains with |v| + mu <= U_c, mu a
 *    margin for the thermostat's drift between two touches of a grain. A grain's class is
 *    implied by its position, so this costs no memory. A pair (a, b) is proposed at the rate
 *    pi sigma_ik^2 (U_a + U_b) / V (thinning, "uniformisation") and accepted with probability
 *    |g| / (U_a + U_b); an accepted one draws e from the kernel |g.e| directly. The proposal
 *    is a sum of products: carrier a with weight U_a (written U_a = sum over the classes
 *    c <= class(a) of U_c - U_{c-1}, so a level is a contiguous suffix of the species'
 *    grains), partner b uniform. The paper's variant (e uniform, acceptance |g.e| / (U_a +
 *    U_b), twice the candidates) is kernel = DG_KERNEL_PAPER. A grain faster than the top
 *    bound raises it (counted); a candidate whose acceptance ratio exceeds 1 is counted
 *    (overshoots: the only approximation, and the run reports how often).
 *  - Two passes a draw of candidates: a vectorised stage pass computes each candidate's
 *    outcome from the state at the start of the draw, a commit pass applies them in order
 *    and stages again alone a candidate whose grains an earlier one wrote (dsmc_stage.c),
 *    so the result is that of one candidate at a time, bit for bit.
 *  - Sub-systems. The grains of every species are split into P sub-systems of volume V/P
 *    (P a power of two set by N alone: 1 below 2^18 grains, up to 1024). Between two epochs
 *    the sub-systems run independently, one thread each at a time; at every epoch boundary
 *    (about two collisions per grain) pairs of sub-systems exchange a random half of their
 *    grains (a hypercube pattern), so that they form one well-mixed system. Results depend
 *    on the seed and P, never on the thread count.
 *
 * Storage: 16 bytes a grain (float velocity, uint32 time stamp), grains sorted by species,
 * sub-system and class. */
#ifndef DG_DSMC_H
#define DG_DSMC_H
#include <signal.h>
#include <stdint.h>

#include "mixture.h"
#include "rng.h"

#define DG_DSMC_LEVELS 4   /* speed classes per species (dsmc_epoch.c: why 4) */

/* One grain: velocity and, for the exact thermostat, the time it was last brought up to
 * date, in ticks of dg_dsmc.tick since dg_dsmc.t_base. */
struct dg_grain {
  float v[3];
  uint32_t tick;
};

enum dg_dsmc_kernel { DG_KERNEL_SAMPLED, DG_KERNEL_PAPER };

/* Switches the tests need beyond the scene (defaults: all zero). */
struct dg_dsmc_opts {
  int no_collisions;  /* 1: thermostat only */
  int no_gas;         /* 1: no thermostat (homogeneous cooling) */
  int kernel;         /* DG_KERNEL_SAMPLED (default) or DG_KERNEL_PAPER */
  int pair_counts;    /* 1: count collisions by species pair (K^2 counters a thread) */
  int subsystems;     /* sub-systems P, a power of two (0: from N, as above) */
  int unstaged;       /* 1: stage each candidate alone, just before its commit, and draw
                         no pairs ahead (the reference the vectorised stage pass and the
                         draws ahead must equal) */
};

/* Counters of a run (cumulative, restored by a restart). */
struct dg_dsmc_stats {
  uint64_t candidates;   /* candidate pairs drawn */
  uint64_t collisions;   /* accepted collisions */
  uint64_t nulls;        /* candidates on an empty slot of a table (rejected at once) */
  uint64_t raises;       /* grains found faster than their species' top bound (raised) */
  uint64_t overshoots;   /* candidates whose acceptance ratio exceeded 1 (a biased step) */
  uint64_t steps;        /* paper/gaussian thermostat steps (all sub-systems) */
  uint64_t rebuilds;     /* pair-table rebuilds (epoch starts, raised bounds, outgrown levels) */
  uint64_t exchanges;    /* exchanges between sub-systems (epoch starts with P > 1) */
};

struct dg_alias_entry {  /* one entry of an alias table */
  uint32_t thresh;       /* keep this entry when the second word is below thresh */
  uint32_t self, alias;  /* codes */
};

/* One sub-system: its clock and counters (the arrays are in struct dg_dsmc). */
struct dg_dsmc_sub {
  double t0;             /* time of candidate n0; candidate m comes at t0 + (m - n0) / R */
  uint64_t n0, n;        /* that anchor, and the candidates drawn so far */
  double R;              /* candidate rate */
  double t_step;         /* paper/gaussian: time of the last thermostat step */
  uint64_t coll_since_step; /* collisions since */
  uint64_t steps;        /* thermostat steps done (the step number of the random numbers) */
  uint64_t N;            /* grains */
  struct dg_dsmc_stats st;
};

struct dg_dsmc_thread;   /* per-thread work space (dsmc_priv.h) */

struct dg_dsmc {
  /* the system */
  int K;                 /* species 0..K-1 (k = j + 1); trailing species with N_k = 0 cut */
  uint64_t N;            /* grains */
  uint64_t *off, *cnt;   /* species j holds grains off[j] .. off[j] + cnt[j] - 1 */
  double *m, *sigma, *gamma; /* mass, diameter, drag rate */
  float *gtick, *tgm;    /* gamma tick and T_g/m, float, for the hot loop */
  double T_g, V;         /* gas temperature, volume N1/n1 */
  int thermostat;        /* DG_THERMO_* */
  double h;              /* paper/gaussian: step = time of N h collisions */
  const struct dg_restitution *r; /* eps of a collision: r->epsilon, or r->eps when r->varies */
  float *sqrt_akappa;    /* viscoelastic: sqrt(A kappa_ki^(2/5)), K x K */
  struct dg_dsmc_opts opt;
  unsigned long seed;
  struct dg_rng rng;     /* the streams of the seed */
  int threads;
  struct dg_grain *g;    /* the grains */

  /* sub-systems: P of them, species j of sub-system p at [lo, hi) = plo/phi[p K + j], its
   * class c from pb[(p K + j) L + c] (pb[.. 0] = lo) to the next class's start (or hi) */
  int P;
  struct dg_dsmc_sub *sub;
  uint32_t *plo, *phi;
  uint32_t *pb, *pcap;   /* class starts; slots of each level (suffix) in the table */
  float *pU;             /* class bounds */
  float *pT;             /* (U_l - mu)^2 of each bound: the class test on |v|^2 */
  float *mu;             /* thermostat margin of each species */
  struct dg_alias_entry *ptop; /* per sub-system: K L entries (species, level) */
  struct dg_alias_entry *partner; /* K x K: partner species given the carrier's */
  uint32_t *capP;        /* partner slots of species k: the most grains of k in a sub-system */
  double *S;             /* sum_k c pi sigma_ik^2 capP_k / (V/P), c = 2 for the paper kernel */

  /* time */
  double t;              /* simulated time */
  double t_base, tick;   /* grain time stamps: t = t_base + tick * stamp */
  double inv_tick;       /* 1 / tick */
  uint64_t nsync;        /* full synchronisations done (exact thermostat) */
  double t_epoch, dt_epoch; /* next epoch boundary, epoch length */

  struct dg_dsmc_stats st; /* sum over the sub-systems (after dg_dsmc_advance) */
  uint64_t *coll_species;/* collisions each species took part in (a grain's count) */
  uint64_t *coll_pairs;  /* K x K, i <= k, when opt.pair_counts */
  struct dg_dsmc_thread *thr;
  uint64_t nchunk;       /* fixed chunks of the passes over all grains */
  int *ch_sp;            /* chunk species */
  uint64_t *ch_lo;       /* chunk first grain */
  double *ch_f;          /* per chunk: sum v^2, sum v^4, largest speed */

  /* sticking counts (dg_dsmc_stick_counts; NULL without), last: dg_dsmc_bytes counts them
   * only when used */
  float *stick_g2;       /* K x K: 2 W_ad/m_eff, the (g.e)^2 below which a collision sticks */
  uint64_t *stick;       /* 2 K x K: [i K + k] collisions of carrier i with partner k, then
                            [K^2 + i K + k] those of them with m_eff (g.e)^2/2 < W_ad */
};

/* Allocate and build the system (*d): species from `mx`, restitution `r` (kept by pointer: it
 * must outlive the run; its akappa gives the viscoelastic pair constants), [dsmc] parameters
 * `p`, switches `o` (NULL: defaults), and draw the initial Maxwellian at p->T0 (mean velocity
 * of each species removed and its temperature set to T0 exactly, for N_k >= 2). Returns DG_OK
 * or DG_EINPUT / DG_EFAIL with the message set; on success free with dg_dsmc_free. */
int dg_dsmc_new(struct dg_dsmc **d, const struct dg_mixture *mx, const struct dg_restitution *r,
                const struct dg_dsmc_params *p, const struct dg_dsmc_opts *o);
void dg_dsmc_free(struct dg_dsmc *d);
/* The grains of a species of number density n_k when species 1, of density n_1, has N1:
 * N_k = floor(N1 n_k / n_1) (dsmc.N1). */
double dg_dsmc_grains(double N1, double n_k, double n_1);

/* Count, from now on, each species pair's collisions and those whose normal impact energy
 * m_eff (g.e)^2/2 is below W[i K + k], the adhesion work of the pair in the energy unit
 * (Eq. Wad), into d->stick (the measured sticking fraction; docs/dsmc.md, Disk scenes).
 * Call it before the first dg_dsmc_advance (and before reading a checkpoint, which holds
 * the counts). DG_EFAIL without memory. */
int dg_dsmc_stick_counts(struct dg_dsmc *d, const double *W);

/* Run until simulated time t_end: every sub-system runs its candidates up to t_end, then
 * d->t = t_end. Work goes in slices of an eighth of an epoch; stops early, at the end of a
 * slice, when *stop becomes nonzero (stop may be NULL); returns DG_OK either way (check
 * d->t). */
int dg_dsmc_advance(struct dg_dsmc *d, double t_end, volatile sig_atomic_t *stop);

/* Per-species moments at the current time: T[j] = m <v^2>/3 and the Sonine coefficient
 * a2[j] = (3/5) <v^4>/<v^2>^2 - 1 (either may be NULL). For the exact thermostat a grain last
 * updated at t0 < t contributes the conditional expectations E[v^2(t)], E[v^4(t)] given
 * v(t0), which are unbiased and need no random numbers (docs/dsmc.md has the formulas).
 * The system is left as it is (grains, clock); the per-chunk sums go to the scratch d->ch_f.
 * Deterministic: the sums run over fixed chunks, whatever the thread count. */
void dg_dsmc_measure(struct dg_dsmc *d, double *T, double *a2);

/* Bring every grain to the current time (exact thermostat) and restart the time stamps. */
void dg_dsmc_sync(struct dg_dsmc *d);


/* The pair tables and candidate rates from the stored slots and bounds (after a restart). */
int dg_dsmc_rebuild(struct dg_dsmc *d);

/* Memory held, and bytes per grain of it (grain store + everything else divided by N). */
double dg_dsmc_bytes(const struct dg_dsmc *d);

/* The collision rule, Eq. v1v2, for unit vector e: v_a -= (m_b/(m_a+m_b))(1+eps)(g.e)e,
 * v_b += (m_a/(m_a+m_b))(1+eps)(g.e)e with g = v_a - v_b. */
void dg_dsmc_collide(float va[3], float vb[3], double ma, double mb, const float e[3],
                     double eps);

/* Checkpoint: the whole state (grains, sub-systems, counters, time, bounds), the keys of
 * scene `s` that decide the trajectory and its sample grid ([mixture], [collisions], [gas],
 * [dsmc] but threads and transient; disk scenes also [disk], [material]) and `nextra` doubles of the caller's (its accumulated
 * samples), with a crc32, written atomically. Reading checks the checksum, that the file was
 * written for the same system (K, N, seed, thermostat, species counts) and scene (naming the
 * keys that differ), and every field (clock, sub-systems, classes, finite speeds below
 * sqrt(3e6 max(T0, T_g)/m_k), time stamps), all before the state is used, and returns the
 * caller's doubles (at most 2 + 2 samples K + 2 K^2 of them) in a malloc'd array. */
int dg_dsmc_checkpoint_write(const struct dg_dsmc *d, const struct dg_scene *s, const char *path,
                             const double *extra, uint64_t nextra);
int dg_dsmc_checkpoint_read(struct dg_dsmc *d, const struct dg_scene *s, const char *path,
                            double **extra, uint64_t *nextra);
#endif
