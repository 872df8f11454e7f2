#!/usr/bin/env bash
# The Slurm test (run by .ci/run): brings up a real single-node Slurm cluster from Debian's
# packages (deploy/slurm/local/up.sh, installing slurm-wlm and munge when missing), submits
# tests/data/slurm-sweep.toml as a 3-task job array with deploy/slurm/sweep.sbatch and the
# merge job with deploy/slurm/merge.sbatch exactly as the README shows, and compares the
# merged points.csv, summary.json and report with a local unsharded run byte for byte. The
# daemons it started are stopped by their pid files on every exit.
set -euo pipefail
cd "$(dirname "$0")/.."
repo=$PWD
bin=$repo/target/release/solidpend
[[ -x "$bin" ]] || cargo build --locked --release

state=$(mktemp -d)
work=$(mktemp -d)
cleanup() {
  "$repo/deploy/slurm/local/down.sh" "$state"
  rm -rf "$work"
}
trap cleanup EXIT
"$repo/deploy/slurm/local/up.sh" "$state"
export SLURM_CONF=$state/slurm.conf
export SOLIDPEND=$bin

sweep=$repo/tests/data/slurm-sweep.toml
cd "$work"
start=$(date +%s)
job=$(sbatch --parsable --array=1-3 "$repo/deploy/slurm/sweep.sbatch" "$sweep" "$work/cluster")
sbatch --wait --dependency=afterok:"$job" "$repo/deploy/slurm/merge.sbatch" "$sweep" "$work/cluster" >/dev/null
echo "slurm: array $job (3 tasks) and its merge job finished in $(( $(date +%s) - start )) s"

"$bin" sweep "$sweep" --out "$work/local" >/dev/null
for f in points.csv summary.json report.md report.html; do
  if ! cmp "$work/local/slurm-check/$f" "$work/cluster/slurm-check/$f"; then
    echo "slurm: the merged $f differs from the local run's" >&2
    cat "$work"/solidpend-*.out >&2 || true
    exit 1
  fi
done
for k in 1 2 3; do
  test -s "$work/cluster/slurm-check/shards/$k-of-3.csv"
done
echo "slurm: the merged points.csv, summary.json and report equal the local run's, byte for byte"
