#!/usr/bin/env bash
# CI: the Slurm recipe (tools/slurm_submit.sh) on a real single-node Slurm.
# Starts munged, slurmctld and slurmd with everything (config, keys, state,
# spool, logs, pid files) in a private temporary folder and on loopback
# only; submits 8 recordings of scenarios/default.toml as 2 shards from
# another folder with relative paths; cancels shard 1 mid-run and
# resubmits it with the command the submit script printed; requeues shard
# 0; waits (bounded) for the dependent merge; and checks the merged
# folder byte for byte against a single-machine run. Needs root (Debian's
# slurm-wlm and munge are installed with apt-get if missing) and
# target/release/rubsim (`cargo build --release`; .ci/run's tests build it).
# KEEP=1 keeps the temporary folder (daemon and job logs) for inspection.
# `tools/ci_slurm.sh --install` installs the packages only (.ci/run does it
# while the build runs).
set -euo pipefail
cd "$(dirname "$0")/.."
repo=$PWD
rubsim=$repo/target/release/rubsim
count=8
deadline=$((SECONDS + 600)) # for everything after the install

fail() {
    echo "ci_slurm: FAILED: $*" >&2
    exit 1
}
[[ $(id -u) == 0 ]] || fail "needs root (slurmd runs the jobs as the submitting user)"

if ! command -v slurmctld >/dev/null || ! command -v munged >/dev/null; then
    apt-cache policy slurm-wlm munge
    # Keep the packages' scripts from starting system-wide daemons.
    made_policy=
    if [[ ! -e /usr/sbin/policy-rc.d ]]; then
        printf '#!/bin/sh\nexit 101\n' >/usr/sbin/policy-rc.d
        chmod +x /usr/sbin/policy-rc.d
        made_policy=1
    fi
    timeout 600 apt-get update -q
    DEBIAN_FRONTEND=noninteractive timeout 600 apt-get install -y -q slurm-wlm munge
    [[ -z $made_policy ]] || rm -f /usr/sbin/policy-rc.d
fi
slurmctld -V
[[ ${1:-} != --install ]] || exit 0
[[ -x $rubsim ]] || fail "$rubsim missing: cargo build --release first"

T=$(mktemp -d /tmp/rubsim-ci-slurm.XXXXXX)
chmod 755 "$T" # munged wants its socket's folders searchable by all
mkdir -p "$T"/{etc,munge,state,spool,log,run,submit}
export SLURM_CONF=$T/etc/slurm.conf

