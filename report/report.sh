#!/bin/sh
# report/report.sh: the error-against-run-time and stability report, report/REPORT.md with its
# tables (report/*.tsv) and plots (report/*.png, report/*.gp). QUICK=1: a reduced form (under
# 2 minutes) that tests/cli_report.sh runs. Environment: DG_BIN (default bin/dustgas),
# DG_REPORT (output folder, default report).
set -eu
cd "$(dirname "$0")/.."
bin=${DG_BIN:-bin/dustgas}
quick=${QUICK:-0}
out=${DG_REPORT:-report}
mkdir -p "$out"
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
start=$(date +%s)
say() { echo "report: $* ($(( $(date +%s) - start )) s)" >&2; }
# scal FILE NAME: the value of the scalar "# NAME = value"
scal() { sed -n "s/^# $2 = //p" "$1" | head -1; }
# now: wall seconds with nanoseconds
now() { date +%s.%N; }
# col FILE K COLUMN: column COLUMN of the table row of species K
col() { awk -F'\t' -v k="$2" -v c="$3" '/^#/ { next } $1 == "k" { for (i = 1; i <= NF; i++) if ($i == c) j = i; next } $1 == k { print $j }' "$1"; }
# reldev A B: |A/B - 1|
reldev() { awk -v a="$1" -v b="$2" 'BEGIN { d = a / b - 1; printf "%.3g", d < 0 ? -d : d }'; }
le() { awk -v a="$1" -v b="$2" 'BEGIN { exit !(a + 0 <= b + 0) }'; }
# maxdev A.tsv B.tsv: max |A/B - 1| over the T columns of two evolve tables of the same shape
maxdev() { paste "$1" "$2" | awk -F'\t' '/^#/ || $1 == "t" { next } { n = NF / 2; for (i = 2; i <= n; i++) { d = $i / $(i + n) - 1; if (d < 0) d = -d; if (d > m) m = d } } END { printf "%.3g", m + 0 }'; }

stab=$work/stability.tsv
printf 'case\tmethod\tresult\terror\ttime_s\texpect\tpass\twhy_and_what_to_do\n' > "$stab"
# row CASE METHOD RESULT ERROR TIME EXPECT PASS WHY: EXPECT is pass or fail (a known failing
# case: the row passes when the program reports it)
row() {
  printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$1" "$2" "$3" "$(g3 "$4")" "$(g3 "$5")" "$6" "$7" "$8" >> "$stab"
}
g3() { case $1 in -|'') echo "${1:--}" ;; *) awk -v x="$1" 'BEGIN { printf "%.3g", x }' ;; esac; }

base="scenes/fig1a.ini"
# ---- stability: b ---------------------------------------------------------------------------
for g in 1e-12 1e-6 1 1e6 1e12; do
  "$bin" steady $base gas.gamma01=$g gas.gamma01_Tg_power=0 mixture.kmax=100 > "$work/s.tsv"
  b=$(scal "$work/s.tsv" b) x=$(scal "$work/s.tsv" x) res=$(scal "$work/s.tsv" residual)
  e=$(awk -v b="$b" -v x="$x" 'BEGIN { r = x^3 + b * x^2 - b; if (r < 0) r = -r; m = b > x^3 ? b : x^3; printf "%.3g", r / m }')
  w=$(scal "$work/s.tsv" wall_full_s)
  p=fail; le "$e" 1e-12 && le "$res" 1e-10 && p=pass
  row "b = $(g3 $b) (gamma01 = $g)" "cubic root; full Newton" "x = $x, residual $(g3 $res)" "$e" "$w" pass $p \
      "cubic residual abs(x^3+bx^2-b)/max(b,x^3) <= 1e-12 and Newton residual <= 1e-10"
done
say "b"
# ---- stability: eps ---------------------------------------------------------------------------
for e in 1e-3 0.1 0.7 1; do
  "$bin" steady $base collisions.epsilon=$e > "$work/s.tsv"
  res=$(scal "$work/s.tsv" residual) it=$(scal "$work/s.tsv" iterations) T1=$(scal "$work/s.tsv" T1_full)
  err=$res; [ "$e" = 1 ] && err=$(reldev "$T1" 1)
  p=fail; le "$err" 1e-10 && p=pass
  row "eps = $e" "full Newton (K = 100)" "T_1 = $T1, $it iterations" "$err" "$(scal "$work/s.tsv" wall_full_s)" pass $p \
      "residual <= 1e-10 (eps = 1: T_1 = T_g to 1e-10)"
