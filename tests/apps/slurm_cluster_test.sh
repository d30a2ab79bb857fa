#!/usr/bin/env bash
# grasp-bench on a real Slurm cluster: a one-node cluster started here (munged, slurmctld and
# slurmd on localhost, 2 CPUs, a fresh munge key, every spool, state and log file under a
# temporary directory, no system file changed), the job script of docs/grasp-bench.md
# submitted as it stands there (`sbatch --array`), the shards merged and compared with a
# single-process run of the same meshes (every column but stage seconds and peak memory).
# Then the fault cases on the real scheduler: a task cancelled mid-run (`scancel`) and
# resubmitted, and a task requeued mid-run (`scontrol requeue`): no row lost, none doubled.
# Every daemon it started is stopped by its PID at the end, and the directory removed.
# Usage: slurm_cluster_test.sh APPS_DIR SOURCE_DIR SHARED_MESHES
set -u
# shellcheck source=tests/apps/cli_harness.sh
source "$(dirname "$0")/cli_harness.sh"
apps=$(cd "$1" && pwd)
src=$(cd "$2" && pwd)
shared=$(cd "$3" && pwd)
bin=$apps/grasp-bench

for tool in munged slurmctld slurmd sbatch squeue scancel scontrol; do
  command -v "$tool" >/dev/null || { echo "FAIL $tool is missing: scripts/install-deps.sh installs slurm-wlm and munge"; exit 1; }
done

