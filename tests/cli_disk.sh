#!/bin/sh
# cli_disk.sh: disk scenes (size bins in SI) on the command line: a good scene runs with SI
# columns and unit scalars, and every rejection rule of docs/disk.md gives exit status 2, a
# message "file:line: section.key: reason" and no output file. DG_BIN: the binary under test.
bin=${DG_BIN:-bin/dustgas}
dir=$(mktemp -d); trap 'rm -rf "$dir"' EXIT
pass() { echo "PASS $1"; }
fail() { echo "FAIL $1: $2"; }
G='[disk]
model = mmsn
r_AU = 1
dust_to_gas = 0.01
dust_to_gas_by = mass
[collisions]
model = constant
epsilon = 0.5'
P='[mixture]
distribution = size_power
sigma_min_m = 1e-8
sigma_max_m = 2e-5
bins = 16'

printf '%s\n%s\n' "$P" "$G" > "$dir/good.ini"
out=$("$bin" steady "$dir/good.ini" 2>"$dir/err"); rc=$?
hdr=$(printf '%s\n' "$out" | grep -v '^#' | head -n 1)
if [ "$rc" -eq 0 ] && [ "$hdr" = "$(printf 'k\tsigma_m\tm_kg\tn_m3\tT_K\tT_over_T_g\ttau_s\tW_ad_self_J\tf_stick_self\tbounce_self')" ] &&
   [ "$(printf '%s\n' "$out" | grep -v '^#' | wc -l)" -eq 17 ] &&
   printf '%s\n' "$out" | grep -q '^# time_unit_s = ' &&
   printf '%s\n' "$out" | grep -q '^# temperature_unit_K = 280$'; then
  pass "steady on a 16-bin MMSN disk scene: SI table and unit scalars"
else fail "steady disk scene" "rc=$rc header '$hdr' $(cat "$dir/err")"; fi

out=$("$bin" evolve "$dir/good.ini" evolve.t_end=1e4 evolve.samples=5 -o "$dir/ev.h5" 2>"$dir/err"); rc=$?
hdr=$(printf '%s\n' "$out" | grep -v '^#' | head -n 1 | cut -f 1-3)
if [ "$rc" -eq 0 ] && [ "$hdr" = "$(printf 't_s\tT_1_K\tT_2_K')" ] && [ -s "$dir/ev.h5" ]; then
  pass "evolve on a disk scene: columns t_s T_k_K, HDF5 written"
else fail "evolve disk scene" "rc=$rc header '$hdr' $(cat "$dir/err")"; fi

