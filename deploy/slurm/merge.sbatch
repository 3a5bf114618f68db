#!/bin/bash
# Merges the shards of a sweep or an optimisation, $VERMIS_OUT/shards/*,
# into $VERMIS_OUT/merged, after the array (deploy/slurm/submit.sh submits
# it with --dependency=afterany on the array, so that it runs even when a
# task failed, and names the shards to resubmit).
#
#   VERMIS_KIND=sweep|optimize VERMIS_OUT=runs/amplitude sbatch deploy/slurm/merge.sbatch
#SBATCH --job-name=vermis-merge
#SBATCH --output=vermis-merge-%j.log
set -euo pipefail
: "${VERMIS_KIND:?sweep or optimize}" "${VERMIS_OUT:?the output folder}"
case "$VERMIS_KIND" in
    sweep | optimize) ;;
    *) echo "VERMIS_KIND must be sweep or optimize, not $VERMIS_KIND" >&2; exit 1 ;;
esac
exec "${VERMIS:-vermis}" "$VERMIS_KIND-merge" --out "$VERMIS_OUT/merged" "$VERMIS_OUT"/shards/*
