#!/usr/bin/env bash
# Slurm job array for the regression suite: task K of N runs `abslam suite --shard K/N`; a
# dependent job merges the shards (see docs/suite.md). Submit from the repository root:
#   jid=$(sbatch --parsable --array=1-4 tools/suite/slurm-array.sh)
#   sbatch --dependency=afterany:$jid --wrap 'build/abslam suite merge out/shard-* --report out/suite'
# Runs outside Slurm too (one shard): SLURM_ARRAY_TASK_ID=1 SLURM_ARRAY_TASK_COUNT=2 bash tools/suite/slurm-array.sh
#SBATCH --job-name=abslam-suite
#SBATCH --cpus-per-task=2
#SBATCH --time=00:30:00
#SBATCH --output=out/slurm-%A_%a.log
set -euo pipefail
K=${SLURM_ARRAY_TASK_ID:?run as a job array (sbatch --array=1-N)}
N=${SLURM_ARRAY_TASK_COUNT:?run as a job array (sbatch --array=1-N)}
ABSLAM=${ABSLAM:-build/abslam}
OUT=${ABSLAM_SUITE_OUT:-out}
# A node-local cache: sequences are generated where they are used.
CACHE=${ABSLAM_CACHE:-${TMPDIR:-/tmp}/abslam-cache}
# Exit 1 (regression) is a result, not a failed task: the merge decides.
"$ABSLAM" suite "$@" --shard "$K/$N" -j "${SLURM_CPUS_PER_TASK:-2}" --report "$OUT/shard-$K" --cache "$CACHE" || \
  [[ $? -eq 1 ]]
