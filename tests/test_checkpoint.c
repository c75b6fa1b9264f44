/* test_checkpoint.c: DSMC checkpoints (dsmc_io.c) that are corrupt, or of another scene, are
 * refused with DG_EINPUT and a message naming what is wrong, before the state is used: a
 * flipped byte run (the checksum), a truncated file, a state with a bad field written with a
 * valid checksum (huge or non-finite velocities, a sub-system record of 0xff bytes, bad class
 * starts, a bad clock), another epsilon or t_end (the keys named), and, through the command
 * line (bin/dustgas next to this program's folder), sample counters -50, 1e12 and NaN. */
#define _GNU_SOURCE /* memmem */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <zlib.h>

#include "dsmc_sys.h"

#define SCENE "scenes/dsmc-fig1.ini"
#define OVERRIDES "dsmc.N1=2e4", "dsmc.t_end=1", "dsmc.samples=6"

static char ck[64];

/* Read ck into a fresh system of the same scene: the status, the message in msg. */
static int read_back(const char *msg_part, const char *label) {
  struct sys c;
  if (sys_make(&c, NULL, OVERRIDES, NULL)) return 1;
  double *x = NULL;
  uint64_t nx = 0;
  int st = dg_dsmc_checkpoint_read(c.d, &c.s, ck, &x, &nx);
  CHECK(st == DG_EINPUT && strstr(dg_error_message(), msg_part), label, "status %d: %s", st,
        st ? dg_error_message() : "accepted");
  free(x);
  sys_free(&c);
  return st;
}

/* A run to t = 0.5, then `spoil` on its state, then a checkpoint of it. */
static void write_spoiled(void (*spoil)(struct dg_dsmc *d)) {
  struct sys a;
  if (sys_make(&a, NULL, OVERRIDES, NULL)) return;
  dg_dsmc_advance(a.d, 0.5, NULL);
  if (spoil) spoil(a.d);
  double extra[2 + 2 * 6 * 64] = {6, 0};
  size_t n = 2 + 2 * 6 * (size_t)a.d->K;
  if (dg_dsmc_checkpoint_write(a.d, &a.s, ck, extra, n)) {
    printf("FAIL write: %s\n", dg_error_message());
    check_failures++;
  }
  sys_free(&a);
}

static void huge_speeds(struct dg_dsmc *d) {
  for (int i = 0; i < 1000; i++) d->g[i * 7].v[i % 3] = 1e30f;
}
static void nan_speed(struct dg_dsmc *d) { d->g[d->N - 1].v[2] = NAN; }
static void part_ff(struct dg_dsmc *d) { memset(&d->sub[0], 0xff, sizeof d->sub[0]); }
static void class_starts(struct dg_dsmc *d) { d->pb[2] = d->phi[0] + 5; }
static void clock_bad(struct dg_dsmc *d) { d->t_epoch = -1; }
static void slots_bad(struct dg_dsmc *d) { d->pcap[1] = 0xffffffffu; }
static void tick_tiny(struct dg_dsmc *d) { d->tick = 1e-320; } /* a libFuzzer find */
/* libFuzzer finds that ran for minutes: a huge class bound (candidate rate), and a clock far
 * back with a tiny stored rate that the rebuilt rate turns into 1e290 candidates */
static void bound_huge(struct dg_dsmc *d) { d->pU[3] = 1e30f; }
static void clock_back(struct dg_dsmc *d) {
  d->sub[0].t0 = -1e290, d->sub[0].R = 1e-300, d->sub[0].n0 = d->sub[0].n;
}

