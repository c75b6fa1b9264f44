#!/bin/sh
# cli_sweep.sh: sweeps/run.sh and `dustgas sweep` end to end: tables from a small manifest,
# resume after a simulated kill (removed, truncated and half-written point files), resume after
# a real kill of the whole run, failed points recorded, and a bad manifest stopping everything
# before anything runs. DG_BIN is the binary under test; DG_QUICK=1 (sanitizer build) skips the
# real kill.
bin=${DG_BIN:-bin/dustgas}
case $bin in /*) ;; *) bin=$(pwd)/$bin ;; esac
top=$(cd "$(dirname "$0")/.." && pwd)
dir=$(mktemp -d); trap 'rm -rf "$dir"' EXIT
export DG_BIN="$bin" DG_WORK="$dir/work" DG_TABLES="$dir/tables" DG_PLOTS= DG_SWEEP_QUIET=1 DG_JOBS=2
pass() { echo "PASS $1"; }
fail() { echo "FAIL $1: $2"; }
rows() { grep -v '^#' "$1" | tail -n +2 | wc -l; }
col() { # col FILE NAME: the values of column NAME
  awk -F'\t' -v n="$2" '/^#/ { next } !h { for (i = 1; i <= NF; i++) if ($i == n) c = i; h = 1; next } { print $c }' "$1"
}
run() { sh "$top/sweeps/run.sh" "$@" 2> "$dir/run.err"; }

cat > "$dir/mini.ini" <<'INI'
[sweep]
engine = estimate
batch = 3
[disk]
T_g_K = 100, 300, 1000
n_g_m3 = 1e14
sigma_m = 1e-8..1e-6:5
[collisions]
epsilon = 0.5
INI

run "$dir/mini.ini"; rc=$?
t=$dir/tables/mini.tsv
if [ "$rc" -eq 0 ] && [ "$(rows "$t")" -eq 15 ] && [ "$(col "$t" point_status | sort -u)" = 0 ]; then
  pass "make-sweep flow: 15 points into tables/mini.tsv"
else fail "make-sweep flow" "rc=$rc rows=$(rows "$t" 2>/dev/null) $(cat "$dir/run.err")"; fi
n=$(h5dump -H -d /columns/sigma_c_m "$dir/tables/mini.h5" 2>/dev/null | grep -c 'DATASPACE  SIMPLE { ( 15 )')
[ "$n" -eq 1 ] && pass "HDF5 table: /columns/sigma_c_m has 15 rows" || fail "HDF5 table" "$(ls "$dir/tables")"
missing=""
for c in run_id disk.T_g_K disk.sigma_m T_g_K n_g_m3 m_g_g_mol sigma_m rho_kg_m3 Y_Pa nu chi_J_m2 \
         dust_to_gas epsilon b B T1_K W_ad_J bounce f_stick tau_s tau_h tau_yr sigma_c_m point_status; do
  grep -v '^#' "$t" | head -n 1 | tr '\t' '\n' | grep -qx "$c" || missing="$missing $c"
done
[ -z "$missing" ] && pass "table has the named columns" || fail "table has the named columns" "$missing"
[ -z "$("$bin" sweep todo "$dir/work/mini")" ] && pass "sweep todo: nothing left" || fail "sweep todo" "not empty"
cp "$t" "$dir/ref.tsv"

# --- simulated kill: points removed, one truncated, a half-written temporary left behind
pts=$dir/work/mini/points
set -- $(ls "$pts")
rm -f "$pts/$1" "$pts/$2"
head -c 200 "$pts/$3" > "$dir/trunc" && cp "$dir/trunc" "$pts/$3"
echo "# half" > "$pts/$4.tmp.99999"
keep_inode=$(ls -i "$pts/$5" | cut -d' ' -f1)
trunc_inode=$(ls -i "$pts/$3" | cut -d' ' -f1)
rm -f "$t"
run "$dir/mini.ini"; rc=$?
if [ "$rc" -eq 0 ] && cmp -s "$t" "$dir/ref.tsv"; then pass "resume after a simulated kill gives the same table"
else fail "resume after a simulated kill" "rc=$rc $(cat "$dir/run.err")"; fi
if [ "$(ls -i "$pts/$5" | cut -d' ' -f1)" = "$keep_inode" ] && [ "$(ls -i "$pts/$3" | cut -d' ' -f1)" != "$trunc_inode" ] &&
   [ -e "$pts/$1" ] && [ ! -e "$pts/$4.tmp.99999" ] && [ "$(ls "$pts" | wc -l)" -eq 15 ]; then
  pass "only unfinished points were recomputed (finished ones kept, truncated one redone)"
else fail "only unfinished points were recomputed" "$(ls -i "$pts" | head -3)"; fi

# --- a real kill of the whole run, at an arbitrary moment, then a rerun
if [ "${DG_QUICK:-0}" != 1 ]; then
  cat > "$dir/big.ini" <<'INI'
[sweep]
engine = estimate
batch = 100
[disk]
T_g_K = 30..3000:20
n_g_m3 = 1e14
sigma_m = 1e-9..1e-5:40
[collisions]
epsilon = 0.3, 0.6, 0.9
INI
  "$bin" sweep all "$dir/big.ini" -d "$dir/work-ref" -o "$dir/big-ref.tsv" || fail "reference sweep" "rc=$?"
  # a wrapper binary that makes every batch take 0.4 s while DG_SLOW=1, so that a kill just
  # after the first point file appears lands mid-run (24 batches on 2 jobs take about 5 s,
  # however long the start takes on a loaded machine); the same wrapper runs the rerun
  printf '#!/bin/sh\n[ "${DG_SLOW:-0}" = 1 ] && [ "$2" = run ] && sleep 0.4\nexec "%s" "$@"\n' "$bin" > "$dir/slowbin"
  chmod +x "$dir/slowbin"
  DG_BIN="$dir/slowbin" DG_SLOW=1 setsid sh "$top/sweeps/run.sh" "$dir/big.ini" 2>/dev/null &
  pid=$!
  for i in $(seq 300); do # at most 30 s
    [ -n "$(ls "$dir/work/big/points" 2>/dev/null | grep -v tmp | head -n 1)" ] && break
    sleep 0.1
  done
  kill -s TERM -- "-$pid" 2>/dev/null || /bin/kill -s TERM -- "-$pid"; wait "$pid" 2>/dev/null
  done_before=$(ls "$dir/work/big/points" 2>/dev/null | grep -vc tmp)
  DG_BIN="$dir/slowbin" run "$dir/big.ini"; rc=$?
  if [ "$rc" -eq 0 ] && cmp -s "$dir/tables/big.tsv" "$dir/big-ref.tsv"; then
    if [ "$done_before" -gt 0 ] && [ "$done_before" -lt 2400 ]; then
      pass "kill -TERM of the run mid-way ($done_before of 2400 points done), rerun: same table as a serial run"
    else fail "kill mid-way" "the kill did not land mid-run: $done_before of 2400 points done"; fi
  else fail "kill and rerun" "rc=$rc done_before=$done_before $(cat "$dir/run.err")"; fi
fi

# --- a point that fails is recorded, not retried forever; the sweep still completes
cat > "$dir/fails.ini" <<'INI'
; the second point names a size-distribution file that does not exist: the engine fails there
[sweep]
engine = estimate
[disk]
T_g_K = 287.5
n_g_m3 = 3.7e13
sigma_m = 2.385e-7
[mixture]
distribution = power, list
list = no-such-file.txt
[collisions]
epsilon = 0.5
INI
run "$dir/fails.ini"; rc=$?
st=$(col "$dir/tables/fails.tsv" point_status | tr '\n' ' ')
if [ "$rc" -eq 0 ] && [ "$st" = "0 2 " ] && grep -q '^# failed_points = 1' "$dir/tables/fails.tsv"; then
  pass "a failing point is recorded with its status"
else fail "a failing point is recorded" "rc=$rc status='$st'"; fi
# the collected table names its manifest, the single-valued keys as written and the swept
# keys; the HDF5 file the same as attributes
t="$dir/tables/fails.tsv"
if grep -qx "# manifest = $dir/fails.ini" "$t" && grep -qx '# base.disk.T_g_K = 287.5' "$t" &&
   grep -qx '# base.mixture.list = no-such-file.txt' "$t" && grep -qx '# base.collisions.epsilon = 0.5' "$t" &&
   grep -qx '# swept = mixture.distribution' "$t" &&
   h5dump -a base_scene "$dir/tables/fails.h5" 2>/dev/null | grep -q 'disk.sigma_m = 2.385e-7' &&
   h5dump -a manifest "$dir/tables/fails.h5" 2>/dev/null | grep -q "fails.ini"; then
  pass "a collected table records its manifest, base keys and swept keys"
else fail "a collected table records its provenance" "$(grep '^#' "$t" | head -20)"; fi
grep -q "^# point_message = .*no-such-file.txt" "$dir"/work/fails/points/*.tsv &&
  pass "the failing point keeps the engine's message" || fail "the failing point keeps its message" "none"
run "$dir/fails.ini"; rc=$?
[ "$rc" -eq 0 ] && ! grep -q "no-such-file" "$dir/run.err" && pass "a recorded failure is not retried" ||
  fail "a recorded failure is not retried" "rc=$rc $(cat "$dir/run.err")"
# a size-distribution file named relative to the manifest is found from the work folder
mkdir -p "$dir/m"
printf '1 1\n2 0.1\n3 0.02\n' > "$dir/m/sizes.txt"
sed 's/no-such-file.txt/sizes.txt/; s/^distribution = power, list/distribution = list/' "$dir/fails.ini" > "$dir/m/listed.ini"
run "$dir/m/listed.ini"; rc=$?
st=$(col "$dir/tables/listed.tsv" point_status 2>/dev/null)
[ "$rc" -eq 0 ] && [ "$st" = 0 ] && pass "mixture.list relative to the manifest" ||
  fail "mixture.list relative to the manifest" "rc=$rc status=$st $(cat "$dir/run.err")"

# --- a bad manifest stops everything before anything runs
printf '[sweep]\nengine = estimate\n[disk]\nsigma_m = 1e-6\nT_g_K = 300:100\n' > "$dir/bad.ini"
rm -rf "$dir/tables" "$dir/work"
run "$dir/mini.ini" "$dir/bad.ini"; rc=$?
if [ "$rc" -eq 2 ] && grep -q "bad.ini:5: disk.T_g_K:" "$dir/run.err" && [ ! -e "$dir/work" ] && [ ! -e "$dir/tables" ]; then
  pass "a bad manifest stops the run before any point (file:line: key)"
else fail "a bad manifest stops the run" "rc=$rc $(cat "$dir/run.err") $(ls "$dir")"; fi

# --- a point file holds what the engine's command prints for the same scene (each engine)
strip() { grep -v '^# point_\|^# scene = \|wall\|_per_s\|bytes_per\|^# setup_s\|^# engine_s\|^# sample_s' "$1"; }  # run times vary
for e in estimate steady evolve dsmc; do
  case $e in
    estimate) keys='[disk]\nT_g_K = 100, 300\nn_g_m3 = 1e14\nsigma_m = 1e-7\n[collisions]\nepsilon = 0.5' ;;
    dsmc) keys='[mixture]\nkmax = 3\n[gas]\nT_g = 1, 2\n[collisions]\nepsilon = 0.8\n[dsmc]\nN1 = 2000\nt_end = 1\nsamples = 5\nthreads = 1' ;;
    *) keys='[mixture]\nkmax = 4\n[gas]\nT_g = 1, 2\n[collisions]\nepsilon = 0.8\n[evolve]\nsamples = 5' ;;
  esac
  printf "[sweep]\nengine = $e\n$keys\n" > "$dir/same-$e.ini"
  "$bin" sweep all "$dir/same-$e.ini" -d "$dir/same-$e" -o "$dir/same-$e.tsv" 2>/dev/null
  axis=$(head -n 20 "$dir/same-$e/jobs.tsv" | grep '^run_id' | cut -f4)
  same=0
  for id in $(tail -n +2 "$dir/same-$e/jobs.tsv" | grep -v '^#\|^run_id' | cut -f1); do
    v=$(grep "^$id" "$dir/same-$e/jobs.tsv" | cut -f4)
    OPENBLAS_NUM_THREADS=1 "$bin" $e "$dir/same-$e/base.ini" "$axis=$v" > "$dir/cmd.tsv" 2>/dev/null
    [ "$(strip "$dir/cmd.tsv")" = "$(strip "$dir/same-$e/points/$id.tsv")" ] && [ -s "$dir/cmd.tsv" ] &&
      same=$((same + 1))
  done
  [ "$same" = 2 ] && pass "$e: both point files hold what 'dustgas $e' prints" ||
    fail "$e: point files = command output" "$same of 2 the same"
done

# --- the disk manifests of sweeps/ parse, each with the product of its value counts
for mp in disk-mmsn:144 disk-evolve:8 disk-cloud:5 disk-pairs:1 disk-dsmc:3; do
  m=${mp%:*}; want=${mp#*:}
  got=$("$bin" sweep check "$top/sweeps/$m.ini" 2>"$dir/check.err" | sed -n 's/^# points = //p'); rc=$?
  [ "$rc" -eq 0 ] && [ "$got" = "$want" ] && pass "sweeps/$m.ini parses: $want points" ||
    fail "sweeps/$m.ini parses" "points=$got (want $want) $(cat "$dir/check.err")"
done

# --- row = all: a tiny disk-mmsn (4 bins, 2 radii x 2 dust-to-gas ratios) through run.sh; every
# row of each point's table is a row of the collected table, beside the point's scalars, as
# 'dustgas steady' prints them
sed 's/^bins = 48/bins = 4/; s/^r_AU = .*/r_AU = 1, 10/; s/^dust_to_gas = .*/dust_to_gas = 0.01, 100/' \
  "$top/sweeps/disk-mmsn.ini" > "$dir/tiny-mmsn.ini"
