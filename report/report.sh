#!/bin/sh
# report/report.sh: the error-against-run-time and stability report, report/REPORT.md with its
# tables (report/*.tsv) and plots (report/*.png, report/*.gp). Every engine run is a point of
# a sweep manifest report/<name>.ini (the keys of scenes/fig1a.ini with each case's keys as
# lists): sweeps/run.sh validates them, runs their points into DG_REPORT_WORK/<form>/work
# (default report/work; form full, or quick with QUICK=1) and collects them into
# DG_REPORT_WORK/<form>/tables/<name>.tsv; every row and table of the report is computed from
# those (a point's message, e.g. the refusal of a known failing case, from its point file).
# The sweep's resume rule is the only cache: a complete point file is kept, a missing or
# truncated one is run again, and a change of the program's sources reruns every point.
# Two stages and repeats: the DSMC error runs (dsmc-error.ini) give each run's N_k, written
# as list files (DG_REPORT_WORK/<form>/lists/<md5 of the file>.txt) that a second manifest,
# written here (DG_REPORT_WORK/<form>/manifests/dsmc-error-sonine.ini), runs the Sonine
# closure for; the ODE work-precision manifests (ode-mild.ini, ode-stiff.ini) run into three
# work folders (work, repeat-2, repeat-3; QUICK=1: one), the wall time the least of the three.
# QUICK=1: a reduced form (under 2 minutes) that tests/cli_report.sh runs: copies of the
# manifests in DG_REPORT_WORK/quick/manifests, each key under a "; quick: key = value" line
# set to that value. Environment: DG_BIN (default bin/dustgas), DG_REPORT (output folder,
# default report), DG_REPORT_WORK (default report/work), DG_JOBS (points run at once,
# default 1: the report measures wall times).
set -eu
cd "$(dirname "$0")/.."
bin=${DG_BIN:-bin/dustgas}
quick=${QUICK:-0}
out=${DG_REPORT:-report}
form=full; [ "$quick" = 1 ] && form=quick
W=${DG_REPORT_WORK:-report/work}/$form
TB=$W/tables
mkdir -p "$out" "$W/manifests" "$W/lists"
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
start=$(date +%s)
say() { echo "report: $* ($(( $(date +%s) - start )) s)" >&2; }
# reldev A B: |A/B - 1|
reldev() { awk -v a="$1" -v b="$2" 'BEGIN { d = a / b - 1; printf "%.3g", d < 0 ? -d : d }'; }
le() { awk -v a="$1" -v b="$2" 'BEGIN { exit !(a + 0 <= b + 0) }'; }

# ---- the sweeps ------------------------------------------------------------------------------
# manifest NAME: the path of manifest NAME of this form (QUICK=1: a copy with the quick values)
manifest() {
  [ "$quick" = 1 ] || { echo "report/$1.ini"; return; }
  m=$W/manifests/$1.ini
  { printf '; report/report.sh QUICK=1: report/%s.ini with its quick values\n' "$1"
    awk '/^; quick: / { q = substr($0, 10); print; next } q != "" && /^[a-zA-Z0-9_]+ *=/ { print q; q = ""; next } { print }' "report/$1.ini"
  } > "$m.tmp"
  cmp -s "$m.tmp" "$m" && rm -f "$m.tmp" || mv "$m.tmp" "$m"
  echo "$m"
}
# sweep DIR MANIFEST...: run the manifests' points into DIR/work, their tables into DIR/tables
sweep() {
  d=$1; shift
  DG_BIN=$bin DG_WORK=$d/work DG_TABLES=$d/tables DG_PLOTS= DG_JOBS=${DG_JOBS:-1} sh sweeps/run.sh "$@"
}
stage1="stability-b stability-eps stability-Tg-evolve stability-Tg-steady stability-K stability-sonine
  stability-stiff stability-visco-exact stability-visco-series thermostat-h dsmc-single dsmc-T0
  stability-theta ode-mild-ref ode-stiff-ref ode-mild ode-stiff solvers dsmc-error"
# shellcheck disable=SC2046
sweep "$W" $(for n in $stage1; do manifest "$n"; done)
say "sweeps"

