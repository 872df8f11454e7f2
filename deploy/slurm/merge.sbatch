#!/usr/bin/env bash
# The job that runs after a sweep's array (sbatch --dependency=afterok:JOBID): merges the
# shards into DIR/<name>/points.csv, summary.json and the report, the same bytes as an
# unsharded run, and fails naming any shard or point that is missing.
#
#   sbatch --dependency=afterok:$JOB deploy/slurm/merge.sbatch SWEEP.toml DIR
#SBATCH --job-name=solidpend-merge
#SBATCH --cpus-per-task=1
#SBATCH --output=solidpend-merge-%j.out
set -euo pipefail
if [[ $# -ne 2 ]]; then
  echo "usage: sbatch --dependency=afterok:JOBID deploy/slurm/merge.sbatch SWEEP.toml DIR" >&2
  exit 2
fi
exec "${SOLIDPEND:-solidpend}" sweep-merge "$1" --out "$2"
