#!/usr/bin/env bash
# The last step of a `lasyn stimuli` batch: once every shard has finished, writes the manifest
# from their outputs. ci/slurm/submit-stimuli submits it after the shard array with
# --dependency=afterok:<array job>, so it runs once and only if all shards succeeded.
# Options given to sbatch on its command line override these defaults.
#SBATCH --job-name=lasyn-stimuli-merge
#SBATCH --cpus-per-task=1
#SBATCH --output=stimuli-merge-%j.out
set -euo pipefail

exec "${LASYN:-lasyn}" stimuli "$@" --merge