# ---- reading the collected tables -------------------------------------------------------------
# SEL: "column=value ..." (values as the manifest writes them); empty: every row
# rows NAME SEL: the header and the rows of collected table NAME whose columns match SEL
rows() {
  awk -F'\t' -v sel="$2" 'BEGIN { n = split(sel, s, " ") } /^#/ { next }
    !h { for (i = 1; i <= NF; i++) c[$i] = i; h = 1; print; next }
    { for (i = 1; i <= n; i++) { e = index(s[i], "="); if ($c[substr(s[i], 1, e - 1)] != substr(s[i], e + 1)) next } print }' "$TB/$1.tsv"
}
# get NAME SEL COLUMN: the column COLUMN of the first row of NAME matching SEL (its point's
# value: scalars repeat on every row of a point); getin DIR ...: the same in the tables of DIR
get() { rows "$1" "$2" | awk -F'\t' -v n="$3" 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == n) c = i; next } { print $c; exit }'; }
getin() { (TB=$1; get "$2" "$3" "$4"); }
# values NAME COLUMN: the values of COLUMN in NAME, each once, in the table's order; base NAME
# KEY: the value of a key the manifest gives one value (its "# base.KEY = " line)
values() { rows "$1" "" | awk -F'\t' -v n="$2" 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == n) c = i; next } !s[$c]++ { print $c }'; }
base() { sed -n "s/^# base\.$2 = //p" "$TB/$1.tsv"; }
# pointfile NAME SEL: the point file of the point of NAME matching SEL; pscal ... SCALAR: its
# scalar SCALAR; message NAME SEL: its message (an engine's failure or warning)
pointfile() { echo "$W/work/$1/points/$(get "$1" "$2" run_id).tsv"; }
pscal() { sed -n "s/^# $3 = //p" "$(pointfile "$1" "$2")" | head -1; }
message() { sed -n 's/^# point_message = //p' "$(pointfile "$1" "$2")"; }
ok() { [ "$(get "$1" "$2" point_status)" = 0 ]; }

stab=$work/stability.tsv
printf 'case\tmethod\tresult\terror\ttime_s\texpect\tpass\twhy_and_what_to_do\n' > "$stab"
# row CASE METHOD RESULT ERROR TIME EXPECT PASS WHY: EXPECT is pass or fail (a known failing
# case: the row passes when the program reports it)
row() {
  printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$1" "$2" "$3" "$(g3 "$4")" "$(g3 "$5")" "$6" "$7" "$8" >> "$stab"
}
g3() { case $1 in -|'') echo "${1:--}" ;; *) awk -v x="$1" 'BEGIN { printf "%.3g", x }' ;; esac; }

# ---- stability: b ---------------------------------------------------------------------------
for g in 1e-12 1e-6 1 1e6 1e12; do
  s="gas.gamma01=$g"
  b=$(get stability-b "$s" b) x=$(get stability-b "$s" x) res=$(get stability-b "$s" residual)
  e=$(awk -v b="$b" -v x="$x" 'BEGIN { r = x^3 + b * x^2 - b; if (r < 0) r = -r; m = b > x^3 ? b : x^3; printf "%.3g", r / m }')
  w=$(get stability-b "$s" wall_full_s)
  p=fail; le "$e" 1e-12 && le "$res" 1e-10 && p=pass
  row "b = $(g3 $b) (gamma01 = $g)" "cubic root; full Newton" "x = $x, residual $(g3 $res)" "$e" "$w" pass $p \
      "cubic residual abs(x^3+bx^2-b)/max(b,x^3) <= 1e-12 and Newton residual <= 1e-10"
done
# ---- stability: eps ---------------------------------------------------------------------------
for e in 1e-3 0.1 0.7 1; do
  s="collisions.epsilon=$e"
  res=$(get stability-eps "$s" residual) it=$(get stability-eps "$s" iterations) T1=$(get stability-eps "$s" T1_full)
  err=$res; [ "$e" = 1 ] && err=$(reldev "$T1" 1)
  p=fail; le "$err" 1e-10 && p=pass
  row "eps = $e" "full Newton (K = 100)" "T_1 = $T1, $it iterations" "$err" "$(get stability-eps "$s" wall_full_s)" pass $p \
      "residual <= 1e-10 (eps = 1: T_1 = T_g to 1e-10)"
done
# ---- stability: T_g/T_0 -----------------------------------------------------------------------
# evolve to t = 200 T_g = 200/(2 gamma_1), its last row against the steady T_k
for Tg in 1e-6 1e-3 1e3 1e6; do
  s="gas.T_g=$Tg"
  err=$( { rows stability-Tg-steady "$s"; rows stability-Tg-evolve "$s"; } | awk -F'\t' '$1 == "run_id" { f++; for (i = 1; i <= NF; i++) c[f, $i] = i; next }
    f == 1 { T[$c[1, "k"]] = $c[1, "T_k"]; next }
    { for (k in T) { d = $c[2, "last_T_" k] / T[k] - 1; if (d < 0) d = -d; if (d > m) m = d } }
    END { printf "%.3g", m }')
  p=fail; le "$err" 1e-7 && p=pass
  row "T_g/T_0 = $Tg" "evolve auto -> $(get stability-Tg-evolve "$s" stepper), $(get stability-Tg-evolve "$s" steps) steps, to t = 200/(2 gamma_1), K = 30" "T_k(t_end) against the steady state" "$err" "$(get stability-Tg-evolve "$s" wall_s)" pass $p \
      "max_k abs(T_k(t_end)/T_k,steady - 1) <= 1e-7 (the slowest gas relaxation, gamma_30 = gamma_1 30^(-1/3), leaves e^-64 of the start; rtol 1e-10)"
done
# ---- stability: K -----------------------------------------------------------------------------
Ks=$(values stability-K mixture.kmax | awk '$1 >= 300' | tr '\n' ' ') # the stability rows
: > "$work/steadyK.tsv"
for K in $(values stability-K mixture.kmax); do
  s="mixture.kmax=$K"
  res=$(get stability-K "$s" residual) it=$(get stability-K "$s" iterations)
  printf '%s\t%s\t%s\t%s\t%s\t%s\n' "$K" "$it" "$(get stability-K "$s" wall_full_s)" "$res" "$(get stability-K "$s" wall_single_s)" "$(get stability-K "$s" T1_full)" >> "$work/steadyK.tsv"
  case " $Ks " in *" $K "*)
    p=fail; le "$res" 1e-10 && p=pass
    row "K = $K" "full Newton" "$it iterations" "$res" "$(get stability-K "$s" wall_full_s)" pass $p "residual <= 1e-10" ;;
  esac
