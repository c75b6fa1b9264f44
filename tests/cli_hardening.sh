#!/bin/sh
# cli_hardening.sh: hostile use of the command line (docs/input.md): a full disk is exit 1;
# each command takes exactly the options its usage line shows; outputs are checked before any
# computing; inputs whose work or results would be unbounded or not finite are refused with
# exit 2 and no output; stale temporaries are removed; the build is not redone when nothing
# changed. DG_BIN is the binary under test; DG_QUICK=1 (sanitizer builds) skips the make check.
bin=${DG_BIN:-bin/dustgas}
dir=$(mktemp -d); trap 'rm -rf "$dir"' EXIT
pass() { echo "PASS $1"; }
fail() { echo "FAIL $1: $2"; }
export OPENBLAS_NUM_THREADS=1
C=scenes/fig1-const.ini
D=scenes/dsmc-fig1.ini
EST="disk.T_g_K=100 disk.n_g_m3=1e14 disk.sigma_m=1e-6"

# expect LABEL STATUS GREP COMMAND...: the exit status, a line of stderr matching GREP, and
# nothing on stdout (for status 2)
expect() {
  label=$1 want=$2 pat=$3; shift 3
  "$@" > "$dir/out" 2> "$dir/err"; rc=$?
  if [ "$rc" -eq "$want" ] && grep -q -e "$pat" "$dir/err" &&
     { [ "$want" -ne 2 ] || [ ! -s "$dir/out" ]; }; then pass "$label"
  else fail "$label" "rc=$rc (want $want) stderr '$(head -c 300 "$dir/err")' stdout $(wc -c < "$dir/out") bytes"; fi
}

# a full disk: every write is checked
if [ -w /dev/full ]; then
  for c in "steady $C" "evolve $C evolve.samples=5" "eps scenes/fig1-visco.ini" "estimate $C $EST" \
           "dsmc $D dsmc.N1=1e4 dsmc.t_end=1 dsmc.transient=0.5 dsmc.samples=3"; do
    # shellcheck disable=SC2086
    "$bin" $c > /dev/full 2> "$dir/err"; rc=$?
    if [ $rc -eq 1 ] && grep -q "No space left" "$dir/err"; then pass "${c%% *} > /dev/full: exit 1"
    else fail "${c%% *} > /dev/full" "rc=$rc $(head -c 200 "$dir/err")"; fi
  done
fi

# options: exactly those honoured, and the usage line says so
expect "eps refuses -o (it writes no file)" 2 "'-o' is not one of its options" \
  "$bin" eps scenes/fig1-visco.ini -o "$dir/x.h5"
[ ! -e "$dir/x.h5" ] || fail "eps -o" "wrote $dir/x.h5"
u_steady=$("$bin" steady --help | head -1) u_evolve=$("$bin" evolve --help | head -1)
u_dsmc=$("$bin" dsmc --help | head -1) u_eps=$("$bin" eps --help | head -1)
case "$u_steady|$u_eps|$u_evolve|$u_dsmc" in
  *'|'*-o*'|'*'|'*) fail "usage lines" "eps offers -o: $u_eps" ;;
  *"[-o OUT.h5]"*'|'*'|'*"[-o OUT.h5]"*'|'*"[-o OUT.h5] [--checkpoint FILE] [--checkpoint-every SEC]"*)
    pass "usage lines show each command's options" ;;
  *) fail "usage lines" "$u_steady / $u_eps / $u_evolve / $u_dsmc" ;;
esac

# outputs checked before computing: nothing printed, exit 2 at once
expect "dsmc -o /proc/x.h5 refused before the run" 2 "/proc/x.h5: cannot be written" \
  "$bin" dsmc $D dsmc.N1=1e5 -o /proc/x.h5
