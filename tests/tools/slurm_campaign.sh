#!/usr/bin/env bash
# `flowlayer campaign slurm` against a real Slurm: a single-node cluster of its own (munged,
# slurmctld and slurmd with their key, socket, ports, state, spool and logs in a temporary
# directory; the system's Slurm and MUNGE configuration is neither read nor changed), then
#  1. tests/tools/data/slurm_campaign.toml (2 runs) through sbatch: both array tasks complete,
#     every record done with finite KPIs, `campaign status` all done, `campaign run` on the same
#     directory runs nothing again;
#  2. the same runs, longer: array task 1 gets USR1 as Slurm sends it before the time limit
#     (--signal=B:USR1@120), writes a checkpoint and requeues itself, continuing from it; task 2
#     is cancelled (scancel: TERM) and leaves a checkpoint; sbatch of the same script again
#     continues it and leaves the finished run alone. Both records done after two executions.
# Every daemon and job process is stopped and the directory removed on any exit (each daemon
# also runs under `timeout`). Exit 77, a ctest skip, without munged, slurmctld, slurmd or sbatch,
# or when not root (slurmd).
#
#   tests/tools/slurm_campaign.sh FLOWLAYER_EXE SOURCE_DIR
set -euo pipefail
fl=$(realpath "$1")
src=$(realpath "$2")
export PATH="$PATH:/usr/sbin:/sbin"
for t in munged munge unmunge slurmctld slurmd sbatch squeue scontrol scancel sinfo; do
  command -v "$t" >/dev/null || {
    echo "SKIP: $t is not installed (Debian: apt-get install slurm-wlm munge)"
    exit 77
  }
done
[ "$(id -u)" -eq 0 ] || {
  echo "SKIP: the test's own slurmd must run as root"
  exit 77
}

t0=$SECONDS
limit=250 # [s] every daemon's life at most (ctest's timeout: 240 s)
tmp=$(mktemp -d "${TMPDIR:-/tmp}/flowlayer-slurm.XXXXXX")
mkdir -p "$tmp"/{munge,state,spool,log,run}
daemons=()

