#!/bin/sh
# cli_dsmc.sh: the command line of `dustgas dsmc`: the TSV contract, HDF5 output, same seed =
# same output, a run interrupted by SIGINT and resumed from its checkpoint reproduces the
# uninterrupted run, and bad input is rejected with status 2 and no output file.
# DG_BIN is the dustgas binary under test; DG_QUICK=1 (sanitizer builds) runs less.
bin=${DG_BIN:-bin/dustgas}
dir=$(mktemp -d); trap 'rm -rf "$dir"' EXIT
pass() { echo "PASS $1"; }
fail() { echo "FAIL $1: $2"; }
scene=scenes/dsmc-fig1.ini
N1=${DG_QUICK:+2e4}
N1=${N1:-1e5}
run() { OPENBLAS_NUM_THREADS=1 "$bin" dsmc "$scene" dsmc.N1=$N1 dsmc.t_end=2 dsmc.transient=1 \
          dsmc.samples=21 output.species=1-5 "$@"; }

# contract: scalars, header, one row per selected species
run -o "$dir/a.h5" > "$dir/a.tsv" 2> "$dir/a.err"; rc=$?
hdr=$(grep -v '^#' "$dir/a.tsv" | head -1)
rows=$(grep -v '^#' "$dir/a.tsv" | tail -n +2 | wc -l)
if [ $rc -eq 0 ] && [ "$hdr" = "$(printf 'k\tN_k\tT_k\tT_k_err\tT_k_neff\tT_k_over_T_g\ta2\ta2_err\tT_k_theory\tT_k_rel_dev\terr_flag')" ] &&
   [ "$rows" -eq 5 ]; then pass "dsmc table: header and 5 rows"
else fail "dsmc table" "rc=$rc header '$hdr' rows $rows $(cat "$dir/a.err")"; fi
missing=""
for s in collisions candidates wall_s collisions_per_s bytes_per_particle seed acceptance \
         bound_raises overshoots subsystems exchanges setup_s engine_s sample_s \
         engine_collisions_per_s window window_over_tau_slow errors_reliable; do
  grep -q "^# $s = " "$dir/a.tsv" || missing="$missing $s"
done
[ -z "$missing" ] && pass "dsmc scalars present" || fail "dsmc scalars" "missing$missing"
# a window of 1 time unit is 1.3 relaxation times 1/(2 gamma_5): every error flagged, and said
flags=$(grep -v '^#' "$dir/a.tsv" | tail -n +2 | awk -F'\t' '{ s += $11 } END { print s }')
if grep -q '^# errors_reliable = 0$' "$dir/a.tsv" && [ "$flags" = 5 ] &&
   grep -q 'warning: the errors of 5 of 5 printed species are not reliable' "$dir/a.err"; then
  pass "dsmc short window: errors flagged (err_flag, errors_reliable = 0, stderr)"
else fail "dsmc short window flags" "flags $flags $(grep errors_reliable "$dir/a.tsv") $(cat "$dir/a.err")"; fi
bpp=$(sed -n 's/^# bytes_per_particle = //p' "$dir/a.tsv")
awk -v b="$bpp" 'BEGIN { exit !(b > 0 && b <= 24) }' && pass "dsmc bytes per grain <= 24 ($bpp)" \
  || fail "dsmc bytes per grain" "$bpp"

