#!/bin/bash
# A study as a Slurm job array: every array task runs the shard of its index and writes its
# own table; `rheodyn merge` joins them afterwards (see README, "Studies on a cluster").
#
#   sbatch --array=0-3 --export=ALL,STUDY=cases/studies/mistuning.toml,PARTS=out/parts scripts/sweep.sbatch
#   rheodyn merge out/mistuning.csv out/parts/part-*.csv
#
#SBATCH --job-name=rheodyn-sweep
#SBATCH --cpus-per-task=1
#SBATCH --output=slurm-%A_%a.out
set -euo pipefail
: "${STUDY:?set STUDY to the study file}"
PARTS="${PARTS:-parts}"
mkdir -p "$PARTS"
# --shard slurm: shard (SLURM_ARRAY_TASK_ID - SLURM_ARRAY_TASK_MIN) of SLURM_ARRAY_TASK_COUNT;
# --resume: a requeued or rerun task carries on where it stopped
exec "${RHEODYN:-rheodyn}" sweep "$STUDY" --shard slurm --resume --quiet \
  --jobs "${SLURM_CPUS_PER_TASK:-1}" -o "$PARTS/part-${SLURM_ARRAY_TASK_ID}.csv"
