#!/bin/sh
# bench/run.sh BUILD: every benchmark: the C programs BUILD/bench/bench_* and the scripts
# bench/bench_*.sh. Each prints its figures and writes bench/<name>.tsv.
set -eu
cd "$(dirname "$0")/.."
build=${1:-build}
for b in "$build"/bench/bench_*; do
  [ -x "$b" ] || continue
  echo "== $(basename "$b")"
  "$b"
done
for s in bench/bench_*.sh; do
  [ -f "$s" ] || continue
  echo "== $(basename "$s")"
  DG_BIN="$build/dustgas" sh "$s"
done
