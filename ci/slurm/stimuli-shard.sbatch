#!/usr/bin/env bash
# One shard of a `lasyn stimuli` batch: array task I of an array 1-N renders shard I/N into the
# --out directory, which every node must see (shared file system). ci/slurm/submit-stimuli
# submits it; by hand: sbatch --array=1-N ci/slurm/stimuli-shard.sbatch STIMULI-ARGS...
# Options given to sbatch on its command line override these defaults.
#SBATCH --job-name=lasyn-stimuli
#SBATCH --cpus-per-task=2
#SBATCH --output=stimuli-shard-%A_%a.out
set -euo pipefail

# N is the submit script's LASYN_SHARDS; by hand, the array's task count. A gapped array
# (--array=1,3) would have no consistent N, hence the check below.
task="${SLURM_ARRAY_TASK_ID:-}"
shards="${LASYN_SHARDS:-${SLURM_ARRAY_TASK_COUNT:-}}"
if ! [[ "$task" =~ ^[1-9][0-9]*$ && "$shards" =~ ^[1-9][0-9]*$ ]] || [ "$task" -gt "$shards" ]; then
  echo "stimuli-shard.sbatch: array task '$task' is not a shard of 1..'$shards'" \
    "(submit with --array=1-N)" >&2
  exit 2
fi

exec "${LASYN:-lasyn}" stimuli "$@" --shard "$task/$shards"