done
say "eps"
# ---- stability: T_g/T_0 -----------------------------------------------------------------------
for Tg in 1e-6 1e-3 1e3 1e6; do
  tend=$(awk -v t="$Tg" 'BEGIN { print 200 * t }') # 1/(2 gamma_1) = T_g here
  t0=$(now)
  "$bin" evolve $base mixture.kmax=30 gas.T_g=$Tg evolve.t_end=$tend evolve.samples=3 output.species=all > "$work/e.tsv" 2>/dev/null
  t1=$(now)
  "$bin" steady $base mixture.kmax=30 gas.T_g=$Tg output.species=all > "$work/s.tsv"
  err=$(awk -F'\t' 'NR == FNR { if ($1 ~ /^[0-9]/) T[$1] = $3; next } /^#/ || $1 == "t" { next } { last = $0 } END { n = split(last, v, "\t"); for (i = 2; i <= n; i++) { d = v[i] / T[i - 1] - 1; if (d < 0) d = -d; if (d > m) m = d } printf "%.3g", m }' "$work/s.tsv" "$work/e.tsv")
  p=fail; le "$err" 1e-7 && p=pass
  row "T_g/T_0 = $Tg" "evolve auto -> $(scal "$work/e.tsv" stepper), $(scal "$work/e.tsv" steps) steps, to t = 200/(2 gamma_1), K = 30" "T_k(t_end) against the steady state" "$err" "$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.3f", b - a }')" pass $p \
      "max_k abs(T_k(t_end)/T_k,steady - 1) <= 1e-7 (the slowest gas relaxation, gamma_30 = gamma_1 30^(-1/3), leaves e^-64 of the start; rtol 1e-10)"
done
say "T_g/T_0"
# ---- stability: K -----------------------------------------------------------------------------
Ks="1000 3000 5000"; [ "$quick" = 1 ] && Ks="300 1000"
: > "$work/steadyK.tsv"
for K in 10 30 100 $Ks; do
  "$bin" steady $base mixture.kmax=$K output.species=1 > "$work/s.tsv"
  res=$(scal "$work/s.tsv" residual) it=$(scal "$work/s.tsv" iterations)
  printf '%s\t%s\t%s\t%s\t%s\t%s\n' "$K" "$it" "$(scal "$work/s.tsv" wall_full_s)" "$res" "$(scal "$work/s.tsv" wall_single_s)" "$(scal "$work/s.tsv" T1_full)" >> "$work/steadyK.tsv"
  case " $Ks " in *" $K "*)
    p=fail; le "$res" 1e-10 && p=pass
    row "K = $K" "full Newton" "$it iterations" "$res" "$(scal "$work/s.tsv" wall_full_s)" pass $p "residual <= 1e-10" ;;
  esac
done
say "K"
# ---- stability: the Sonine closure (theory.closure = sonine) ------------------------------------
# the same extreme b and eps and the largest K as above; the Newton solve on (ln T_k, a2_k)
# starts from the Maxwellian full system's T_k (docs/theory.md, "The Sonine closure")
# sonine_row CASE OVERRIDES...: steady with the closure (%b in CASE: the run's b); pass:
# residual <= 1e-10 and every T_k positive and finite, every a2_k finite
sonine_row() {
  c=$1; shift
  if ! "$bin" steady $base theory.closure=sonine output.species=all "$@" > "$work/s.tsv" 2> "$work/err"; then
    row "$c, Sonine" "Sonine Newton" "failed: $(tail -1 "$work/err" | cut -c1-90)" "-" "-" pass fail "the solve must converge"
    return
  fi
  res=$(scal "$work/s.tsv" sonine_residual) c=$(printf '%s' "$c" | sed "s/%b/$(g3 "$(scal "$work/s.tsv" b)")/")
  eval "$(awk -F'\t' '/^#/ { next } $1 == "k" { for (i = 1; i <= NF; i++) c[$i] = i; next }
    { T = $c["T_k"]; a = $c["a2"]; if (T !~ /^[0-9.]+([eE][-+]?[0-9]+)?$/ || !(T > 0) || a !~ /^-?[0-9.]+([eE][-+]?[0-9]+)?$/) bad++
      aa = a < 0 ? -a : a; if (aa > am) { am = aa; ka = $1 } }
    END { printf "bad=%d amax=\"%s\"\n", bad, (am > 0 ? sprintf("%.3g (k = %d)", am, ka) : "0 (all k)") }' "$work/s.tsv")"
  T1=$(scal "$work/s.tsv" T1_sonine) T1m=$(scal "$work/s.tsv" T1_full)
  p=fail; [ "$bad" = 0 ] && le "$res" 1e-10 && p=pass
  row "$c, Sonine" "Sonine Newton (from the Maxwellian full system)" \
      "$(scal "$work/s.tsv" sonine_iterations) iterations, T_1 = $T1 (Maxwell $(g3 $T1m)), max abs(a2_k) $amax" \
      "$res" "$(scal "$work/s.tsv" wall_sonine_s)" pass $p \
      "Sonine residual <= 1e-10, every T_k positive and finite, every a2_k finite"
}
for g in 1e-12 1e-6 1 1e6 1e12; do
  sonine_row "b = %b (gamma01 = $g)" gas.gamma01=$g gas.gamma01_Tg_power=0 mixture.kmax=100
