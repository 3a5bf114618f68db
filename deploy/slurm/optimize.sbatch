#!/bin/bash
# One shard of a Vermis optimisation's restarts per task of a Slurm job
# array: task I of N runs restarts I, I + N, ... into $VERMIS_OUT/shards/I.
#
#   VERMIS_SCENE=scenes/gait_n7_a4.ron \
#   VERMIS_ARGS="--param worms[0].gait.amplitude=0.02..0.45 --objective speed --restarts 16 --budget 800" \
#   VERMIS_SHARDS=16 VERMIS_OUT=runs/fastest \
#       sbatch --array=1-16 deploy/slurm/optimize.sbatch
#
# VERMIS_ARGS holds `--restarts K` (N ≤ K); the rest as in sweep.sbatch.
#SBATCH --job-name=vermis-optimize
#SBATCH --output=vermis-optimize-%A_%a.log
set -euo pipefail -o noglob
: "${VERMIS_SCENE:?the scene file}" "${VERMIS_SHARDS:?the shard count N}" "${VERMIS_OUT:?the output folder}"
: "${SLURM_ARRAY_TASK_ID:?submit as a job array: sbatch --array=1-N}"
# shellcheck disable=SC2086 # VERMIS_ARGS is a list of arguments
exec "${VERMIS:-vermis}" optimize "$VERMIS_SCENE" ${VERMIS_ARGS:-} \
    --shard "$SLURM_ARRAY_TASK_ID/$VERMIS_SHARDS" --out "$VERMIS_OUT/shards/$SLURM_ARRAY_TASK_ID"
