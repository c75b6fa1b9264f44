#!/bin/sh
# cli_figures.sh: figures/figures.sh (`make figures`) at a reduced DSMC size (DG_FIG_SET), into
# a temporary folder: every table has its blocks in the documented order (docs/figures.md),
# Fig. 2's deviation blocks hold finite relative deviations, Figs. 1(a), 1(b)'s average blocks
# the DSMC's own T_k and T_k_err (those `dustgas dsmc` prints), and every plot is written; a
# second run keeps every sweep point (no point file written again) and writes the same
# tables; with one point file removed and one truncated, only those two points run again and
# the tables are the same but for their wall times (the DSMC is seeded). `figures.sh check`
# passes on fresh tables, names a table whose inputs line is not the current one, and passes
# on the committed default-scale tables (it fails once src/, the Makefile, figures/ or a
# figure's manifest changes until `make figures` is run). DG_BIN is the binary under test;
# DG_QUICK=1 (sanitizer build) runs nothing here (the script runs the optimised build).
[ -n "${DG_QUICK:-}" ] && exit 0
bin=${DG_BIN:-bin/dustgas}
bin=$(cd "$(dirname "$bin")" && pwd)/$(basename "$bin")
dir=$(mktemp -d); trap 'rm -rf "$dir"' EXIT
pass() { echo "PASS $1"; }
fail() { echo "FAIL $1: $2"; }

# every DSMC made short (set in copies of the figure manifests; at the manifests' N1 every
# species of Fig. 1 up to k = 100 has grains, so the DSMC's K is fig-steady's K = 100)
small="dsmc.t_end=2 dsmc.transient=1"
run() { # OUTDIR: figures.sh default into OUTDIR/tables, OUTDIR/plots; stderr in OUTDIR/err
  mkdir -p "$1"
  DG_BIN="$bin" DG_TABLES="$1/tables" DG_PLOTS="$1/plots" DG_FIG_WORK="$dir/work" DG_FIG_SET="$small" \
    sh figures/figures.sh default > "$1/out" 2> "$1/err"
}
blocks() { grep '^# block' "$1" | cut -d' ' -f3 | tr '\n' ' '; }
points=$dir/work/default/work
# point N (1, 2, ...) of sweep NAME: its point file
point() { echo "$points/$1/points/$(awk -F'\t' -v n="$2" '/^#/ || $1 == "run_id" { next } ++i == n { print $1 }' "$points/$1/jobs.tsv").tsv"; }

run "$dir/a"; rc=$?
bad=""
for f in fig1a fig1b fig2; do
  want="dsmc evolve analytic average dsmc evolve analytic average dsmc evolve analytic average "
  [ $f = fig2 ] && want="dsmc evolve analytic sonine deviation dsmc evolve analytic sonine deviation dsmc evolve analytic sonine deviation "
  [ "$(blocks "$dir/a/tables/$f.tsv")" = "$want" ] || bad="$bad $f:[$(blocks "$dir/a/tables/$f.tsv")]"
  [ "$(grep -c '^# wall_s' "$dir/a/tables/$f.tsv")" -eq 3 ] || bad="$bad $f:wall"
