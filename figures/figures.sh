#!/bin/sh
# figures/figures.sh [default|paper|check]: the paper's Figs. 1a, 1b, 2 and the steady T_k/T_1
# against k, DSMC and theory, from the sweep manifests figures/<figure>-<run>.ini (the keys of
# scenes/fig1a.ini, fig1b.ini, fig2.ini with the parameter sets as lists; docs/figures.md).
# Every engine run is a sweep point: sweeps/run.sh validates the manifests, runs their points
# (work folders DG_FIG_WORK/<scale>/work/<manifest>, default figures/work) and collects them
# into DG_FIG_WORK/<scale>/tables/<manifest>.tsv (and .<table>.tsv); this script assembles the
# figures' tables from those. The sweep's resume rule is the only cache: a point file that
# is complete is kept, a missing or truncated one is run again, and a change of the program's
# sources (its checksum) or of a manifest's values runs the changed points again.
# Data: tables/fig*.tsv (blocks separated by two blank lines, one per curve set, each headed
# by a "# block" line; gnuplot's `index`); plots: plots/fig*.png and .pdf (figures/fig*.gp).
# SCALE=paper runs the DSMC at the paper's N1 = 3e8 (kmax = 669 for Fig. 1; Fig. 2 with
# 1.5e7 grains per species) and names its outputs fig*-paper.tsv, .png, .pdf: its manifests
# are copies of figures/*.ini with those keys set (DG_FIG_WORK/paper/manifests).
# Every table records in its "# inputs = " line the md5 of what it and its plots are made
# from (inputs(), below); `check` (run first by every run too) names each table whose line is
# not the current one, and exits 1 when a default-scale table is stale or missing.
# Environment: DG_BIN (default bin/dustgas), DG_TABLES (tables), DG_PLOTS (plots),
# DG_FIG_WORK (figures/work), DG_JOBS (points run at once, default: CPUs; paper: 1), DG_FIG_SET
# (section.key=value ..., set in every manifest after the scale's keys, in copies as for
# SCALE=paper: tests/cli_figures.sh runs small DSMCs so).
set -eu
cd "$(dirname "$0")/.."
scale=${1:-default}
bin=${DG_BIN:-bin/dustgas}
TABLES=${DG_TABLES:-tables}
PLOTS=${DG_PLOTS:-plots}
case $scale in
  default) big1=""; big2=""; sfx="" ;;
  paper) big1="dsmc.N1=3e8 mixture.kmax=669 dsmc.max_updates=1e12"
         big2="dsmc.N1=1.5e7 dsmc.max_updates=1e12"; sfx=-paper ;;
  check) ;;
  *) echo "figures: SCALE must be default, paper or check, not '$scale'" >&2; exit 2 ;;
esac
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
start=$(date +%s)
srcsum=$("$bin" --version | sed -n 's/.* sources //p')
# the manifests of each figure (figures/<figure>-<run>.ini)
runs() { case $1 in fig2) echo dsmc evolve sonine steady ;; fig-steady) echo dsmc steady ;; *) echo dsmc evolve steady ;; esac; }