expect "dsmc -o a directory refused" 2 "is a directory" "$bin" dsmc $D dsmc.N1=1e5 -o "$dir"
expect "dsmc --checkpoint unwritable refused" 2 "cannot be written" \
  "$bin" dsmc $D dsmc.N1=1e5 --checkpoint /proc/ck
expect "evolve -o /proc/x.h5 refused" 2 "cannot be written" "$bin" evolve $C -o /proc/x.h5
# only regular files are replaced: a FIFO (or a link to one) is refused, never turned into
# a regular file; a symbolic link to a regular file stays a link and its target is replaced
mkfifo "$dir/fifo"; ln -s fifo "$dir/lfifo"
expect "steady -o a FIFO refused" 2 "fifo: is a FIFO, not a file to write" "$bin" steady $C -o "$dir/fifo"
expect "estimate -o a link to a FIFO refused" 2 "lfifo: is a symbolic link to a FIFO" \
  "$bin" estimate $C $EST -o "$dir/lfifo"
expect "dsmc --checkpoint a FIFO refused" 2 "fifo: is a FIFO" \
  "$bin" dsmc $D dsmc.N1=1e5 --checkpoint "$dir/fifo"
[ -p "$dir/fifo" ] && pass "the FIFO is still a FIFO" || fail "FIFO replaced" "$(ls -l "$dir/fifo")"
printf '[sweep]\nengine = estimate\n[disk]\nT_g_K = 100, 300\nn_g_m3 = 1e14\nsigma_m = 1e-7\n[collisions]\nepsilon = 0.5\n' > "$dir/sw.ini"
expect "sweep all -o a FIFO refused before any point" 2 "is a FIFO" \
  "$bin" sweep all "$dir/sw.ini" -d "$dir/sw" -o "$dir/fifo"
expect "sweep all --h5 a directory refused before any point" 2 "is a directory" \
  "$bin" sweep all "$dir/sw.ini" -d "$dir/sw" --h5 "$dir"
expect "sweep all -o /proc/x.tsv refused before any point" 2 "/proc/x.tsv: cannot be written" \
  "$bin" sweep all "$dir/sw.ini" -d "$dir/sw" -o /proc/x.tsv
[ ! -e "$dir/sw" ] && pass "refused sweeps made no work folder" || fail "sweep work folder" "$(ls "$dir/sw")"
echo old > "$dir/target.h5"; ln -s target.h5 "$dir/link.h5"; ln -s nothing "$dir/dangling.h5"
"$bin" steady $C -o "$dir/link.h5" > /dev/null 2>&1
[ -L "$dir/link.h5" ] && [ "$(head -c 4 "$dir/target.h5" | tail -c 3)" = HDF ] &&
  pass "-o a link to a regular file: the link stays, its target is replaced" ||
  fail "-o a symbolic link" "$(ls -l "$dir/link.h5" "$dir/target.h5")"
expect "-o a link to nothing refused" 2 "dangling.h5: is a symbolic link that cannot be followed" \
  "$bin" steady $C -o "$dir/dangling.h5"

# unbounded work refused
expect "dsmc.samples=1e7 at N1 = 1e4 refused (more samples than candidates)" 2 \
  "candidate pairs expected" "$bin" dsmc $D dsmc.N1=1e4 dsmc.t_end=0.5 dsmc.transient=0.1 \
  dsmc.samples=10000000
expect "dsmc.T0=1e30 refused" 2 "dsmc.T0: 1e+30 is above" "$bin" dsmc $D dsmc.N1=1e4 dsmc.T0=1e30
printf '1 1\n2 1e30\n' > "$dir/l.txt"
printf '[mixture]\ndistribution = list\nlist = l.txt\n[collisions]\nepsilon = 0.7\n[gas]\nT_g = 1\n[dsmc]\nN1 = 1e4\n' > "$dir/l.ini"
expect "a list with n_2 = 1e30 at N1 = 1e4 refused (no float-to-integer overflow)" 2 \
  "species 2: N_k" "$bin" dsmc "$dir/l.ini"