# reject NAME 'expected message part' ini-text [overrides...]  (evolve -o: no file may remain)
reject() {
  name=$1; want=$2; text=$3; shift 3
  printf '%s\n' "$text" > "$dir/bad.ini"
  out=$("$bin" evolve "$dir/bad.ini" evolve.t_end=10 "$@" -o "$dir/out.h5" 2>&1 >/dev/null); rc=$?
  if [ "$rc" -eq 2 ] && printf '%s' "$out" | grep -qF -- "$want" && [ ! -e "$dir/out.h5" ] &&
     [ -z "$(ls "$dir" | grep tmp)" ]; then pass "rejects $name"
  else fail "rejects $name" "rc=$rc msg='$out' want '$want'"; fi
}
reject "bins < 1" "bad.ini:5: mixture.bins: bins = 0 is outside its range" "[mixture]
distribution = size_power
sigma_min_m = 1e-8
sigma_max_m = 2e-5
bins = 0
$G"
reject "sigma_min >= sigma_max" "bad.ini:4: mixture.sigma_max_m: 1e-08 must be above mixture.sigma_min_m 2e-05" "[mixture]
distribution = size_power
sigma_min_m = 2e-5
sigma_max_m = 1e-8
bins = 4
$G"
reject "q not finite" "bad.ini:6: mixture.q: 'inf' is not a decimal number" "$P
q = inf
$G"
reject "q nan" "bad.ini:6: mixture.q: 'nan' is not a decimal number" "$P
q = nan
$G"
reject "a bin left empty by the distribution" "mixture.distribution: bin" "[mixture]
distribution = size_power
sigma_min_m = 1e-9
sigma_max_m = 0.1
bins = 8
q = -50
$G"
printf '# sigma_m n\n1e-8 5\n2e-8 3\n2e-8 1\n' > "$dir/dup.txt"
reject "a size list with non-increasing sizes" "dup.txt:4: mixture.list: sizes must increase" "[mixture]
distribution = size_list
list = dup.txt
$G"
printf '1e-8 5\n2e-8 0\n' > "$dir/empty.txt"
reject "a size list with an empty bin" "empty.txt:2: mixture.list: n must be > 0 (an empty bin)" "[mixture]
distribution = size_list
list = empty.txt
$G"
printf '1e-8 5\n-2e-8 1\n' > "$dir/neg.txt"
reject "a size list with a negative size" "neg.txt:2: mixture.list: sigma_m must be > 0" "[mixture]
distribution = size_list
list = neg.txt
$G"
reject "size_list without a file" "mixture.distribution: distribution = size_list needs mixture.list" "[mixture]
distribution = size_list
$G"
reject "a size key with k-mers" "bad.ini:3: mixture.bins: only for mixture.distribution = size_power" "[mixture]
kmax = 3
bins = 4
$G"
reject "kmax with size bins" "bad.ini:6: mixture.kmax: not used with size bins" "$P
kmax = 3
$G"
reject "a reduced-unit key in a disk scene" "bad.ini:15: gas.T_g: a reduced-unit key in a disk scene" "$P
$G
[gas]
T_g = 1"
reject "[disk] keys in a reduced scene" "bad.ini:8: disk.T_g_K: [disk] and [material] need grain sizes in metres" "[mixture]
kmax = 3
[collisions]
epsilon = 0.5
[gas]
T_g = 1
[disk]
T_g_K = 100"
reject "size_power without its range" "mixture.sigma_max_m: required key missing" "[mixture]
distribution = size_power
sigma_min_m = 1e-8
bins = 4
$G"
reject "a fixed disk without its gas" "disk.n_g_m3: required key missing" "$P
[disk]
T_g_K = 100
[collisions]
epsilon = 0.5"
# evolve on a disk scene needs its end time in seconds
printf '%s\n%s\n' "$P" "$G" > "$dir/bad.ini"
out=$("$bin" evolve "$dir/bad.ini" 2>&1 >/dev/null); rc=$?
if [ "$rc" -eq 2 ] && printf '%s' "$out" | grep -qF "evolve.t_end: required key missing"; then
  pass "rejects a disk evolve without evolve.t_end [s]"
else fail "rejects a disk evolve without evolve.t_end" "rc=$rc msg='$out'"; fi
# estimate takes one grain size: size bins are for the full solvers
printf '%s\n%s\n' "$P" "$G" > "$dir/bad.ini"
out=$("$bin" estimate "$dir/bad.ini" 2>&1 >/dev/null); rc=$?
if [ "$rc" -eq 2 ] && printf '%s' "$out" | grep -qF "bad.ini:2: mixture.distribution: estimate takes one grain size"; then
  pass "estimate refuses size bins, naming the key"
else fail "estimate refuses size bins" "rc=$rc msg='$out'"; fi
# a viscoelastic series far beyond its range: evolve fails (exit 1) and says what to do
out=$("$bin" evolve "$dir/bad.ini" collisions.model=viscoelastic material.A_s=1e-10 disk.dust_to_gas=100 evolve.t_end=1e4 evolve.T0=30 2>&1 >/dev/null); rc=$?
if [ "$rc" -eq 1 ] && printf '%s' "$out" | grep -qF "beyond the series' range s <= 0.7: use collisions.viscoelastic = exact"; then
  pass "evolve beyond the series' range names the cause and the fix"
else fail "evolve beyond the series' range" "rc=$rc msg='$out'"; fi
# output.pairs is steady's: evolve refuses it, naming the key
out=$("$bin" evolve "$dir/good.ini" evolve.t_end=10 output.pairs=1 2>&1 >/dev/null); rc=$?
if [ "$rc" -eq 2 ] && printf '%s' "$out" | grep -qF "command line: output.pairs: evolve writes a time series"; then
  pass "evolve refuses output.pairs"
else fail "evolve refuses output.pairs" "rc=$rc msg='$out'"; fi