done
sonine_row "eps = 1e-3 (K = 100)" collisions.epsilon=1e-3
Kson=5000; [ "$quick" = 1 ] && Kson=1000
sonine_row "K = $Kson" mixture.kmax=$Kson
say "sonine"
# ---- stability: rates over 12 orders ------------------------------------------------------------
stiff0="mixture.kmax=50 mixture.n1=1e-6 gas.gamma01=1e6 gas.gamma01_Tg_power=0 gas.T_g=1.37 evolve.t_end=10 evolve.samples=3"
stiff="$stiff0 evolve.max_steps=20000"
t0=$(now); "$bin" evolve $base $stiff > "$work/e.tsv" 2>/dev/null; t1=$(now)
T1=$(awk -F'\t' '/^#/ || $1 == "t" { next } { v = $2 } END { print v }' "$work/e.tsv")
err=$(reldev "$T1" 1.37)
p=fail; le "$err" 1e-6 && p=pass
row "gas rate 2 gamma = 2e6 against collision rates ~1e-6" "evolve auto -> $(scal "$work/e.tsv" stepper)" "T_1(10) = $T1" "$err" "$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.3f", b - a }')" pass $p \
    "T_1 -> T_g: abs(T_1/T_g - 1) <= 1e-6 (collisions move it by ~1e-12)"
t0=$(now)
# passes only when the run stops for the reason the row is about: max_steps, naming the
# implicit steppers
if "$bin" evolve $base $stiff0 evolve.stepper=rk8pd evolve.max_steps=2000 > /dev/null 2> "$work/err"; then r="finished"; p=fail
else
  r="refused: $(sed 's/^dustgas evolve: //' "$work/err" | cut -c1-90)"; p=fail
  grep -q "exceeded evolve.max_steps.*msbdf or bsimp" "$work/err" && p=pass
fi
t1=$(now)
row "gas rate 2 gamma = 2e6 against collision rates ~1e-6" "evolve rk8pd (explicit)" "$r" "-" "$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.3f", b - a }')" fail $p \
    "explicit steppers need ~gamma t_end steps: the program stops at evolve.max_steps and names msbdf/bsimp; use evolve.stepper = auto (default) or msbdf"