"$bin" steady $C mixture.kmax=2000 steady.max_iter=1 output.species=1 > /dev/null 2> "$dir/err"
grep -q "K = 2000 species: a dense 0.032 GB Jacobian, about 5.33 Gflop a Newton iteration" "$dir/err" &&
  pass "steady at K = 2000 says its cost first" || fail "steady cost" "$(cat "$dir/err")"
grep -q "^dustgas steady: Newton iteration 1, residual [0-9.e+-]*, [0-9.]* s$" "$dir/err" &&
  pass "steady at K = 2000 reports each Newton iteration" || fail "steady progress" "$(cat "$dir/err")"
if [ -z "${DG_QUICK:-}" ]; then # the Sonine system: 2K x 2K, two LUs of 4000 x 4000 (3 s)
  "$bin" steady $C mixture.kmax=2000 theory.closure=sonine output.species=1 > /dev/null 2> "$dir/err"
  grep -q "then the Sonine system of 2K = 4000 unknowns: a dense 0.128 GB Jacobian, about 42.7 Gflop" "$dir/err" &&
    pass "Sonine steady at K = 2000 says its cost first" || fail "Sonine steady cost" "$(cat "$dir/err")"
  grep -q "^dustgas steady: Sonine Newton iteration 1, residual [0-9.e+-]*, [0-9.]* s$" "$dir/err" &&
    pass "Sonine steady at K = 2000 reports each Newton iteration" || fail "Sonine steady progress" "$(cat "$dir/err")"
fi

# results that would not be finite are refused (exit 2), never printed
expect "estimate sigma_m = 1e-300 refused" 2 "m1_kg = 0" "$bin" estimate $C disk.T_g_K=100 disk.n_g_m3=1e14 disk.sigma_m=1e-300
expect "estimate mmsn r_AU = 1e-300 refused" 2 "n_g_m3 = inf" \
  "$bin" estimate $C disk.sigma_m=1e-6 disk.model=mmsn disk.r_AU=1e-300
expect "estimate dust_to_gas = 1e300 by mass refused" 2 "n1_m3 = inf" \
  "$bin" estimate $C $EST disk.dust_to_gas=1e300 disk.dust_to_gas_by=mass
expect "steady with T_g^p overflowing: the drag is named, not the series" 2 \
  "gas drag gamma_1 = .* is inf" "$bin" steady $C gas.T_g=1e-300 gas.gamma01_Tg_power=-10

# refusals found by the engines, not the scene reader, name the file, the line and the key
# that caused them: whereis LABEL 'FILE:LINE: KEY:' COMMAND SCENE-TEXT
whereis() {
  label=$1 want=$2 cmd=$3; shift 3
  printf "$1" > "$dir/w.ini"
  # shellcheck disable=SC2086
  "$bin" $cmd "$dir/w.ini" > "$dir/w.out" 2> "$dir/w.err"; rc=$?
  [ "$rc" -eq 2 ] && [ ! -s "$dir/w.out" ] && grep -qF "w.ini:$want" "$dir/w.err" && pass "file:line: key: $label" ||
    fail "file:line: key: $label" "rc=$rc $(head -c 300 "$dir/w.err") (want w.ini:$want)"
}
R='[collisions]\nepsilon = 0.7\n[gas]\nT_g = 1\n[mixture]\n'
whereis "dsmc N_k beyond 2^32" "9: dsmc.N1: species 2: N_k" dsmc \
  "[mixture]\ndistribution = list\nlist = l.txt\n[collisions]\nepsilon = 0.7\n[gas]\nT_g = 1\n[dsmc]\nN1 = 1e4\n"
whereis "dsmc of one grain" "8: dsmc.N1: 1 grains" dsmc "${R}kmax = 3\n[dsmc]\nN1 = 1\n"
whereis "steady's Jacobian at K = 30000" "6: mixture.kmax: K = 30000 species" steady "${R}kmax = 30000\n"
whereis "evolve's implicit Jacobian" "6: mixture.kmax: K = 30000 species: msbdf" evolve \
  "${R}kmax = 30000\n[evolve]\nstepper = msbdf\n"
