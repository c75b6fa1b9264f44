#!/bin/sh
# figures/figures.sh [default|paper|check]: the paper's Figs. 1a, 1b, 2 and the steady T_k/T_1
# against k, DSMC and theory on the same axes, from scenes/fig1a.ini, fig1b.ini, fig2.ini.
# Data: tables/fig*.tsv (blocks separated by two blank lines, one per curve set, each headed
# by a "# block" line; gnuplot's `index`); plots: plots/fig*.png and .pdf (figures/fig*.gp).
# SCALE=paper runs the DSMC at the paper's N1 = 3e8 (kmax = 669 for Fig. 1; Fig. 2 with
# 1.5e7 grains per species) and names its outputs fig*-paper.tsv, .png, .pdf.
# Every table records in its "# inputs = " line the md5 of what it and its plots are made
# from (inputs(), below); `check` (run first by every run too) names each table whose line is
# not the current one, and exits 1 when a default-scale table is stale or missing.
# Environment: DG_BIN (default bin/dustgas), DG_TABLES (tables), DG_PLOTS (plots), DG_CACHE
# (figures/cache). Each parameter set's blocks are kept in DG_CACHE under a key of the
# program's source checksum, this script, the scene file and the overrides, with a checksum:
# an interrupted run, started again, redoes only the parameter sets it had not finished (an
# entry truncated or changed counts as not finished).
set -eu
cd "$(dirname "$0")/.."
scale=${1:-default}
bin=${DG_BIN:-bin/dustgas}
TABLES=${DG_TABLES:-tables}
PLOTS=${DG_PLOTS:-plots}
CACHE=${DG_CACHE:-figures/cache}
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
case $scale in
  default) big1=""; big2=""; sfx="" ;;
  paper) big1="dsmc.N1=3e8 mixture.kmax=669 dsmc.max_updates=1e12"
         big2="dsmc.N1=1.5e7 dsmc.max_updates=1e12"; sfx=-paper ;;
  check) ;;
  *) echo "figures: SCALE must be default, paper or check, not '$scale'" >&2; exit 2 ;;
esac
start=$(date +%s)
srcsum=$("$bin" --version | sed -n 's/.* sources //p')
sources="$srcsum $(md5sum < figures/figures.sh)"