int main(int argc, char **argv) {
  (void)argc;
  snprintf(ck, sizeof ck, "/tmp/test_checkpoint.%ld", (long)getpid());

  /* a sound checkpoint reads back */
  write_spoiled(NULL);
  {
    struct sys c;
    if (sys_make(&c, NULL, OVERRIDES, NULL)) CHECK_DONE();
    double *x = NULL;
    uint64_t nx = 0;
    int st = dg_dsmc_checkpoint_read(c.d, &c.s, ck, &x, &nx);
    CHECK(st == 0 && c.d->t == 0.5, "a sound checkpoint reads back", "%s t %g",
          st ? dg_error_message() : "ok", c.d->t);
    free(x);
    sys_free(&c);
  }
  /* bytes 272..335 set to 0xff (inside the header, the scene text or the counts) */
  FILE *f = fopen(ck, "r+b");
  unsigned char ff[64];
  memset(ff, 0xff, sizeof ff);
  fseek(f, 272, SEEK_SET);
  fwrite(ff, 1, sizeof ff, f);
  fclose(f);
  read_back("corrupt (checksum", "bytes 272-335 at 0xff: the checksum");
  /* one flipped byte in the grains, far from the header */
  write_spoiled(NULL);
  f = fopen(ck, "r+b");
  fseek(f, -1000, SEEK_END);
  int c0 = fgetc(f);
  fseek(f, -1000, SEEK_END);
  fputc(c0 ^ 1, f);
  fclose(f);
  read_back("corrupt (checksum", "one flipped bit in the grains: the checksum");
  /* truncated */
  write_spoiled(NULL);
  f = fopen(ck, "r+b");
  fseek(f, 0, SEEK_END);
  long size = ftell(f);
  fclose(f);
  if (truncate(ck, size - 9)) perror("truncate");
  read_back("truncated", "a truncated checkpoint");

  /* bad fields with a valid checksum */
  write_spoiled(huge_speeds);
  read_back("m v^2/3 is above", "1000 velocities at 1e30");
  write_spoiled(nan_speed);
  read_back("not finite", "a NaN velocity");
  write_spoiled(part_ff);
  read_back("sub-system 0", "a sub-system record of 0xff bytes");
  write_spoiled(class_starts);
  read_back("speed classes", "class starts outside the species");
  write_spoiled(slots_bad);
  read_back("speed classes", "more slots than grains");
  write_spoiled(clock_bad);
  read_back("bad clock", "the next epoch before t");
  write_spoiled(tick_tiny);
  read_back("bad clock", "a subnormal tick (1/tick is inf)");
  write_spoiled(bound_huge);
  read_back("class bound 1e+30 of species 1", "a class bound of 1e30");
  write_spoiled(clock_back);
  read_back("the candidate clock of sub-system 0", "a candidate clock at -1e290");

  /* the stored scene text without its last newline, with a valid checksum (a libFuzzer
   * find: the key comparison read past the text) */
  write_spoiled(NULL);
  {
    f = fopen(ck, "rb");
    fseek(f, 0, SEEK_END);
    long len = ftell(f);
    unsigned char *b = malloc((size_t)len);
    fseek(f, 0, SEEK_SET);
    if (fread(b, 1, (size_t)len, f) != (size_t)len) perror("fread");
    fclose(f);
    unsigned char *t = memmem(b, (size_t)len, "dsmc.min_grains = 100\n", 22);
    if (t) t[21] = ' ';
    uint32_t crc = (uint32_t)crc32_z(crc32_z(0, NULL, 0), b, (size_t)len - 4);
    memcpy(b + len - 4, &crc, 4);
    f = fopen(ck, "wb");
    fwrite(b, 1, (size_t)len, f);
    fclose(f);
    free(b);
    CHECK(t != NULL, "the scene text is in the checkpoint", "%s", t ? "found" : "not found");
    read_back("of another scene: dsmc.min_grains: checkpoint 100 , scene 100",
              "a stored scene text without its last newline");
  }

  /* another scene: the keys are named */
  write_spoiled(NULL);
  struct sys c;
  if (!sys_make(&c, NULL, OVERRIDES, "collisions.epsilon=0.9", NULL)) {
    double *x = NULL;
    uint64_t nx = 0;
    int st = dg_dsmc_checkpoint_read(c.d, &c.s, ck, &x, &nx);
    CHECK(st == DG_EINPUT && strstr(dg_error_message(), "collisions.epsilon: checkpoint "
                                                        "0.69999999999999996, scene 0.9"),
          "another epsilon is refused, named", "%s", st ? dg_error_message() : "accepted");
    free(x);
    sys_free(&c);
  }
  if (!sys_make(&c, NULL, "dsmc.N1=2e4", "dsmc.t_end=2", "dsmc.samples=6",
                "dsmc.threads=1", NULL)) {
    double *x = NULL;
    uint64_t nx = 0;
    int st = dg_dsmc_checkpoint_read(c.d, &c.s, ck, &x, &nx);
    CHECK(st == DG_EINPUT && strstr(dg_error_message(), "dsmc.t_end: checkpoint 1, scene 2") &&
              !strstr(dg_error_message(), "threads"),
          "another t_end is refused, named (the thread count is not compared)", "%s",
          st ? dg_error_message() : "accepted");
    free(x);
    sys_free(&c);
  }

  /* the sample counter of the command line's record: -50, 1e12, NaN */
  char bin[1024];
  const char *slash = strrchr(argv[0], '/');
  snprintf(bin, sizeof bin, "%.*s/../dustgas", slash ? (int)(slash - argv[0]) : 1,
           slash ? argv[0] : ".");
  const double counters[] = {-50, 1e12, NAN, 2.5};
  for (int i = 0; i < 4; i++) {
    struct sys a;
    if (sys_make(&a, NULL, OVERRIDES, NULL)) break;
    dg_dsmc_advance(a.d, 0.5, NULL);
    size_t n = 2 + 2 * 6 * (size_t)a.d->K;
    double *extra = calloc(n, sizeof *extra);
    extra[0] = counters[i];
    dg_dsmc_checkpoint_write(a.d, &a.s, ck, extra, n);
    free(extra);
    sys_free(&a);
    char cmd[1600];
    snprintf(cmd, sizeof cmd,
             "OPENBLAS_NUM_THREADS=1 %s dsmc " SCENE " dsmc.N1=2e4 dsmc.t_end=1 "
             "dsmc.transient=0.5 dsmc.samples=6 --checkpoint %s 2>%s.err >/dev/null; "
             "[ $? = 2 ] && grep -q 'corrupt (sample record)' %s.err",
             bin, ck, ck, ck);
    int rc = system(cmd);
    char label[96];
    snprintf(label, sizeof label, "dsmc refuses a sample counter of %g (exit 2, message)",
             counters[i]);
    CHECK(rc == 0, label, "system() %d", rc);
  }
  remove(ck);
  char err[80];
  snprintf(err, sizeof err, "%s.err", ck);
  remove(err);
  CHECK_DONE();
}