whereis "the Sonine Jacobian (2K x 2K) at K = 12000" "6: mixture.kmax: K = 12000 species: the full system needs a 24000 x 24000 Jacobian, 4.61 GB (limit 4 GB); use theory.closure = maxwell or fewer" \
  steady "${R}kmax = 12000\n[theory]\nclosure = sonine\n"
whereis "the Sonine implicit Jacobian at K = 30000" "6: mixture.kmax: K = 30000 species: msbdf needs a 60000 x 60000 Jacobian, 28.8 GB (limit 4 GB); use theory.closure = maxwell and an explicit stepper" \
  evolve "${R}kmax = 30000\n[theory]\nclosure = sonine\n[evolve]\nstepper = msbdf\n"
whereis "steady without drag" "5: gas.gamma01: no steady state" steady \
  "[collisions]\nepsilon = 0.7\n[gas]\nT_g = 1\ngamma01 = 0\n[mixture]\nkmax = 3\n"
E='[collisions]\nepsilon = 0.5\n[disk]\nT_g_K = 100\nn_g_m3 = 1e14\n'
whereis "estimate m1_kg = 0" "6: disk.sigma_m: estimate: m1_kg = 0" estimate "${E}sigma_m = 1e-300\n"
whereis "estimate mmsn n_g_m3 = inf" "5: disk.r_AU: estimate: n_g_m3 = inf" estimate \
  "[collisions]\nepsilon = 0.5\n[disk]\nmodel = mmsn\nr_AU = 1e-300\nsigma_m = 1e-6\n"
whereis "estimate viscoelastic with A = 0" "8: material.A_s: viscoelastic" estimate \
  "[collisions]\nmodel = viscoelastic\n[disk]\nT_g_K = 100\nn_g_m3 = 1e14\nsigma_m = 1e-6\n[material]\nA_s = 0\n"

# a killed writer's temporary is removed by the next writer of the file
dead=$(sh -c 'echo $$')
touch "$dir/e.h5.tmp.$dead"
"$bin" estimate $C $EST -o "$dir/e.h5" > /dev/null 2>&1
[ -e "$dir/e.h5" ] && [ ! -e "$dir/e.h5.tmp.$dead" ] && pass "stale e.h5.tmp.PID removed" ||
  fail "stale temporary" "$(ls "$dir")"

# make: nothing rebuilt or reinstalled when nothing changed (bin/dustgas replaced by rename)
if [ -z "${DG_QUICK:-}" ] && [ -x bin/dustgas ]; then
  make -s bin/dustgas > /dev/null 2>&1
  before=$(ls -i --full-time bin/dustgas)
  make -s bin/dustgas > "$dir/make.out" 2>&1
  after=$(ls -i --full-time bin/dustgas)
  [ "$before" = "$after" ] && [ ! -s "$dir/make.out" ] && pass "make with nothing changed rebuilds nothing" ||
    fail "make rebuilds" "$before -> $after $(cat "$dir/make.out")"
  "$bin" --version | grep -q ' sources [0-9]' && pass "the version names a checksum of the sources" ||
    fail "version" "$("$bin" --version)"
fi