# The processes of this test's cluster: each was started from this script with SLURM_CONF
# set to its own slurm.conf (the daemons, slurmstepd, the job scripts, the runs).
own_pids() {
  local e p
  for e in /proc/[0-9]*/environ; do
    p=${e#/proc/}
    p=${p%/environ}
    if [ "$p" = "$$" ] || [ "$p" = "$BASHPID" ]; then continue; fi
    { tr '\0' '\n' <"$e"; } 2>/dev/null | grep -qxF "SLURM_CONF=$tmp/slurm.conf" && echo "$p"
  done
  return 0
}

cleanup() {
  local rc=$? deadline p
  trap - EXIT INT TERM
  set +e
  if [ -n "${SLURM_CONF:-}" ]; then
    timeout 10 scancel --quiet --user=root 2>/dev/null
    deadline=$((SECONDS + 15))
    while [ -n "$(timeout 5 squeue -h -o %i 2>/dev/null)" ] && ((SECONDS < deadline)); do sleep 0.5; done
  fi
  for p in "${daemons[@]}"; do kill -TERM "$p" 2>/dev/null; done
  deadline=$((SECONDS + 10))
  for p in "${daemons[@]}"; do
    while kill -0 "$p" 2>/dev/null && ((SECONDS < deadline)); do sleep 0.2; done
  done
  for p in "${daemons[@]}" $(own_pids); do kill -KILL "$p" 2>/dev/null; done
  if [ "$rc" -ne 0 ] && [ "$rc" -ne 77 ]; then
    for f in "$tmp"/log/*.log "$tmp"/c*/runs/slurm-*.out; do
      [ -f "$f" ] && { echo "== ${f#"$tmp"/}"; tail -n 30 "$f"; }
    done
  fi
  rm -rf "$tmp"
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 143' INT TERM

fail() {
  echo "slurm campaign: $*" >&2
  exit 1
}

# Two free TCP ports (nothing listening on them).
listening() { awk -v p="$(printf '%04X' "$1")" '$4 == "0A" && substr($2, length($2) - 3) == p' /proc/net/tcp /proc/net/tcp6 2>/dev/null | grep -q .; }
ctld_port=0
for _ in $(seq 50); do
  p=$((20000 + RANDOM % 30000))
  listening "$p" || listening $((p + 1)) || {
    ctld_port=$p
    break
  }
done
[ "$ctld_port" -ne 0 ] || fail "no free port"
slurmd_port=$((ctld_port + 1))

# MUNGE: a key of its own and a socket in the directory.
sock=$tmp/munge/munge.socket
head -c 1024 /dev/urandom >"$tmp/munge/munge.key"
chmod 400 "$tmp/munge/munge.key"
timeout -k 5 "$limit" munged --foreground --force --socket="$sock" --key-file="$tmp/munge/munge.key" \
  --pid-file="$tmp/munge/munged.pid" --log-file="$tmp/log/munged.log" --seed-file="$tmp/munge/munged.seed" \
  >"$tmp/log/munged.out" 2>&1 &
daemons+=($!)
for _ in $(seq 100); do
  [ -S "$sock" ] && break
  sleep 0.1
done
munge -n -S "$sock" | unmunge -S "$sock" >/dev/null || fail "munged does not answer on its socket"

# Slurm: one node, this machine's CPUs (slurmd -C, memory left out), one partition.
node=$(slurmd -C | head -n 1 | sed -E 's/^NodeName=[^ ]+/NodeName=localhost NodeAddr=127.0.0.1/; s/ RealMemory=[0-9]+//')
cat >"$tmp/slurm.conf" <<EOF
ClusterName=flowlayer-test
SlurmctldHost=localhost
SlurmUser=root
SlurmdUser=root
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$sock,cred_expire=10
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/run/slurmctld.pid
SlurmdPidFile=$tmp/run/slurmd.pid
SlurmctldLogFile=$tmp/log/slurmctld.log
SlurmdLogFile=$tmp/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/builtin
SchedulerParameters=sched_interval=1
MpiDefault=none
MailProg=/bin/true
ReturnToService=2
MinJobAge=300
KillWait=10
InactiveLimit=0
$node State=UNKNOWN
PartitionName=flowlayer Nodes=localhost Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF=$tmp/slurm.conf
timeout -k 5 "$limit" slurmctld -D -i -f "$SLURM_CONF" >"$tmp/log/slurmctld.out" 2>&1 &
daemons+=($!)
timeout -k 5 "$limit" slurmd -D -N localhost -f "$SLURM_CONF" >"$tmp/log/slurmd.out" 2>&1 &
daemons+=($!)
for _ in $(seq 60); do
  [ "$(timeout 5 sinfo -h -n localhost -o %T 2>/dev/null)" = idle ] && break
  sleep 0.5
done
[ "$(timeout 5 sinfo -h -n localhost -o %T 2>/dev/null)" = idle ] || fail "the node did not come up idle"
echo "slurm campaign: cluster up in $((SECONDS - t0)) s (ports $ctld_port, $slurmd_port)"

# Job state of array task $1 (JOB_TASK): "STATE RESTARTS EXIT".
task_state() {
  timeout 10 scontrol -o show job "$1" 2>/dev/null |
    sed -nE 's/.*JobState=([A-Z_]+).* Restarts=([0-9]+).* ExitCode=([0-9:]+).*/\1 \2 \3/p' | head -n 1
}
# Wait (at most $2 s) until every task of array job $1 has ended.
wait_job() {
  local deadline=$((SECONDS + $2)) states
  while :; do
    states=$(timeout 10 scontrol -o show job "$1" 2>/dev/null | grep -oE 'JobState=[A-Z_]+' | sort -u)
    if [ -n "$states" ] && ! grep -qvE '=(COMPLETED|FAILED|CANCELLED|TIMEOUT|NODE_FAIL|OUT_OF_MEMORY|BOOT_FAIL|DEADLINE|PREEMPTED)$' <<<"$states"; then
      return 0
    fi
    ((SECONDS < deadline)) || {
      timeout 10 scontrol -o show job "$1"
      fail "job $1 not finished after $2 s"
    }
    sleep 0.5
  done
}
# Field $3 of DIR/runs/ID/record.json ($1, $2): a number or a quoted string, as written.
record_field() { sed -nE "s/^  \"$3\": (.*[^,]),?$/\\1/p" "$1/runs/$2/record.json"; }
check_done() { # DIR ID EXECUTIONS
  [ -f "$1/runs/$2/record.json" ] || fail "$2: no record"
  [ "$(record_field "$1" "$2" status)" = '"done"' ] || fail "$2: not done: $(cat "$1/runs/$2/record.json")"
  [ "$(record_field "$1" "$2" executions)" = "$3" ] || fail "$2: not $3 executions: $(cat "$1/runs/$2/record.json")"
}
# Every KPI (the columns after the seed) of every run finite in `campaign report`'s runs.csv.
check_kpis() {
  "$fl" campaign report "$1" --out "$tmp/report" >/dev/null
  awk -F, 'NR == 1 { for (i = 1; i <= NF; ++i) if (kpi) k[i] = $i; else kpi = $i == "seed"; next }
           { for (i in k) if ($i !~ /^-?[0-9.]+([eE][-+]?[0-9]+)?$/) { print "not finite: " k[i] " of " $1 ": " $i; bad = 1 } }
           END { exit bad || NR != 3 }' "$tmp/report/runs.csv" || fail "KPIs: $(cat "$tmp/report/runs.csv")"
}
status_is() { # DIR DONE RESUMABLE
  local want="{\"done\":$2,\"failed\":0,\"not_started\":0,\"resumable\":$3,\"total\":2}"
  [ "$("$fl" campaign status "$1" --json)" = "$want" ] || fail "status of $1: $("$fl" campaign status "$1" --json), not $want"
}

# 1. The campaign through sbatch, uninterrupted.
file=$src/tests/tools/data/slurm_campaign.toml
c1=$tmp/c1
"$fl" campaign slurm "$file" --dir "$c1" --out "$tmp/c1.sbatch" --time 00:10:00 --partition flowlayer >/dev/null
t1=$SECONDS
job=$(sbatch --parsable "$tmp/c1.sbatch")
wait_job "$job" 120
for task in 1 2; do
  [ "$(task_state "${job}_$task")" = "COMPLETED 0 0:0" ] || fail "task $task: $(task_state "${job}_$task")"
done
mapfile -t ids <"$c1/ids.txt"
[ ${#ids[@]} -eq 2 ] || fail "ids.txt: ${ids[*]}"
for id in "${ids[@]}"; do check_done "$c1" "$id" 1; done
check_kpis "$c1"
status_is "$c1" 2 0
echo "slurm campaign: 2 array tasks done in $((SECONDS - t1)) s"
sums=$(cat "$c1"/runs/*/record.json "$c1"/runs/*/executions.log | md5sum)
out=$("$fl" campaign run "$file" --dir "$c1" --workers 1 2>&1) || fail "campaign run again: $out"
grep -q "campaign: 2 done, 0 failed, 0 pending" <<<"$out" || fail "campaign run again: $out"
[ "$(cat "$c1"/runs/*/record.json "$c1"/runs/*/executions.log | md5sum)" = "$sums" ] || fail "campaign run again ran a run"

# 2. Longer runs: task 1 warned before its time limit (requeued, resumed), task 2 cancelled
# (resumed by sbatch of the same script).
c2=$tmp/c2
sed -E 's/^protocol\.rotation_time = .*/protocol.rotation_time = 1.0/' "$file" >"$tmp/long.toml"
grep -q '^protocol.rotation_time = 1.0$' "$tmp/long.toml" || fail "long.toml"
"$fl" campaign slurm "$tmp/long.toml" --dir "$c2" --out "$tmp/c2.sbatch" --time 00:10:00 >/dev/null
mapfile -t ids <"$c2/ids.txt"
t2=$SECONDS
job=$(sbatch --parsable "$tmp/c2.sbatch")
deadline=$((SECONDS + 60))
until [ -f "$c2/runs/${ids[0]}/run.h5.ckpt" ] && [ -f "$c2/runs/${ids[1]}/run.h5.ckpt" ]; do
  ((SECONDS < deadline)) || fail "no checkpoints after 60 s: $(ls -R "$c2/runs")"
  if [ -f "$c2/runs/${ids[0]}/record.json" ] || [ -f "$c2/runs/${ids[1]}/record.json" ]; then
    fail "a run ended before its first checkpoint was seen"
  fi
  sleep 0.2
done
scancel --signal=USR1 --batch "${job}_1"
scancel "${job}_2"
wait_job "$job" 120
[ "$(task_state "${job}_1")" = "COMPLETED 1 0:0" ] || fail "task 1 (USR1): $(task_state "${job}_1"), not requeued once and completed"
[ "$(task_state "${job}_2" | cut -d' ' -f1)" = CANCELLED ] || fail "task 2 (scancel): $(task_state "${job}_2")"
check_done "$c2" "${ids[0]}" 2
resumed=$(sed -n 2p "$c2/runs/${ids[0]}/executions.log" | cut -d' ' -f2)
awk -v t="$resumed" 'BEGIN { exit !(t > 0) }' || fail "${ids[0]}: not resumed from a checkpoint: $(cat "$c2/runs/${ids[0]}/executions.log")"
[ ! -f "$c2/runs/${ids[1]}/record.json" ] || fail "${ids[1]}: a record after scancel"
status_is "$c2" 1 1
sum1=$(md5sum <"$c2/runs/${ids[0]}/record.json")
job=$(sbatch --parsable "$tmp/c2.sbatch")
wait_job "$job" 120
for task in 1 2; do
  [ "$(task_state "${job}_$task")" = "COMPLETED 0 0:0" ] || fail "resubmitted task $task: $(task_state "${job}_$task")"
done
[ "$(md5sum <"$c2/runs/${ids[0]}/record.json")" = "$sum1" ] || fail "the resubmission ran the finished run again"
check_done "$c2" "${ids[1]}" 2
check_kpis "$c2"
status_is "$c2" 2 0
echo "slurm campaign: requeue and resubmission done in $((SECONDS - t2)) s"
echo "slurm campaign: ok in $((SECONDS - t0)) s"
