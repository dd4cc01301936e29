#!/bin/bash
# The batch script that tools/slurm_submit.sh submits; do not sbatch it
# yourself: the submit script resolves the settings below to absolute paths
# and passes them with --export, along with the CPUs, array and dependency.
#
#   slurm_job.sh generate   one array task = shard SLURM_ARRAY_TASK_ID of SHARDS
#                           into SHARD_ROOT/shard-<index> (a rerun resumes it)
#   slurm_job.sh merge      SHARD_ROOT/shard-0 … shard-<SHARDS-1> into OUT
#
# Slurm appends every attempt of a job (a requeue keeps its job id) to the
# same log, so each attempt starts with a header line.
set -euo pipefail
step=${1:-}
for v in RUBSIM SCENARIO OUT SHARD_ROOT COUNT SHARDS SPLIT_BY SPLIT_RATIOS; do
    if [[ -z ${!v:-} ]]; then
        echo "error: $v is not set; submit with tools/slurm_submit.sh, which sets it" >&2
        exit 2
    fi
done
job=${SLURM_ARRAY_JOB_ID:+${SLURM_ARRAY_JOB_ID}_${SLURM_ARRAY_TASK_ID}}
echo "== rubsim $step: job ${job:-${SLURM_JOB_ID:-?}} attempt $((${SLURM_RESTART_COUNT:-0} + 1))" \
    "on $(hostname) at $(date -u +%Y-%m-%dT%H:%M:%SZ)"
if [[ ! -x $RUBSIM ]]; then
    echo "error: RUBSIM=$RUBSIM is not an executable file on $(hostname); allowed: a rubsim" \
        "binary on a file system every node mounts at the same path (docs/datasets.md, Slurm)" >&2
    exit 2
fi
case $step in
generate)
    i=${SLURM_ARRAY_TASK_ID:?generate runs as a job-array task}
    cmd=("$RUBSIM" generate "$SCENARIO" --out "$SHARD_ROOT/shard-$i" --count "$COUNT"
        --shard "$i/$SHARDS" --jobs "${SLURM_CPUS_PER_TASK:-1}"
        --split-by "$SPLIT_BY" --split-ratios "$SPLIT_RATIOS")
    ;;
merge)
    cmd=("$RUBSIM" merge "$OUT")
    for ((i = 0; i < SHARDS; i++)); do cmd+=("$SHARD_ROOT/shard-$i"); done
    ;;
*)
    echo "error: step '$step'; allowed: generate, merge" >&2
    exit 2
    ;;
esac
echo "== ${cmd[*]}"
exec "${cmd[@]}"