done
say "b, eps, T_g/T_0, K"
# ---- stability: the Sonine closure (theory.closure = sonine) ------------------------------------
# the same extreme b and eps and the largest K as above; the Newton solve on (ln T_k, a2_k)
# starts from the Maxwellian full system's T_k (docs/theory.md, "The Sonine closure")
# sonine_row CASE SEL: the point of stability-sonine matching SEL (%b in CASE: the run's b);
# pass: residual <= 1e-10 and every T_k positive and finite, every a2_k finite
sonine_row() {
  c=$1 s=$2 n=stability-sonine
  if ! ok $n "$s"; then
    row "$c, Sonine" "Sonine Newton" "failed: $(message $n "$s" | tail -1 | cut -c1-90)" "-" "-" pass fail "the solve must converge"
    return
  fi
  res=$(get $n "$s" sonine_residual) c=$(printf '%s' "$c" | sed "s/%b/$(g3 "$(get $n "$s" b)")/")
  eval "$(rows $n "$s" | awk -F'\t' 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
    { T = $c["T_k"]; a = $c["a2"]; if (T !~ /^[0-9.]+([eE][-+]?[0-9]+)?$/ || !(T > 0) || a !~ /^-?[0-9.]+([eE][-+]?[0-9]+)?$/) bad++
      aa = a < 0 ? -a : a; if (aa > am) { am = aa; ka = $c["k"] } }
    END { printf "bad=%d amax=\"%s\"\n", bad, (am > 0 ? sprintf("%.3g (k = %d)", am, ka) : "0 (all k)") }')"
  T1=$(get $n "$s" T1_sonine) T1m=$(get $n "$s" T1_full)
  p=fail; [ "$bad" = 0 ] && le "$res" 1e-10 && p=pass
  row "$c, Sonine" "Sonine Newton (from the Maxwellian full system)" \
      "$(get $n "$s" sonine_iterations) iterations, T_1 = $T1 (Maxwell $(g3 $T1m)), max abs(a2_k) $amax" \
      "$res" "$(get $n "$s" wall_sonine_s)" pass $p \
      "Sonine residual <= 1e-10, every T_k positive and finite, every a2_k finite"
}
for g in 1e-12 1e-6 1 1e6 1e12; do
  sonine_row "b = %b (gamma01 = $g)" "gas.gamma01=$g"
done
sonine_row "eps = 1e-3 (K = 100)" "collisions.epsilon=1e-3"
Kson=$(values stability-sonine mixture.kmax | tail -1)
sonine_row "K = $Kson" "mixture.kmax=$Kson"
# ---- stability: rates over 12 orders ------------------------------------------------------------
n=stability-stiff s="evolve.stepper=auto"
T1=$(get $n "$s" last_T_1)
err=$(reldev "$T1" 1.37)
p=fail; le "$err" 1e-6 && p=pass
row "gas rate 2 gamma = 2e6 against collision rates ~1e-6" "evolve auto -> $(get $n "$s" stepper)" "T_1(10) = $T1" "$err" "$(get $n "$s" wall_s)" pass $p \
    "T_1 -> T_g: abs(T_1/T_g - 1) <= 1e-6 (collisions move it by ~1e-12)"
# passes only when the point fails for the reason the row is about: max_steps, naming the
# implicit steppers (a failed point has no wall time)
s="evolve.stepper=rk8pd"
if ok $n "$s"; then r="finished"; p=fail
else
  r="refused: $(message $n "$s" | cut -c1-90)"; p=fail
  message $n "$s" | grep -q "exceeded evolve.max_steps.*msbdf or bsimp" && p=pass
fi
row "gas rate 2 gamma = 2e6 against collision rates ~1e-6" "evolve rk8pd (explicit)" "$r" "-" "-" fail $p \
    "explicit steppers need ~gamma t_end steps: the program stops at evolve.max_steps and names msbdf/bsimp; use evolve.stepper = auto (default) or msbdf"