# inputs NAME SCALE: the md5 of what figure NAME's table and plots at SCALE are made from: the
# program's sources checksum, this script, the figure's gnuplot files (NAME.gp and what it
# loads) and its manifests
inputs() {
  gp="figures/$1.gp $(sed -n 's/^load "\(.*\)"$/\1/p' "figures/$1.gp")"
  ini=$(for r in $(runs "$1"); do printf ' figures/%s-%s.ini' "$1" "$r"; done)
  { printf '%s %s\n' "$srcsum" "$2"; cat figures/figures.sh $gp $ini; } | md5sum | cut -c1-32
  echo "$gp $ini" | tr -s ' ' > "$work/inputs-files"
}
# check: says which committed outputs are not what the current code writes (false when a
# default-scale one is stale or missing; paper-scale tables, hours to make, are only named)
check() {
  st=0; n=0
  for f in fig1a fig1b fig2 fig-steady; do
    for s in default paper; do
      x=; [ $s = paper ] && x=-paper
      t=$TABLES/$f$x.tsv; p="$PLOTS/$f$x.png, .pdf"
      if [ ! -f "$t" ]; then [ $s = default ] && { echo "figures: missing: $t"; st=1; }; continue; fi
      [ "$(sed -n 's/^# inputs = \([0-9a-f]*\).*/\1/p' "$t")" = "$(inputs $f $s)" ] &&
        [ -f "$PLOTS/$f$x.png" ] && [ -f "$PLOTS/$f$x.pdf" ] && { n=$((n + 1)); continue; }
      made=$(sed -n '1s/^# \(.*\) figure .*/\1/p' "$t")
      why="its sources checksum ${made##* } is not the current $srcsum"
      [ "${made##* }" = "$srcsum" ] && why="figures/figures.sh or $(sed 's/ /, /g' "$work/inputs-files") changed since"
      if [ $s = default ]; then st=1; echo "figures: stale: $t and $p (made by $made: $why)"
      else echo "figures: paper scale, not current: $t and $p (made by $made; make figures SCALE=paper renews them, about 4 h)"; fi
    done
  done
  [ $st = 0 ] && echo "figures: current: $n table(s) with their plots are what the current code writes"
  return $st
}
if [ "$scale" = check ]; then check; exit; fi
check >&2 || echo "figures: (the default-scale outputs above are written again now)" >&2
mkdir -p "$TABLES" "$PLOTS"

# ---- the sweeps ----------------------------------------------------------------------------
# with_keys INI KEYS: INI with each section.key=value of KEYS set (its line replaced, else
# added at the end of its section)
with_keys() {
  awk -v keys="$2" 'BEGIN { n = split(keys, a, " ")
      for (i = 1; i <= n; i++) { e = index(a[i], "="); k[i] = substr(a[i], 1, e - 1); v[k[i]] = substr(a[i], e + 1) } }
    function add(  i) { for (i = 1; i <= n; i++) if (index(k[i], sec ".") == 1 && !(k[i] in done)) {
        print substr(k[i], length(sec) + 2) " = " v[k[i]]; done[k[i]] = 1 } }
    /^[ \t]*$/ { blank++; next } # held: a key added to a section goes before them
    /^\[/ { if (sec != "") add(); sec = substr($0, 2, index($0, "]") - 2) }
    { for (; blank; blank--) print "" }
    /^[a-zA-Z0-9_]+ *=/ { key = $0; sub(/ *=.*/, "", key); if ((sec "." key) in v) { print key " = " v[sec "." key]; done[sec "." key] = 1; next } }
    { print }
    END { add(); for (i = 1; i <= n; i++) if (!(k[i] in done)) { print "figures: no section for " k[i] > "/dev/stderr"; exit 1 } }' "$1"
}
W=${DG_FIG_WORK:-figures/work}/$scale
T=$W/tables
mkdir -p "$W/manifests" "$T"
manifests=""
for f in fig1a fig1b fig2 fig-steady; do
  keys=$big1; [ $f = fig2 ] && keys=$big2
  keys="$keys ${DG_FIG_SET:-}"
  for r in $(runs $f); do
    m=figures/$f-$r.ini
    if [ -n "$(echo $keys)" ]; then # a copy with the keys set
      { printf '; figures/figures.sh %s: %s with %s\n' "$scale" "$m" "$(echo $keys)"; with_keys "$m" "$keys"; } > "$W/manifests/$f-$r.ini.tmp"
      cmp -s "$W/manifests/$f-$r.ini.tmp" "$W/manifests/$f-$r.ini" || mv "$W/manifests/$f-$r.ini.tmp" "$W/manifests/$f-$r.ini"
      rm -f "$W/manifests/$f-$r.ini.tmp"
      m=$W/manifests/$f-$r.ini
    fi
    manifests="$manifests $m"
  done
done
# a paper-scale DSMC holds 5.7 GB: one point at a time unless DG_JOBS says otherwise
[ "$scale" = paper ] && DG_JOBS=${DG_JOBS:-1} && export DG_JOBS
# shellcheck disable=SC2086
DG_BIN=$bin DG_WORK=$W/work DG_TABLES=$T DG_PLOTS= sh sweeps/run.sh $manifests

