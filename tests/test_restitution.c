/* test_restitution.c: the restitution models (Eq. epsx and the contact equation).
 * Tolerances: 1e-9 for series against exact at s <= 0.3 is the accuracy asked of the models (the
 * series itself is good to 1e-12 there, docs/corrections.md §10); the table against a direct integration
 * is held to 1e-9, well above the 6-point interpolation error (~1e-12) and below any error
 * that would matter for the rates. */
#include <string.h>

#include "check.h"
#include "dustgas.h"

int main(void) {
  struct dg_collision_params px = {.model = DG_EPS_VISCOELASTIC, .visco = DG_VISCO_EXACT};
  struct dg_collision_params ps = {.model = DG_EPS_VISCOELASTIC, .visco = DG_VISCO_SERIES};
  struct dg_collision_params pc = {.model = DG_EPS_CONSTANT, .epsilon = 0.723};
  struct dg_restitution ex, se, co;
  CHECK(dg_restitution_create(&ex, &px) == DG_OK, "exact table built", "%s",
        dg_error_message());
  dg_restitution_create(&se, &ps);
  dg_restitution_create(&co, &pc);

  /* C1 and C2 of the literature */
  CHECK(fabs(dg_h[2] + 1.15345) < 5e-6 && fabs(dg_h[4] - 0.79827) < 5e-6, "h2=-C1, h4=C2",
        "h2 %.6f h4 %.6f", dg_h[2], dg_h[4]);
  double worst = 0, at = 0;
  for (double s = 0.001; s <= 0.3; s += 0.001) {
    double d = fabs(ex.eps(&ex, s) - dg_eps_series(s));
    if (d > worst) worst = d, at = s;
  }
  CHECK(worst <= 1e-9, "exact vs series s<=0.3", "max |diff| %.3g at s = %.3f", worst, at);

  /* the table against a fresh integration of the contact equation */
  double s_test[] = {0.0137, 0.2385, 0.61, 1.3, 4.7, 23.0};
  worst = 0;
  for (int i = 0; i < 6; i++) {
    double e;
    dg_eps_contact(s_test[i], &e);
    worst = fmax(worst, fabs(ex.eps(&ex, s_test[i]) - e));
  }
  CHECK(worst <= 1e-9, "table vs direct contact integration", "max |diff| %.3g", worst);

  /* in (0,1) and decreasing for every s, including the tail beyond the table */
  int ok = 1;
  double prev = 1, bad = 0;
  for (double s = 1e-4; s < 1e4; s *= 1.01) {
    double e = ex.eps(&ex, s);
    if (!(e > 0 && e < 1 && e <= prev)) ok = 0, bad = s;
    prev = e;
  }
  CHECK(ok, "exact eps in (0,1), decreasing, s = 1e-4..1e4", "first bad s = %g", bad);
  /* the series leaves its range: docs/corrections.md §10 gives eps(1.3) = -9.3 */
  CHECK(dg_eps_series(1.3) < -9 && dg_eps_series(1.3) > -9.6, "series diverges at s=1.3",
        "series %.3f", dg_eps_series(1.3));

  /* moments: F_p(q) = int y e^-y (1 + eps(q y^(1/20)))^p dy, by composite Simpson in
   * w = y^(1/20) on [0, 1.4] with 20000 panels (error < 1e-12) */
  double qs[] = {0.05, 0.37, 0.9, 2.5};
  for (int m = 0; m < 2; m++) {
    struct dg_restitution *r = m ? &ex : &se;
    worst = 0;
    for (int iq = 0; iq < 4; iq++) {
      double q = qs[iq];
      if (m == 0 && q > 0.5) continue; /* the series moments are for the series eps */
      double F[2] = {0, 0}, Fm[2], dF[2];
      int n = 20000;
      double hw = 1.4 / n;
      for (int j = 0; j <= n; j++) {
        double w = j * hw, y = pow(w, 20), wt = (j == 0 || j == n) ? 1 : (j % 2 ? 4 : 2);
        double dens = 20 * pow(w, 39) * exp(-y), e1 = 1 + r->eps(r, q * w);
        F[0] += wt * dens * e1 * hw / 3;
        F[1] += wt * dens * e1 * e1 * hw / 3;
      }
      r->moments(r, q, Fm, dF);
      worst = fmax(worst, fmax(fabs(Fm[0] - F[0]), fabs(Fm[1] - F[1])));
      /* derivative against a central difference (error ~ h^2 F''' ~ 1e-10) */
      double hq = 1e-5, Fp[2], Fq[2], d2[2];
      r->moments(r, q + hq, Fp, d2);
      r->moments(r, q - hq, Fq, d2);
      worst = fmax(worst, fabs((Fp[0] - Fq[0]) / (2 * hq) - dF[0]) * 1e-2);
    }
    CHECK(worst <= 1e-9, m ? "exact moments vs Simpson" : "series moments vs Simpson",
          "max |diff| %.3g (derivative diffs scaled by 1e-2)", worst);
  }
  double F[2], dF[2];
  co.moments(&co, 1.0, F, dF);
  CHECK(fabs(F[0] - 1.723) < 1e-15 && fabs(F[1] - 1.723 * 1.723) < 1e-14, "constant moments", "%g %g", F[0],
        F[1]);
  /* pair constant: f(1,1) = sqrt 2 gives the monomer value */
  struct dg_mixture km;
  dg_mixture_create(&km, &(struct dg_mixture_params){.distribution = DG_DIST_FLAT, .kmax = 7,
                                                       .n1 = 1, .m1 = 1, .sigma1 = 1},
                    &(struct dg_gas_params){.T_g = 1, .gamma01 = 0.5});
  CHECK_REL(dg_akappa_pair(&km, 0.2385, 0, 0), 0.2385, 1e-15, "akappa_11 = akappa");
  double f = (3.0 + 7.0) / (pow(21.0, 5.0 / 6.0) * sqrt(cbrt(3.0) + cbrt(7.0)));
  CHECK_REL(dg_akappa_pair(&km, 0.2385, 2, 6), 0.2385 * pow(f / sqrt(2), 0.4), 1e-14,
            "akappa_37 from Eq. kappa (corrected)");
  dg_mixture_free(&km);
  /* grains of any size: kappa_ki/kappa_11 = sqrt(R_ki/R_11) m_eff,11/m_eff,ki with the reduced
   * radius R and mass m_eff of each pair (docs/corrections.md §2), here for two bins of mass
   * ratio 5.3 and diameter ratio 1.9 (not a k-mer: 5.3^(1/3) = 1.74) */
  struct dg_mixture bm;
  dg_mixture_alloc(&bm, 2);
  double xm[2] = {1, 5.3}, cm[2] = {1, 1.9};
  for (int j = 0; j < 2; j++) bm.x[j] = xm[j], bm.c[j] = cm[j], bm.p[j] = pow(xm[j], 4) / (cm[j] * cm[j]);
  double Rr = (cm[0] * cm[1] / (cm[0] + cm[1])) / 0.5, Mr = 0.5 / (xm[0] * xm[1] / (xm[0] + xm[1]));
  CHECK_REL(dg_akappa_pair(&bm, 0.2385, 0, 1), 0.2385 * pow(sqrt(Rr) * Mr, 0.4), 1e-14,
            "akappa of two size bins from R_eff and m_eff (Eq. kappa, corrected)");
  dg_mixture_free(&bm);
  /* the model owns its range: the series holds to s = 0.7 and is held to [0, 1] beyond,
   * where it leaves that interval (eps_series(1.5) ~ -211); inside, eps is passed unchanged */
  int clamp_ok = 1;
  for (double s = 0; s <= 3; s += 0.01) {
    double raw = se.eps(&se, s), c = dg_restitution_eps_clamped(&se, s);
    if (raw >= 0 && raw <= 1 ? c != raw : c != (raw < 0 ? 0 : 1)) clamp_ok = 0;
  }
  CHECK(clamp_ok && dg_restitution_eps_clamped(&se, 1.5) == 0, "series eps clamped to [0, 1]",
        "eps_series(1.5) = %g", se.eps(&se, 1.5));
  CHECK(se.s_valid == DG_SERIES_S_VALID && isinf(ex.s_valid) && isinf(co.s_valid),
        "validity range: series 0.7, exact and constant everywhere", "%g %g %g", se.s_valid,
        ex.s_valid, co.s_valid);
  dg_restitution_free(&ex);
  CHECK_DONE();
}
