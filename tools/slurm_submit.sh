#!/usr/bin/env bash
# Submits a rubsim dataset to Slurm: a job array with one task per shard,
# then a merge job that starts once every task has succeeded
# (--dependency=afterok). Run it on the login node, from any folder:
#
#   SHARDS=16 COUNT=10000 CPUS=4 OUT=/scratch/$USER/rubsim-data bash tools/slurm_submit.sh
#
# Settings (environment variables; [default]). Relative paths are resolved
# here, against the folder you submit from; the paths must be on a file
# system every node mounts at the same path.
#   SCENARIO      dataset scenario file          [scenarios/default.toml of this repository]
#   OUT           merged dataset folder          [./rubsim-data]
#   SHARD_ROOT    shard folders shard-<i>, logs  [$OUT-shards]
#   COUNT         recordings in the dataset      [100]
#   SHARDS        shards = array tasks           [4]
#   CPUS          CPUs (worker threads) per task [1]
#   TIME          time limit per job (Slurm)     [02:00:00]
#   SPLIT_BY      build | speed                  [build]
#   SPLIT_RATIOS  train,validation,test          [0.7,0.15,0.15]
#   RUBSIM        the rubsim binary              [rubsim on PATH, else target/release/rubsim here]
#   INDICES       array indices to submit        [0-(SHARDS-1)]; e.g. 3 or 3,7 resubmits
#                 those shards (same other settings) with a new merge job
# Other sbatch options through sbatch's own variables: SBATCH_PARTITION,
# SBATCH_ACCOUNT, SBATCH_QOS, ...
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)

