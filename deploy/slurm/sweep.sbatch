#!/bin/bash
# One shard of a Vermis sweep per task of a Slurm job array: task I of N
# runs grid points I, I + N, I + 2N, ... into $VERMIS_OUT/shards/I.
#
#   VERMIS_SCENE=scenes/gait_n7_a4.ron \
#   VERMIS_ARGS="--param worms[0].gait.amplitude=0.05:0.4:64 --duration 6" \
#   VERMIS_SHARDS=16 VERMIS_OUT=runs/amplitude \
#       sbatch --array=1-16 deploy/slurm/sweep.sbatch
#
# VERMIS_SHARDS is the shard count N of the whole sweep (not the size of
# this array), so that one failed task can be resubmitted alone with
# --array=I. VERMIS_ARGS is split at spaces and never globbed (a PATH
# such as worms[0].load is not a pattern); VERMIS (default: vermis) is
# the command. A task takes one CPU unless you ask for more
# (sbatch --cpus-per-task=C): a shard runs its grid points on all it has.
# deploy/slurm/submit.sh submits the array and the merge.
#SBATCH --job-name=vermis-sweep
#SBATCH --output=vermis-sweep-%A_%a.log
set -euo pipefail -o noglob
: "${VERMIS_SCENE:?the scene file}" "${VERMIS_SHARDS:?the shard count N}" "${VERMIS_OUT:?the output folder}"
: "${SLURM_ARRAY_TASK_ID:?submit as a job array: sbatch --array=1-N}"
# shellcheck disable=SC2086 # VERMIS_ARGS is a list of arguments
exec "${VERMIS:-vermis}" sweep "$VERMIS_SCENE" ${VERMIS_ARGS:-} \
    --shard "$SLURM_ARRAY_TASK_ID/$VERMIS_SHARDS" --out "$VERMIS_OUT/shards/$SLURM_ARRAY_TASK_ID"