say "stiff"
# ---- stability: viscoelastic series beyond its range --------------------------------------------
for ak in 0.1 1; do for Tg in 1 1e6; do
  v="collisions.model=viscoelastic collisions.akappa=$ak gas.T_g=$Tg gas.gamma01_Tg_power=0 output.full=0"
  "$bin" steady $base $v collisions.viscoelastic=exact > "$work/x.tsv"
  Tx=$(scal "$work/x.tsv" T1_single)
  if ! "$bin" steady $base $v collisions.viscoelastic=series > "$work/s.tsv" 2> "$work/err"; then
    p=fail; grep -q "viscoelastic = exact" "$work/err" && p=pass
    row "viscoelastic akappa = $ak, T_g = $Tg" "EqT1, series against exact" "series refused: $(sed 's/^dustgas steady: //' "$work/err")" "-" "-" fail $p \
        "the series' cooling rate changes sign far beyond its range; the program stops and names the remedy: collisions.viscoelastic = exact (T_1 = $Tx)"
    continue
  fi
  Ts=$(scal "$work/s.tsv" T1_single) sth=$(scal "$work/s.tsv" s_thermal)
  err=$(reldev "$Ts" "$Tx")
  if le "$sth" 0.7; then ex=pass; p=fail; le "$err" 1e-4 && p=pass
    why="series within its range (s <= 0.7): EqT1 with series and exact eps agree to 1e-4"
  else ex=fail; p=fail; grep -q "^# warning_series_range = 1" "$work/s.tsv" && grep -q warning "$work/err" && p=pass
    why="s = $(g3 $sth) > 0.7: the 20-term series is invalid there; the program warns (stderr, '# warning_series_range = 1'); use collisions.viscoelastic = exact"
  fi
  row "viscoelastic akappa = $ak, T_g = $Tg" "EqT1, series against exact" "T_1 $(g3 $Ts) vs $(g3 $Tx) (s_thermal $(g3 $sth))" "$err" "-" $ex $p "$why"
done; done
say "visco"
# ---- DSMC scenes ------------------------------------------------------------------------------
dsm="mixture.kmax=20 dsmc.t_end=10 dsmc.transient=5 output.species=1-20"
N1q=2e4
# dsmc_row CASE METHOD EXPECT overrides...: T_1 of the run against the theory's full system
# dsmc_run OVERRIDES...: the DSMC of $base with $dsm, where an override given here replaces
# the one of $dsm with the same key (the program refuses a key given twice)
dsmc_run() {
  ov=""
  for o in $dsm; do case " $* " in *" ${o%%=*}="*) ;; *) ov="$ov $o" ;; esac; done
  "$bin" dsmc $base $ov "$@" > "$work/d.tsv" 2> "$work/err"
}
T1dev() { # the deviation of T_1 from the theory and its allowance 4 err + 0.005 T (model)
  T=$(col "$work/d.tsv" 1 T_k) E=$(col "$work/d.tsv" 1 T_k_err) Th=$(col "$work/d.tsv" 1 T_k_theory)
  dev=$(reldev "$T" "$Th"); tol=$(awk -v e="$E" -v t="$T" 'BEGIN { printf "%.3g", 4 * e / t + 0.005 }')
}
# thermostat steps
for h in 0.1 0.5 2 10; do
  dsmc_run dsmc.N1=$N1q dsmc.thermostat=paper dsmc.h=$h
  T1dev; gdt=$(scal "$work/d.tsv" thermostat_gamma_dt)
  printf '%s\t%s\t%s\t%s\t%s\n' "$h" "$gdt" "$T" "$E" "$Th" >> "$work/hbias.tsv"
  if le "$gdt" 0.1; then ex=pass; p=fail; le "$dev" "$tol" && p=pass
    why="gamma_1 dt = $(g3 $gdt) <= 0.1: T_1 within 4 sigma + 0.5 % (the Maxwellian theory's model error) of the theory"
  else ex=fail; p=fail; grep -q "^# warning_thermostat_step = 1" "$work/d.tsv" && grep -q warning "$work/err" && p=pass
    why="gamma_1 dt = $(g3 $gdt) > 0.1: the step lumps the gas heating and biases T_k; the program warns; use dsmc.thermostat = exact (default) or smaller dsmc.h"
  fi
  row "thermostat paper, h = $h" "DSMC N1 = $N1q, K = 20" "T_1 = $T +- $E (theory $Th)" "$dev" "$(scal "$work/d.tsv" wall_s)" $ex $p "$why"
done
say "thermostat"
# a species with a single grain (N_21 = floor(1e4/21^3) = 1)
dsmc_run dsmc.N1=1e4 mixture.kmax=21 output.species=21
T=$(col "$work/d.tsv" 21 T_k) E=$(col "$work/d.tsv" 21 T_k_err) Th=$(col "$work/d.tsv" 21 T_k_theory) N=$(col "$work/d.tsv" 21 N_k)
dev=$(reldev "$T" "$Th"); tol=$(awk -v e="$E" -v t="$T" 'BEGIN { printf "%.3g", 4 * e / t + 0.005 }')
p=fail; awk -v t="$T" -v e="$E" 'BEGIN { exit !(t > 0 && e > 0) }' && le "$dev" "$tol" && p=pass
row "a species with a single grain (k = 21, N_k = $N)" "DSMC N1 = 1e4" "T_21 = $T +- $E (theory $Th)" "$dev" "$(scal "$work/d.tsv" wall_s)" pass $p \
    "finite T_k and error bar; within 4 sigma + 0.5 % of the theory"