# HDF5 outputs describe themselves: every dataset has a units attribute; the estimator's pair
# table is in its file
if command -v h5dump > /dev/null; then
  "$bin" estimate $C $EST mixture.kmax=3 disk.pair_sigma2_m=1e-5 -o "$dir/p.h5" > /dev/null 2>&1
  "$bin" evolve $C evolve.samples=5 -o "$dir/v.h5" > /dev/null 2>&1
  "$bin" steady $C -o "$dir/s.h5" > /dev/null 2>&1
  printf '[mixture]\ndistribution = size_power\nsigma_min_m = 1e-8\nsigma_max_m = 1e-5\nbins = 4\n[disk]\nT_g_K = 100\nn_g_m3 = 1e14\n[collisions]\nepsilon = 0.5\n' > "$dir/disk.ini"
  "$bin" steady "$dir/disk.ini" -o "$dir/d.h5" > /dev/null 2>&1
  for f in p v s d; do
    nd=$(h5dump -A "$dir/$f.h5" 2>/dev/null | grep -c 'DATASET "')
    nu=$(h5dump -A "$dir/$f.h5" 2>/dev/null | grep -c 'ATTRIBUTE "units"')
    [ "$nd" -gt 0 ] && [ "$nu" -eq "$nd" ] && pass "$f.h5: units on all $nd datasets" ||
      fail "$f.h5 units" "$nd datasets, $nu units attributes"
  done
  h5dump -d /pairs/W_ad_J "$dir/p.h5" 2>/dev/null | grep -q '(0): 3.50564' &&
    h5dump -a /pairs/W_ad_J/units "$dir/p.h5" 2>/dev/null | grep -q '"J"' &&
    pass "estimate: the pair table in the HDF5 file (pairs/W_ad_J in J)" ||
    fail "estimate pair table" "$(h5dump -d /pairs/W_ad_J "$dir/p.h5" 2>&1 | head -5)"
fi

# messages that said the wrong thing
expect "sweep check refuses -o (it writes no table)" 2 "unexpected '-o'" \
  "$bin" sweep check sweeps/cloud.ini -o "$dir/t.tsv"
expect "a bad sigma_c_max_m is blamed on itself" 2 "disk.sigma_c_max_m: 1e-10 must be above" \
  "$bin" estimate $C $EST disk.sigma_c_max_m=1e-10
expect "evolve.samples - 1 above evolve.max_steps refused up front (not blamed on stiffness)" 2 \
  "evolve.samples: 2000 sample times need 1999 steps at least" \
  "$bin" evolve $C evolve.samples=2000 evolve.max_steps=1000 evolve.stepper=rk8pd
expect "msbdf at max_steps: not advised to use msbdf" 1 "msbdf exceeded evolve.max_steps = 2" \
  "$bin" evolve $C evolve.stepper=msbdf evolve.max_steps=2 evolve.samples=3
"$bin" dsmc --help | grep -q 'default: t_end/2) (default' && fail "help" "two defaults for transient" ||
  pass "help names one default for dsmc.transient"
expect "a directory as scene says so" 2 "is a directory, not a scene" "$bin" steady scenes

# the version names the sources only: in a fresh clone, rewritten tables and plots (what make
# sweep does) leave it clean and unchanged; an edited source makes it -dirty with another
# checksum (the sweep's "did the engine change" test reads that checksum)
if [ -z "${DG_QUICK:-}" ] && command -v git > /dev/null && git rev-parse HEAD > /dev/null 2>&1; then
  git clone -q --local . "$dir/clone" 2>/dev/null
  v0=$(make -s -C "$dir/clone" version)
  echo x >> "$dir/clone/tables/cloud.tsv"; echo x >> "$dir/clone/plots/cloud.png"
  v1=$(make -s -C "$dir/clone" version)
  echo '/* edited */' >> "$dir/clone/src/version.c"
  v2=$(make -s -C "$dir/clone" version)
  case "$v0|$v1|$v2" in
    *-dirty*'|'*'|'*|*'|'*-dirty*'|'*) fail "version of a fresh clone" "$v0 / $v1" ;;
    *) if [ "$v0" = "$v1" ] && [ "${v2#*-dirty sources }" != "${v0#* sources }" ]; then
         pass "version: tables and plots do not count, sources do ($v0 / $v2)"
       else fail "version" "$v0 / $v1 / $v2"; fi ;;
  esac
fi
