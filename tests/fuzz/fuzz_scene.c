/* fuzz_scene.c: libFuzzer harness of the scene loader (scene.c, lex.c) with a list file and
 * overrides, then the species it builds (mixture.c). The input is up to three parts split at
 * "\n%%\n": the scene, the list file l.txt beside it, and overrides one a line. Any input must
 * load or be refused with DG_EINPUT and a message; the sanitizers catch the rest. A disk
 * scene (size bins in SI) that passes its key checks has its bins and reduced mixture built
 * (disk.c), a size list read from l.txt. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "disk.h"
#include "dustgas.h"

static char dir[64], scene[96], list[96];

static void put(const char *path, const uint8_t *p, size_t n) {
  FILE *f = fopen(path, "wb");
  if (!f) abort();
  fwrite(p, 1, n, f);
  fclose(f);
}

/* The part of [p, end) before the next separator; *next after it (or end). */
static size_t part(const uint8_t *p, const uint8_t *end, const uint8_t **next) {
  for (const uint8_t *q = p; q + 4 <= end; q++)
    if (!memcmp(q, "\n%%\n", 4)) return *next = q + 4, (size_t)(q - p);
  return *next = end, (size_t)(end - p);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  if (!dir[0]) {
    snprintf(dir, sizeof dir, "/tmp/fuzz_scene.%ld", (long)getpid());
    if (mkdir(dir, 0700) && access(dir, W_OK)) abort();
    snprintf(scene, sizeof scene, "%s/s.ini", dir);
    snprintf(list, sizeof list, "%s/l.txt", dir);
  }
  const uint8_t *end = data + size, *p = data, *next;
  size_t n = part(p, end, &next);
  put(scene, p, n);
  p = next, n = part(p, end, &next);
  put(list, p, n);
  p = next;
  /* overrides: the remaining lines (NUL bytes end an argument, as on a command line) */
  char *ov_text = malloc((size_t)(end - p) + 1), *ov[16];
  memcpy(ov_text, p, (size_t)(end - p));
  ov_text[end - p] = 0;
  int nov = 0;
  for (char *t = ov_text, *save = NULL; nov < 16 && (t = strtok_r(t, "\n", &save)); t = NULL)
    ov[nov++] = t;
  static struct dg_scene s;
  int st = dg_scene_load(&s, scene, nov, ov);
  if (st && st != DG_EINPUT) abort();
  if (st && !dg_error_message()[0]) abort();
  if (!st && dg_disk_mode(&s)) {
    struct dg_disk d;
    struct dg_mixture mx;
    struct dg_restitution r;
    st = dg_disk_require(&s);
    if (!st && s.mixture.bins <= 1000 && s.mixture.kmax <= 1000 && !(st = dg_disk_create(&d, &s))) {
      if (!(st = dg_disk_mixture(&d, &s, &mx, &r))) {
        dg_restitution_free(&r);
        dg_mixture_free(&mx);
      }
      dg_disk_free(&d);
    }
    if (st && st != DG_EINPUT && st != DG_EFAIL) abort();
    if (st && !dg_error_message()[0]) abort();
  } else if (!st) {
    struct dg_mixture mx;
    if (s.mixture.kmax <= 1000 && !dg_mixture_create(&mx, &s.mixture, &s.gas)) {
      dg_scene_species_check(&s, mx.K);
      for (int k = 1; k <= mx.K && k <= 100; k++) dg_scene_species_selected(&s, k);
      dg_mixture_free(&mx);
    }
  }
  free(ov_text);
  return 0;
}