say "sonine, stiff"
# ---- stability: viscoelastic series beyond its range --------------------------------------------
for ak in 0.1 1; do for Tg in 1 1e6; do
  s="collisions.akappa=$ak gas.T_g=$Tg" n=stability-visco-series
  Tx=$(get stability-visco-exact "$s" T1_single)
  if ! ok $n "$s"; then
    p=fail; message $n "$s" | grep -q "viscoelastic = exact" && p=pass
    row "viscoelastic akappa = $ak, T_g = $Tg" "EqT1, series against exact" "series refused: $(message $n "$s")" "-" "-" fail $p \
        "the series' cooling rate changes sign far beyond its range; the program stops and names the remedy: collisions.viscoelastic = exact (T_1 = $Tx)"
    continue
  fi
  Ts=$(get $n "$s" T1_single) sth=$(get $n "$s" s_thermal)
  err=$(reldev "$Ts" "$Tx")
  if le "$sth" 0.7; then ex=pass; p=fail; le "$err" 1e-4 && p=pass
    why="series within its range (s <= 0.7): EqT1 with series and exact eps agree to 1e-4"
  else ex=fail; p=fail; [ "$(pscal $n "$s" warning_series_range)" = 1 ] && message $n "$s" | grep -q warning && p=pass
    why="s = $(g3 $sth) > 0.7: the 20-term series is invalid there; the program warns (stderr, '# warning_series_range = 1'); use collisions.viscoelastic = exact"
  fi
  row "viscoelastic akappa = $ak, T_g = $Tg" "EqT1, series against exact" "T_1 $(g3 $Ts) vs $(g3 $Tx) (s_thermal $(g3 $sth))" "$err" "-" $ex $p "$why"
done; done
say "visco"
# ---- DSMC scenes ------------------------------------------------------------------------------
N1q=$(base thermostat-h dsmc.N1)
# T1dev NAME SEL: T, E, Th of the point's first species against the theory, its deviation
# dev and its allowance tol = 4 err + 0.005 T (model)
T1dev() {
  T=$(get "$1" "$2" first_T_k) E=$(get "$1" "$2" first_T_k_err) Th=$(get "$1" "$2" first_T_k_theory)
  dev=$(reldev "$T" "$Th"); tol=$(awk -v e="$E" -v t="$T" 'BEGIN { printf "%.3g", 4 * e / t + 0.005 }')
}
# thermostat steps
n=thermostat-h
for h in $(values $n dsmc.h); do
  s="dsmc.h=$h"
  T1dev $n "$s"; gdt=$(get $n "$s" thermostat_gamma_dt)
  printf '%s\t%s\t%s\t%s\t%s\n' "$h" "$gdt" "$T" "$E" "$Th" >> "$work/hbias.tsv"
  if le "$gdt" 0.1; then ex=pass; p=fail; le "$dev" "$tol" && p=pass
    why="gamma_1 dt = $(g3 $gdt) <= 0.1: T_1 within 4 sigma + 0.5 % (the Maxwellian theory's model error) of the theory"
  else ex=fail; p=fail; [ "$(pscal $n "$s" warning_thermostat_step)" = 1 ] && message $n "$s" | grep -q warning && p=pass
    why="gamma_1 dt = $(g3 $gdt) > 0.1: the step lumps the gas heating and biases T_k; the program warns; use dsmc.thermostat = exact (default) or smaller dsmc.h"
  fi
  row "thermostat paper, h = $h" "DSMC N1 = $N1q, K = 20" "T_1 = $T +- $E (theory $Th)" "$dev" "$(get $n "$s" wall_s)" $ex $p "$why"
done
# a species with a single grain (N_21 = floor(1e4/21^3) = 1)
n=dsmc-single
T1dev $n ""; N=$(get $n "" first_N_k)
p=fail; awk -v t="$T" -v e="$E" 'BEGIN { exit !(t > 0 && e > 0) }' && le "$dev" "$tol" && p=pass
row "a species with a single grain (k = 21, N_k = $N)" "DSMC N1 = 1e4" "T_21 = $T +- $E (theory $Th)" "$dev" "$(get $n "" wall_s)" pass $p \
    "finite T_k and error bar; within 4 sigma + 0.5 % of the theory"
# DSMC started far from T_g
n=dsmc-T0
for T0 in 1e-3 1e3; do
  T1dev $n "dsmc.T0=$T0"
  p=fail; le "$dev" "$tol" && p=pass
  row "DSMC from T0 = $T0 T_g" "DSMC N1 = $N1q, K = 20, exact thermostat" "T_1 = $T +- $E (theory $Th)" "$dev" "$(get $n "dsmc.T0=$T0" wall_s)" pass $p \
      "steady T_1 within 4 sigma + 0.5 % of the theory"
done
say "dsmc"
# ---- stability: theta ---------------------------------------------------------------------------
n=stability-theta
for th in 0 1 2 3 4 6; do
  s="mixture.theta=$th"
  res=$(get $n "$s" residual)
  p=fail; le "$res" 1e-10 && p=pass
  row "theta = $th (n_k = k^-theta, K = 669)" "full Newton" "$(get $n "$s" iterations) iterations, T_1 = $(get $n "$s" T1_full)" "$res" "$(get $n "$s" wall_full_s)" pass $p "residual <= 1e-10"
done
say "theta"