stop() { # PIDFILE: stops that daemon (TERM, then KILL after 10 s)
    [[ -s $1 ]] || return 0
    local pid
    pid=$(cat "$1")
    kill "$pid" 2>/dev/null || return 0
    for _ in $(seq 100); do
        kill -0 "$pid" 2>/dev/null || return 0
        sleep 0.1
    done
    kill -9 "$pid" 2>/dev/null || true
}
cleanup() {
    local rc=$?
    if [[ $rc != 0 ]]; then
        for f in "$T"/log/*.log "$T"/submit/data-shards/logs/*.log; do
            [[ -f $f ]] && echo "--- $f" && tail -n 30 "$f"
        done
    fi
    # Jobs of this private cluster only (SLURM_CONF), then the daemons.
    [[ -s $T/run/slurmctld.pid ]] && scancel --user="$(id -un)" 2>/dev/null && sleep 2
    stop "$T/run/slurmd.pid"
    stop "$T/run/slurmctld.pid"
    stop "$T/munge/munged.pid"
    [[ -n ${KEEP:-} ]] || rm -rf "$T"
    exit "$rc"
}
trap cleanup EXIT

read -r ctld_port slurmd_port < <(python3 -c '
import socket
s = [socket.socket() for _ in range(2)]
for x in s: x.bind(("127.0.0.1", 0))
print(*(x.getsockname()[1] for x in s))')

mungekey --create --keyfile="$T/munge/munge.key"
munged --key-file="$T/munge/munge.key" --socket="$T/munge/munge.socket" \
    --pid-file="$T/munge/munged.pid" --log-file="$T/munge/munged.log" \
    --seed-file="$T/munge/munged.seed" --origin=127.0.0.1

cat >"$SLURM_CONF" <<EOF
ClusterName=rubsimci
SlurmctldHost=localhost(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$T/munge/munge.socket
StateSaveLocation=$T/state
SlurmdSpoolDir=$T/spool
SlurmctldPidFile=$T/run/slurmctld.pid
SlurmdPidFile=$T/run/slurmd.pid
SlurmctldLogFile=$T/log/slurmctld.log
SlurmdLogFile=$T/log/slurmd.log
SlurmdParameters=config_overrides
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
ReturnToService=2
KillWait=5
MinJobAge=600
NodeName=localhost NodeAddr=127.0.0.1 CPUs=2 State=UNKNOWN
PartitionName=ci Nodes=localhost Default=YES MaxTime=30 State=UP
EOF
slurmctld
slurmd -N localhost
until sinfo -h -o %t 2>/dev/null | grep -qx idle; do
    ((SECONDS < deadline)) || fail "the node never became idle"
    sleep 0.5
done

# The reference: one machine, one command.
"$rubsim" generate scenarios/default.toml --out "$T/single" --count $count --jobs 2 >/dev/null

job_state() { # JOBID: its JobState
    scontrol -o show job "$1" | sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p' | head -n 1
}
files() { # DIR: finished recordings in it
    find "$1" -maxdepth 1 -name 'rec_*.mcap' ! -name '*.truth.mcap' 2>/dev/null | wc -l
}
wait_until() { # DESCRIPTION COMMAND...: polls COMMAND every 0.05 s until the deadline
    local what=$1
    shift
    until "$@"; do
        ((SECONDS < deadline)) || fail "timed out waiting for: $what"
        sleep 0.05
    done
}
running_with_a_file() { # INDEX
    [[ $(job_state "${array}_$1") == RUNNING && $(files "$T/submit/data-shards/shard-$1") -ge 1 ]]
}
attempt_logged() { # INDEX: its task has begun an attempt and said so in its log
    grep -q '^== rubsim generate: job .* attempt' "data-shards/logs/generate-${array}_$1.log" 2>/dev/null
}
pending() { # JOBID
    [[ $(job_state "$1") == PENDING ]]
}
finished() { # JOBID
    [[ $(job_state "$1") =~ ^(COMPLETED|FAILED|CANCELLED|TIMEOUT|NODE_FAIL|OUT_OF_MEMORY)$ ]]
}

# Submit from another folder, with relative paths, as a user would.
cd "$T/submit"
started=$SECONDS
submitted=$(SCENARIO=$(realpath --relative-to=. "$repo/scenarios/default.toml") OUT=data \
    COUNT=$count SHARDS=2 CPUS=1 TIME=10 RUBSIM=$rubsim bash "$repo/tools/slurm_submit.sh")
echo "$submitted"
array=$(sed -n 's/^generate: job \([0-9]*\),.*/\1/p' <<<"$submitted")
merge=$(sed -n 's/^merge: *job \([0-9]*\) .*/\1/p' <<<"$submitted")
[[ -n $array && -n $merge ]] || fail "no job ids in the submit script's output"

wait_until "shard 1 running with a finished file" running_with_a_file 1
scancel "${array}_1"
wait_until "shard 1 cancelled" finished "${array}_1"
[[ $(job_state "${array}_1") == CANCELLED ]] || fail "shard 1 ended $(job_state "${array}_1"), not CANCELLED"
echo "ci_slurm: cancelled shard 1 with $(files data-shards/shard-1) of $((count / 2)) files"
# A requeue (node failure, preemption) keeps the job id: the log must keep
# the first attempt's lines. Before the resubmission, so that its merge job
# waits for this task too. Slurm delays a requeued job; start it now.
# Requeue only once its first attempt has begun: on a busy machine Slurm
# may not have launched task 0 yet, and a task requeued before its start has
# one attempt, not two.
wait_until "shard 0 began its first attempt" attempt_logged 0
scontrol requeue "${array}_0"
wait_until "shard 0 requeued" pending "${array}_0"
# slurmd refuses to launch a job whose credential is from the same second
# as the requeue's revocation of the old one ("Job credential revoked":
# whole-second times), which is why Slurm itself delays a requeued job;
# start it now only once that second has passed.
sleep 2
scontrol update jobid="${array}_0" StartTime=now
resubmit=$(sed -n 's/^resubmit: //p' <<<"$submitted")
resubmitted=$(eval "${resubmit/<k>/1}")
echo "$resubmitted"
merge2=$(sed -n 's/^merge: *job \([0-9]*\) .*/\1/p' <<<"$resubmitted")
[[ -n $merge2 ]] || fail "no merge job id in the resubmission's output"

wait_until "merge job $merge2" finished "$merge2"
[[ $(job_state "$merge2") == COMPLETED ]] || fail "merge job $merge2 ended $(job_state "$merge2")"
wait_until "first merge job $merge cancelled" finished "$merge"
[[ $(job_state "$merge") == CANCELLED ]] ||
    fail "the first merge job (its shard 1 was cancelled) ended $(job_state "$merge"), not CANCELLED"
took=$((SECONDS - started))

diff -r "$T/single" data || fail "the merged dataset differs from the single-machine run"
[[ $(files data) == "$count" ]] || fail "$(files data) recordings merged, expected $count"
log0=data-shards/logs/generate-${array}_0.log
attempts=$(grep -c '^== rubsim generate: job .* attempt' "$log0")
[[ $attempts == 2 ]] || fail "$log0: $attempts attempt headers after a requeue, expected 2"
sha256sum data/manifest.jsonl "$T/single/manifest.jsonl"
echo "ci_slurm: OK: $count recordings in 2 shards, shard 1 cancelled and resubmitted," \
    "shard 0 requeued (log of 2 attempts); merged = single-machine run byte for byte;" \
    "submit to merged ${took} s, whole script ${SECONDS} s"
