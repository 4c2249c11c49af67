#!/usr/bin/env bash
# The cluster path of docs/cluster.md, run for real on this machine:
#   - a one-node Slurm cluster (munged, slurmctld, slurmd on localhost) runs the job-array
#     script of docs/cluster.md as written there, on a small sweep, and the doc's merge line
#     joins its shards;
#   - the doc's GNU parallel lines do the same without a scheduler;
#   - both merged files must hold exactly the rows of one single-machine sweep.
# The doc's blocks are read from docs/cluster.md (the block after each
# `<!-- tests/cluster/slurm.sh ... -->` marker), so the doc cannot drift from what is tested.
# They run in a scratch directory whose problems/paper-sweep.toml is a 24-case sweep of
# 0.02 s drops, so that the doc's commands run verbatim in a few seconds.
#
# Needs root (it installs Debian's slurm-wlm, munge and parallel where missing). Takes about
# 45 s once the packages are there, most of it Slurm scheduling 16 tasks on 2 cores.
set -euo pipefail
repo="$(cd "$(dirname "$0")/../.." && pwd)"
cd "$repo"

log() { printf 'slurm.sh: %s\n' "$*" >&2; }
fail() {
  log "FAILED: $*"
  exit 1
}

missing=()
command -v munged >/dev/null 2>&1 || missing+=(munge)
command -v slurmctld >/dev/null 2>&1 || missing+=(slurm-wlm)
command -v parallel >/dev/null 2>&1 || missing+=(parallel)
if ((${#missing[@]})); then
  log "installing ${missing[*]}"
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${missing[@]}" >/dev/null
fi

# The binary that cargo test built and tested (.ci/run runs this script right after it); built
# here only when there is none, since a plain cargo build would recompile the dependencies.
[[ -x target/debug/rotordrop ]] || cargo build --profile test --bin rotordrop -q
export PATH="$repo/target/debug:$PATH"

scratch="$(mktemp -d /tmp/rotordrop-cluster.XXXXXX)"
pids=()
cleanup() {
  local status=$?
  for pid in "${pids[@]}"; do
    kill "$pid" 2>/dev/null || true
  done
  for pid in "${pids[@]}"; do
    wait "$pid" 2>/dev/null || true
  done
  if ((status != 0)); then
    for f in "$scratch"/*.log "$scratch"/work/logs/*; do
      [[ -f $f ]] && { log "--- $f"; tail -n 20 "$f" >&2; }
    done
  fi
  rm -rf "$scratch"
  exit "$status"
}
trap cleanup EXIT

# The fenced block that follows the marker line naming this script, occurrence $1 (1-based).
doc_block() {
  awk -v want="$1" '
    /^<!-- tests\/cluster\/slurm.sh / { seen++; next }
    seen == want && /^```/ { if (inside) exit; inside = 1; next }
    seen == want && inside { print }
  ' docs/cluster.md
}
job_script="$(doc_block 1)"
merge_line="$(doc_block 2)"
parallel_lines="$(doc_block 3)"
[[ $job_script == '#!/bin/bash'* ]] || fail "no job script found in docs/cluster.md"
[[ $merge_line == 'rotordrop merge'* ]] || fail "no merge line found in docs/cluster.md"
[[ $parallel_lines == parallel* ]] || fail "no GNU parallel lines found in docs/cluster.md"

# A scratch project: problems/paper-sweep.toml is a small sweep of the paper's own two-speed
# study.
work="$scratch/work"
mkdir -p "$work/problems"
cat >"$work/problems/paper-sweep.toml" <<EOF
extends = "$repo/problems/paper-sweep.toml"
[simulation]
duration_s = 0.02
[sweep]
[[sweep.axis]]
key = "buffer.stiffness_n_per_m"
min = 3.0e5
max = 3.0e6
points = 4
scale = "log"
[[sweep.axis]]
key = "buffer.damping_n_s_per_m"
min = 1000.0
max = 5000.0
points = 3
EOF
cd "$work"

rows() { tail -n +3 "$1" | sort; }
log "single-machine sweep"
rotordrop sweep problems/paper-sweep.toml --out single.csv >/dev/null
expected="$(rows single.csv)"
[[ $(wc -l <<<"$expected") -eq 24 ]] || fail "single-machine sweep has not 24 rows"

# ---- GNU parallel: the doc's lines as they stand (one thread per process: 8 on 2 cores).
log "GNU parallel"
mkdir -p "$scratch/home"
(
  cd "$work"
  export HOME="$scratch/home" RAYON_NUM_THREADS=1
  bash -euo pipefail -c "$parallel_lines" </dev/null >"$scratch/parallel.log" 2>&1
) || fail "the GNU parallel lines of docs/cluster.md failed"
[[ "$(rows sweep.csv)" == "$expected" ]] || fail "GNU parallel shards merged differ from the single-machine sweep"
rm -f sweep.csv shard-*.csv

# ---- Slurm: a one-node cluster on localhost, private to this run.
host="$(hostname)"
cpus="$(nproc)"
mkdir -p "$scratch/state" "$scratch/spool"
dd if=/dev/urandom of="$scratch/munge.key" bs=1024 count=1 status=none
chmod 400 "$scratch/munge.key"
munge_socket="$scratch/munge.socket"
munged --force --foreground --key-file="$scratch/munge.key" --socket="$munge_socket" \
  --pid-file="$scratch/munged.pid" --log-file="$scratch/munged.log" \
  --seed-file="$scratch/munge.seed" >/dev/null 2>&1 &
pids+=($!)

# Ports away from Slurm's defaults, so that a cluster already on this machine is not touched.
cat >"$scratch/slurm.conf" <<EOF
ClusterName=rotordrop-ci
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=16817
SlurmdPort=16818
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$munge_socket
CryptoType=crypto/munge
StateSaveLocation=$scratch/state
SlurmdSpoolDir=$scratch/spool
SlurmctldPidFile=$scratch/slurmctld.pid
SlurmdPidFile=$scratch/slurmd.pid
SlurmctldLogFile=$scratch/slurmctld.log
SlurmdLogFile=$scratch/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
MpiDefault=none
ReturnToService=2
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=1 State=UNKNOWN
PartitionName=ci Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF="$scratch/slurm.conf"

for _ in $(seq 50); do [[ -S $munge_socket ]] && break; sleep 0.1; done
[[ -S $munge_socket ]] || fail "munged did not start"
slurmctld -D -f "$SLURM_CONF" >/dev/null 2>&1 &
pids+=($!)
slurmd -D -f "$SLURM_CONF" >/dev/null 2>&1 &
pids+=($!)

log "waiting for the node"
for _ in $(seq 120); do
  state="$(sinfo -h -n "$host" -o %T 2>/dev/null || true)"
  [[ $state == idle* ]] && break
  sleep 0.5
done
[[ $state == idle* ]] || fail "node not idle after 60 s (state: ${state:-none})"

log "submitting the job array of docs/cluster.md"
printf '%s\n' "$job_script" >sweep.sbatch
# The doc's submission line, with the one option a 2-core node needs: the script asks for 8 CPUs
# per task, and options given to sbatch override its #SBATCH lines.
mkdir -p logs
timeout 180 sbatch --wait --cpus-per-task=1 sweep.sbatch >"$scratch/sbatch.log" 2>&1 ||
  fail "the job array did not complete: $(cat "$scratch/sbatch.log")"
shards=(results/shard-*.csv)
[[ ${#shards[@]} -eq 16 ]] || fail "expected 16 shard files, found ${#shards[@]}"

log "merging with the doc's line"
bash -euo pipefail -c "$merge_line" >"$scratch/merge.log" 2>&1 ||
  fail "the merge line of docs/cluster.md failed: $(cat "$scratch/merge.log")"
[[ "$(rows sweep.csv)" == "$expected" ]] || fail "Slurm shards merged differ from the single-machine sweep"

log "passed: the Slurm job array and GNU parallel each reproduce the single-machine sweep"