if command -v h5dump > /dev/null; then
  # the time series: temperature/{t_sample,T_k...}, a row per sample, t_sample the scale of
  # every T_k (dustgas record layout, docs/outputs.md)
  ns=$(sed -n 's/^# samples = //p' "$dir/a.tsv")
  if h5dump -A "$dir/a.h5" 2>/dev/null | grep -q '"seed"' &&
     h5dump -a layout_version "$dir/a.h5" 2>/dev/null | grep -q '(0): 2' &&
     h5dump -H -d /temperature/T_1 "$dir/a.h5" 2>/dev/null | grep -q "SIMPLE { ( $ns )" &&
     h5dump -A -d /temperature/T_1 "$dir/a.h5" 2>/dev/null | grep -q 'DIMENSION_LIST' &&
     h5dump -H -d /temperature/t_sample "$dir/a.h5" 2>/dev/null | grep -q "SIMPLE { ( $ns )"; then
    pass "dsmc HDF5: temperature/{t_sample,T_k} of $ns samples, t_sample their scale, seed attribute"
  else fail "dsmc HDF5" "$(h5dump -H "$dir/a.h5" 2>&1 | head -20)"; fi
  # the steady-state table of stdout, column by column, in steady/<column>
  tsv=$(awk -F'\t' '/^#/ { next } $1 == "k" { for (i = 1; i <= NF; i++) c[$i] = i; next }
                    { printf "%s %s %.6g\n", $1, $c["N_k"], $c["T_k"] }' "$dir/a.tsv")
  for col in k N_k T_k; do
    h5dump -y -w 0 -d /steady/$col -o "$dir/c.raw" "$dir/a.h5" > /dev/null 2>&1
    tr ', ' '\n\n' < "$dir/c.raw" | sed '/^$/d' > "$dir/c.$col"
  done
  h5=$(paste -d ' ' "$dir/c.k" "$dir/c.N_k" "$dir/c.T_k" | awk '{ printf "%s %s %.6g\n", $1, $2, $3 }')
  [ -n "$tsv" ] && [ "$tsv" = "$h5" ] && pass "dsmc -o: the steady table in steady/<column> equals stdout's" ||
    fail "dsmc HDF5 steady table" "tsv [$tsv] h5 [$h5]"
fi

# same seed, same output (wall-clock lines aside)
strip() { grep -v -e '_s = ' -e '^# version' "$1"; }
run > "$dir/b.tsv" 2>/dev/null
if [ "$(strip "$dir/a.tsv")" = "$(strip "$dir/b.tsv")" ]; then
  pass "dsmc same seed same output"
else fail "dsmc same seed" "$(diff "$dir/a.tsv" "$dir/b.tsv" | head -5)"; fi
run dsmc.seed=2 > "$dir/c.tsv" 2>/dev/null
[ "$(strip "$dir/a.tsv")" != "$(strip "$dir/c.tsv")" ] && pass "dsmc another seed another output" \
  || fail "dsmc another seed" "identical output"

# SIGINT, checkpoint, resume: the same table as the uninterrupted run
if [ -z "$DG_QUICK" ]; then
  long() { OPENBLAS_NUM_THREADS=1 "$bin" dsmc "$scene" dsmc.N1=3e5 dsmc.t_end=20 dsmc.transient=2 \
             dsmc.samples=11 output.species=1-5 "$@"; }
  long > "$dir/u.tsv" 2>/dev/null
  OPENBLAS_NUM_THREADS=1 "$bin" dsmc "$scene" dsmc.N1=3e5 dsmc.t_end=20 dsmc.transient=2 \
    dsmc.samples=11 output.species=1-5 --checkpoint "$dir/ck" > /dev/null 2>"$dir/i.err" &
  pid=$!
  sleep 1.5
  kill -INT $pid 2>/dev/null
  wait $pid; rc=$?
  if [ $rc -eq 1 ] && [ -s "$dir/ck" ] && grep -q interrupted "$dir/i.err"; then
    long --checkpoint "$dir/ck" > "$dir/r.tsv" 2>"$dir/r.err"; rc2=$?
    if [ $rc2 -eq 0 ] && grep -q resumed "$dir/r.err" && [ "$(strip "$dir/u.tsv")" = "$(strip "$dir/r.tsv")" ]; then
      pass "dsmc SIGINT + --checkpoint resume = uninterrupted run"
    else fail "dsmc resume" "rc=$rc2 $(cat "$dir/r.err") $(diff "$dir/u.tsv" "$dir/r.tsv" | head -6)"; fi
  else
    # the run may have finished before the signal on a fast machine
    fail "dsmc SIGINT" "rc=$rc $(cat "$dir/i.err")"
  fi
fi

# bad input: status 2, message, no output file
out=$("$bin" dsmc "$scene" dsmc.thermostat=langevin -o "$dir/bad.h5" 2>&1 >/dev/null); rc=$?
if [ $rc -eq 2 ] && printf '%s' "$out" | grep -q 'dsmc.thermostat' && [ ! -e "$dir/bad.h5" ]; then
  pass "dsmc rejects an unknown thermostat"
else fail "dsmc rejects thermostat" "rc=$rc '$out'"; fi
printf '[mixture]\nkmax = 3\n[collisions]\nmodel = constant\nepsilon = 0.7\n[gas]\nT_g = 1\n' > "$dir/non1.ini"
out=$("$bin" dsmc "$dir/non1.ini" 2>&1 >/dev/null); rc=$?
if [ $rc -eq 2 ] && printf '%s' "$out" | grep -q 'dsmc.N1'; then pass "dsmc requires dsmc.N1"
else fail "dsmc requires N1" "rc=$rc '$out'"; fi
out=$("$bin" dsmc "$scene" --checkpoint "$dir/a.tsv" 2>&1 >/dev/null); rc=$?
if [ $rc -eq 2 ] && printf '%s' "$out" | grep -q 'not a dustgas DSMC checkpoint'; then
  pass "dsmc rejects a file that is not a checkpoint"
else fail "dsmc rejects bad checkpoint" "rc=$rc '$out'"; fi
"$bin" dsmc --help | grep -q 'checkpoint' && pass "dsmc --help" || fail "dsmc --help" "no usage"

# disk scenes (docs/dsmc.md, Disk scenes): SI table, dropped bins named, sticking datasets,
# a checkpoint that restores the sticking counts, min_grains above every bin refused
cat > "$dir/disk.ini" <<'INI'
[mixture]
distribution = size_power
sigma_min_m = 5e-9
sigma_max_m = 2e-8
bins = 16
[collisions]
model = constant
epsilon = 0.5
[disk]
T_g_K = 100
n_g_m3 = 1e20
dust_to_gas = 100
[dsmc]
N1 = 2000
t_end = 0.02
transient = 0.005
INI
"$bin" dsmc "$dir/disk.ini" -o "$dir/disk.h5" --checkpoint "$dir/disk.ck" > "$dir/disk.tsv" 2> "$dir/disk.err"; rc=$?
hdr=$(grep -v '^#' "$dir/disk.tsv" | head -1)
if [ $rc -eq 0 ] && [ "$hdr" = "$(printf 'k\tsigma_m\tm_kg\tn_m3\tN_k\tT_K\tT_K_err\tT_k_neff\tT_over_T_g\ta2\ta2_err\tT_K_theory\tT_k_rel_dev\terr_flag\ttau_s')" ] &&
   grep -q '^# dropped_bins = 15-16$' "$dir/disk.tsv" && grep -q '^# bins_dropped = 2$' "$dir/disk.tsv" &&
   grep -q '^# t_s = ' "$dir/disk.tsv" && grep -q '^# time_unit_s = ' "$dir/disk.tsv" &&
   grep -q 'dropped 2 of 16 bins .*: 15-16' "$dir/disk.err"; then
  pass "dsmc disk scene: SI table, bins 15-16 dropped and named (stdout, stderr)"
else fail "dsmc disk scene" "rc=$rc header '$hdr' $(grep dropped "$dir/disk.tsv") $(cat "$dir/disk.err")"; fi
if command -v h5dump > /dev/null; then
  if h5dump -H "$dir/disk.h5" 2>/dev/null | grep -q 'DATASET "f_stick_dsmc"' &&
     h5dump -d sticking/collisions -H "$dir/disk.h5" 2>/dev/null | grep -q 'SIMPLE { ( 14, 14 )'; then
    pass "dsmc disk -o: sticking/f_stick_dsmc, collisions 14 x 14"
  else fail "dsmc disk h5" "$(h5dump -H "$dir/disk.h5" 2>&1 | grep -A2 sticking | head -5)"; fi
fi
# resumed from its final checkpoint, the run prints the same sticking figures
"$bin" dsmc "$dir/disk.ini" --checkpoint "$dir/disk.ck" > "$dir/disk2.tsv" 2> "$dir/disk2.err"; rc=$?
a=$(grep '^# stick_' "$dir/disk.tsv"); b=$(grep '^# stick_' "$dir/disk2.tsv")
if [ $rc -eq 0 ] && [ -n "$a" ] && [ "$a" = "$b" ] && grep -q 'resumed' "$dir/disk2.err"; then
  pass "dsmc disk checkpoint: the sticking counts restored"
else fail "dsmc disk checkpoint" "rc=$rc '$a' vs '$b' $(cat "$dir/disk2.err")"; fi
out=$("$bin" dsmc "$dir/disk.ini" dsmc.min_grains=1e4 -o "$dir/none.h5" 2>&1 >/dev/null); rc=$?
if [ $rc -eq 2 ] && printf '%s' "$out" | grep -q 'dsmc.min_grains: .*no bin gets' && [ ! -e "$dir/none.h5" ]; then
  pass "dsmc disk: min_grains above every bin refused (status 2, no output)"
else fail "dsmc disk min_grains" "rc=$rc '$out'"; fi
# the [disk] keys decide the trajectory: a checkpoint of another gas is refused, naming the key
out=$("$bin" dsmc "$dir/disk.ini" disk.T_g_K=120 --checkpoint "$dir/disk.ck" 2>&1 >/dev/null); rc=$?
if [ $rc -eq 2 ] && printf '%s' "$out" | grep -q 'of another scene: disk.T_g_K'; then
  pass "dsmc disk checkpoint of another disk.T_g_K refused"
else fail "dsmc disk checkpoint disk keys" "rc=$rc '$out'"; fi
# the work of a disk run is estimated before it starts: 4 bins at disk.T_g_K = 1e7 to
# t_end = 200 s need ~1e8 epochs (an eighth of the gas relaxation time each) of 1237 grains,
# 1.5e11 grain updates: refused at once above dsmc.max_updates (default 1e11), naming the
# estimate; raised, the same scene runs (here to a shorter t_end)
hot="$dir/disk.ini mixture.sigma_min_m=1e-8 mixture.sigma_max_m=1e-7 mixture.bins=4 disk.T_g_K=1e7
  disk.dust_to_gas=1 disk.dust_to_gas_by=mass dsmc.N1=1e3 dsmc.threads=1"
timeout 20 "$bin" dsmc $hot dsmc.t_end=200 -o "$dir/hot.h5" > "$dir/hot.out" 2> "$dir/hot.err"; rc=$?
if [ $rc -eq 2 ] && [ ! -s "$dir/hot.out" ] && [ ! -e "$dir/hot.h5" ] &&
   grep -q "until t_end: about [0-9.e+]* candidate pairs .*, [0-9.]*e+0[89] epochs .* of 1237 grains: [0-9.e+]* grain updates" "$dir/hot.err" &&
   grep -q "disk.ini: dsmc.max_updates: the run needs about [0-9.]*e+11 grain updates, more than 1e+11" "$dir/hot.err"; then
  pass "dsmc disk: a run of 1e11+ grain updates (1e8+ epochs) refused at once, with its estimate"
else fail "dsmc disk work bound" "rc=$rc $(head -c 400 "$dir/hot.err")"; fi
"$bin" dsmc $hot dsmc.t_end=0.02 dsmc.samples=3 dsmc.max_updates=1e9 > "$dir/hot.out" 2> "$dir/hot.err"; rc1=$?
"$bin" dsmc $hot dsmc.t_end=0.02 dsmc.samples=3 dsmc.max_updates=1e6 > /dev/null 2> "$dir/hot2.err"; rc2=$?
[ $rc1 -eq 0 ] && grep -q '^# collisions = ' "$dir/hot.out" && [ $rc2 -eq 2 ] && grep -q 'raise dsmc.max_updates' "$dir/hot2.err" &&
  pass "dsmc.max_updates: above the estimate the run goes, below it is refused" ||
  fail "dsmc.max_updates raised" "rc $rc1 / $rc2 $(head -c 300 "$dir/hot.err" "$dir/hot2.err")"
# progress on stderr also without a terminal (a log): a line every 10 s of wall time
if [ -n "${DG_LONG:-}" ]; then
  "$bin" dsmc $hot dsmc.t_end=3 dsmc.samples=3 > /dev/null 2> "$dir/hot3.err"; rc=$?
  [ $rc -eq 0 ] && grep -q '^dsmc: t = .* collisions, .* M/s, ETA [0-9]* s$' "$dir/hot3.err" &&
    pass "dsmc progress lines in a log" || fail "dsmc progress in a log" "rc=$rc $(cat "$dir/hot3.err")"
fi