done
# Fig. 2's deviation blocks: a row per species of the DSMC (k = 1, 2, 5, 10, 20), every
# deviation a finite relative number (a column read at the wrong place gives 1 or more, or NaN)
dev=$(awk -F'\t' '/^# block deviation/ { b = 1; next } /^$/ { b = 0 } b && $1 != "k" { n++; for (i = 6; i <= 8; i++) if (!($i + 0 == $i && $i > -0.2 && $i < 0.2)) bad++ }
  END { printf "%d %d", n, bad }' "$dir/a/tables/fig2.tsv")
[ "$dev" = "15 0" ] || bad="$bad fig2:deviation[$dev]"
# Figs. 1(a), 1(b)'s average blocks: a row per species of the DSMC's table with its T_k and
# T_k_err (the same run as a sweep point, as `dustgas dsmc` prints it) and rel_err their ratio to its 3 printed digits (rounding: at most half a unit of the third
# digit, 5e-3 relative)
# shellcheck disable=SC2086
"$bin" dsmc scenes/fig1a.ini collisions.epsilon=0.9 gas.T_g=2 $small > "$dir/d.tsv" 2> /dev/null
avg=$(awk -F'\t' 'FNR == 1 { f++ } f == 1 && /^# block average eps=0.9/ { b = 1; next } f == 1 && /^$/ { b = 0 }
  f == 1 && b && $1 != "k" { n++; T[$1] = $3; E[$1] = $4; r = $4 / $3; if ($5 + 0 == 0 || (r - $5) / $5 > 5e-3 || ($5 - r) / $5 > 5e-3) bad++ }
  f == 2 && /^[0-9]/ { m++; if (T[$1] != $3 || E[$1] != $4) bad++ }
  END { printf "%d %d", (n == m && n > 0), bad }' "$dir/a/tables/fig1a.tsv" "$dir/d.tsv")
[ "$avg" = "1 0" ] || bad="$bad fig1a:average[$avg]"
[ "$(blocks "$dir/a/tables/fig-steady.tsv")" = "dsmc theory theory single sonine sonine deviation " ] ||
  bad="$bad fig-steady:[$(blocks "$dir/a/tables/fig-steady.tsv")]"
for f in fig1a fig1b fig2 fig-steady; do
  for e in png pdf; do [ -s "$dir/a/plots/$f.$e" ] || bad="$bad $f.$e"; done
done
left=$(find "$dir/a/tables" "$dir/a/plots" -name "*.tmp*" | wc -l)
if [ "$rc" -eq 0 ] && [ -z "$bad" ] && [ "$left" -eq 0 ]; then
  pass "figures.sh writes four tables with their blocks in order and eight plots"
else fail "figures.sh run" "rc=$rc missing or out of order:$bad; temporary files $left; $(tail -n 3 "$dir/a/err")"; fi

touch "$dir/mark"; sleep 1
run "$dir/b"; rc=$?
same=1; for f in fig1a fig1b fig2 fig-steady; do cmp -s "$dir/a/tables/$f.tsv" "$dir/b/tables/$f.tsv" || same=0; done
np=$(find "$points" -path '*/points/*.tsv' | wc -l); new=$(find "$points" -path '*/points/*' -newer "$dir/mark" | wc -l)
if [ "$rc" -eq 0 ] && [ "$same" -eq 1 ] && [ "$np" -eq 33 ] && [ "$new" -eq 0 ]; then
  pass "a second run keeps all 33 sweep points (none written again), same tables"
else fail "rerun" "rc=$rc same=$same points=$np written again=$new $(tail -n 3 "$dir/b/err")"; fi

# remove the point file of Fig. 1(b)'s second DSMC parameter set and truncate Fig. 2's third
# (as a full disk or a killed copy would): only those two run again
rm -f "$(point fig1b-dsmc 2)"
head -n 20 "$(point fig2-dsmc 3)" > "$dir/half" && cat "$dir/half" > "$(point fig2-dsmc 3)"
touch "$dir/mark"; sleep 1
run "$dir/c"; rc=$?
same=1; for f in fig1a fig1b fig2 fig-steady; do
  grep -v '^# wall_s' "$dir/a/tables/$f.tsv" > "$dir/x"; grep -v '^# wall_s' "$dir/c/tables/$f.tsv" > "$dir/y"
  cmp -s "$dir/x" "$dir/y" || same=0
done
new=$(find "$points" -path '*/points/*' -newer "$dir/mark" | sort | tr '\n' ' ')
want=$(printf '%s\n' "$(point fig1b-dsmc 2)" "$(point fig2-dsmc 3)" | sort | tr '\n' ' ')
if [ "$rc" -eq 0 ] && [ "$same" -eq 1 ] && [ "$new" = "$want" ]; then
  pass "a removed and a truncated point file: only those two points run again, same blocks"
else fail "partial rerun" "rc=$rc same=$same written again: '$new', want '$want'"; fi

# the staleness check: fresh tables pass; one whose inputs line is not the current one (as
# after a change of the sources or of figures/) is named and fails the check
check() { DG_BIN="$bin" DG_TABLES="$1/tables" DG_PLOTS="$1/plots" sh figures/figures.sh check > "$1/check" 2>&1; }
check "$dir/a"; rc=$?
sed 's/^# inputs = [0-9a-f]*/# inputs = 0123/' "$dir/a/tables/fig2.tsv" > "$dir/c/tables/fig2.tsv"
check "$dir/c"; rc2=$?
if [ "$rc" -eq 0 ] && grep -q "current: 4 table" "$dir/a/check" && [ "$rc2" -eq 1 ] &&
   [ "$(grep -c 'stale' "$dir/c/check")" -eq 1 ] && grep -q "stale: $dir/c/tables/fig2.tsv" "$dir/c/check"; then
  pass "figures.sh check: fresh tables current, a changed inputs line named stale (exit 1)"
else fail "figures.sh check" "rc=$rc rc2=$rc2 $(cat "$dir/a/check" "$dir/c/check")"; fi
DG_BIN="$bin" sh figures/figures.sh check > "$dir/committed" 2>&1; rc=$?
if [ "$rc" -eq 0 ]; then pass "the committed default-scale figure tables and plots are what the current code writes"
else fail "committed figures stale (run make figures)" "$(grep -v 'paper scale' "$dir/committed")"; fi

DG_TABLES="$dir/t" DG_PLOTS="$dir/p" DG_FIG_WORK="$dir/k" sh figures/figures.sh huge > /dev/null 2> "$dir/err"; rc=$?
if [ "$rc" -eq 2 ] && grep -q "SCALE must be default, paper or check" "$dir/err"; then pass "an unknown SCALE: exit 2, named"
else fail "unknown SCALE" "rc=$rc $(cat "$dir/err")"; fi
