#!/bin/sh
# cli_theory.sh: the command line of steady/evolve/eps, and every scene rejection rule once:
# exit status 2, a message "file:line: section.key: reason", and no output file left.
# DG_BIN is the dustgas binary under test.
bin=${DG_BIN:-bin/dustgas}
dir=$(mktemp -d); trap 'rm -rf "$dir"' EXIT
good="$dir/good.ini"
cat > "$good" <<'INI'
[mixture]
kmax = 12
[collisions]
model = constant
epsilon = 0.7
[gas]
T_g = 1
INI

pass() { echo "PASS $1"; }
fail() { echo "FAIL $1: $2"; }

# reject NAME 'expected message part' ini-text [overrides...]
reject() {
  name=$1; want=$2; text=$3; shift 3
  printf '%s\n' "$text" > "$dir/bad.ini"
  out=$("$bin" evolve "$dir/bad.ini" "$@" -o "$dir/out.h5" 2>&1 >/dev/null); rc=$?
  if [ "$rc" -eq 2 ] && printf '%s' "$out" | grep -qF -- "$want" && [ ! -e "$dir/out.h5" ] &&
     [ -z "$(ls "$dir" | grep tmp)" ]; then pass "rejects $name"
  else fail "rejects $name" "rc=$rc msg='$out' want '$want'"; fi
}
B='[mixture]
kmax = 12
[collisions]
model = constant
epsilon = 0.7'
reject "unknown section" "bad.ini:2: foo.x: unknown section [foo]" "[foo]
x = 1"
reject "unknown key" "bad.ini:2: mixture.kmaxx: unknown key" "[mixture]
kmaxx = 12"
reject "missing required key" "gas.T_g: required key missing" "$B"
reject "malformed number" "bad.ini:7: gas.T_g: '1.0.3' is not a decimal number" "$B
[gas]
T_g = 1.0.3"
reject "NaN" "bad.ini:7: gas.T_g: 'nan' is not a decimal number" "$B
[gas]
T_g = nan"
reject "inf" "bad.ini:7: gas.T_g: 'inf' is not a decimal number" "$B
[gas]
T_g = inf"
reject "epsilon above 1" "bad.ini:5: collisions.epsilon: epsilon = 1.5 is outside its range (0, 1]" "[mixture]
kmax = 12
[collisions]
model = constant
epsilon = 1.5
[gas]
T_g = 1"
reject "epsilon 0" "collisions.epsilon: epsilon = 0 is outside" "[mixture]
kmax = 12
[collisions]
epsilon = 0"
reject "negative density" "bad.ini:3: mixture.n1: n1 = -1 is outside" "[mixture]
kmax = 12
n1 = -1"
reject "negative temperature" "bad.ini:7: gas.T_g: T_g = -2 is outside" "$B
[gas]
T_g = -2"
reject "kmax < 1" "bad.ini:2: mixture.kmax: kmax = 0 is outside" "[mixture]
kmax = 0"
reject "non-integer kmax" "mixture.kmax: '2.5' is not an integer" "[mixture]
kmax = 2.5"
reject "akappa < 0" "bad.ini:4: collisions.akappa: akappa = -0.1 is outside" "[mixture]
kmax = 3
[collisions]
akappa = -0.1"
reject "unknown model" "collisions.model: 'hertz' is not one of: constant viscoelastic" "[collisions]
model = hertz"
reject "duplicate key" "bad.ini:3: mixture.kmax: given twice (first at line 2)" "[mixture]
kmax = 3
kmax = 4"
reject "malformed line" "bad.ini:2: malformed line" "[mixture]
this is not a key"
reject "bad override" "command line: gas.T_g: 'abc' is not a decimal number" "$B
[gas]
T_g = 1" gas.T_g=abc
reject "unknown override" "command line: gas.Tg: unknown key" "$B
[gas]
T_g = 1" gas.Tg=1
reject "overrides beyond their record" "command line: the overrides take more than 16383 characters" "$B
[gas]
T_g = 1" gas.T_g=1.$(printf '%016400d' 0)
reject "unknown stepper" "evolve.stepper: unknown stepper 'euler'" "$B
[gas]
T_g = 1
[evolve]
stepper = euler"
reject "list file without list" "mixture.distribution: distribution = list needs mixture.list" "[mixture]
distribution = list
[collisions]
epsilon = 0.5
[gas]
T_g = 1"
printf '1 1\n2 abc\n' > "$dir/n.txt"
reject "bad list file" "n.txt:2: mixture.list: n_k must be a decimal number" "[mixture]
distribution = list
list = n.txt
[collisions]
epsilon = 0.5
[gas]
T_g = 1"