# ---- the figures' tables from the collected ones ---------------------------------------------
# pick TABLE P COLUMNS: of a collected table (run_id first, a point's rows together, the points
# in the job table's order) the rows of point number P (1, 2, ...) and the columns whose
# names match the regular expression COLUMNS, in the table's order, header first
pick() {
  awk -F'\t' -v p="$2" -v re="^($3)\$" 'function out(  i, l) { l = $c[1]; for (i = 2; i <= n; i++) l = l "\t" $c[i]; print l }
    /^#/ { next } !h { for (i = 1; i <= NF; i++) if ($i ~ re) c[++n] = i; h = 1; out(); next }
    $1 != id { q++; id = $1 } q == p { out() } q > p { exit }' "$1"
}
# value TABLE P NAME: the column NAME of point number P of a collected table, or, when NAME is
# a single-valued key of the sweep, its value
value() {
  awk -F'\t' -v p="$2" -v n="$3" 'index($0, "# base." n " = ") == 1 { b = substr($0, length(n) + 11) }
    /^#/ { next } !h { for (i = 1; i <= NF; i++) if ($i == n) c = i; h = 1; next }
    $1 != id { q++; id = $1 } q == p { if (c) b = $c; exit } END { print b }' "$1"
}
points() { sed -n 's/^# points = //p' "$1"; }
# the label of parameter set P of a time figure
label_fig1a() { echo "eps=$(value "$1" "$2" collisions.epsilon) T_g=$(value "$1" "$2" gas.T_g)"; }
label_fig1b() { echo "akappa=$(value "$1" "$2" collisions.akappa) T_g=$(value "$1" "$2" gas.T_g)"; }
label_fig2() { echo "eps=$(value "$1" "$2" collisions.epsilon) T_g=$(value "$1" "$2" gas.T_g)"; }

