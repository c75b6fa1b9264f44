/* bench_dsmc.c: DSMC throughput (accepted collisions and candidates per second, bytes per
 * grain) for the paper's k^-3 mixture (scenes/dsmc-fig1.ini) at N1 = 1e5 .. 1e8 on 1 and 2
 * threads, exact thermostat. Each case first runs to t = warm (the bounds settle), then the
 * timed part runs a fixed number of collision times (rows run = engine). Then whole default
 * runs of the command's driver (dg_dsmc_run: set-up, engine, sampling, statistics) at
 * N1 = 1e7, t_end = 1 and 5, 2 threads (rows run = end_to_end), whose collisions_per_s is the
 * whole run's rate and engine_collisions_per_s that of its collision phase, side by side.
 * Writes bench/dsmc.tsv (or argv[1]).
 *   bench_dsmc [OUT.tsv] [N1 ...]      env DG_BENCH_THREADS: only that thread count */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>

#include "dustgas.h"
#include "dsmc_run.h"

/* CPU seconds of the process (all threads): on a shared machine, a measure of the work
 * that time slicing does not inflate. */
static double cpu(void) {
  struct rusage ru;
  getrusage(RUSAGE_SELF, &ru);
  return ru.ru_utime.tv_sec + ru.ru_stime.tv_sec + 1e-6 * (ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
}

int main(int argc, char **argv) {
  const char *out = argc > 1 ? argv[1] : "bench/dsmc.tsv";
  double sizes[8] = {1e5, 1e6, 1e7, 1e8};
  int nsize = 4;
  if (argc > 2) {
    nsize = 0;
    for (int i = 2; i < argc && nsize < 8; i++) sizes[nsize++] = atof(argv[i]);
  }
  const char *thr = getenv("DG_BENCH_THREADS");
  FILE *f = fopen(out, "w");
  if (!f) {
    perror(out);
    return 1;
  }
  fprintf(f, "# program = bench_dsmc\n# version = %s\n# scene = scenes/dsmc-fig1.ini\n"
             "# thermostat = exact\n# machine_cores = 2 (shared)\n",
          dg_version);
  fprintf(f, "N1\tN\tK\tthreads\tcollisions\tcandidates\twall_s\tcollisions_per_s\t"
             "candidates_per_s\tacceptance\tbytes_per_grain\tsubsystems\tovershoot_fraction\tcpu_s\t"
             "candidates_per_cpu_s\tload_avg\trun\tt_end\tsetup_s\tengine_s\tsample_s\t"
             "engine_collisions_per_s\tsample_fraction\n");
  for (int si = 0; si < nsize; si++) {
    for (int threads = 1; threads <= 2; threads++) {
      if (thr && atoi(thr) != threads) continue;
      struct dg_scene s;
      char n1[64], th[64];
      snprintf(n1, sizeof n1, "dsmc.N1=%g", sizes[si]);
      snprintf(th, sizeof th, "dsmc.threads=%d", threads);
      char *ov[] = {n1, th, "dsmc.t_end=100"};
      if (dg_scene_load(&s, "scenes/dsmc-fig1.ini", 3, ov)) {
        fprintf(stderr, "%s\n", dg_error_message());
        return 1;
      }
      struct dg_mixture mx;
      struct dg_restitution r;
      struct dg_dsmc *d;
      struct dg_dsmc_opts o = {0};
      if (dg_mixture_create(&mx, &s.mixture, &s.gas) ||
          dg_restitution_create(&r, &s.collisions) || dg_dsmc_new(&d, &mx, &r, &s.dsmc, &o)) {
        fprintf(stderr, "%s\n", dg_error_message());
        return 1;
      }
      /* warm-up to t = 0.05, then time a run of about 2 collisions per grain (at least) */
      dg_dsmc_advance(d, 0.05, NULL);
      struct dg_dsmc_stats s0 = d->st;
      double t0 = dg_wall_seconds(), tsim = d->t, c0 = cpu();
      double target = sizes[si] >= 1e8 ? 0.15 : 0.5;
      dg_dsmc_advance(d, tsim + target, NULL);
      double w = dg_wall_seconds() - t0, cs = cpu() - c0, load = 0;
      FILE *la = fopen("/proc/loadavg", "r");
      if (la) {
        if (fscanf(la, "%lf", &load) != 1) load = 0;
        fclose(la);
      }
      double coll = (double)(d->st.collisions - s0.collisions);
      double cand = (double)(d->st.candidates - s0.candidates);
      fprintf(f, "%g\t%llu\t%d\t%d\t%.0f\t%.0f\t%.3f\t%.4g\t%.4g\t%.4f\t%.2f\t%d\t%.2e\t%.3f\t%.4g\t%.2f"
                 "\tengine\t%g\tnan\t%.3f\t0\t%.4g\t0\n",
              sizes[si], (unsigned long long)d->N, d->K, d->threads, coll, cand, w, coll / w,
              cand / w, coll / cand, dg_dsmc_bytes(d) / d->N,
              d->P, (double)(d->st.overshoots - s0.overshoots) / cand, cs, cand / cs, load,
              target, w, coll / w);
      fflush(f);
      fprintf(stderr, "N1 %g threads %d: %.3g collisions/s, %.3g candidates/s, %.3g per cpu s\n",
              sizes[si], d->threads, coll / w, cand / w, cand / cs);
      dg_dsmc_free(d);
      dg_restitution_free(&r);
      dg_mixture_free(&mx);
    }
  }
  for (int te = 1; te <= 5; te += 4) {
    struct dg_scene s;
    char t_end[64];
    snprintf(t_end, sizeof t_end, "dsmc.t_end=%d", te);
    char *ov[] = {"dsmc.N1=1e7", "dsmc.threads=2", t_end, "dsmc.transient=0"};
    if (dg_scene_load(&s, "scenes/dsmc-fig1.ini", 4, ov)) {
      fprintf(stderr, "%s\n", dg_error_message());
      return 1;
    }
    struct dg_dsmc_run_opts o = {0};
    struct dg_dsmc_result res;
    double c0 = cpu();
    if (dg_dsmc_run(&s, &o, &res)) {
      fprintf(stderr, "%s\n", dg_error_message());
      return 1;
    }
    const struct dg_dsmc *d = res.d;
    double cs = cpu() - c0, w = res.wall_s, load = 0;
    FILE *la = fopen("/proc/loadavg", "r");
    if (la) {
      if (fscanf(la, "%lf", &load) != 1) load = 0;
      fclose(la);
    }
    double coll = (double)d->st.collisions, cand = (double)d->st.candidates;
    fprintf(f, "%g\t%llu\t%d\t%d\t%.0f\t%.0f\t%.3f\t%.4g\t%.4g\t%.4f\t%.2f\t%d\t%.2e\t%.3f\t%.4g\t%.2f"
               "\tend_to_end\t%d\t%.3f\t%.3f\t%.3f\t%.4g\t%.4f\n",
            1e7, (unsigned long long)d->N, d->K, d->threads, coll, cand, w, coll / w, cand / w,
            coll / cand, dg_dsmc_bytes(d) / d->N, d->P, (double)d->st.overshoots / cand, cs,
            cand / cs, load, te, res.setup_s, res.engine_s, res.sample_s, coll / res.engine_s,
            res.sample_s / w);
    fflush(f);
    fprintf(stderr, "N1 1e7 t_end %d end to end: %.3g collisions/s (engine %.3g), %d samples, "
                    "sampling %.1f %% of %.3g s\n",
            te, coll / w, coll / res.engine_s, res.ns, 100 * res.sample_s / w, w);
    dg_dsmc_result_free(&res);
  }
  fclose(f);
  return 0;
}
