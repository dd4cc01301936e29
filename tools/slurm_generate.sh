#!/bin/bash
# One shard of a rubsim dataset per Slurm array task.
# Adapt SHARDS (= the array size), COUNT, the scenario and the paths, then:
#   sbatch --array=0-$((SHARDS-1)) tools/slurm_generate.sh
# When every task has finished:
#   rubsim merge data/ data-shards/shard-*
#SBATCH --job-name=rubsim-generate
#SBATCH --cpus-per-task=4
#SBATCH --time=02:00:00
#SBATCH --output=rubsim-generate-%A_%a.log
set -euo pipefail
SHARDS=${SHARDS:-16}
COUNT=${COUNT:-10000}
SCENARIO=${SCENARIO:-scenarios/default.toml}
OUT=${OUT:-data-shards}
# Rerunning a task resumes its shard (finished files are kept).
rubsim generate "$SCENARIO" --count "$COUNT" --jobs "$SLURM_CPUS_PER_TASK" \
    --shard "$SLURM_ARRAY_TASK_ID/$SHARDS" --out "$OUT/shard-$SLURM_ARRAY_TASK_ID"
