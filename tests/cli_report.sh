#!/bin/sh
# cli_report.sh: the warnings for scenes in a failing case (stderr and a "# warning_*" scalar:
# the viscoelastic series beyond its range, a paper thermostat with gamma_1 dt > 0.1: h = 3
# against the default 0.1), and
# `make report`'s quick form (report/report.sh, QUICK=1) into a temporary folder: its
# stability table has a row for every case of the report (the Sonine closure's too) and
# every row passes (a case that should pass does; a known failing case is reported by the
# program), and REPORT.md and its plots are written; the report's sweeps resume: a second
# run reruns no point and writes the same tables, a removed point file is redone alone. DG_BIN is the binary under test; DG_QUICK=1 (sanitizer build) checks
# the warnings only (the report's runs are the optimised build's).
bin=${DG_BIN:-bin/dustgas}
dir=$(mktemp -d); trap 'rm -rf "$dir"' EXIT
pass() { echo "PASS $1"; }
fail() { echo "FAIL $1: $2"; }
scene=scenes/fig1a.ini

# warning when s of the monomers' thermal speed exceeds the series' range, none within it
v="collisions.model=viscoelastic collisions.viscoelastic=series gas.gamma01_Tg_power=0 output.full=0"
"$bin" steady $scene $v collisions.akappa=1 > "$dir/w.tsv" 2> "$dir/w.err"
"$bin" steady $scene $v collisions.akappa=0.1 > "$dir/n.tsv" 2> "$dir/n.err"
if grep -q '^# warning_series_range = 1' "$dir/w.tsv" && grep -q 'warning.*viscoelastic = exact' "$dir/w.err" &&
   ! grep -q warning "$dir/n.tsv" "$dir/n.err"; then pass "steady warns beyond the series' range only"
else fail "steady warning" "$(cat "$dir/w.err" "$dir/n.err")"; fi
"$bin" evolve $scene $v collisions.akappa=1 evolve.t_end=1 evolve.samples=3 > "$dir/w.tsv" 2> "$dir/w.err"
if grep -q '^# warning_series_range = 1' "$dir/w.tsv" && grep -q warning "$dir/w.err"; then pass "evolve warns beyond the series' range"
else fail "evolve warning" "$(cat "$dir/w.err")"; fi
# warning for a paper thermostat step with gamma_1 dt > 0.1, none at the default h = 0.1
d="mixture.kmax=5 dsmc.N1=5000 dsmc.t_end=2 dsmc.transient=1 dsmc.threads=1 dsmc.thermostat=paper"
"$bin" dsmc $scene $d dsmc.h=3 > "$dir/w.tsv" 2> "$dir/w.err"
"$bin" dsmc $scene $d dsmc.h=0.1 > "$dir/n.tsv" 2> "$dir/n.err"
if grep -q '^# warning_thermostat_step = 1' "$dir/w.tsv" && grep -q 'warning: thermostat' "$dir/w.err" &&
   ! grep -q '^# warning_thermostat_step = 1' "$dir/n.tsv" && ! grep -q 'warning: thermostat' "$dir/n.err"; then pass "dsmc warns for gamma_1 dt > 0.1 only"
else fail "dsmc warning" "$(grep gamma_dt "$dir/w.tsv" "$dir/n.tsv")"; fi

[ "${DG_QUICK:-0}" = 1 ] && exit 0
report() { QUICK=1 DG_BIN="$bin" DG_REPORT="$dir/$1" DG_REPORT_WORK="$dir/work" sh report/report.sh > "$dir/$1.log" 2>&1; }
if report r; then
  pass "report QUICK=1 runs ($(tail -1 "$dir/r.log"))"
else fail "report QUICK=1" "$(tail -5 "$dir/r.log")"; exit 0; fi
t=$dir/r/stability.tsv
missing=""
for c in '^b = 1.22e-12 ' '^b = 1.22e\+12 ' '^eps = 1e-3	' '^eps = 1	' '^T_g/T_0 = 1e-6	' '^T_g/T_0 = 1e6	' \
         '^K = 1000	' '^gas rate 2 gamma = 2e6' '^viscoelastic akappa = 1, T_g = 1e6' \
         '^thermostat paper, h = 10	' '^a species with a single grain' '^theta = 0 ' '^theta = 6 ' \
         '^DSMC from T0 = 1e-3 ' '^DSMC from T0 = 1e3 ' '^b = 1.22e-12 .*, Sonine' '^b = 1.22e\+12 .*, Sonine' \
         '^eps = 1e-3 .*, Sonine' '^K = 1000, Sonine'; do
  grep -Eq "$c" "$t" || missing="$missing [$c]"
done
[ -z "$missing" ] && pass "stability table has every case ($(($(wc -l < "$t") - 1)) rows)" || fail "stability rows missing" "$missing"
bad=$(awk -F'\t' 'NR > 1 && $7 != "pass" { printf "%s (%s); ", $1, $2 }' "$t")
[ -z "$bad" ] && pass "every stability row passes" || fail "stability rows failing" "$bad"
ok=1
for f in REPORT.md ode-wp.png steady-K.png dsmc-error.png dsmc-eps0.5-error.png ode.tsv dsmc.tsv dsmc-eps0.5.tsv solvers.tsv; do [ -s "$dir/r/$f" ] || ok=0; done
grep -q '^dustgas .*machine: ' "$dir/r/REPORT.md" || ok=0
[ $ok = 1 ] && pass "REPORT.md (machine, date) and its plots written" || fail "report files" "$(ls "$dir/r")"
# the DSMC error tables are read by column name: every run's error against the two theories
# and its printed error bar are relative errors of a few per cent at most (a column read at
# the wrong place gives numbers of order 1 or more)
for f in dsmc dsmc-eps0.5; do
  bad=$(awk -F'\t' 'NR > 1 && !($4 > 0 && $4 < 0.2 && $5 > 0 && $5 < 0.2 && $6 > 0 && $6 < 0.2) { printf "%s ", $1 }' "$dir/r/$f.tsv")
  [ -z "$bad" ] && pass "report's DSMC errors ($f.tsv) are relative errors below 0.2" || fail "report's DSMC error table $f.tsv" "N1 = $bad: $(cat "$dir/r/$f.tsv")"
done

# the resume rule: no point runs again, the tables are the same; a removed point runs alone
points() { find "$dir/work" -path '*/points/*' -name '*.tsv' -newer "$dir/mark" | sort; }
touch "$dir/mark"; sleep 1
if report r2 && [ -z "$(points)" ] && diff -r -x REPORT.md -x '*.png' "$dir/r" "$dir/r2" > "$dir/diff"; then
  pass "report QUICK=1 again: no point rerun, the same tables ($(tail -1 "$dir/r2.log"))"
else fail "report QUICK=1 again" "rerun: $(points | wc -l) points; $(head -5 "$dir/diff")"; fi
gone=$(ls "$dir"/work/quick/work/stability-eps/points/*.tsv | head -1)
rm -f "$gone"; touch "$dir/mark"; sleep 1
# the same tables but for the rerun point's wall time (the time_s column of stability.tsv)
if report r3 && [ "$(points)" = "$gone" ] && diff -r -x REPORT.md -x '*.png' -x stability.tsv "$dir/r" "$dir/r3" > /dev/null &&
   [ "$(cut -f1-4,6- "$dir/r/stability.tsv")" = "$(cut -f1-4,6- "$dir/r3/stability.tsv")" ]; then
  pass "report QUICK=1 after a point file was removed: that point alone is run again"
else fail "report QUICK=1 after removing $gone" "rerun: $(points | tr '\n' ' ')"; fi
