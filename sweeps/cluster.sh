#!/bin/sh
# sweeps/cluster.sh: run a sweep beyond one machine, with the same job table and resume logic
# as sweeps/run.sh (make sweep). The work folder must be on a file system every node sees.
#
#   sweeps/cluster.sh ssh NODEFILE MANIFEST.ini...   GNU Parallel over --sshloginfile NODEFILE
#                                                    (lines like "8/user@node1"; ":" = here)
#   sweeps/cluster.sh slurm MANIFEST.ini...          inside an allocation (salloc/sbatch): one
#                                                    batch per `srun --exclusive -N1 -n1` step,
#                                                    $SLURM_NTASKS at a time
#
# Each batch is `dustgas sweep run DIR BATCH`, which skips the points already finished; the
# joblog gives --resume-failed, and after Parallel every batch still unfinished is run again.
# Killing this script (or losing the allocation) and starting it again finishes the sweep.
# The tables are then collected here as in run.sh. Example sbatch script:
#   #!/bin/sh
#   #SBATCH -N 4 --ntasks-per-node=32 -t 02:00:00
#   cd /shared/dustgas && sweeps/cluster.sh slurm sweeps/paper-bounce.ini
set -eu
top=$(cd "$(dirname "$0")/.." && pwd)
cd "$top"
BIN=${DG_BIN:-$top/bin/dustgas}
WORK=${DG_WORK:-$top/sweeps/work}
TABLES=${DG_TABLES:-$top/tables}
mode=${1:-}
[ $# -ge 1 ] && shift
case $mode in
ssh)
  [ $# -ge 2 ] || { echo "usage: $0 ssh NODEFILE MANIFEST.ini..." >&2; exit 2; }
  nodes=$1; shift
  launch() { parallel --will-cite --sshloginfile "$nodes" --workdir "$top" "$@"; } ;;
slurm)
  [ -n "${SLURM_JOB_ID:-}" ] || { echo "$0 slurm: run inside a Slurm allocation" >&2; exit 2; }
  [ $# -ge 1 ] || { echo "usage: $0 slurm MANIFEST.ini..." >&2; exit 2; }
  launch() { parallel --will-cite -j "${SLURM_NTASKS:-1}" "$@"; }
  SRUN="srun --exclusive -N1 -n1" ;;
*) echo "usage: $0 ssh NODEFILE MANIFEST.ini... | $0 slurm MANIFEST.ini..." >&2; exit 2 ;;
esac
SRUN=${SRUN:-}

for m in "$@"; do "$BIN" sweep check "$m" >/dev/null || exit 2; done
mkdir -p "$TABLES"
for m in "$@"; do
  name=$(basename "$m" .ini)
  dir=$WORK/$name
  "$BIN" sweep expand "$m" -d "$dir" >/dev/null
  find "$dir/points" -name '*.tmp.*' -mmin +60 -exec rm -f {} + 2>/dev/null || true
  nb=$(sed -n 's/^# batches = //p' "$dir/jobs.tsv")
  hash=$(sed -n 's/^# manifest_hash = //p' "$dir/jobs.tsv")
  echo "cluster: $name: $(sed -n 's/^# points = //p' "$dir/jobs.tsv") points in $nb batches" >&2
  seq 0 $((nb - 1)) | launch --joblog "$dir/joblog.$mode.$hash" --resume-failed \
    $SRUN "$BIN" sweep run "$dir" {} || true
  left=$("$BIN" sweep todo "$dir")
  if [ -n "$left" ]; then
    echo "$left" | launch $SRUN "$BIN" sweep run "$dir" {} || true
    left=$("$BIN" sweep todo "$dir")
    [ -z "$left" ] || { echo "cluster: $name: unfinished batches: $(echo $left)" >&2; exit 1; }
  fi
  "$BIN" sweep collect "$dir" -o "$TABLES/$name.tsv" --h5 "$TABLES/$name.h5"
done
