#!/bin/sh
# bench/bench_sonine.sh: what a user sees of the Sonine closure (theory.closure = sonine) on
# scenes/fig1-const.ini (K = 669, eps = 0.7): the whole `steady` and `evolve evolve.t_end=20`
# commands at default settings, Sonine and Maxwell alternated in one sitting, wall and CPU
# seconds (the median of 3 runs each), the load average before each case. The engine-only
# times are in bench/theory.tsv (steady-sonine, evolve-sonine). Writes bench/sonine.tsv.
# DG_BIN is the binary (default bin/dustgas).
set -eu
cd "$(dirname "$0")/.."
bin=${DG_BIN:-bin/dustgas}
dir=$(mktemp -d); trap 'rm -rf "$dir"' EXIT
out=bench/sonine.tsv
scene=scenes/fig1-const.ini
# one CMD CLOSURE [OVERRIDES]: "wall_s cpu_s", the run with the median wall time
# (/usr/bin/time where it exists, else wall only)
one() {
  cmd=$1 closure=$2; shift 2
  for i in 1 2 3; do
    if [ -x /usr/bin/time ]; then
      /usr/bin/time -f '%e %U %S' -o "$dir/t" "$bin" "$cmd" "$scene" theory.closure="$closure" "$@" > /dev/null 2>&1
      awk '{ printf "%.2f %.2f\n", $1, $2 + $3 }' "$dir/t"
    else
      s=$(date +%s.%N)
      "$bin" "$cmd" "$scene" theory.closure="$closure" "$@" > /dev/null 2>&1
      printf '%.2f nan\n' "$(echo "$(date +%s.%N) - $s" | bc)"
    fi
  done | sort -n | sed -n 2p
}
{
  printf '# program = dustgas\n# version = %s\n# command = bench/bench_sonine.sh\n' "$("$bin" --version | head -1)"
  printf '# date = %s\n# machine = %s cores, %s\n' "$(date -u +%Y-%m-%dT%H:%MZ)" "$(nproc)" \
    "$(sed -n 's/^model name[^:]*: //p' /proc/cpuinfo | head -1)"
  printf '# goals: Sonine steady K=669 under 1 s, Sonine evolve K=669 to t=20 under 10 s\n'
  printf 'command\tclosure\tK\twall_s\tcpu_s\tloadavg\n'
  for cmd in steady evolve; do
    for closure in sonine maxwell; do
      load=$(cut -d' ' -f1 /proc/loadavg)
      if [ "$cmd" = evolve ]; then r=$(one evolve "$closure" evolve.t_end=20); else r=$(one steady "$closure"); fi
      set -- $r
      printf '%s\t%s\t669\t%s\t%s\t%s\n' "$cmd" "$closure" "$1" "$2" "$load"
    done
  done
} > "$out.tmp"
mv "$out.tmp" "$out"
cat "$out"
