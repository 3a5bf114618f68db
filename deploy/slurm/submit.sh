#!/bin/bash
# Submits a sharded sweep or optimisation to Slurm: the job array of
# VERMIS_SHARDS tasks, then the merge once every task has ended. Prints the
# two job ids. With --wait, returns when the merge has ended, with its
# exit code.
#
#   VERMIS_KIND=sweep VERMIS_SCENE=... VERMIS_ARGS="--param ..." \
#   VERMIS_SHARDS=16 VERMIS_OUT=runs/amplitude deploy/slurm/submit.sh [--wait]
#
# A task that fails leaves its shard missing: the merge then fails and
# names it; resubmit that index alone (sbatch --array=I deploy/slurm/KIND.sbatch
# with the same variables) and merge again (sbatch deploy/slurm/merge.sbatch).
set -euo pipefail
: "${VERMIS_KIND:?sweep or optimize}" "${VERMIS_SHARDS:?the shard count N}"
here="$(cd "$(dirname "$0")" && pwd)"
array=$(sbatch --parsable --array="1-$VERMIS_SHARDS" "$here/$VERMIS_KIND.sbatch")
echo "array $array"
if [ "${1:-}" = "--wait" ]; then
    exec sbatch --parsable --wait --dependency="afterany:$array" "$here/merge.sbatch"
fi
sbatch --parsable --dependency="afterany:$array" "$here/merge.sbatch"
