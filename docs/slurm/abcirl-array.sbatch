#!/bin/bash
# One experiment as a Slurm job array: task K of N computes the K-th slice of the runs
# (`--shard K/N`) into shards/<file>-K/<name>/ (<file>: the config file's name without .json;
# <name>: the config's "name"); a dependent job merges them (docs/scale-out.md). From the
# repository root, after scripts/build.sh, on a file system that every node sees:
#
#   mkdir -p logs
#   array=$(sbatch --parsable --array=1-8 docs/slurm/abcirl-array.sbatch \
#     experiments/configs/experiment1.json)
#   sbatch --dependency=afterok:"$array" --output=logs/abcirl-merge-%j.out --wrap \
#     "build/experiments/abcirl merge --out results/experiment1 shards/experiment1-*/experiment1"
#
# Slurm opens the --output file before this script runs and does not create its folder: without
# logs/ every task fails at once, with no log. Array indices are the shard numbers 1..N, and N
# is the array's size unless given as the second argument: a failed task K is rerun alone with
#   sbatch --array=K docs/slurm/abcirl-array.sbatch experiments/configs/experiment1.json 8
# (without the 8 it would be shard 1/1, every run). scripts/slurm-check.sh runs these lines on
# a one-node cluster and compares the merged result with an unsharded run.
#
#SBATCH --job-name=abcirl
#SBATCH --cpus-per-task=2
#SBATCH --mem=2G
#SBATCH --time=00:30:00
#SBATCH --output=logs/abcirl-%A_%a.out
set -euo pipefail
config="$1"
file="$(basename "$config" .json)"
shard="${SLURM_ARRAY_TASK_ID:?run as a job array (sbatch --array=1-N)}"
shards="${2:-$SLURM_ARRAY_TASK_COUNT}"
build/experiments/abcirl run "$config" --shard "$shard/$shards" \
  --threads "${SLURM_CPUS_PER_TASK:-1}" --quiet --out "shards/$file-$shard"