# DSMC started far from T_g
for T0 in 1e-3 1e3; do
  dsmc_run dsmc.N1=$N1q dsmc.T0=$T0
  T1dev
  p=fail; le "$dev" "$tol" && p=pass
  row "DSMC from T0 = $T0 T_g" "DSMC N1 = $N1q, K = 20, exact thermostat" "T_1 = $T +- $E (theory $Th)" "$dev" "$(scal "$work/d.tsv" wall_s)" pass $p \
      "steady T_1 within 4 sigma + 0.5 % of the theory"
done
say "dsmc"
# ---- stability: theta ---------------------------------------------------------------------------
for th in 0 1 2 3 4 6; do
  "$bin" steady $base mixture.theta=$th mixture.kmax=669 output.species=1 > "$work/s.tsv"
  res=$(scal "$work/s.tsv" residual)
  p=fail; le "$res" 1e-10 && p=pass
  row "theta = $th (n_k = k^-theta, K = 669)" "full Newton" "$(scal "$work/s.tsv" iterations) iterations, T_1 = $(scal "$work/s.tsv" T1_full)" "$res" "$(scal "$work/s.tsv" wall_full_s)" pass $p "residual <= 1e-10"
done
say "theta"

# ---- ODE work-precision -------------------------------------------------------------------------
# mild: the Fig. 1 mixture, K = 100, t = 0..20; stiff: the 12-orders case above, t = 0..10.
# Error: max relative deviation of T_k at the 21 samples from a reference run at rtol 1e-13.
mild="mixture.kmax=100 evolve.t_end=20 evolve.samples=21 output.species=all"
stiffwp="mixture.kmax=50 mixture.n1=1e-6 gas.gamma01=1e6 gas.gamma01_Tg_power=0 gas.T_g=1.37 evolve.t_end=10 evolve.samples=21 evolve.max_steps=20000 output.species=all"
printf 'case\tstepper\trtol\tsteps\tmax_rel_error\twall_s\n' > "$work/ode.tsv"
rtols="1e-4 1e-6 1e-8 1e-10" reps="2 3"; [ "$quick" = 1 ] && rtols="1e-4 1e-8" reps=""
for c in mild stiff; do
  if [ $c = mild ]; then o=$mild refs=rk8pd; else o=$stiffwp refs=bsimp; fi
  "$bin" evolve $base $o evolve.stepper=$refs evolve.rtol=1e-13 > "$work/ref.tsv"
  for st in rk8pd rkf45 rkck msadams rk4imp bsimp msbdf; do
    for rt in $rtols; do
      if "$bin" evolve $base $o evolve.stepper=$st evolve.rtol=$rt > "$work/e.tsv" 2>/dev/null; then
        w=$(scal "$work/e.tsv" wall_s)
        for rep in $reps; do # the least of the repeated wall times (the machine is shared)
          "$bin" evolve $base $o evolve.stepper=$st evolve.rtol=$rt > "$work/e2.tsv"
          w=$(awk -v a="$w" -v b="$(scal "$work/e2.tsv" wall_s)" 'BEGIN { print (b < a ? b : a) }')
        done
        printf '%s\t%s\t%s\t%s\t%s\t%s\n' $c $st $rt "$(scal "$work/e.tsv" steps)" "$(maxdev "$work/e.tsv" "$work/ref.tsv")" "$w" >> "$work/ode.tsv"
      else
        printf '%s\t%s\t%s\t%s\tNaN\tNaN\n' $c $st $rt "failed" >> "$work/ode.tsv"
      fi
    done
  done