reject "sonine with viscoelastic grains" "theory.closure: sonine needs collisions.model = constant" "[mixture]
kmax = 12
[collisions]
model = viscoelastic
akappa = 0.1
[gas]
T_g = 1" theory.closure=sonine
reject "unknown closure" "theory.closure" "$B
[gas]
T_g = 1" theory.closure=grad

# missing scene file, unknown option
out=$("$bin" steady "$dir/none.ini" 2>&1); rc=$?
[ $rc -eq 2 ] && printf '%s' "$out" | grep -q "cannot open scene" && pass "missing scene file" || fail "missing scene file" "rc=$rc $out"

# good runs: steady prints the contract; evolve writes HDF5 atomically
out=$("$bin" steady "$good"); rc=$?
printf '%s\n' "$out" | grep -q '^# B = ' && printf '%s\n' "$out" | grep -q '^k	n_k	T_k	T_k_over_T_g$' &&
  [ "$(printf '%s\n' "$out" | grep -vc '^#')" -eq 13 ] && [ $rc -eq 0 ] &&
  pass "steady prints scalars and a 12-row table" || fail "steady output" "rc=$rc"
"$bin" evolve "$good" evolve.samples=5 evolve.t_end=10 -o "$dir/ev.h5" > "$dir/ev.tsv"; rc=$?
if [ $rc -eq 0 ] && command -v h5dump >/dev/null; then
  # temperature/T_12 holds stdout's last column, bit for bit (both printed with %.17g)
  h5dump -m %.17g -y -w 0 -d /temperature/T_12 -o "$dir/t12.raw" "$dir/ev.h5" > /dev/null 2>&1
  h5=$(tr ', ' '\n\n' < "$dir/t12.raw" | sed '/^$/d' | awk '{ printf "%.17g\n", $1 }')
  tsv=$(awk -F'\t' '/^#/ || $1 == "t" { next } { printf "%.17g\n", $NF }' "$dir/ev.tsv")
  ver=$(h5dump -a /version "$dir/ev.h5" | grep -c 'dustgas\|[0-9a-f]\{7\}')
  [ -n "$tsv" ] && [ "$h5" = "$tsv" ] && [ "$(printf '%s\n' "$tsv" | wc -l)" -eq 5 ] && [ "$ver" -ge 1 ] &&
    pass "evolve HDF5: temperature/T_12 equals stdout's column, 5 samples, with version" ||
    fail "evolve HDF5" "h5 [$h5] tsv [$tsv]"
else fail "evolve HDF5" "rc=$rc"; fi
# provenance: the preamble names the command-line overrides as given, tab-separated, and
# "none" without any (steady, evolve and eps go through the same preamble)
o1=$("$bin" steady "$good" collisions.epsilon=0.9 'output.species=1-3,5' | sed -n 's/^# overrides = //p')
o2=$("$bin" evolve "$good" evolve.samples=3 | sed -n 's/^# overrides = //p')
o3=$("$bin" eps "$good" collisions.akappa=0.2 | sed -n 's/^# overrides = //p')
[ "$o1" = "$(printf 'collisions.epsilon=0.9\toutput.species=1-3,5')" ] && [ "$o2" = evolve.samples=3 ] &&
  [ "$o3" = collisions.akappa=0.2 ] && [ "$("$bin" steady "$good" | sed -n 's/^# overrides = //p')" = none ] &&
  pass "the TSV preamble records the overrides" || fail "overrides line" "'$o1' '$o2' '$o3'"
