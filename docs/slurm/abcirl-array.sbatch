#!/bin/bash
# One experiment as a Slurm job array: task K of N computes the K-th slice of the runs
# (`--shard K/N`) into its own folder; a dependent job merges them (docs/scale-out.md).
#
#   sbatch --array=1-8 docs/slurm/abcirl-array.sbatch experiments/configs/experiment1.json
#   sbatch --dependency=afterok:<array job id> --wrap \
#     "build/experiments/abcirl merge --out results/experiment1 shards/experiment1-*/experiment1"
#
#SBATCH --job-name=abcirl
#SBATCH --cpus-per-task=2
#SBATCH --mem=2G
#SBATCH --time=00:30:00
#SBATCH --output=logs/abcirl-%A_%a.out
set -euo pipefail
config="$1"
name="$(basename "$config" .json)"
shards="${SLURM_ARRAY_TASK_COUNT:?run as a job array}"
shard="$((SLURM_ARRAY_TASK_ID - SLURM_ARRAY_TASK_MIN + 1))"
build/experiments/abcirl run "$config" --shard "$shard/$shards" \
  --threads "${SLURM_CPUS_PER_TASK:-1}" --quiet --out "shards/$name-$shard"
