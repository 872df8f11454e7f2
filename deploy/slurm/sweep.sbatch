#!/usr/bin/env bash
# One task of a solidpend sweep's job array: runs shard K of N of the sweep, K and N taken from
# the array (solidpend reads SLURM_ARRAY_TASK_ID, _MIN, _COUNT and _STEP), into
# DIR/<name>/shards/K-of-N.csv. Works with any N; a rerun of a task resumes its shard.
#
#   JOB=$(sbatch --parsable --array=1-N deploy/slurm/sweep.sbatch SWEEP.toml DIR)
#   sbatch --dependency=afterok:$JOB deploy/slurm/merge.sbatch SWEEP.toml DIR
#
# SOLIDPEND names the binary when it is not on the nodes' PATH; DIR must be visible to every
# node. Each task uses the CPUs it is given (--cpus-per-task, default 1).
#SBATCH --job-name=solidpend-sweep
#SBATCH --cpus-per-task=1
#SBATCH --output=solidpend-sweep-%A_%a.out
set -euo pipefail
if [[ $# -ne 2 ]]; then
  echo "usage: sbatch --array=1-N deploy/slurm/sweep.sbatch SWEEP.toml DIR" >&2
  exit 2
fi
exec "${SOLIDPEND:-solidpend}" sweep "$1" --out "$2" --shard slurm --jobs "${SLURM_CPUS_PER_TASK:-1}"