run "$dir/tiny-mmsn.ini"; rc=$?
t=$dir/tables/tiny-mmsn.tsv
if [ "$rc" -eq 0 ] && [ "$(rows "$t")" -eq 16 ] && grep -q '^# rows = 16$' "$t" && grep -q '^# points = 4$' "$t"; then
  pass "row = all: 4 points x 4 bins = 16 rows"
else fail "row = all: 16 rows" "rc=$rc rows=$(rows "$t" 2>/dev/null) $(cat "$dir/run.err")"; fi
# pick(FILE, ID, NAMES...): the rows of run ID, the named columns only
pick() {
  f=$1; id=$2; shift 2
  awk -F'\t' -v id="$id" -v names="$*" '/^#/ { next }
    !h { n = split(names, want, " "); for (i = 1; i <= NF; i++) c[$i] = i; h = 1; next }
    $1 == id { line = ""; for (i = 1; i <= n; i++) line = line (i > 1 ? "\t" : "") (want[i] in c ? $c[want[i]] : "MISSING"); print line }' "$f"
}
same=0; npt=0
for id in $(grep -v '^#\|^run_id' "$dir/work/tiny-mmsn/jobs.tsv" | cut -f1); do
  npt=$((npt + 1))
  set -- $(grep "^$id" "$dir/work/tiny-mmsn/jobs.tsv" | cut -f4,5)
  OPENBLAS_NUM_THREADS=1 "$bin" steady "$dir/work/tiny-mmsn/base.ini" disk.r_AU="$1" disk.dust_to_gas="$2" > "$dir/cmd.tsv" 2>/dev/null
  cols=$(grep -v '^#' "$dir/cmd.tsv" | head -n 1 | tr '\t' ' ')
  scal=$(sed -n 's/^# \([A-Za-z0-9_]*\) = .*/\1/p' "$dir/cmd.tsv" | grep -v '^program$\|^version$\|^command$\|^scene$\|^overrides$\|wall' | tr '\n' ' ')
  # each scalar, as printed, on every row of the point; the table rows as printed
  want=$(grep -v '^#' "$dir/cmd.tsv" | tail -n +2 | while read -r row; do
    for v in $scal; do printf '%s\t' "$(sed -n "s/^# $v = //p" "$dir/cmd.tsv")"; done; printf '%s\n' "$row"; done)
  got=$(pick "$t" "$id" $scal $cols)
  [ -n "$want" ] && [ "$got" = "$want" ] && same=$((same + 1))
done
[ "$npt" = 4 ] && [ "$same" = 4 ] && pass "row = all: each point's rows and scalars are what 'dustgas steady' prints" ||
  fail "row = all: rows = command output" "$same of $npt the same"
n=$(h5dump -H -d /columns/T_over_T_g "$dir/tables/tiny-mmsn.h5" 2>/dev/null | grep -c 'DATASPACE  SIMPLE { ( 16 )')
[ "$n" -eq 1 ] && pass "row = all: /columns/T_over_T_g of the .h5 has 16 rows" || fail "row = all: HDF5 rows" "$n"
# a point that fails (a size list that does not exist) gives one row, nan in the table's
# columns
printf '1e-8 1\n3e-8 0.1\n1e-7 0.01\n' > "$dir/m/bins.txt"
cat > "$dir/m/fails-all.ini" <<'INI'
[sweep]
engine = steady
row = all
[mixture]
distribution = size_list
list = bins.txt, no-such-file.txt
[disk]
model = mmsn
dust_to_gas = 0.01
dust_to_gas_by = mass
[collisions]
epsilon = 0.5
INI
run "$dir/m/fails-all.ini"; rc=$?
t=$dir/tables/fails-all.tsv
ok=$(awk -F'\t' '/^#/ { next } !h { for (i = 1; i <= NF; i++) c[$i] = i; h = 1; next }
  { n[$c["point_status"]]++; if ($c["point_status"] != 0 && $c["T_over_T_g"] == "nan" && $c["k"] == "nan") bad++ }
  END { print n[0] + 0, n[2] + 0, bad + 0 }' "$t" 2>/dev/null)
set -- $ok
[ "$rc" -eq 0 ] && [ "${1:-0}" -ge 1 ] && [ "${2:-0}" = 1 ] && [ "${3:-0}" = 1 ] &&
  pass "row = all: a failed point is one row of nan ($1 rows of the other point)" ||
  fail "row = all: a failed point" "rc=$rc counts='$ok' $(cat "$dir/run.err")"
# a table column named as a scalar (estimate: W_ad_J) cannot share the collected table:
# refused by sweep check, before any point runs
printf '[sweep]\nengine = estimate\nrow = all\n[disk]\nT_g_K = 100, 300\nn_g_m3 = 1e14\nsigma_m = 1e-7\n[collisions]\nepsilon = 0.5\n' > "$dir/clash.ini"
run "$dir/clash.ini"; rc=$?
[ "$rc" -eq 2 ] && grep -q "clash.ini:3: sweep.row: all: the estimate engine's table has columns named as its scalars" "$dir/run.err" &&
  [ ! -e "$dir/tables/clash.tsv" ] && [ ! -d "$dir/work/clash/points" ] &&
  pass "row = all with estimate: refused at sweep.row before any point, no table written" ||
  fail "row = all: name clash" "rc=$rc $(cat "$dir/run.err")"
"$bin" sweep check "$dir/clash.ini" > /dev/null 2>&1; rc=$?
[ "$rc" -eq 2 ] && pass "sweep check refuses row = all with estimate (exit 2)" || fail "sweep check row = all" "rc=$rc"

# a manifest over the point limit is refused from its counts, before a value is expanded: in
# 150 MB of address space (expanding these 3e6 values would take more than that)
if [ -z "${DG_QUICK:-}" ]; then
  printf '[sweep]\nengine = estimate\n[disk]\nT_g_K = 1:1000:1000000\nn_g_m3 = 1..1e6:1000000\nsigma_m = 1e-9:1e-6:1000000\n' > "$dir/over.ini"
  (ulimit -v 150000; "$bin" sweep check "$dir/over.ini") > /dev/null 2> "$dir/over.err"; rc=$?
  [ "$rc" -eq 2 ] && grep -q "over.ini:5: disk.n_g_m3: 1000000 values make more than 1000000 points in all (the limit)" "$dir/over.err" &&
    pass "an oversized manifest refused from the counts (in 150 MB)" || fail "oversized manifest" "rc=$rc $(cat "$dir/over.err")"
fi
# check-long: sweep check of a 1e6-point manifest (the limit) in its stated time (bench/README.md)
if [ -n "${DG_LONG:-}" ]; then
  printf '[sweep]\nengine = estimate\n[disk]\nT_g_K = 10:1000:1000\nn_g_m3 = 1e10..1e16:1000\nsigma_m = 1e-6\n[collisions]\nepsilon = 0.5\n' > "$dir/m1e6.ini"
  t0=$(date +%s)
  "$bin" sweep check "$dir/m1e6.ini" > "$dir/m1e6.out" 2>&1; rc=$?
  t=$(( $(date +%s) - t0 ))
  [ "$rc" -eq 0 ] && grep -q "^# points = 1000000$" "$dir/m1e6.out" && [ "$t" -le 30 ] &&
    pass "sweep check of 1e6 points in $t s (stated: 30 s)" || fail "sweep check of 1e6 points" "rc=$rc $t s $(cat "$dir/m1e6.out")"
fi

# critical_sizes.sh puts the smallest self-sticking bin of disk-mmsn (dust/gas 0.01) beside
# sigma_c of mmsn at the same radius
mkdir -p "$dir/cs"
cp "$dir/tables/tiny-mmsn.tsv" "$dir/cs/disk-mmsn.tsv"
sed 's/^r_AU = .*/r_AU = 1, 10/; s/^sigma_m = .*/sigma_m = 1e-6/' "$top/sweeps/mmsn.ini" > "$dir/cs-mmsn.ini"
"$bin" sweep all "$dir/cs-mmsn.ini" -d "$dir/cs-work" -o "$dir/cs/mmsn.tsv" > /dev/null 2>&1
sh "$top/sweeps/critical_sizes.sh" "$dir/cs" > "$dir/cs.tsv" 2>&1
want=$(awk -F'\t' '/^#/ { next } !h { for (i = 1; i <= NF; i++) c[$i] = i; h = 1; next }
  $c["k"] == 1 && $c["disk.dust_to_gas"] == 0.01 { print $c["r_AU"], $c["sigma_stick_self_m"] }' "$dir/cs/disk-mmsn.tsv" | sort)
got=$(awk -F'\t' '/^#/ { next } !h { for (i = 1; i <= NF; i++) c[$i] = i; h = 1; next }
  $1 == "mmsn" && $c["sigma_stick_self_status"] != "nan" { print $c["r_AU"], $c["sigma_stick_self_m"] }' "$dir/cs.tsv" | sort)
[ -n "$want" ] && [ "$(echo "$want" | wc -l)" = 2 ] && [ "$got" = "$want" ] &&
  pass "critical_sizes.tsv: sigma_stick_self_m of disk-mmsn beside sigma_c at both radii" ||
  fail "critical_sizes.tsv: sigma_stick_self_m" "want '$want' got '$got'"
# ... and, from the estimator table, the band of every row: sigma_c_min_m <= sigma_c_m,
# sigma_c_chokshi_m, sigma_c_thornton_ning_m <= sigma_c_max_m (equal to the table's columns)
bad=$(awk -F'\t' '/^#/ { next } !h { for (i = 1; i <= NF; i++) c[$i] = i; h = 1; next }
  $1 == "mmsn" { n++; lo = $c["sigma_c_min_m"] + 0; hi = $c["sigma_c_max_m"] + 0
    if (!(lo > 0 && hi >= lo)) bad++
    split("sigma_c_m sigma_c_chokshi_m sigma_c_thornton_ning_m", m, " ")
    for (j = 1; j <= 3; j++) { v = $c[m[j]]; if (v != "nan" && (v + 0 < lo || v + 0 > hi)) bad++ } }
  END { print n + 0, bad + 0 }' "$dir/cs.tsv")
tab=$(awk -F'\t' '/^#/ { next } !h { for (i = 1; i <= NF; i++) c[$i] = i; h = 1; next }
  { print $c["sigma_c_band_min_m"], $c["sigma_c_band_max_m"] }' "$dir/cs/mmsn.tsv" | sort | tr '\n' ' ')
got=$(awk -F'\t' '/^#/ { next } !h { for (i = 1; i <= NF; i++) c[$i] = i; h = 1; next }
  $1 == "mmsn" { print $c["sigma_c_min_m"], $c["sigma_c_max_m"] }' "$dir/cs.tsv" | sort | tr '\n' ' ')
[ "$bad" = "2 0" ] && [ "$got" = "$tab" ] &&
  pass "critical_sizes.tsv: each row's band holds every model's sigma_c, read from the table" ||
  fail "critical_sizes.tsv: band" "rows/bad '$bad' table '$tab' got '$got'"

# grain_temperature.sh: the dust-to-gas ratio where 1 - T_1/T_g crosses 1 % and 10 %,
# interpolated in the table; checked against the closed form for one size and constant
# epsilon, b = 2 sqrt(2 m_1/m_g)/(ratio (1 - eps^2)), B = x^2, x^3 + b x^2 - b = 0: with
# 1 - B = d, x = sqrt(1 - d), b = x^3/(1 - x^2), ratio = 2 sqrt(2 m_1/m_g)/(b (1 - eps^2)).
# The sweep has 4 points per decade, interpolated log-log: the error is the change of the
# local slope d ln(1 - B)/d ln ratio across one step (0.1 near 10 %) times the step (0.58)
# over 8, below 1 %.
mkdir -p "$dir/gt"
sed 's/^T_g_K = .*/T_g_K = 100/; s/^sigma_m = .*/sigma_m = 1e-7/' "$top/sweeps/grain-temperature.ini" > "$dir/gt.ini"
"$bin" sweep all "$dir/gt.ini" -d "$dir/gt-work" -o "$dir/gt/grain-temperature.tsv" > /dev/null 2>&1
sh "$top/sweeps/grain_temperature.sh" "$dir/gt" > "$dir/gt.tsv" 2>&1
ok=$(awk -F'\t' '/^#/ { next } !h { h = 1; next } { r1 = $3; r10 = $4 } END {
  m1 = 2650 * 3.141592653589793 / 6 * 1e-21; mg = 2.34e-3 / 6.02214076e23
  for (i = 1; i <= 2; i++) { d = i == 1 ? 0.01 : 0.1; x = sqrt(1 - d); b = x^3 / (1 - x^2)
    w[i] = 2 * sqrt(2 * m1 / mg) / (b * 0.75) }
  e1 = r1 / w[1] - 1; e2 = r10 / w[2] - 1
  print (e1 * e1 < 1e-4 && e2 * e2 < 1e-4) ? "yes" : "no " r1 " " w[1] " " r10 " " w[2] }' "$dir/gt.tsv")
[ "$ok" = yes ] && pass "grain_temperature.sh: the 1 % and 10 % ratios of 0.1 um grains (closed form, 1 %)" ||
  fail "grain_temperature.sh: 1 % and 10 % ratios" "$ok $(cat "$dir/gt.tsv" | tail -2)"

# --- zip: the named keys vary together (3 tuples x 2 sizes = 6 points, not 18)
cat > "$dir/zip.ini" <<'INI'
[sweep]
engine = estimate
zip = disk.n_g_m3, disk.T_g_K
[disk]
T_g_K = 10, 100, 1000
n_g_m3 = 1e10, 1e12, 1e14
sigma_m = 1e-8, 1e-7
[collisions]
epsilon = 0.5
INI
run "$dir/zip.ini"; rc=$?
pairs=$(awk -F'\t' '/^#/ { next } !h { for (i = 1; i <= NF; i++) c[$i] = i; h = 1; next }
  { print $c["disk.T_g_K"] "/" $c["disk.n_g_m3"] "/" $c["disk.sigma_m"] }' "$dir/tables/zip.tsv" 2>/dev/null | tr '\n' ' ')
[ "$rc" -eq 0 ] && [ "$pairs" = "10/1e10/1e-8 10/1e10/1e-7 100/1e12/1e-8 100/1e12/1e-7 1000/1e14/1e-8 1000/1e14/1e-7 " ] &&
  pass "zip: keys vary together, at the place of the first" || fail "zip" "rc=$rc points: $pairs"
refused() { # refused MANIFEST KEY LINE WHAT NEWLINE MESSAGE: the [sweep] KEY line of
  # MANIFEST.ini (at LINE) replaced by NEWLINE, check refuses with file:LINE: sweep.KEY: MESSAGE
  sed "s/^$2 = .*/$5/" "$dir/$1.ini" > "$dir/${1}bad.ini"
  "$bin" sweep check "$dir/${1}bad.ini" > "$dir/bad.out" 2> "$dir/bad.err"; rc=$?
  [ "$rc" -eq 2 ] && [ ! -s "$dir/bad.out" ] && grep -q "${1}bad.ini:$3: sweep.$2: .*$6" "$dir/bad.err" &&
    pass "$2 refused: $4" || fail "$2 refused: $4" "rc=$rc $(cat "$dir/bad.err")"
}
zipbad() { refused zip zip 3 "$@"; }
zipbad "different value counts" "zip = disk.T_g_K, disk.sigma_m" "need the same number"
zipbad "a key not in the manifest" "zip = disk.T_g_K, disk.r_AU" "'disk.r_AU' is not a key"
zipbad "one key" "zip = disk.T_g_K" "two or more keys"
zipbad "a key twice" "zip = disk.T_g_K, disk.T_g_K" "named twice"
zipbad "an empty element" "zip = disk.T_g_K,, disk.n_g_m3" "empty element"

# [sweep] table = a list: each point file holds every listed table (the first as without
# the key, each further one after "# table = NAME"), and collection writes one table each:
# the first at tables/<name>.tsv (.h5), the further at tables/<name>.<table>.tsv (.h5);
# row = all applies to each. The first table holds what `dustgas dsmc` prints, the time
# series the rows of its temperature table (a row per sample and point).
cat > "$dir/multi.ini" <<'INI'
[sweep]
engine = dsmc
row = all
table = steady, temperature
[mixture]
distribution = power
theta = 3
kmax = 5
[gas]
T_g = 1
gamma01 = 0.5
[collisions]
epsilon = 0.5, 0.9
[dsmc]
N1 = 2000
t_end = 1
transient = 0.5
samples = 5
threads = 1
seed = 3
INI
run "$dir/multi.ini"; rc=$?
"$bin" dsmc "$dir/work/multi/base.ini" collisions.epsilon=0.9 2>/dev/null | grep -v '^#' > "$dir/multi-cmd.tsv"
t=$dir/tables/multi.tsv; tt=$dir/tables/multi.temperature.tsv
ok=$(awk -F'\t' 'FNR == 1 { f++; h = 0 } /^#/ { next } !h { for (i = 1; i <= NF; i++) c[f, $i] = i; h = 1; next }
  f == 1 && $c[1, "collisions.epsilon"] == 0.9 { a[++n] = $c[1, "k"] "|" $c[1, "T_k"] "|" $c[1, "err_flag"] }
  f == 2 && $c[2, "collisions.epsilon"] == 0.9 { m++; if ($c[2, "T_1"] == "" || $c[2, "t_sample"] == "") bad++ }
  f == 3 && $1 != "k" { b[++q] = $1 "|" $3 "|" $11 }
  END { same = n == q && n > 0; for (i = 1; i <= n; i++) same = same && a[i] == b[i]; print same, m, bad + 0 }' \
  "$t" "$tt" "$dir/multi-cmd.tsv" 2>/dev/null)
pf=$(ls "$dir/work/multi/points/"*.tsv 2>/dev/null | head -n 1)
if [ "$rc" -eq 0 ] && [ "$ok" = "1 5 0" ] && [ -s "$dir/tables/multi.temperature.h5" ] &&
   [ "$(grep -c '^# table = ' "$pf")" = 1 ] && [ "$(tail -n 1 "$pf" | cut -c1-15)" = "# point_done = " ]; then
  pass "table = steady, temperature: a point file holds both, one collected table each (row = all)"
else fail "table = a list" "rc=$rc ok='$ok' $(ls "$dir/tables") $(cat "$dir/run.err")"; fi
# a truncated point file (its further table cut) lacks its trailer: redone, same tables
# but for the wall times (columns *_s, *_per_s)
nowall() { awk -F'\t' '/^#/ { next } !h { for (i = 1; i <= NF; i++) keep[i] = $i !~ /_s$/; h = 1 }
  { l = ""; for (i = 1; i <= NF; i++) if (keep[i]) l = l "\t" $i; print l }' "$1"; }
nowall "$tt" > "$dir/multi-ref.tsv"; touch "$dir/multi-mark"; sleep 1
head -n 50 "$pf" > "$dir/half" && cat "$dir/half" > "$pf"
run "$dir/multi.ini"; rc=$?
nowall "$tt" > "$dir/multi-new.tsv"
[ "$rc" -eq 0 ] && cmp -s "$dir/multi-new.tsv" "$dir/multi-ref.tsv" &&
  [ "$(find "$dir/work/multi/points" -name '*.tsv' -newer "$dir/multi-mark")" = "$pf" ] &&
  pass "table = a list: a truncated point file is redone (only it), same tables" ||
  fail "table = a list: resume" "rc=$rc $(diff "$dir/multi-new.tsv" "$dir/multi-ref.tsv" | head -5)"
tablebad() { refused multi table 4 "$@"; }
tablebad "an unknown table in a list" "table = steady, temperature, pressure" "no table 'pressure'"
tablebad "the first table as a further one" "table = temperature, steady" "no table 'steady'"
tablebad "a name twice" "table = steady, temperature, temperature" "temperature named twice"
tablebad "an empty element" "table = steady,, temperature" "empty element"
tablebad "a single first table" "table = steady" "no table 'steady'"

"$bin" sweep run "$dir/nowhere" 0 2>/dev/null; rc=$?
[ "$rc" -eq 2 ] && pass "sweep run without a job table: exit 2" || fail "sweep run without a job table" "rc=$rc"
exit 0
