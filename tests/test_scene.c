/* test_scene.c: the scene parser on hostile input. 3000 random mutations of a valid scene
 * (bytes replaced, inserted, deleted; long lines; NUL bytes; random overrides) must each load
 * or fail with DG_EINPUT and a message that starts with the scene path or "command line";
 * under AddressSanitizer (make test runs this again in build/asan) any memory error aborts. */
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "check.h"
#include "dustgas.h"

static const char good[] =
    "[mixture]\ndistribution = power\ntheta = 3\nkmax = 12\nn1 = 1\n"
    "[collisions]\nmodel = viscoelastic\nakappa = 0.2\nviscoelastic = exact\n"
    "[gas]\nT_g = 1.5\ngamma01 = 0.5\ngamma01_Tg_power = -1.5\n"
    "[output]\nspecies = 1-3,7\n[evolve]\nstepper = rk8pd\nsamples = 11\n"
    "[dsmc]\nN1 = 1e5\nseed = 42\n";

static unsigned long long state = 2385;
static unsigned rnd(unsigned n) {
  state = state * 6364136223846793005ULL + 1442695040888963407ULL;
  return (unsigned)(state >> 33) % n;
}

int main(void) {
  char path[] = "/tmp/dg_test_scene_XXXXXX";
  int fd = mkstemp(path);
  close(fd);
  struct dg_scene *s = malloc(sizeof *s);
  FILE *f = fopen(path, "w");
  fputs(good, f);
  fclose(f);
  int st = dg_scene_load(s, path, 0, NULL);
  CHECK(st == 0 && s->mixture.kmax == 12 && s->gas.gamma01_Tg_power == -1.5 &&
            s->dsmc.N1 == 1e5 && dg_scene_species_selected(s, 7) &&
            !dg_scene_species_selected(s, 4),
        "valid scene loads", "status %d %s", st, st ? dg_error_message() : "");
  CHECK(strstr(s->resolved, "akappa = 0.20000000000000001") != NULL, "resolved scene text",
        "%.40s", s->resolved);

  const char alphabet[] = "[]=.#;-+e0123456789 \n\tabcxyz_nanif\"'\\";
  int bad = 0, loaded = 0, rejected = 0;
  char text[4096], why[256] = "";
  for (int it = 0; it < 3000; it++) {
    size_t n = strlen(good);
    memcpy(text, good, n + 1);
    int edits = 1 + rnd(6);
    for (int e = 0; e < edits; e++) {
      size_t at = rnd((unsigned)n);
      switch (rnd(5)) {
      case 0: text[at] = alphabet[rnd(sizeof alphabet - 1)]; break;
      case 1: /* insert */
        if (n < sizeof text - 2) {
          memmove(text + at + 1, text + at, n - at + 1);
          text[at] = alphabet[rnd(sizeof alphabet - 1)];
          n++;
        }
        break;
      case 2: /* delete */
        memmove(text + at, text + at + 1, n - at);
        n--;
        break;
      case 3: /* a long line */
        if (n + 400 < sizeof text) {
          memmove(text + at + 300, text + at, n - at + 1);
          memset(text + at, 'x', 300);
          n += 300;
        }
        break;
      default: text[at] = (char)rnd(256); break;
      }
    }
    f = fopen(path, "wb");
    fwrite(text, 1, n, f);
    fclose(f);
    char ov[64], *ovp[1] = {ov};
    snprintf(ov, sizeof ov, "%s.%s=%c%c", rnd(2) ? "gas" : "mixture", rnd(2) ? "T_g" : "kmax",
             alphabet[rnd(sizeof alphabet - 1)], alphabet[rnd(sizeof alphabet - 1)]);
    st = dg_scene_load(s, path, (int)rnd(2), ovp);
    const char *m = dg_error_message();
    if (st == 0) loaded++;
    else if (st == DG_EINPUT &&
             (!strncmp(m, path, strlen(path)) || !strncmp(m, "command line", 12)))
      rejected++;
    else if (!bad++)
      snprintf(why, sizeof why, "status %d message '%.200s'", st, m);
  }
  CHECK(bad == 0, "3000 mutated scenes load or are rejected with file:line",
        "%d loaded, %d rejected, %d bad %s", loaded, rejected, bad, why);
  remove(path);
  free(s);
  CHECK_DONE();
}