fail() {
    echo "error: $*" >&2
    exit 2
}
positive() { # NAME: fails unless $NAME is a whole number ≥ 1
    [[ ${!1} =~ ^[1-9][0-9]*$ ]] || fail "$1=${!1}: allowed: a whole number ≥ 1"
}
seconds() { # a Slurm time ([D-]HH:MM:SS, MM:SS, minutes, D-HH, ...) in s; -1: infinite
    local t=$1 d=0 h=0 m=0 s=0 f
    if [[ $t =~ ^(infinite|UNLIMITED)$ ]]; then
        echo -1
        return
    fi
    [[ $t =~ ^([0-9]+-)?[0-9]+(:[0-9]+){0,2}$ ]] ||
        fail "TIME=$t: allowed: minutes, MM:SS, HH:MM:SS, D-HH, D-HH:MM or D-HH:MM:SS"
    if [[ $t == *-* ]]; then
        d=${t%%-*}
        IFS=: read -ra f <<<"${t#*-}"
        h=${f[0]} m=${f[1]:-0} s=${f[2]:-0}
    else
        IFS=: read -ra f <<<"$t"
        case ${#f[@]} in
        1) m=${f[0]} ;;
        2) m=${f[0]} s=${f[1]} ;;
        3) h=${f[0]} m=${f[1]} s=${f[2]} ;;
        esac
    fi
    echo $(((((10#$d * 24 + 10#$h) * 60) + 10#$m) * 60 + 10#$s))
}

SCENARIO=$(realpath -m -- "${SCENARIO:-$here/../scenarios/default.toml}")
OUT=$(realpath -m -- "${OUT:-rubsim-data}")
SHARD_ROOT=$(realpath -m -- "${SHARD_ROOT:-$OUT-shards}")
COUNT=${COUNT:-100}
SHARDS=${SHARDS:-4}
CPUS=${CPUS:-1}
TIME=${TIME:-02:00:00}
SPLIT_BY=${SPLIT_BY:-build}
SPLIT_RATIOS=${SPLIT_RATIOS:-0.7,0.15,0.15}
INDICES=${INDICES:-0-$((SHARDS - 1))}
if [[ -z ${RUBSIM:-} ]]; then
    RUBSIM=$(command -v rubsim || echo "$here/../target/release/rubsim")
fi
RUBSIM=$(realpath -m -- "$RUBSIM")

for v in COUNT SHARDS CPUS; do positive "$v"; done
seconds "$TIME" >/dev/null
[[ -f $SCENARIO ]] || fail "SCENARIO=$SCENARIO: no such file; allowed: a dataset scenario file"
[[ -x $RUBSIM ]] && "$RUBSIM" --version >/dev/null ||
    fail "RUBSIM=$RUBSIM: not a working rubsim binary; allowed: the path of one" \
        "(install: cargo install --locked --path <repository> --root <shared folder>)"
[[ $SPLIT_BY == build || $SPLIT_BY == speed ]] || fail "SPLIT_BY=$SPLIT_BY: allowed: build, speed"

name="rubsim-generate-$(basename "$OUT")"
vars=RUBSIM,SCENARIO,OUT,SHARD_ROOT,COUNT,SHARDS,SPLIT_BY,SPLIT_RATIOS
export RUBSIM SCENARIO OUT SHARD_ROOT COUNT SHARDS SPLIT_BY SPLIT_RATIOS
# By name, not NAME=value: --export splits at commas, and SPLIT_RATIOS has some.
common=(--export="ALL,$vars" --chdir="$SHARD_ROOT" --open-mode=append --time="$TIME")
generate=(--job-name="$name" --array="$INDICES" --cpus-per-task="$CPUS"
    --output="$SHARD_ROOT/logs/generate-%A_%a.log")
job=$here/slurm_job.sh

# A request no node or partition can meet would pend for ever (reasons
# PartitionConfig, PartitionTimeLimit): refuse it here instead.
partition=${SBATCH_PARTITION:-$(sinfo -h -o %P | sed -n 's/\*$//p' | head -n 1)}
limit=$(sinfo -h -p "$partition" -o %l | head -n 1)
if [[ -n $limit && $(seconds "$limit") -ge 0 && $(seconds "$TIME") -gt $(seconds "$limit") ]]; then
    fail "TIME=$TIME: above the time limit $limit of partition $partition;" \
        "allowed: at most $limit (or another partition: SBATCH_PARTITION)"
fi
if ! refusal=$(sbatch --test-only "${common[@]}" "${generate[@]}" "$job" generate 2>&1); then
    fail "sbatch refuses CPUS=$CPUS TIME=$TIME${SBATCH_PARTITION:+ SBATCH_PARTITION=$SBATCH_PARTITION}:" \
        "${refusal//$'\n'/ }; allowed: at most one node's CPUs and the partition's limits" \
        "(sinfo -o '%P %c %l' lists them)"
fi
mkdir -p "$SHARD_ROOT/logs"
# Tasks of earlier submissions of this dataset still queued (a resubmitted
# shard's siblings): the merge waits for them too.
earlier=$(squeue -h -u "$(id -un)" -n "$name" -o %F | sort -u)
array=$(sbatch --parsable "${common[@]}" "${generate[@]}" "$job" generate)
array=${array%%;*}
dependency=afterok:$array
for j in $earlier; do dependency+=",afterany:$j"; done
merge=$(sbatch --parsable "${common[@]}" --job-name=rubsim-merge-"$(basename "$OUT")" \
    --dependency="$dependency" --kill-on-invalid-dep=yes --cpus-per-task=1 \
    --output="$SHARD_ROOT/logs/merge-%j.log" "$job" merge)
merge=${merge%%;*}

resubmit=$(printf 'INDICES=<k> RUBSIM=%q SCENARIO=%q OUT=%q SHARD_ROOT=%q COUNT=%q SHARDS=%q CPUS=%q TIME=%q SPLIT_BY=%q SPLIT_RATIOS=%q bash %q' \
    "$RUBSIM" "$SCENARIO" "$OUT" "$SHARD_ROOT" "$COUNT" "$SHARDS" "$CPUS" "$TIME" "$SPLIT_BY" "$SPLIT_RATIOS" "$here/slurm_submit.sh")
tee -a "$SHARD_ROOT/logs/submissions.log" <<EOF
$(date -u +%Y-%m-%dT%H:%M:%SZ) submitted
generate: job $array, array $INDICES of $SHARDS shards, $CPUS CPU(s) each, into $SHARD_ROOT/shard-<i>, logs $SHARD_ROOT/logs/generate-${array}_<i>.log
merge:    job $merge after $dependency, into $OUT, log $SHARD_ROOT/logs/merge-$merge.log
watch:    squeue -j $array,$merge
resubmit: $resubmit
EOF
