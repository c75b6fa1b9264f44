/* cmd_eps.c: the eps subcommand, the restitution coefficient of viscoelastic monomers against
 * the normal impact speed (restitution.c). */
#include <math.h>
#include <stdio.h>

#include "commands.h"

/* eps against the normal impact speed v_n of the monomer pair, s = sqrt(akappa) v_n^(1/10):
 * the series (Eq. epsx) beside the exact contact solution, and where the series is valid. */
int dg_cmd_eps(int argc, char **argv) {
  struct dg_args a;
  struct dg_scene s;
  int st = dg_args_parse(&a, argc, argv, NULL);
  if (!st && a.help) {
    dg_args_help("eps", NULL,
                 "Restitution coefficient of viscoelastic monomers against the normal impact\n"
                 "speed v_n (reduced units), s = sqrt(collisions.akappa) v_n^(1/10): columns\n"
                 "v_n s eps_series eps_exact series_valid (1 where s <= 0.7, where the 20-term\n"
                 "series errs by under 1.5e-6). Uses collisions.akappa only.",
                 "collisions");
    return 0;
  }
  if (!st && (st = dg_args_scene(&a, &s))) return st;
  if (st || (st = dg_scene_require(&s, "collisions.akappa"))) {
    fprintf(stderr, "dustgas eps: %s\n", dg_error_message());
    return st;
  }
  if (!(s.collisions.akappa > 0)) {
    fprintf(stderr, "dustgas eps: %s: must be > 0 to depend on speed\n",
            dg_scene_where(&s, "collisions.akappa"));
    return DG_EINPUT;
  }
  /* the two viscoelastic models of this akappa, whatever the scene's model */
  struct dg_collision_params cp = {.model = DG_EPS_VISCOELASTIC, .akappa = s.collisions.akappa};
  struct dg_restitution se, ex;
  cp.visco = DG_VISCO_SERIES;
  dg_restitution_create(&se, &cp); /* the series builds nothing: it cannot fail */
  cp.visco = DG_VISCO_EXACT;
  if ((st = dg_restitution_create(&ex, &cp))) {
    fprintf(stderr, "dustgas eps: %s\n", dg_error_message());
    return st;
  }
  double ak = se.akappa, sval = se.s_valid, vlim = pow(sval * sval / ak, 5);
  dg_tsv_preamble(stdout, "eps", &s);
  dg_tsv_scalar(stdout, "akappa", ak);
  dg_tsv_scalar(stdout, "s_series_valid", sval);
  dg_tsv_scalar(stdout, "v_series_valid", vlim);
  printf("v_n\ts\teps_series\teps_exact\tseries_valid\n");
  for (int j = 0; j <= 120; j++) {
    double sv = 0.02 * j, v = pow(sv * sv / ak, 5);
    printf("%.10g\t%.6g\t%.15g\t%.15g\t%d\n", v, sv, se.eps(&se, sv), ex.eps(&ex, sv),
           sv <= sval);
  }
  dg_restitution_free(&ex);
  return DG_OK;
}
