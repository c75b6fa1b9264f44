#!/bin/sh
# sweeps/critical_sizes.sh TABLES_DIR > critical_sizes.tsv
# The critical grain diameter sigma_c (T_1(sigma_c) = W_ad(sigma_c), dustgas estimate) per
# regime and material corner, from the estimator tables of the bounce sweeps. sigma_c does not
# depend on the point's own grain diameter, so each (regime, material) corner is one row.
# The '#' lines on top summarise the range over the material corners per sweep and T_g.
# Beside sigma_c of the mmsn and cloud rows: the polydisperse critical size of the MRN steady
# runs at the same point (disk-mmsn at dust/gas mass 0.01, disk-cloud), sigma_stick_self_m:
# the smallest size bin whose collisions with its own bin do not bounce.
set -eu
dir=${1:-tables}
files=""
for n in disk-mmsn disk-cloud paper-bounce bounce-map mmsn cloud; do
  [ -f "$dir/$n.tsv" ] && files="$files $dir/$n.tsv"
done
version=$(sed -n 's/^# version = //p' $files /dev/null 2>/dev/null | head -n 1)
# shellcheck disable=SC2086
awk -F'\t' -v version="${version:-unknown}" '
function name(f) { sub(/.*\//, "", f); sub(/\.tsv$/, "", f); return f }
FNR == 1 { h = 0; sw = name(FILENAME) }
/^#/ { next }
!h { delete c; for (i = 1; i <= NF; i++) c[$i] = i; h = 1; next }
# the MRN runs (row = all: one row per bin; the scalars repeat): the first bin of each point
# gives the sigma_stick_self_m of the point and whether that bin bounces off itself
# (bounce_self, the engine'"'"'s sticking rule); 0 found (the first bin bounces), 1 the smallest
# bin sticks (an upper bound), -1 no bin sticks
sw ~ /^disk-/ {
  if ($c["point_status"] != 0 || $c["k"] != 1) next
  if (sw == "disk-mmsn" && $c["disk.dust_to_gas"] + 0 != 0.01) next
  pk = sw == "disk-mmsn" ? "mmsn|" $c["r_AU"] : "cloud|" $c["n_g_m3"]
  v = $c["sigma_stick_self_m"]
  poly[pk] = v
  pst[pk] = (v == "nan" || v == "-nan") ? -1 : ($c["bounce_self"] == 0) ? 1 : 0
  next
}
{
  if ($c["point_status"] != 0) next
  key = sw
  split("r_AU T_g_K n_g_m3 m_g_g_mol rho_kg_m3 Y_Pa nu chi_J_m2 dust_to_gas epsilon", cols, " ")
  row = sw
  for (i = 1; i <= 10; i++) { v = $c[cols[i]]; row = row "\t" v; key = key "|" v }
  if (key in seen) next
  seen[key] = 1
  s = $c["sigma_c_m"]; st = $c["sigma_c_status"]
  um = (s == "nan" || s == "-nan") ? "nan" : sprintf("%.4g", s * 1e6)
  pk = sw "|" (sw == "mmsn" ? $c["r_AU"] : $c["n_g_m3"])
  v = (pk in poly) ? poly[pk] : "nan"
  pum = (v == "nan" || v == "-nan") ? "nan" : sprintf("%.4g", v * 1e6)
  bl = $c["sigma_c_band_min_m"]; bh = $c["sigma_c_band_max_m"]
  band = $c["sigma_c_chokshi_m"] "\t" $c["sigma_c_thornton_ning_m"] "\t" bl "\t" bh "\t" $c["sigma_c_band_min_at"] "\t" $c["sigma_c_band_max_at"] "\t" $c["sigma_c_band_below"]
  rows[++n] = row "\t" s "\t" um "\t" st "\t" v "\t" pum "\t" ((pk in pst) ? pst[pk] : "nan") "\t" band
  g = sw "\tT_g_K = " $c["T_g_K"]
  if (sw == "mmsn") g = sw "\tall radii"
  if (sw == "bounce-map") g = sw "\tall T_g"
  if (sw == "cloud") g = sw "\tT_g_K = " $c["T_g_K"]
  if (um != "nan") {
    if (!(g in lo) || s + 0 < lo[g] + 0) lo[g] = s
    if (!(g in hi) || s + 0 > hi[g] + 0) hi[g] = s
  }
  if (bl + 0 > 0 && bh + 0 > 0) { f = bh / bl; if (!(g in fmax) || f > fmax[g]) fmax[g] = f; if (!(g in fmin) || f < fmin[g]) fmin[g] = f }
  if (!(g in cnt)) order[++ng] = g
  cnt[g]++
  if (st == -1) allb[g]++
  if (st == 1) alls[g]++
}
END {
  print "# program = dustgas"
  print "# version = " version
  print "# command = sweeps/critical_sizes.sh"
  print "# critical diameter sigma_c: T_1(sigma_c) = W_ad(sigma_c) (Eqs. Wad, cond); smaller grains bounce"
  print "# sigma_c_status: 0 found, -1 every size in the searched range bounces, 1 every size sticks, 2 several crossings"
  print "# paper (Sec. IV): bouncing only for sigma ~ 0.01-1 um and smaller at 300 K, ~ 0.1-5 um and smaller at 1500 K"
  print "# sigma_stick_self_m: polydisperse critical size, the smallest MRN bin (48 log bins, 1e-8 to 2e-5 m) whose self-collisions stick (T_k <= W_ad), steady runs of disk-mmsn (dust/gas mass 0.01) and disk-cloud at the same point; nan where there is none"
  print "# sigma_stick_self_status: 0 found (the bin below bounces), 1 the smallest bin sticks (an upper bound), -1 no bin sticks"
  for (i = 1; i <= ng; i++) {
    g = order[i]; split(g, p, "\t")
    r = (g in lo) ? sprintf("%.3g to %.3g um", lo[g] * 1e6, hi[g] * 1e6) : "none found"
    printf "# range %s %s: sigma_c %s over %d corners (%d all-bounce, %d all-stick)\n", p[1], p[2], r, cnt[g], allb[g] + 0, alls[g] + 0
    if (g in fmax) printf "# band %s %s: sigma_c_max_m/sigma_c_min_m %.3g to %.3g over the corners\n", p[1], p[2], fmin[g], fmax[g]
  }
  print "# sigma_c_chokshi_m, sigma_c_thornton_ning_m: sigma_c under the other adhesion models (material.adhesion, docs/sticking.md) with the row'"'"'s material; sigma_c_min_m .. sigma_c_max_m: the band over the three models and the materials {the row'"'"'s, silica, water_ice} (docs/estimate.md), its ends at model/material; sigma_c_band_below: combinations under which every searched size (from 1 nm) sticks, each taken as sigma_c = 1 nm (so sigma_c_min_m is then an upper bound); all read from the estimator tables"
  print "sweep\tr_AU\tT_g_K\tn_g_m3\tm_g_g_mol\trho_kg_m3\tY_Pa\tnu\tchi_J_m2\tdust_to_gas\tepsilon\tsigma_c_m\tsigma_c_um\tsigma_c_status\tsigma_stick_self_m\tsigma_stick_self_um\tsigma_stick_self_status\tsigma_c_chokshi_m\tsigma_c_thornton_ning_m\tsigma_c_min_m\tsigma_c_max_m\tsigma_c_min_at\tsigma_c_max_at\tsigma_c_band_below"
  for (i = 1; i <= n; i++) print rows[i]
}' $files /dev/null