# ---- ODE work-precision -------------------------------------------------------------------------
# mild: the Fig. 1 mixture, K = 100, t = 0..20; stiff: the 12-orders case above, t = 0..10.
# Error: max relative deviation of T_k at the 21 samples from a reference run at rtol 1e-13.
# The wall time: the least of the runs of the manifest in the work folders (the machine is
# shared): work, repeat-2, repeat-3 (QUICK=1: work only)
reps=""; [ "$quick" = 1 ] || reps="2 3"
for r in $reps; do sweep "$W/repeat-$r" "$(manifest ode-mild)" "$(manifest ode-stiff)"; done
printf 'case\tstepper\trtol\tsteps\tmax_rel_error\twall_s\n' > "$work/ode.tsv"
for c in mild stiff; do
  rows ode-$c-ref "" > "$work/ref.tsv"
  for st in $(values ode-$c evolve.stepper); do
    for rt in $(values ode-$c evolve.rtol); do
      s="evolve.stepper=$st evolve.rtol=$rt"
      if ok ode-$c "$s"; then
        w=$(get ode-$c "$s" wall_s)
        for r in $reps; do w=$(awk -v a="$w" -v b="$(getin "$W/repeat-$r/tables" ode-$c "$s" wall_s)" 'BEGIN { print (b < a ? b : a) }'); done
        # max |T/T_ref - 1| over the T_k columns, sample by sample
        err=$(rows ode-$c "$s" | awk -F'\t' 'FNR == 1 { f++; for (i = 1; i <= NF; i++) if ($i ~ /^T_[0-9]+$/) nm[f, i] = $i; next }
          f == 1 { n++; for (i = 1; i <= NF; i++) if ((1, i) in nm) R[n, nm[1, i]] = $i; next }
          { r++; for (i = 1; i <= NF; i++) if ((2, i) in nm) { d = $i / R[r, nm[2, i]] - 1; if (d < 0) d = -d; if (d > m) m = d } }
          END { printf "%.3g", m + 0 }' "$work/ref.tsv" -)
        printf '%s\t%s\t%s\t%s\t%s\t%s\n' $c $st $rt "$(get ode-$c "$s" steps)" "$err" "$w" >> "$work/ode.tsv"
      else
        printf '%s\t%s\t%s\t%s\tNaN\tNaN\n' $c $st $rt "failed" >> "$work/ode.tsv"
      fi
    done
  done
done
say "ode"
# ---- steady solvers ----------------------------------------------------------------------------
printf 'model\tsolver\tT_1\tdev_from_full\twall_s\n' > "$work/solvers.tsv"
n=solvers
for m in constant viscoelastic; do
  s="collisions.model=$m"
  Tf=$(get $n "$s" T1_full) Tc=$(get $n "$s" T1_cubic) Ts=$(get $n "$s" T1_single)
  printf '%s\tcubic (Eq. x)\t%s\t%s\t-\n' $m "$Tc" "$(reldev "$Tc" "$Tf")" >> "$work/solvers.tsv"
  printf '%s\tEqT1\t%s\t%s\t%s\n' $m "$Ts" "$(reldev "$Ts" "$Tf")" "$(get $n "$s" wall_single_s)" >> "$work/solvers.tsv"
  printf '%s\tfull system (Newton, residual %s)\t%s\t0\t%s\n' $m "$(get $n "$s" residual)" "$Tf" "$(get $n "$s" wall_full_s)" >> "$work/solvers.tsv"
done
say "steady"
# ---- DSMC error against run time ------------------------------------------------------------------
# Fig. 1 mixture, T_g = 1, K = 20, t = 10 (averages over t > 5), at eps = 0.7 and 0.5; error of
# T_1..T_5 against the longest run (reference), against the Maxwellian theory's full system
# (the DSMC's T_k_theory) and against the Sonine closure, both solved for the species and
# densities N_k/V of the run (V = N1/n1, n1 = 1 here, as tests/cli_sonine.sh does); z: the
# largest relative deviation from a theory in units of the printed error bar of its species.
# The second stage: each run's N_k/V as a list file named by its md5 (a changed run gives a new
# file, so a new point), the Sonine closure for each in the manifest dsmc-error-sonine.ini
n=dsmc-error
N1s=$(values $n dsmc.N1 | tr '\n' ' ') N1s=${N1s% }
lists=$(cd "$W/lists" && pwd)
eps="" N1z="" files=""
for e in 0.7 0.5; do
  for N in $N1s; do
    rows $n "collisions.epsilon=$e dsmc.N1=$N" | awk -F'\t' -v N1="$N" 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
      { printf "%d %.17g\n", $c["k"], $c["N_k"] / N1 }' > "$work/list.txt"
    f=$lists/$(md5sum < "$work/list.txt" | cut -c1-32).txt
    cmp -s "$work/list.txt" "$f" || mv "$work/list.txt" "$f"
    eps="$eps, $e" N1z="$N1z, $N" files="$files, $f"
  done
done
m=$W/manifests/dsmc-error-sonine.ini
cat > "$m.tmp" <<INI
; written by report/report.sh: the Sonine closure (theory.closure = sonine) for the species and
; densities N_k/V of each run of $(manifest dsmc-error) (mixture.list, a file of the run's
; N_k/N1 named by its md5); the keys of scenes/fig1a.ini
[sweep]
engine = steady
batch = 1
row = all
zip = collisions.epsilon, dsmc.N1, mixture.list

[mixture]
distribution = list
list = ${files#, }
theta = 3
kmax = 100

[collisions]
model = constant
epsilon = ${eps#, }

[gas]
T_g = 1
gamma01 = 0.5
gamma01_Tg_power = -1.5

[dsmc]
N1 = ${N1z#, }

[theory]
closure = sonine

[output]
species = all
cubic = 0
single = 0
INI
cmp -s "$m.tmp" "$m" && rm -f "$m.tmp" || mv "$m.tmp" "$m"
sweep "$W" "$m"
# dsmc_error EPS TABLE: the runs at eps = EPS and their errors into TABLE
dsmc_error() {
  printf 'N1\twall_s\terr_vs_ref\terr_vs_theory\tprinted_err\terr_vs_sonine\tz_theory\tz_sonine\n' > "$2"
  last=${N1s##* }
  for N in $N1s; do
    # columns by name; species k = 1..5
    { rows dsmc-error-sonine "collisions.epsilon=$1 dsmc.N1=$N"; rows $n "collisions.epsilon=$1 dsmc.N1=$last"
      rows $n "collisions.epsilon=$1 dsmc.N1=$N"; } |
    awk -F'\t' -v N="$N" -v w="$(get $n "collisions.epsilon=$1 dsmc.N1=$N" wall_s)" '$1 == "run_id" { f++; for (i = 1; i <= NF; i++) c[f, $i] = i; next }
      $c[f, "k"] > 5 { next }
      f == 1 { S[$c[1, "k"]] = $c[1, "T_k"]; next }
      f == 2 { R[$c[2, "k"]] = $c[2, "T_k"]; next }
      { k = $c[3, "k"]; T = $c[3, "T_k"]; E = $c[3, "T_k_err"]; d = T / R[k] - 1; if (d < 0) d = -d; if (d > mr) mr = d
        e = T - $c[3, "T_k_theory"]; if (e < 0) e = -e; if (e / T > mt) { mt = e / T; zt = e / E }
        s = T - S[k]; if (s < 0) s = -s; if (s / T > ms) { ms = s / T; zs = s / E }
        if (E / T > pe) pe = E / T }
      END { printf "%s\t%s\t%.3g\t%.3g\t%.3g\t%.3g\t%.3g\t%.3g\n", N, w, mr, mt, pe, ms, zt, zs }' >> "$2"
  done
}
dsmc_error 0.7 "$work/dsmc.tsv"
dsmc_error 0.5 "$work/dsmc-eps0.5.tsv"
say "dsmc error"

# ---- tables, plots, REPORT.md -------------------------------------------------------------------
printf 'K\titerations\twall_full_s\tresidual\twall_single_s\tT1_full\n' | cat - "$work/steadyK.tsv" > "$work/steadyK2.tsv"
printf 'h\tthermostat_gamma_dt\tT_1\tT_1_err\tT_1_theory\n' | cat - "$work/hbias.tsv" > "$work/hbias2.tsv"
for f in stability ode solvers dsmc dsmc-eps0.5; do cp "$work/$f.tsv" "$out/$f.tsv"; done
cp "$work/steadyK2.tsv" "$out/steady-K.tsv"; cp "$work/hbias2.tsv" "$out/thermostat-h.tsv"
# crossing TABLE: the longest run's deviations from the Maxwellian theory (merr, z in zM) and
# from the Sonine closure (serr, zS), its printed error pe, c of c/sqrt(wall time) through the
# printed error of the shortest run, and the wall times tM, tS past which c/sqrt(t) falls
# below merr and serr: beyond them a DSMC run is more accurate than that theory. A deviation
# within 2 printed errors (z < 2) is the run's noise, not the theory's model error; the model
# error is then below dev + 2 pe (2 sigma), so the time is at least (c/(dev + 2 pe))^2.
crossing() {
  eval "$(awk -F'\t' 'NR == 2 { printf "cfit=%.6g\n", $5 * sqrt($2) }
    NR > 1 { l = $0 } END { split(l, v, "\t"); printf "merr=%s pe=%s serr=%s zM=%s zS=%s\n", v[4], v[5], v[6], v[7], v[8] }' "$1")"
  tM=$(awk -v c="$cfit" -v m="$merr" 'BEGIN { printf "%.3g", (c / m)^2 }')
  tS=$(awk -v c="$cfit" -v m="$serr" 'BEGIN { printf "%.3g", (c / m)^2 }')
}
# beat NAME DEV Z T: the sentence on the time a DSMC run needs to beat the theory NAME
beat() {
  if le 2 "$3"; then echo "$1 theory: $2 ($3 error bars, resolved): beyond about $4 s of wall time"
  else echo "$1 theory: $2 (only $3 error bars: noise, the model error is not resolved): about $4 s of wall time were this deviation the model error, at least $(awk -v c="$cfit" -v d="$2" -v p="$pe" 'BEGIN { printf "%.3g", (c / (d + 2 * p))^2 }') s (the 2-sigma bound), likely far longer"
  fi
}
for g in ode-wp steady-K; do gnuplot -e "dir='$out'" "report/$g.gp"; done
for e in 0.7 0.5; do
  f=dsmc; [ $e = 0.7 ] || f=dsmc-eps$e
  crossing "$out/$f.tsv"
  gnuplot -e "dir='$out'; name='$f'; eps='$e'; merr=$merr; serr=$serr; c=$cfit" report/dsmc-error.gp
  beatM=$(beat Maxwellian "$merr" "$zM" "$tM") beatS=$(beat Sonine "$serr" "$zS" "$tS")
  eval "beatM_${e#0.}=\$beatM beatS_${e#0.}=\$beatS"
done
npass=$(awk -F'\t' 'NR > 1 && $7 == "pass"' "$out/stability.tsv" | wc -l)
nrows=$(($(wc -l < "$out/stability.tsv") - 1))
md=$out/REPORT.md.tmp
num='function g(x) { return x ~ /[0-9]/ && x ~ /^[-+0-9.eE]+$/ ? sprintf("%.3g", x) : x } '  # awk: 3 digits
{
  echo "# dustgas: error against run time, and stability"
  echo
  echo "Generated by \`make report\`$([ "$quick" = 1 ] && echo " QUICK=1 (the reduced form)") (report/report.sh) on $(date -u '+%Y-%m-%d %H:%M UTC'),"
  echo "dustgas $("$bin" --version | head -1 | sed 's/^dustgas //'), machine: $(lscpu | sed -n 's/^Model name: *//p' | head -1), $(nproc) cores,"
  echo "$(awk '/MemTotal/ { printf "%.0f GiB", $2 / 1048576 }' /proc/meminfo), load average at the start $(cut -d' ' -f1-3 /proc/loadavg) (the machine is shared:"
  echo "wall times are indicative; compare ratios within one run). Run time: RUNTIME s."
  echo
  echo "Every engine run is a point of a sweep manifest, report/<name>.ini (the keys of"
  echo "scenes/fig1a.ini with each case's keys as lists), run by sweeps/run.sh (docs/sweeps.md) into"
  echo "$W/ (not committed), one point at a time (\`DG_JOBS\`, default 1 here); every"
  echo "table below is computed from the collected tables, a failing point's message from its point"
  echo "file. The sweep's resume rule holds: a point whose file is complete is not run again (a"
  echo "change of the program's sources runs every point again), so the run time above counts only"
  echo "the points this run made, and a wall time below is that of the run that made its point."
  if [ "$quick" = 1 ]; then echo "QUICK=1: copies of the manifests with their \`; quick:\` values ($W/manifests)."; fi
  echo
  echo "## Stability on stiff and extreme cases"
  echo
  echo "$npass of $nrows rows pass. \`expect\` is what the case should give: \`pass\`, or \`fail\` for a case"
  echo "the methods cannot handle, where the row passes when the program reports it (stderr and a"
  echo "\`# warning_...  = 1\` scalar, or a refusal naming the remedy; in a sweep point its message, the"
  echo "\`# point_message\` line of its point file). Errors: relative, as stated per row. \`time_s\`: the"
  echo "engine's wall time of the solve (steady: \`wall_full_s\`, Sonine \`wall_sonine_s\`; evolve and"
  echo "dsmc: \`wall_s\`), not the process's (the evolve rows had the process's before the report ran"
  echo "as sweeps); a failed point (the known failing rk8pd case) has none (-)."
  echo
  awk -F'\t' 'NR == 1 { printf "|"; for (i = 1; i <= NF; i++) printf " %s |", $i; printf "\n|"; for (i = 1; i <= NF; i++) printf "---|"; printf "\n"; next }
    { printf "|"; for (i = 1; i <= NF; i++) { g = $i; gsub(/\|/, "/", g); printf " %s |", g }; printf "\n" }' "$out/stability.tsv"
  echo
  echo "The gas rates gamma_k of the toolkit's drag law vary as k^(-1/3), so a spread of 12 orders of"
  echo "magnitude between rates is tested as gas rates 2 gamma = 2e6 against collision rates ~1e-6."
  echo
  echo "## ODE (evolve): work-precision"
  echo
  echo "Max relative error of T_k at 21 sample times against a reference run at rtol 1e-13 (mild:"
  echo "rk8pd; stiff: bsimp), against the wall time, for every stepper. Mild: the Fig. 1 mixture,"
  echo "K = 100, eps = 0.7, T_g = 1, t = 0..20. Stiff: K = 50, n1 = 1e-6, gamma01 = 1e6 (2 gamma_1 ="
  echo "2e6 against collision rates ~1e-6), t = 0..10, max_steps 20000 (explicit steppers fail)."
  echo "The default stepper \`auto\` takes rk8pd on the mild case and msbdf on the stiff one. Wall"
  echo "times (\`wall_s\`) are the least of $([ "$quick" = 1 ] && echo "1 run" || echo "3 runs: the manifests ode-mild, ode-stiff run into three work folders"); below ~10 ms they are dominated by the shared machine's noise."
  echo
  echo "![work-precision](ode-wp.png)"
  echo
  echo "Data: ode.tsv."
  echo
  echo "## Steady solvers"
  echo
  echo "T_1 of the Fig. 1 mixture (K = 669, eps = 0.7 or viscoelastic akappa = 0.1, T_g = 1) from the"
  echo "cubic, EqT1 and the full system, the deviation from the full system (the model error of"
  echo "equipartition) and the wall time:"
  echo
  awk -F'\t' "$num"'NR == 1 { print "| model | solver | T_1 | deviation from full | wall s |"; print "|---|---|---|---|---|"; next } { printf "| %s | %s | %.10g | %s | %s |\n", $1, $2, $3, g($4), g($5) }' "$out/solvers.tsv"
  echo
  echo "Newton iterations and time of the full system against K (constant eps = 0.7):"
  echo
  echo "![steady against K](steady-K.png)"
  echo
  echo "Data: steady-K.tsv."
  echo
  echo "## DSMC: error against run time"
  echo
  echo "Fig. 1 mixture with K = 20 (T_g = 1), t = 10, averages over t > 5, N1 = $(echo $N1s | sed 's/ /, /g'),"
  echo "at eps = 0.7 and 0.5: max over k = 1..5 of the relative error of the steady T_k against the"
  echo "longest run, against the Maxwellian theory's full system and against the Sonine closure"
  echo "(\`theory.closure = sonine\`, docs/theory.md; both solved for the species and densities N_k/V"
  echo "of the run), and the printed error bar (T_k_err/T_k), against the wall time. The error bar is"
  echo "the \`T_k_err\` column that \`dustgas dsmc\` prints (docs/dsmc.md); z is the largest relative"
  echo "deviation from a theory in units of the error bar of its species. The error against the longest run"
  echo "omits that run's own error; the error against a theory levels off at its model error."
  echo
  echo "The printed error falls as c/sqrt(time), c through the shortest run. The longest run's"
  echo "deviation from a theory is its model error plus that run's own noise; when it is at least 2"
  echo "error bars (resolved), the time past which c/sqrt(time) falls below it is the time a DSMC run"
  echo "needs to be more accurate than that theory; when it is less, the model error is only bounded"
  echo "(below the deviation plus 2 printed errors), and so is the time (from below). The largest"
  echo "of five species' deviations is taken, so a z just above 2 can be chance. Wall times depend"
  echo "on the load of the shared machine (the load average above). The longest run against each"
  echo "theory:"
  echo
  echo "- eps = 0.7: $beatM_7;"
  echo "  $beatS_7."
  echo "- eps = 0.5: $beatM_5;"
  echo "  $beatS_5."
  echo
  echo "Near eps = 0.7 the fourth cumulant a2 of the Fig. 1 mixture is close to zero, so both theories"
  echo "are close (docs/theory.md, \"Accuracy against the DSMC\": 1e-4 in a 300-seed ensemble); at eps ="
  echo "0.5 the Maxwellian theory's error is resolved and the Sonine closure removes most of it."
  echo
  echo "![DSMC error, eps = 0.7](dsmc-error.png)"
  echo
  echo "![DSMC error, eps = 0.5](dsmc-eps0.5-error.png)"
  echo
  for f in dsmc dsmc-eps0.5; do
    echo "eps = $([ $f = dsmc ] && echo 0.7 || echo 0.5) ($f.tsv):"
    echo
    awk -F'\t' "$num"'NR == 1 { print "| N1 | wall s | error vs longest run | error vs Maxwell | z | error vs Sonine | z | printed error bar |"; print "|---|---|---|---|---|---|---|---|"; next } { printf "| %s | %s | %s | %s | %s | %s | %s | %s |\n", $1, g($2), g($3), g($4), g($7), g($6), g($8), g($5) }' "$out/$f.tsv"
    echo
  done
  echo "Bias of the \`paper\` thermostat against h (N1 = $N1q, K = 20), T_1 against the theory; the"
  echo "program warns when gamma_1 dt > 0.1 (\`DG_THERMO_GDT_MAX\`, src/dustgas.h):"
  echo
  awk -F'\t' "$num"'NR == 1 { print "| h | gamma_1 dt | T_1 | T_1 err | theory | deviation |"; print "|---|---|---|---|---|---|"; next } { printf "| %s | %s | %s | %s | %s | %+.2g %% |\n", $1, g($2), $3, $4, $5, 100 * ($3 / $5 - 1) }' "$out/thermostat-h.tsv"
} > "$md"
sed "s/RUNTIME/$(( $(date +%s) - start ))/" "$md" > "$out/REPORT.md"; rm -f "$md"
say "done: $out/REPORT.md ($npass of $nrows stability rows pass)"