# curves NAME P: append to $out the blocks of parameter set P of time figure NAME: a DSMC block
# (its time series at the printed precision, 6 digits), an evolve block and the analytic T_1
# (Eq. Tempconst for constant eps, EqT1 for viscoelastic). Figs. 1a, 1b also an average
# block: per species of the DSMC's table its time average T_k over t > transient, T_k_err,
# rel_err = T_k_err/T_k and err_flag. Fig. 2 also the Sonine closure's evolve block
# (theory.closure = sonine: t, T_k, a2_k) and a deviation block: per species of the DSMC's
# table its T_k and T_k_err (the average over t > transient) and the averages of both evolve
# runs over the same sample times.
curves() {
  d=$T/$1-dsmc.tsv e=$T/$1-evolve.tsv p=$2
  label=$(label_$1 "$d" $p)
  pick "$T/$1-dsmc.temperature.tsv" $p 't_sample|T_[0-9]+' > "$work/dt.tsv"
  pick "$d" $p 'k|N_k|T_k|T_k_err|err_flag' > "$work/d.tsv"
  pick "$e" $p 't|T_[0-9]+' > "$work/e.tsv"
  transient=$(value "$d" $p transient)
  ks=$(head -n 1 "$work/dt.tsv" | tr '\t' '\n' | sed -n 's/^T_//p' | tr '\n' ' ')
  {
    printf '# block dsmc %s: t then T_k for k =  %s\n' "$label" "${ks% }"
    awk -F'\t' 'NR == 1 { printf "t"; for (i = 2; i <= NF; i++) printf "\t%s", $i; printf "\n"; next }
      { printf "%g", $1; for (i = 2; i <= NF; i++) printf "\t%g", $i; printf "\n" }
      END { printf "\n\n" }' "$work/dt.tsv"
    printf '# block evolve %s (stepper %s)\n' "$label" "$(value "$e" $p stepper)"
    cat "$work/e.tsv"
    printf '\n\n# block analytic %s: T_1 = B T_g\nt\tT_1\n0\t%s\n%s\t%s\n\n\n' "$label" \
      "$(value "$T/$1-steady.tsv" $p T1_single)" "$(value "$e" $p t_stop)" "$(value "$T/$1-steady.tsv" $p T1_single)"
  } >> "$out"
  if [ "$1" != fig2 ]; then # Fig. 2 has these numbers in its deviation block
    printf '# block average %s: the DSMC time average over t > %s and its error (rel_err = T_k_err/T_k)\n' \
      "$label" "$transient" >> "$out"
    awk -F'\t' '$1 == "k" { for (i = 1; i <= NF; i++) c[$i] = i; print "k\tN_k\tT_k_dsmc\tT_k_err\trel_err\terr_flag"; next }
      { printf "%s\t%s\t%s\t%s\t%.3g\t%s\n", $1, $c["N_k"], $c["T_k"], $c["T_k_err"], $c["T_k_err"] / $c["T_k"], $c["err_flag"] }
      END { printf "\n\n" }' "$work/d.tsv" >> "$out"
  else
    pick "$T/$1-sonine.tsv" $p 't|T_[0-9]+|a2_[0-9]+' > "$work/es.tsv"
    {
      printf '# block sonine evolve %s (theory.closure = sonine, stepper %s): t, T_k, a2_k\n' "$label" \
        "$(value "$T/$1-sonine.tsv" $p stepper)"
      cat "$work/es.tsv"
      printf '\n\n# block deviation %s: the theories against the DSMC, averages over t > %s\n' "$label" "$transient"
      awk -F'\t' -v t0="$transient" 'FNR == 1 { f++ }
        $1 == "k" || $1 == "t" { for (i = 1; i <= NF; i++) c[f, $i] = i; next }
        f == 1 { k[++n] = $1; T[$1] = $c[1, "T_k"]; E[$1] = $c[1, "T_k_err"]; next }
        $1 > t0 + 1e-6 { m[f]++; for (j = 1; j <= n; j++) S[f, k[j]] += $c[f, "T_" k[j]] }
        END { print "k\tT_k_dsmc\tT_k_err\tT_k_maxwell\tT_k_sonine\tdev_maxwell\tdev_sonine\trel_err"
          for (j = 1; j <= n; j++) { q = k[j]; M = S[2, q] / m[2]; Z = S[3, q] / m[3]
            printf "%s\t%s\t%s\t%.9g\t%.9g\t%.4g\t%.4g\t%.3g\n", q, T[q], E[q], M, Z, M / T[q] - 1, Z / T[q] - 1, E[q] / T[q] } }' \
        "$work/d.tsv" "$work/e.tsv" "$work/es.tsv"
      printf '\n\n'
    } >> "$out"
  fi
  printf '# wall_s %s = %.0f (dsmc %s grains)\n' "$label" "$(value "$d" $p wall_s)" "$(value "$d" $p N)" >> "$work/walls"
}

# figure NAME: header, then the blocks, then the plot
begin() { out=$work/$1.tsv; : > "$out"; : > "$work/walls"; }
finish() {
  { printf '# %s figure %s (figures/figures.sh %s)\n' "$("$bin" --version 2>/dev/null | head -1)" "$1" "$scale"
    h=$(inputs "$1" "$scale"); printf '# inputs = %s (md5 of sources %s, figures/figures.sh, %s, scale %s)\n' \
      "$h" "$srcsum" "$(sed 's/ /, /g' "$work/inputs-files")" "$scale"
    cat "$work/walls"; cat "$work/$1.tsv"; } > "$TABLES/$1$sfx.tsv.tmp"
  mv "$TABLES/$1$sfx.tsv.tmp" "$TABLES/$1$sfx.tsv"
  gnuplot -e "data='$TABLES/$1$sfx.tsv'; out='$PLOTS/$1$sfx.tmp'; scale='$scale'" "figures/$1.gp"
  for f in png pdf; do mv "$PLOTS/$1$sfx.tmp.$f" "$PLOTS/$1$sfx.$f"; done
  echo "figures: $1 done ($(( $(date +%s) - start )) s so far)"
}

for f in fig1a fig1b fig2; do
  begin $f
  p=1; while [ $p -le "$(points "$T/$f-dsmc.tsv")" ]; do curves $f $p; p=$((p + 1)); done
  finish $f
done