# theory.closure = sonine: steady adds a2 and T_k_maxwell (the default closure's T_k, bit
# for bit), evolve adds a2_k columns (in HDF5 too)
out=$("$bin" steady "$good" theory.closure=sonine); rc=$?
m=$("$bin" steady "$good" | awk -F'\t' '/^[0-9]/ { print $3 }')
s=$(printf '%s\n' "$out" | awk -F'\t' '/^[0-9]/ { print $6 }')
[ $rc -eq 0 ] && printf '%s\n' "$out" | grep -q '^k	n_k	T_k	T_k_over_T_g	a2	T_k_maxwell$' && [ "$m" = "$s" ] &&
  pass "steady sonine prints a2 and T_k_maxwell (= the Maxwellian T_k)" || fail "steady sonine" "rc=$rc"
"$bin" evolve "$good" theory.closure=sonine evolve.samples=5 evolve.t_end=10 -o "$dir/es.h5" > "$dir/es.tsv"; rc=$?
if [ $rc -eq 0 ] && command -v h5dump >/dev/null; then
  dims=$(h5dump -H -d /temperature/a2_12 "$dir/es.h5" | grep -o 'DATASPACE  SIMPLE { ( [0-9, ]* )' | head -1)
  tdims=$(h5dump -H -d /temperature/T_12 "$dir/es.h5" | grep -o 'DATASPACE  SIMPLE { ( [0-9, ]* )' | head -1)
  printf '%s' "$dims$tdims" | grep -q '( 5 ).*( 5 )' && grep -q '	a2_12$' "$dir/es.tsv" &&
    pass "evolve sonine: a2_k columns, HDF5 temperature/a2_12 and T_12 of 5 samples" || fail "evolve sonine HDF5" "$dims $tdims"
else fail "evolve sonine" "rc=$rc"; fi
"$bin" --version | grep -q '^dustgas ' && pass "--version" || fail "--version" ""
"$bin" steady --help | grep -q 'epsilon' && pass "steady --help lists keys" || fail "steady --help" ""
out=$("$bin" eps "$good" collisions.akappa=0.2 | grep -c '	1$'); [ "$out" -gt 10 ] && pass "eps table marks the series range" || fail "eps" "$out"

# the cubic and the single equation over the whole range of mixture.m1: m_k m_i under- or
# overflows beyond about 1e+-154, the pair's m_eff must not. One species: all three solve the
# same equation, so they agree to rounding (1e-12 relative: the cubic's root and Newton's
# residual are ~1e-15); m1 = 1e-170 is the same physics as n1 = 1e85 (reduced units), and
# gives the same T1 to rounding.
t1() { "$bin" steady scenes/fig1-const.ini "$@" 2>/dev/null | awk -v k="$1" '$2 == "T1_cubic" || $2 == "T1_single" || $2 == "T1_full" { printf "%s ", $4 }'; }
for m in 1e-300 1e-170 1e170 1e300; do
  set -- $(t1 mixture.m1=$m mixture.kmax=1)
  if [ $# -eq 3 ] && awk -v a="$1" -v b="$2" -v c="$3" 'function r(x, y) { return (x > y ? x - y : y - x) / y }
       BEGIN { exit !(r(a, c) < 1e-12 && r(b, c) < 1e-12) }'; then
    pass "m1 = $m, one species: T1_cubic = T1_single = T1_full ($1)"
  else fail "m1 = $m, one species" "cubic, single, full: $*"; fi
done
a=$(t1 mixture.m1=1e-170 mixture.kmax=3) b=$(t1 mixture.n1=1e85 mixture.kmax=3)
set -- $a $b
[ $# -eq 6 ] && awk -v a="$1" -v b="$4" -v c="$2" -v d="$5" 'function r(x, y) { return (x > y ? x - y : y - x) / y }
  BEGIN { exit !(r(a, b) < 1e-12 && r(c, d) < 1e-12) }' &&
  pass "m1 = 1e-170 gives the T1_cubic, T1_single of n1 = 1e85" || fail "m1 = 1e-170 against n1 = 1e85" "$a / $b"
