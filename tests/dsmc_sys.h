/* dsmc_sys.h: a DSMC system of the Fig. 1 scene with overrides, for the tests. */
#ifndef DG_TEST_DSMC_SYS_H
#define DG_TEST_DSMC_SYS_H
#include <stdarg.h>
#include <string.h>

#include "check.h"
#include "dsmc.h"
#include "restitution.h"

struct sys {
  struct dg_scene s;
  struct dg_mixture mx;
  struct dg_restitution r;
  struct dg_dsmc *d;
};

/* The Fig. 1 scene with dsmc.transient=0 and the overrides (NULL-terminated). */
static int sys_make(struct sys *y, const struct dg_dsmc_opts *o, ...) {
  char *ov[32] = {"dsmc.transient=0"};
  int n = 1;
  va_list ap;
  va_start(ap, o);
  for (char *a; n < 32 && (a = va_arg(ap, char *));) ov[n++] = a;
  va_end(ap);
  memset(y, 0, sizeof *y);
  if (dg_scene_load(&y->s, "scenes/dsmc-fig1.ini", n, ov) ||
      dg_mixture_create(&y->mx, &y->s.mixture, &y->s.gas) ||
      dg_restitution_create(&y->r, &y->s.collisions) ||
      dg_dsmc_new(&y->d, &y->mx, &y->r, &y->s.dsmc, o)) {
    printf("FAIL setup: %s\n", dg_error_message());
    check_failures++;
    return 1;
  }
  return 0;
}
static void sys_free(struct sys *y) {
  dg_dsmc_free(y->d);
  dg_restitution_free(&y->r);
  dg_mixture_free(&y->mx);
}
#endif