# steady T_k/T_1 against k: DSMC (all species, error bars T_k_err), the full K-species
# theory at the DSMC's K and at K = 669, the single equation EqT1 (T_k = T_1), the Sonine
# closure at both K, and the deviation of both closures' T_k from the DSMC's at its K
begin fig-steady
d=$T/fig-steady-dsmc.tsv s=$T/fig-steady-steady.tsv
K=$(value "$d" 1 K)
{
  printf '# block dsmc eps=0.7 T_g=1 K=%s: T_k/T_1 with its error (T_k_err/T_1)\n' "$K"
  printf 'k\tN_k\tT_k_over_T_1\terr\tT_k\tT_k_err\n'
  pick "$d" 1 'k|N_k|T_k|T_k_err' |
    awk -F'\t' '$1 == "k" { next } { if (!T1) T1 = $3; printf "%s\t%s\t%.9g\t%.3g\t%s\t%s\n", $1, $2, $3 / T1, $4 / T1, $3, $4 }'
  printf '\n\n'
} > "$work/dsmc-block.tsv"
cat "$work/dsmc-block.tsv" >> "$out"
printf '# wall_s steady = %.0f (dsmc %s grains)\n' "$(value "$d" 1 wall_s)" "$(value "$d" 1 N)" > "$work/walls"
# the steady points: K = the DSMC's first, K = 669 last (the same one when both are 669)
n=$(points "$s")
[ "$(value "$s" 1 K)" = "$K" ] && [ "$(value "$s" "$n" K)" = 669 ] ||
  { echo "figures: $s: K = $(value "$s" 1 K) and $(value "$s" "$n" K), not the DSMC's $K and 669" >&2; exit 1; }
pick "$s" 1 'k|T_k|T_k_maxwell' > "$work/s-$K.tsv"
pick "$s" "$n" 'k|T_k|T_k_maxwell' > "$work/s-669.tsv"
# ratio COLUMN FILE: k and T_k/T_1 of the column COLUMN (by name) of a steady table
ratio() { awk -F'\t' -v n="$1" '$1 == "k" { for (i = 1; i <= NF; i++) if ($i == n) j = i; next }
  { if (!T1) T1 = $j; printf "%s\t%.12g\n", $1, $j / T1 }' "$2"; }
for KK in $K 669; do # theory.closure = sonine: the Sonine T_k and the Maxwellian T_k_maxwell
  { printf '# block theory full K=%s\nk\tT_k_over_T_1\n' "$KK"; ratio T_k_maxwell "$work/s-$KK.tsv"
    printf '\n\n'; } >> "$out"
done
printf '# block single equation EqT1: T_k = T_1 = %s (full system T_1 = %s)\nk\tT_k_over_T_1\n1\t1\n669\t1\n\n\n' \
  "$(value "$s" "$n" T1_single)" "$(value "$s" "$n" T1_full)" >> "$out"
for KK in $K 669; do
  { printf '# block sonine full K=%s (theory.closure = sonine)\nk\tT_k_over_T_1\n' "$KK"; ratio T_k "$work/s-$KK.tsv"
    printf '\n\n'; } >> "$out"
done
{ printf '# block deviation K=%s: both closures T_k against the DSMC T_k\n' "$K"
  printf 'k\tN_k\tdev_maxwell\tdev_sonine\trel_err\n'
  awk -F'\t' 'FNR == 1 { f++ } /^#/ { next } $1 == "k" { for (i = 1; i <= NF; i++) c[f, $i] = i; next }
    f == 1 { M[$1] = $c[1, "T_k_maxwell"]; S[$1] = $c[1, "T_k"]; next }
    /^$/ { next }
    { printf "%s\t%s\t%.4g\t%.4g\t%.3g\n", $1, $2, M[$1] / $c[2, "T_k"] - 1, S[$1] / $c[2, "T_k"] - 1, $c[2, "T_k_err"] / $c[2, "T_k"] }' \
    "$work/s-$K.tsv" "$work/dsmc-block.tsv"
  printf '\n\n'; } >> "$out"
finish fig-steady
echo "figures: done in $(( $(date +%s) - start )) s: tables/fig*$sfx.tsv, plots/fig*$sfx.png and .pdf"