# inputs NAME SCALE: the md5 of what figure NAME's table and plots at SCALE are made from: the
# program's sources checksum, this script, the figure's gnuplot files (NAME.gp and what it
# loads) and its scene
inputs() {
  sc=scenes/$1.ini; [ "$1" = fig-steady ] && sc=scenes/fig1a.ini
  gp="figures/$1.gp $(sed -n 's/^load "\(.*\)"$/\1/p' "figures/$1.gp")"
  { printf '%s %s\n' "$srcsum" "$2"; cat figures/figures.sh $gp "$sc"; } | md5sum | cut -c1-32
  echo "$gp $sc" | tr -s ' ' > "$work/inputs-files"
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
mkdir -p "$TABLES" "$PLOTS" "$CACHE"

# A cache entry: KEY.blk (the blocks), KEY.wall (the wall line) and, written last, KEY.sum
# (the md5 of both): an entry is used only when complete and unchanged, else run again.
entry_sum() { cat "$CACHE/$key.blk" "$CACHE/$key.wall" 2>/dev/null | md5sum | cut -c1-32; }
# cached KEYTEXT...: true (and appends the kept blocks and wall line) when a parameter set with
# this key was finished before; else sets $key for store()
cached() {
  key=$(printf '%s\n' "$sources" "$*" | cat - "$scene" | md5sum | cut -c1-16)
  if [ "$(cat "$CACHE/$key.sum" 2>/dev/null)" != "$(entry_sum)" ] || [ ! -f "$CACHE/$key.sum" ]; then
    [ -f "$CACHE/$key.blk" ] && echo "figures: $label: $CACHE/$key.blk incomplete or changed" >&2
    echo "figures: $label: running ($(date +%H:%M))" >&2; return 1
  fi
  cat "$CACHE/$key.blk" >> "$out"; cat "$CACHE/$key.wall" >> "$work/walls"
  echo "figures: $label: kept from $CACHE/$key.blk" >&2
}
# store BLOCKFILE WALLLINE: keep a finished parameter set's blocks under $key, then append them
store() {
  printf '%s\n' "$2" > "$CACHE/$key.wall.tmp" && mv "$CACHE/$key.wall.tmp" "$CACHE/$key.wall"
  cp "$1" "$CACHE/$key.blk.tmp" && mv "$CACHE/$key.blk.tmp" "$CACHE/$key.blk"
  entry_sum > "$CACHE/$key.sum.tmp" && mv "$CACHE/$key.sum.tmp" "$CACHE/$key.sum"
  cat "$1" >> "$out"; printf '%s\n' "$2" >> "$work/walls"
}

# dataset NAME.h5 PATH: the dataset as rows of numbers
dataset() { h5dump -y -w 0 -d "$2" -o "$work/ds.txt" "$1" >/dev/null && tr -d ',' < "$work/ds.txt" | sed '/^ *$/d'; }

# curves OUT SCENE LABEL overrides...: append a DSMC block, an evolve block and the analytic
# T_1 (Eq. Tempconst for constant eps, EqT1 for viscoelastic) for one parameter set; $big (the
# SCALE=paper overrides) applies to all, so the theory has the DSMC's K. With son = 0 (Figs.
# 1a, 1b) also an average block: per species of the DSMC's table its time average T_k over
# t > transient, T_k_err, rel_err = T_k_err/T_k and err_flag. With son = 1 (Fig. 2)
# also the Sonine closure's evolve block (theory.closure = sonine: t, T_k, a2_k) and a
# deviation block: per species of the DSMC's table its T_k and T_k_err (the average over
# t > transient) and the averages of both evolve runs over the same sample times.
curves() {
  out=$1 scene=$2 label=$3; shift 3
  cached "$label" "$@" $big && return 0
  t0=$(date +%s); : > "$work/c.blk"
  "$bin" dsmc "$scene" "$@" $big -o "$work/d.h5" > "$work/d.tsv" || exit 1
  ks=$(dataset "$work/d.h5" /observables/temperature/species | tr -s ' \n' ' ')
  {
    printf '# block dsmc %s: t then T_k for k = %s\n' "$label" "$ks"
    printf 't'; for k in $ks; do printf '\tT_%s' "$k"; done; printf '\n'
    dataset "$work/d.h5" /observables/temperature/time | tr -s ' ' '\n' | sed '/^$/d' > "$work/t.txt"
    dataset "$work/d.h5" /observables/temperature/value | paste -d ' ' "$work/t.txt" - |
      awk '{ printf "%s", $1; for (i = 2; i <= NF; i++) printf "\t%s", $i; printf "\n" }'
    printf '\n\n'
  } >> "$work/c.blk"
  "$bin" evolve "$scene" "$@" $big > "$work/e.tsv"
  {
    printf '# block evolve %s (stepper %s)\n' "$label" "$(sed -n 's/^# stepper = //p' "$work/e.tsv")"
    grep -v '^#' "$work/e.tsv"
    printf '\n\n'
  } >> "$work/c.blk"
  "$bin" steady "$scene" "$@" $big output.full=0 > "$work/s.tsv"
  T1=$(sed -n 's/^# T1_single = //p' "$work/s.tsv")
  tend=$(sed -n 's/^# t_stop = //p' "$work/e.tsv")
  printf '# block analytic %s: T_1 = B T_g\nt\tT_1\n0\t%s\n%s\t%s\n\n\n' "$label" "$T1" "$tend" "$T1" >> "$work/c.blk"
  if [ "$son" = 0 ]; then # Fig. 2 has these numbers in its deviation block
    printf '# block average %s: the DSMC time average over t > %s and its error (rel_err = T_k_err/T_k)\n' \
      "$label" "$(sed -n 's/^# transient = //p' "$work/d.tsv")" >> "$work/c.blk"
    awk -F'\t' '/^#/ { next } $1 == "k" { for (i = 1; i <= NF; i++) c[$i] = i; print "k\tN_k\tT_k_dsmc\tT_k_err\trel_err\terr_flag"; next }
      { printf "%s\t%s\t%s\t%s\t%.3g\t%s\n", $1, $c["N_k"], $c["T_k"], $c["T_k_err"], $c["T_k_err"] / $c["T_k"], $c["err_flag"] }
      END { printf "\n\n" }' "$work/d.tsv" >> "$work/c.blk"
  fi
  if [ "$son" = 1 ]; then
    "$bin" evolve "$scene" "$@" $big theory.closure=sonine > "$work/es.tsv"
    {
      printf '# block sonine evolve %s (theory.closure = sonine, stepper %s): t, T_k, a2_k\n' "$label" \
        "$(sed -n 's/^# stepper = //p' "$work/es.tsv")"
      grep -v '^#' "$work/es.tsv"
      printf '\n\n# block deviation %s: the theories against the DSMC, averages over t > %s\n' "$label" \
        "$(sed -n 's/^# transient = //p' "$work/d.tsv")"
      awk -F'\t' -v t0="$(sed -n 's/^# transient = //p' "$work/d.tsv")" 'FNR == 1 { f++ } /^#/ { next }
        $1 == "k" || $1 == "t" { for (i = 1; i <= NF; i++) c[f, $i] = i; next }
        f == 1 { k[++n] = $1; T[$1] = $c[1, "T_k"]; E[$1] = $c[1, "T_k_err"]; next }
        $1 > t0 + 1e-6 { m[f]++; for (j = 1; j <= n; j++) S[f, k[j]] += $c[f, "T_" k[j]] }
        END { print "k\tT_k_dsmc\tT_k_err\tT_k_maxwell\tT_k_sonine\tdev_maxwell\tdev_sonine\trel_err"
          for (j = 1; j <= n; j++) { q = k[j]; M = S[2, q] / m[2]; Z = S[3, q] / m[3]
            printf "%s\t%s\t%s\t%.9g\t%.9g\t%.4g\t%.4g\t%.3g\n", q, T[q], E[q], M, Z, M / T[q] - 1, Z / T[q] - 1, E[q] / T[q] } }' \
        "$work/d.tsv" "$work/e.tsv" "$work/es.tsv"
      printf '\n\n'
    } >> "$work/c.blk"
  fi
  store "$work/c.blk" "$(printf '# wall_s %s = %d (dsmc %s)' "$label" $(( $(date +%s) - t0 )) \
    "$(sed -n 's/^# N = //p' "$work/d.tsv") grains")"
}

# figure NAME: header, then the blocks, then the plot
begin() { : > "$work/$1.tsv"; : > "$work/walls"; }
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

# three NAME SCENE BIG SON "LABEL|OVERRIDES"...: a time figure of three parameter sets (SON:
# son of curves)
three() {
  name=$1 scene=$2 big=$3 son=$4; shift 4
  begin "$name"
  for set in "$@"; do
    curves "$work/$name.tsv" "$scene" "${set%%|*}" ${set#*|}
  done
  finish "$name"
}
three fig1a scenes/fig1a.ini "$big1" 0 "eps=0.9 T_g=2|collisions.epsilon=0.9 gas.T_g=2" \
  "eps=0.7 T_g=1|collisions.epsilon=0.7 gas.T_g=1" "eps=0.5 T_g=0.5|collisions.epsilon=0.5 gas.T_g=0.5"
three fig1b scenes/fig1b.ini "$big1" 0 "akappa=0.1 T_g=2|gas.T_g=2" "akappa=0.1 T_g=1|gas.T_g=1" \
  "akappa=0.1 T_g=0.5|gas.T_g=0.5"
three fig2 scenes/fig2.ini "$big2" 1 "eps=0.9 T_g=1|collisions.epsilon=0.9" \
  "eps=0.7 T_g=1|collisions.epsilon=0.7" "eps=0.5 T_g=1|collisions.epsilon=0.5"

# steady T_k/T_1 against k: DSMC (all species, error bars T_k_err), the full K-species
# theory at the DSMC's K and at K = 669, the single equation EqT1 (T_k = T_1), the Sonine
# closure at both K, and the deviation of both closures' T_k from the DSMC's at its K
big=$big1
begin fig-steady
out=$work/fig-steady.tsv scene=scenes/fig1a.ini label=steady
if ! cached steady output.species=all $big; then
  t0=$(date +%s)
  "$bin" dsmc "$scene" output.species=all $big > "$work/d.tsv" || exit 1
  {
    printf '# block dsmc eps=0.7 T_g=1 K=%s: T_k/T_1 with its error (T_k_err/T_1)\n' \
      "$(sed -n 's/^# K = //p' "$work/d.tsv")"
    printf 'k\tN_k\tT_k_over_T_1\terr\tT_k\tT_k_err\n'
    awk -F'\t' '/^#/ || $1 == "k" { next } { if (!T1) T1 = $3; printf "%s\t%s\t%.9g\t%.3g\t%s\t%s\n", $1, $2, $3 / T1, $4 / T1, $3, $4 }' "$work/d.tsv"
    printf '\n\n'
  } > "$work/c.blk"
  store "$work/c.blk" "$(printf '# wall_s steady = %d (dsmc %s grains)' $(( $(date +%s) - t0 )) \
    "$(sed -n 's/^# N = //p' "$work/d.tsv")")"
fi
K=$(sed -n 's/^# block dsmc .* K=\([0-9]*\):.*/\1/p' "$out")
# ratio COLUMN FILE: k and T_k/T_1 of the column COLUMN (by name) of a steady table
ratio() { awk -F'\t' -v n="$1" '/^#/ { next } $1 == "k" { for (i = 1; i <= NF; i++) if ($i == n) j = i; next }
  { if (!T1) T1 = $j; printf "%s\t%.12g\n", $1, $j / T1 }' "$2"; }
for KK in $K 669; do # theory.closure = sonine: the Sonine T_k and the Maxwellian T_k_maxwell
  "$bin" steady scenes/fig1a.ini mixture.kmax=$KK theory.closure=sonine output.species=all > "$work/s-$KK.tsv"
  { printf '# block theory full K=%s\nk\tT_k_over_T_1\n' "$KK"; ratio T_k_maxwell "$work/s-$KK.tsv"
    printf '\n\n'; } >> "$work/fig-steady.tsv"
done
T1s=$(sed -n 's/^# T1_single = //p' "$work/s-669.tsv"); T1f=$(sed -n 's/^# T1_full = //p' "$work/s-669.tsv")
printf '# block single equation EqT1: T_k = T_1 = %s (full system T_1 = %s)\nk\tT_k_over_T_1\n1\t1\n669\t1\n\n\n' "$T1s" "$T1f" >> "$work/fig-steady.tsv"
for KK in $K 669; do
  { printf '# block sonine full K=%s (theory.closure = sonine)\nk\tT_k_over_T_1\n' "$KK"; ratio T_k "$work/s-$KK.tsv"
    printf '\n\n'; } >> "$work/fig-steady.tsv"
done
sed -n '1,/^$/p' "$out" > "$work/dsmc-block.tsv" # the DSMC block, first in the table
{ printf '# block deviation K=%s: both closures T_k against the DSMC T_k\n' "$K"
  printf 'k\tN_k\tdev_maxwell\tdev_sonine\trel_err\n'
  awk -F'\t' 'FNR == 1 { f++ } /^#/ { next } $1 == "k" { for (i = 1; i <= NF; i++) c[f, $i] = i; next }
    f == 1 { M[$1] = $c[1, "T_k_maxwell"]; S[$1] = $c[1, "T_k"]; next }
    /^$/ { next }
    { printf "%s\t%s\t%.4g\t%.4g\t%.3g\n", $1, $2, M[$1] / $c[2, "T_k"] - 1, S[$1] / $c[2, "T_k"] - 1, $c[2, "T_k_err"] / $c[2, "T_k"] }' \
    "$work/s-$K.tsv" "$work/dsmc-block.tsv"
  printf '\n\n'; } >> "$work/fig-steady.tsv"
finish fig-steady
echo "figures: done in $(( $(date +%s) - start )) s: tables/fig*$sfx.tsv, plots/fig*$sfx.png and .pdf"
