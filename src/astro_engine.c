/* astro_engine.c: the estimate engine and its record schema, the SI estimate for one disk point (astro.h), and its
 * command's hooks (dg_command_estimate; the driver is command.c).
 *
 * The engine (dg_engine_estimate) fills a record: "# name = value" scalars (every input
 * parameter and every result, units in the names), then a table of W_ad and f_stick per
 * grain pair: the monomer with each species selected by output.species, and (sigma_1,
 * disk.pair_sigma2_m) when set: the table "pairs" (in HDF5, -o: pairs/<column>). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "constants.h"

#include "astro.h"
#include "disk.h"
#include "si.h"
#include "sticking.h"
#include "commands.h"
#include "engine.h"

struct named { const char *name; double v; };

static void put_all(struct dg_record *rec, const struct named *x, size_t n) {
  for (size_t i = 0; i < n; i++) dg_record_num(rec, x[i].name, x[i].v);
}

/* The scalars: every input parameter and every result. */
static void put_scalars(struct dg_record *rec, const struct dg_scene *s,
                        const struct dg_astro_result *r) {
  const struct dg_material_params *m = &s->material;
  const double kB = DG_K_B;
  const struct named inputs[] = {
      {"T_g_K", r->T_g_K},
      {"n_g_m3", r->n_g_m3},
      {"m_g_g_mol", r->m_g_kg * 1e3 * DG_N_A}, /* the MMSN's: mu m_p */
      {"sigma_m", s->disk.sigma_m},
      {"rho_kg_m3", m->rho_kg_m3},
      {"Y_Pa", m->Y_Pa},
      {"nu", m->nu},
      {"chi_J_m2", m->chi_J_m2},
      {"W_ad_scale", m->W_ad_scale},
      {"dust_to_gas", s->disk.dust_to_gas},
      {"dust_to_gas_number", r->dust_to_gas_number},
      {"dust_to_gas_mass", r->dust_to_gas_mass},
      {"epsilon", r->epsilon},
      {"A_s", s->collisions.model == DG_EPS_VISCOELASTIC ? m->A_s : NAN},
      {"kmax", s->mixture.distribution == DG_DIST_LIST ? NAN : r->K},
  };
  const struct named results[] = {
      {"r_AU", r->r_AU},
      {"H_m", r->H_m},
      {"m1_kg", r->m1_kg},
      {"n1_m3", r->n1_m3},
      {"gamma01_SI", r->gamma01},
      {"gamma1_per_s", r->gamma1_s},
      {"xi01_SI", r->xi01},
      {"b", r->b},
      {"B", r->B},
      {"T1_K", r->T1_K},
      {"T1_over_Tg", r->B},
      {"T1_J", r->T1_J},
      {"kTg_J", kB * r->T_g_K},
      {"W_ad_J", r->W_ad_J},
      {"W_ad_over_T1", r->W_ad_over_T1},
      {"bounce", r->bounce},
      {"f_stick", r->f_stick},
      {"tau_s", r->tau_s},
      {"tau_h", r->tau_s / DG_HOUR},
      {"tau_yr", r->tau_s / DG_YEAR},
      {"sigma_c_min_m", s->disk.sigma_c_min_m},
      {"sigma_c_max_m", s->disk.sigma_c_max_m},
      {"sigma_c_m", r->sigma_c_m},
      {"sigma_c_um", r->sigma_c_m * 1e6},
      {"sigma_c_status", r->sigma_c_status},
      {"sigma_c_outside", r->sigma_c_outside},
      {"sigma_c_paper_m", r->sigma_c_model_m[DG_ADH_PAPER]},
      {"sigma_c_chokshi_m", r->sigma_c_model_m[DG_ADH_CHOKSHI]},
      {"sigma_c_thornton_ning_m", r->sigma_c_model_m[DG_ADH_THORNTON_NING]},
      {"sigma_c_band_min_m", r->sigma_c_band_min_m},
      {"sigma_c_band_max_m", r->sigma_c_band_max_m},
      {"sigma_c_band_found", r->sigma_c_band_found},
      {"sigma_c_band_below", r->sigma_c_band_below},
      {"s_thermal", r->s_thermal},
      {"W_ad_pair_J", r->W_ad_pair_J},
      {"f_stick_pair", r->f_stick_pair},
  };
  put_all(rec, inputs, sizeof inputs / sizeof inputs[0]);
  dg_record_text(rec, "drag", dg_drag_names[s->disk.drag]);
  dg_record_text(rec, "dust_to_gas_by", dg_d2g_by_names[s->disk.dust_to_gas_by]);
  dg_record_text(rec, "preset", dg_preset_name[m->preset]);
  dg_record_text(rec, "adhesion", dg_adhesion_name[m->adhesion]);
  dg_disk_record_sizes(rec, s);
  put_all(rec, results, sizeof results / sizeof results[0]);
  /* the band's ends: "model/material" (material: the scene's, or a preset) */
  for (int e = 0; e < 2; e++) {
    const int *at = e ? r->band_max_at : r->band_min_at;
    char v[64];
    snprintf(v, sizeof v, "%s/%s", dg_adhesion_name[at[0]], at[1] ? dg_preset_name[at[1]] : "scene");
    dg_record_text(rec, e ? "sigma_c_band_max_at" : "sigma_c_band_min_at",
                   r->sigma_c_band_found ? v : "none");
  }
}