# --- The cluster -------------------------------------------------------------------------
c=$tmp/cluster
mkdir -p "$c/state" "$c/spool" "$c/log"
pids=()
stop_cluster() {
  # Jobs first (their slurmstepd belongs to slurmd), then the daemons, each by its PID.
  if [ -n "${SLURM_CONF:-}" ] && [ ${#pids[@]} -ge 3 ]; then
    scancel --quiet --full --user="$(id -un)" 2>/dev/null
    for _ in $(seq 100); do [ -z "$(squeue -h 2>/dev/null)" ] && break; sleep 0.1; done
  fi
  for pid in "${pids[@]}"; do kill "$pid" 2>/dev/null; done
  for pid in "${pids[@]}"; do
    for _ in $(seq 100); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$pid" 2>/dev/null
    wait "$pid" 2>/dev/null
  done
  rm -rf "$tmp"
}
trap stop_cluster EXIT
die() {
  echo "FAIL $1"
  for f in "$c"/log/*; do echo "--- $f"; tail -n 15 "$f"; done
  exit 1
}

# Two free TCP ports (controller, node daemon) so that parallel runs do not collide.
free_port() {
  local p
  while :; do
    p=$((20000 + RANDOM % 40000))
    ss -Htln "sport = :$p" 2>/dev/null | grep -q . || { echo "$p"; return; }
  done
}
ctld_port=$(free_port)
slurmd_port=$(free_port)
[ "$slurmd_port" = "$ctld_port" ] && slurmd_port=$((ctld_port + 1))

head -c 1024 /dev/urandom >"$c/munge.key"
chmod 400 "$c/munge.key"
munged -F --force --key-file="$c/munge.key" --socket="$c/munge.socket" --pid-file="$c/munged.pid" \
  --log-file="$c/log/munged.log" --seed-file="$c/munged.seed" >"$c/log/munged.out" 2>&1 &
pids+=($!)
for _ in $(seq 100); do [ -S "$c/munge.socket" ] && break; sleep 0.1; done
[ -S "$c/munge.socket" ] || die "munged did not start"

user=$(id -un)
cat >"$c/slurm.conf" <<EOF
ClusterName=grasp-test
SlurmctldHost=localhost
SlurmUser=$user
SlurmdUser=$user
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
AuthType=auth/munge
CredType=cred/munge
# cred_expire: how long a requeued job waits before it may start again (default 120 s).
AuthInfo=socket=$c/munge.socket,cred_expire=10
StateSaveLocation=$c/state
SlurmdSpoolDir=$c/spool
SlurmctldPidFile=$c/slurmctld.pid
SlurmdPidFile=$c/slurmd.pid
SlurmctldLogFile=$c/log/slurmctld.log
SlurmdLogFile=$c/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/builtin
# sched_interval: the scheduler's pass over pending jobs (default 60 s).
SchedulerParameters=sched_interval=1
ReturnToService=2
NodeName=localhost NodeAddr=127.0.0.1 CPUs=2 RealMemory=4096 State=UNKNOWN
PartitionName=grasp Nodes=localhost Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF=$c/slurm.conf
slurmctld -D -i -f "$SLURM_CONF" >"$c/log/slurmctld.out" 2>&1 &
pids+=($!)
slurmd -D -N localhost -f "$SLURM_CONF" >"$c/log/slurmd.out" 2>&1 &
pids+=($!)
for _ in $(seq 300); do
  [ "$(sinfo -h -N -o %t 2>/dev/null)" = "idle" ] && break
  sleep 0.1
done
[ "$(sinfo -h -N -o %t 2>/dev/null)" = "idle" ] || die "the node did not come up: $(sinfo 2>&1)"
ok

# --- The job script, from the docs -------------------------------------------------------
job=$tmp/grasp-bench.sbatch
awk '/^### A Slurm job array/ {section = 1; next}
     section && /^```bash$/ && !done {inside = 1; next}
     inside && /^```$/ {inside = 0; done = 1}
     inside {print}' "$src/docs/grasp-bench.md" >"$job"
grep -q '^#SBATCH --array' "$job" || die "no job script under '### A Slurm job array' in docs/grasp-bench.md"

# --- The reference: one process over the 36 YCB meshes -----------------------------------
unset SHARDS
export PATH="$apps:$PATH"  # the job finds grasp-bench on the PATH it inherits
opts=(--include 'ycb_*' --fingers 3 --seed 1)
[ "$(run "$shared" "${opts[@]}" --threads 2 --out "$tmp/single.csv" --json "$tmp/single.json" -q)" -eq 0 ] \
  || die "the single-process run: $(cat "$tmp/err")"
[ "$(jq '.rows | length' "$tmp/single.json")" -eq 36 ] || die "the single-process run has $(jq '.rows | length' "$tmp/single.json") rows, not 36"
reference=$(stable_rows "$tmp/single.json")

# merged_equals_reference NAME DIR: merges DIR/shard-*.csv and compares with the reference.
merged_equals_reference() {
  [ "$(run merge "$2"/shard-*.csv --out "$tmp/$1.csv" --json "$tmp/$1.json")" -eq 0 ] \
    && jq -e '.complete' "$tmp/$1.json" >/dev/null \
    && [ "$(stable_rows "$tmp/$1.json")" = "$reference" ]
}
# task_state JOB_TASK: its Slurm state (PENDING, RUNNING, COMPLETED, ...), or nothing when gone.
task_state() { scontrol -o show job "$1" 2>/dev/null | grep -o 'JobState=[A-Z_]*' | head -n 1 | cut -d= -f2; }
# wait_rows FILE ROWS: until FILE has at least ROWS rows (up to 120 s).
wait_rows() {
  for _ in $(seq 1200); do
    [ -f "$1" ] && [ $(($(wc -l <"$1") - 1)) -ge "$2" ] && return 0
    sleep 0.1
  done
  return 1
}
# wait_gone JOB: until no task of JOB is pending or running (up to 300 s).
wait_gone() {
  for _ in $(seq 3000); do
    [ -z "$(squeue -h -j "$1" 2>/dev/null)" ] && return 0
    sleep 0.1
  done
  return 1
}
rows_of() { echo $(($(wc -l <"$1") - 1)); }
# submit_and_wait SBATCH_ARGS...: submits, waits until the job has left the queue, and
# succeeds when every task of it COMPLETED (sbatch --wait polls every 30 s or so: slower).
submit_and_wait() {
  local id
  id=$(sbatch --parsable "$@") || return 1
  wait_gone "$id" || return 1
  ! scontrol -o show job "$id" | grep -v -q 'JobState=COMPLETED'
}

# --- 1. The job array as documented: 4 shards ---------------------------------------------
cd "$tmp" || exit 1
if submit_and_wait --array=1-4 --output="$c/log/array-%a.out" "$job" "$shared" "$tmp/array" "${opts[@]}" \
   && [ "$(ls "$tmp/array" | wc -l)" -eq 4 ] && merged_equals_reference array "$tmp/array"; then
  ok
else
  fail "4-task job array merged against one process: $(cat "$tmp/err" "$c"/log/array-*.out | tail -n 20)"
fi

# --- 2. A task cancelled mid-run, resubmitted alone ---------------------------------------
# One CPU per task: both tasks run at once, each on one thread, 18 meshes each.
id=$(sbatch --parsable --array=1-2 --cpus-per-task=1 --output="$c/log/cancel-%a.out" "$job" "$shared" "$tmp/cancel" "${opts[@]}")
if wait_rows "$tmp/cancel/shard-1.csv" 3; then
  scancel "${id}_1"
  for _ in $(seq 300); do [ "$(task_state "${id}_1")" = CANCELLED ] && break; sleep 0.1; done
fi
state=$(task_state "${id}_1")
at_cancel=$(rows_of "$tmp/cancel/shard-1.csv" 2>/dev/null || echo 0)
wait_gone "$id"
if [ "$state" = CANCELLED ] && [ "$at_cancel" -ge 3 ] && [ "$at_cancel" -lt 18 ] \
   && SHARDS=2 submit_and_wait --array=1 --cpus-per-task=1 --output="$c/log/cancel-again.out" "$job" "$shared" "$tmp/cancel" "${opts[@]}" \
   && [ "$(rows_of "$tmp/cancel/shard-1.csv")" -eq 18 ] && merged_equals_reference cancel "$tmp/cancel"; then
  ok
else
  fail "scancel mid-run ($state with $at_cancel of 18 rows), resubmitted with --resume: $(cat "$tmp/err" "$c"/log/cancel-*.out | tail -n 20)"
fi

# --- 3. A task requeued mid-run -----------------------------------------------------------
id=$(sbatch --parsable --array=1-2 --cpus-per-task=1 --output="$c/log/requeue-%a.out" --open-mode=append "$job" "$shared" "$tmp/requeue" "${opts[@]}")
at_requeue=0
if wait_rows "$tmp/requeue/shard-2.csv" 3; then
  scontrol requeue "${id}_2"
  for _ in $(seq 100); do [ "$(task_state "${id}_2")" = PENDING ] && break; sleep 0.1; done
  at_requeue=$(rows_of "$tmp/requeue/shard-2.csv")
fi
wait_gone "$id"
restarts=$(scontrol -o show job "${id}_2" 2>/dev/null | grep -o 'Restarts=[0-9]*' | cut -d= -f2)
if [ "${restarts:-0}" -ge 1 ] && [ "$at_requeue" -ge 3 ] && [ "$at_requeue" -lt 18 ] \
   && [ "$(task_state "${id}_2")" = COMPLETED ] && [ "$(task_state "${id}_1")" = COMPLETED ] \
   && merged_equals_reference requeue "$tmp/requeue"; then
  ok
else
  fail "scontrol requeue mid-run (${restarts:-no} restarts, $at_requeue of 18 rows at the requeue; tasks $(task_state "${id}_1"), $(task_state "${id}_2"); $(rows_of "$tmp/requeue/shard-2.csv") rows now): $(cat "$tmp/err" "$c"/log/requeue-*.out | tail -n 20)"
fi

finish