done
say "ode"
# ---- steady solvers ----------------------------------------------------------------------------
printf 'model\tsolver\tT_1\tdev_from_full\twall_s\n' > "$work/solvers.tsv"
for m in constant viscoelastic; do
  "$bin" steady $base collisions.model=$m collisions.akappa=0.1 mixture.kmax=669 output.species=1 > "$work/s.tsv"
  Tf=$(scal "$work/s.tsv" T1_full)
  printf '%s\tcubic (Eq. x)\t%s\t%s\t-\n' $m "$(scal "$work/s.tsv" T1_cubic)" "$(reldev "$(scal "$work/s.tsv" T1_cubic)" "$Tf")" >> "$work/solvers.tsv"
  printf '%s\tEqT1\t%s\t%s\t%s\n' $m "$(scal "$work/s.tsv" T1_single)" "$(reldev "$(scal "$work/s.tsv" T1_single)" "$Tf")" "$(scal "$work/s.tsv" wall_single_s)" >> "$work/solvers.tsv"
  printf '%s\tfull system (Newton, residual %s)\t%s\t0\t%s\n' $m "$(scal "$work/s.tsv" residual)" "$Tf" "$(scal "$work/s.tsv" wall_full_s)" >> "$work/solvers.tsv"
done
say "steady"
# ---- DSMC error against run time ------------------------------------------------------------------
# Fig. 1 mixture, T_g = 1, K = 20, t = 10 (averages over t > 5), at eps = 0.7 and 0.5; error of
# T_1..T_5 against the longest run (reference), against the Maxwellian theory's full system
# (the DSMC's T_k_theory) and against the Sonine closure, both solved for the species and
# densities N_k/V of the run (V = N1/n1, n1 = 1 here, as tests/cli_sonine.sh does); z: the
# largest relative deviation from a theory in units of the printed error bar of its species.
N1s="1e4 3e4 1e5 3e5 1e6"; [ "$quick" = 1 ] && N1s="5e3 2e4"
# dsmc_error EPS TABLE: the runs at eps = EPS and their errors into TABLE
dsmc_error() {
  printf 'N1\twall_s\terr_vs_ref\terr_vs_theory\tprinted_err\terr_vs_sonine\tz_theory\tz_sonine\n' > "$2"
  for N in $N1s; do
    dsmc_run dsmc.N1=$N collisions.epsilon=$1 output.species=all; cp "$work/d.tsv" "$work/d-$N.tsv"; last=$N
    awk -F'\t' -v N1="$N" '/^k\t/ { t = 1; next } t && !/^#/ { printf "%d %.17g\n", $1, $2 / N1 }' "$work/d.tsv" > "$work/list.txt"
    "$bin" steady $base collisions.epsilon=$1 mixture.distribution=list mixture.list="$work/list.txt" \
      theory.closure=sonine output.cubic=0 output.single=0 output.species=all > "$work/son-$N.tsv"
  done
  for N in $N1s; do
    # columns by name (the header line starts with k); species k = 1..5
    awk -F'\t' -v N="$N" -v w="$(scal "$work/d-$N.tsv" wall_s)" 'FNR == 1 { f++ } /^#/ { next }
      $1 == "k" { for (i = 1; i <= NF; i++) c[f, $i] = i; next }
      $1 > 5 { next }
      f == 1 { S[$1] = $c[1, "T_k"]; next }
      f == 2 { R[$1] = $c[2, "T_k"]; next }
      { T = $c[3, "T_k"]; E = $c[3, "T_k_err"]; d = T / R[$1] - 1; if (d < 0) d = -d; if (d > mr) mr = d
        e = T - $c[3, "T_k_theory"]; if (e < 0) e = -e; if (e / T > mt) { mt = e / T; zt = e / E }
        s = T - S[$1]; if (s < 0) s = -s; if (s / T > ms) { ms = s / T; zs = s / E }
        if (E / T > pe) pe = E / T }
      END { printf "%s\t%s\t%.3g\t%.3g\t%.3g\t%.3g\t%.3g\t%.3g\n", N, w, mr, mt, pe, ms, zt, zs }' \
      "$work/son-$N.tsv" "$work/d-$last.tsv" "$work/d-$N.tsv" >> "$2"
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
  echo "## Stability on stiff and extreme cases"
  echo
  echo "$npass of $nrows rows pass. \`expect\` is what the case should give: \`pass\`, or \`fail\` for a case"
  echo "the methods cannot handle, where the row passes when the program reports it (stderr and a"
  echo "\`# warning_...  = 1\` scalar, or a refusal naming the remedy). Errors: relative, as stated per row."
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
  echo "times are the least of $([ "$quick" = 1 ] && echo 1 || echo 3) runs; below ~10 ms they are dominated by the shared machine's noise."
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