int dg_engine_estimate(const struct dg_scene *s, struct dg_record *rec,
                       const struct dg_engine_io *io) {
  (void)io; /* quick: no progress, and -o writes the record */
  struct dg_astro_result r;
  int st = dg_astro_estimate(s, &r);
  if (st) return st;
  if (r.s_thermal > r.s_valid)
    snprintf(rec->note, sizeof rec->note, "warning: s = %.3g at the thermal speed is beyond "
             "the series' validity (s <= %g, docs/corrections.md §10); use "
             "collisions.viscoelastic = exact", r.s_thermal, r.s_valid);
  else if (r.sigma_c_outside)
    snprintf(rec->note, sizeof rec->note, "warning: the critical-size search left out %d of its "
             "49 sizes, outside the restitution model's range (%.300s); sigma_c_status = %d%s",
             r.sigma_c_outside, r.sigma_c_why, r.sigma_c_status,
             r.sigma_c_status == 3 ? ": no critical size where the model holds" : "");
  put_scalars(rec, s, &r);
  /* W_ad per pair: the monomer with each species k selected by output.species (all species
   * share T_1 at equipartition, and the normal impact energy of any pair at a common
   * temperature T is exponential with mean T, docs/corrections.md §15), then (sigma_1,
   * disk.pair_sigma2_m) with k_b = nan. */
  static const char *const cols[] = {"k_a",     "k_b",    "sigma_a_m", "sigma_b_m", "R_eff_m",
                                     "W_ad_J", "W_ad_over_T1", "bounce", "f_stick"};
  dg_record_table(rec, "pairs");
  for (int c = 0; c < 9; c++)
    dg_record_column(rec, cols[c], c < 2 || c == 7 ? "%.17g" : "%.10g", 0);
  int K = s->mixture.distribution == DG_DIST_LIST ? 0 : r.K;
  for (int k = 1; k <= K + 1; k++) {
    int extra = k == K + 1;
    if (extra ? !(s->disk.pair_sigma2_m > 0) : !dg_scene_species_selected(s, k)) continue;
    double sa = s->disk.sigma_m, sb = extra ? s->disk.pair_sigma2_m : sa * cbrt(k);
    double W = dg_stick_threshold(&s->material, sa, sb);
    dg_record_row(rec, (double[]){1, extra ? NAN : k, sa, sb, dg_si_pair_radius(sa, sb), W,
                                  W / r.T1_J, dg_stick_bounces(W, r.T1_J),
                                  dg_stick_fraction(W, r.T1_J)});
  }
  return DG_OK;
}

const struct dg_command dg_command_estimate = {
    .help = "SI estimate for a disk or cloud point (paper Sec. IV): gamma_1, xi_01,\n"
            "b = 2 gamma_01/xi_01, B = T_1/T_g (cubic Eq. x for constant eps, EqT1 for\n"
            "viscoelastic grains), W_ad (Eq. Wad, q0 = 0.09), the bouncing criterion\n"
            "T_1 > W_ad (Eq. cond), the sticking fraction 1 - exp(-W_ad/T_1), the\n"
            "relaxation time tau = 1/(2 gamma_1) and the critical diameter sigma_c at which\n"
            "T_1 = W_ad, searched between disk.sigma_c_min_m and disk.sigma_c_max_m\n"
            "(sigma_c_status: 0 found, -1 every size bounces, 1 every size sticks, 2 several\n"
            "crossings, the smallest reported, 3 none where the restitution model holds;\n"
            "sigma_c_outside: searched sizes outside the model's range). W_ad is the\n"
            "threshold energy of material.adhesion; sigma_c_<model>_m and the band\n"
            "sigma_c_band_min_m .. max_m over the models and the materials {the scene's,\n"
            "silica, water_ice} (docs/sticking.md). mixture.kmax defaults to 1 here.",
    .options = dg_args_h5,
    .outputs = 1,
    .prefix = "dustgas",
    .out_prefix = "dustgas: estimate",
};
