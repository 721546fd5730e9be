#!/bin/bash
# A design study of many cases as a SLURM job array: one shard per task.
#   sbatch --array=1-64 docs/sweep.slurm CASES.toml results/
# then, when every task has finished:
#   rotorsid merge results/shard-* --out results/merged
#SBATCH --job-name=rotorsid-sweep
#SBATCH --cpus-per-task=2
#SBATCH --time=02:00:00
#SBATCH --output=logs/rotorsid-%A_%a.out
set -euo pipefail
CASES=${1:?case list}
OUT=${2:?output directory}
N=${SLURM_ARRAY_TASK_COUNT:?run as a job array}
K=${SLURM_ARRAY_TASK_ID:?run as a job array}
# Shards are deterministic: task K of N always runs the same cases, and a
# re-run of a failed task rewrites only its own case files (atomically).
rotorsid sweep "$CASES" --shard "$K/$N" --out "$OUT/shard-$K" --threads "${SLURM_CPUS_PER_TASK:-1}" --quiet
