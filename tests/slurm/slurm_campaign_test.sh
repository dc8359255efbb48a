#!/usr/bin/env bash
# A 20-mission campaign through a real one-node Slurm cluster on localhost
# (munged, slurmctld and slurmd from a slurm.conf generated in a temp dir),
# whose report must equal the local backend's for the same spec, wall times
# aside. Needs root (slurmd runs jobs as their user) and Debian's slurm-wlm
# and munge; exits 77 (ctest's skip) saying which is missing.
# Usage: slurm_campaign_test.sh BINARY_DIR SOURCE_DIR
set -euo pipefail
bin=$1 src=$2

skip() { echo "SKIPPED: $*"; exit 77; }
[[ $(id -u) -eq 0 ]] || skip "needs root to run munged, slurmctld and slurmd"
for tool in munged slurmctld slurmd sbatch squeue sinfo jq; do
  command -v "$tool" >/dev/null || skip "$tool is missing (scripts/install-deps.sh installs slurm-wlm, munge, jq)"
done

tmp=$(mktemp -d /tmp/plansim-slurm.XXXXXX)
pids=()
cleanup() {
  # munged forks into the background: its own pid file names it.
  [[ -f $tmp/munge-run/munged.pid ]] && pids+=("$(cat "$tmp/munge-run/munged.pid")")
  for pid in "${pids[@]}"; do kill "$pid" 2>/dev/null || true; done
  for pid in "${pids[@]}"; do wait "$pid" 2>/dev/null || true; done
  [[ ${KEEP:-0} == 1 ]] || rm -rf "$tmp"
}
trap cleanup EXIT
fail() { echo "FAILED: $*"; for f in "$tmp"/*.log; do echo "== $f"; tail -20 "$f"; done; exit 1; }

# munge: its own key, socket and files, so nothing of the host's is touched.
mkdir -p "$tmp/munge-key" "$tmp/munge-run" "$tmp/state" "$tmp/spool"
chmod 755 "$tmp" "$tmp/munge-run"  # the socket's folder must be reachable by all; the key's not
chmod 700 "$tmp/munge-key"
dd if=/dev/urandom of="$tmp/munge-key/munge.key" bs=1024 count=1 status=none
chmod 400 "$tmp/munge-key/munge.key"
munged --force --key-file="$tmp/munge-key/munge.key" --socket="$tmp/munge-run/munge.sock" \
  --pid-file="$tmp/munge-run/munged.pid" --log-file="$tmp/munged.log" --seed-file="$tmp/munge-key/seed" \
  || fail "munged did not start"

# A port no socket uses, in any state, and not $1 (bash alone: a bare Debian
# has no python3). Below the kernel's ephemeral range, so that no client
# connection of a test running beside this one takes it before slurmd binds
# it (a probe by connect() once passed a port a client held).
free_port() {
  local first ephemeral port hex
  read -r ephemeral _ < /proc/sys/net/ipv4/ip_local_port_range
  first=$(( ephemeral > 12000 ? 10000 : 1024 ))
  while :; do
    port=$(shuf -i "$first-$(( ephemeral - 1 ))" -n 1)
    [[ $port == "${1:-}" ]] && continue
    printf -v hex ':%04X ' "$port"
    grep -qs -- "$hex" /proc/net/tcp /proc/net/tcp6 || { echo "$port"; return; }
  done
}
host=$(hostname -s)
ctld_port=$(free_port)
cat > "$tmp/slurm.conf" <<CONF
ClusterName=plansimtest
SlurmctldHost=$host(127.0.0.1)
SlurmUser=root
SlurmdUser=root
SlurmctldPort=$ctld_port
SlurmdPort=$(free_port "$ctld_port")
AuthType=auth/munge
AuthInfo=socket=$tmp/munge-run/munge.sock
CredType=cred/munge
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/slurmctld.log
SlurmdLogFile=$tmp/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
ReturnToService=2
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
JobCompType=jobcomp/none
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
MaxArraySize=1001
NodeName=$host NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=plansim Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF=$tmp/slurm.conf
slurmctld -D -i > "$tmp/slurmctld.out.log" 2>&1 & pids+=($!)
slurmd -D > "$tmp/slurmd.out.log" 2>&1 & pids+=($!)
for _ in $(seq 100); do
  [[ $(sinfo -h -o %T 2>/dev/null) == idle ]] && break
  sleep 0.2
done
[[ $(sinfo -h -o %T 2>/dev/null) == idle ]] || fail "the node did not come up: $(sinfo 2>&1)"

# The exam reminder with a flaky notify (symbolic: the cost is Slurm's, not the sim's).
mkdir -p "$tmp/worlds/exam_flaky"
cat > "$tmp/worlds/exam_flaky/world.json" <<JSON
{"name": "exam_flaky", "domain": "$src/pddl/exam_reminder/domain_distance.pddl",
 "problem": "$src/pddl/exam_reminder/problem_distance.pddl",
 "controllers": {"notify_waypoint": {"type": "symbolic", "failure_probability": 0.4}, "*": {"type": "symbolic"}}}
JSON
cat > "$tmp/campaign.json" <<JSON
{"name": "slurm vs local", "seed": 3,
 "template": {"world": "exam_flaky", "goals": ["(notified wp1)", "(notified wp2)", "(notified wp3)"],
              "replan": {"max_replans": 4, "max_attempts_per_goal": 2, "retry_delay_s": 5}},
 "seeds": {"from": 1, "count": 10},
 "variants": [{"name": "none", "patch": {"replan": {"strategy": "none"}}},
              {"name": "alg1", "patch": {"replan": {"strategy": "on_failure"}}}]}
JSON

job=$("$bin/server/plansim-campaign" submit "$tmp/campaign.json" --slurm --out "$tmp/on_slurm" \
        --worlds "$tmp/worlds" --array-max 4 --partition plansim) || fail "submit failed"
echo "Slurm job $job"
for _ in $(seq 600); do
  [[ -z $(squeue -h -j "$job" 2>/dev/null) ]] && break
  sleep 0.5
done
[[ -z $(squeue -h -j "$job" 2>/dev/null) ]] || fail "job $job still queued or running after 300 s"
"$bin/server/plansim-campaign" run "$tmp/campaign.json" --out "$tmp/local" --jobs 2 --worlds "$tmp/worlds" \
  > /dev/null || fail "the local run failed"

strip='del(.wall_time_s) | .variants |= map(del(.wall_s))'
"$bin/server/plansim-campaign" report "$tmp/on_slurm" | jq -S "$strip" > "$tmp/slurm.json"
jq -S "$strip" "$tmp/local/report.json" > "$tmp/local.json"
[[ $(jq .finished "$tmp/slurm.json") == 20 ]] || fail "Slurm finished $(jq .finished "$tmp/slurm.json") of 20 missions"
diff -u "$tmp/local.json" "$tmp/slurm.json" || fail "the Slurm report differs from the local one"
echo "PASSED: 20 missions (and 2 baselines) on Slurm job $job; the report equals the local backend's"
