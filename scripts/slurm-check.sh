#!/usr/bin/env bash
# Runs docs/slurm/abcirl-array.sbatch under a real Slurm: brings up a one-node cluster on this
# machine (munged, slurmctld and slurmd on localhost, no cgroups), submits one small
# experiment as a job array of shards with the dependent merge job exactly as docs/scale-out.md
# says, waits (bounded), compares the merged result byte for byte (timings.csv.zst apart: wall-clock
# times) with an unsharded run, checks the two failure paths the docs describe (no logs/; one
# task rerun alone), and shuts the cluster down.
#
#   bash scripts/slurm-check.sh            # after scripts/build.sh; as root (installs packages)
#
# Environment: SLURM_CHECK_SHARDS (array tasks, 2..4, default 2), SLURM_CHECK_TIMEOUT (seconds
# to wait for all jobs, default 600), SLURM_CHECK_KEEP=1 keeps the work folder for inspection.
# The cluster uses its own ports (16817/16818), configuration and state under a temporary
# folder, so it touches no system-wide Slurm setup; it needs root (slurmd starts the job steps
# as the submitting user).
set -euo pipefail
repo="$(cd "$(dirname "$0")/.." && pwd)"
shards="${SLURM_CHECK_SHARDS:-2}"  # 2..4: the experiment has 4 runs
timeout="${SLURM_CHECK_TIMEOUT:-600}"
abcirl="$repo/build/experiments/abcirl"
[ "$shards" -ge 2 ] && [ "$shards" -le 4 ] ||
  { echo "slurm-check: SLURM_CHECK_SHARDS = '$shards': expected 2..4" >&2; exit 2; }
[ -x "$abcirl" ] || { echo "slurm-check: $abcirl missing: run scripts/build.sh first" >&2; exit 2; }
[ "$(id -u)" -eq 0 ] || { echo "slurm-check: needs root (slurmd, munged)" >&2; exit 2; }
bash "$repo/scripts/setup.sh" "$repo/third_party/packages-slurm"

work="$(mktemp -d /tmp/abcirl-slurm-check.XXXXXX)"
state="$work/slurm"
mkdir -p "$state/ctld" "$state/d" "$state/munge" "$state/munge-key"
host="$(hostname -s)"
munged_pid=""
cleanup() {
  local status=$?
  # Stop what this script started, by pid file, and nothing else.
  if [ -f "$state/slurm.conf" ]; then
    SLURM_CONF="$state/slurm.conf" scontrol shutdown >/dev/null 2>&1 || true
    for pid_file in "$state/slurmctld.pid" "$state/slurmd.pid"; do
      for _ in $(seq 50); do
        [ -f "$pid_file" ] && kill -0 "$(cat "$pid_file")" 2>/dev/null || break
        sleep 0.2
      done
      [ -f "$pid_file" ] && kill "$(cat "$pid_file")" 2>/dev/null || true
    done
  fi
  [ -n "$munged_pid" ] && kill "$munged_pid" 2>/dev/null || true
  if [ "$status" -ne 0 ]; then
    for log in "$state"/*.log "$work"/logs/* "$work"/slurm-*.out; do
      [ -f "$log" ] && { echo "---- $log" >&2; tail -n 30 "$log" >&2; }
    done
  fi
  if [ "${SLURM_CHECK_KEEP:-0}" = 1 ] || [ "$status" -ne 0 ]; then
    echo "slurm-check: work folder kept: $work" >&2
  else
    rm -rf "$work"
  fi
  exit "$status"
}
trap cleanup EXIT

# munge: its own key and socket, so that no system munged is needed or disturbed.
dd if=/dev/urandom of="$state/munge-key/munge.key" bs=1024 count=1 status=none
chmod 400 "$state/munge-key/munge.key"
chmod 700 "$state/munge-key"
chmod 755 "$state/munge"
munged --force --key-file="$state/munge-key/munge.key" --socket="$state/munge/socket" \
  --pid-file="$state/munge/munged.pid" --log-file="$state/munge.log" \
  --seed-file="$state/munge/seed"
for _ in $(seq 50); do [ -s "$state/munge/munged.pid" ] && break; sleep 0.1; done
munged_pid="$(cat "$state/munge/munged.pid")"

cpus="$(nproc)"
memory_mb="$(awk '/MemTotal/ {print int($2 / 1024 / 2)}' /proc/meminfo)"
cat >"$state/slurm.conf" <<EOF
ClusterName=abcirl-check
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=16817
SlurmdPort=16818
SlurmUser=root
AuthType=auth/munge
AuthInfo=socket=$state/munge/socket
CredType=cred/munge
StateSaveLocation=$state/ctld
SlurmdSpoolDir=$state/d
SlurmctldPidFile=$state/slurmctld.pid
SlurmdPidFile=$state/slurmd.pid
SlurmctldLogFile=$state/slurmctld.log
SlurmdLogFile=$state/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
ReturnToService=2
MinJobAge=600
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$memory_mb State=UNKNOWN
PartitionName=check Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF="$state/slurm.conf"
slurmctld
slurmd
for _ in $(seq 100); do
  grep -qx idle <<<"$(sinfo -h -o '%T' 2>/dev/null)" && break
  sleep 0.3
done
grep -qx idle <<<"$(sinfo -h -o '%T')" || { echo "slurm-check: the node did not come up" >&2; exit 1; }
echo "slurm-check: one-node cluster up ($host, $cpus CPUs, $memory_mb MB)"

# A small experiment: 2 AIs x 2 obstacle sets, 200 transitions, every registered method.
cd "$work"
ln -s "$repo/build" build
cat >small.json <<'EOF'
{
  "name": "slurm-check",
  "description": "scripts/slurm-check.sh: a small Experiment 2",
  "ais": [ { "sigma": 0.55, "alpha": 0.72 }, { "sigma": 1.40, "alpha": 0.75 } ],
  "obstacle_sets": [1, 2],
  "max_transitions": 200,
  "secondary": { "alpha": 1.0 },
  "snapshot_steps": [100]
}
EOF

deadline=$((SECONDS + timeout))
wait_for() {  # job ids: until none is queued or running, within the deadline
  # (here-strings, not pipes: grep -q stops early and pipefail would count the writer's SIGPIPE)
  while grep -q . <<<"$(squeue -h -j "$(IFS=,; echo "$*")" 2>/dev/null)"; do
    if [ "$SECONDS" -ge "$deadline" ]; then
      echo "slurm-check: jobs $* still queued after ${timeout} s" >&2
      squeue >&2 || true
      scancel "$@" || true
      exit 1
    fi
    sleep 1
  done
}
job_states() {  # the distinct end states of a job's tasks, e.g. "COMPLETED "
  scontrol show job -o "$1" | tr ' ' '\n' | sed -n 's/^JobState=//p' | sort -u | tr '\n' ' '
}

# What the sbatch file's header warns of: without logs/ the tasks fail (no folder for --output).
early="$(sbatch --parsable --array=1-1 "$repo/docs/slurm/abcirl-array.sbatch" small.json)"
wait_for "${early%%;*}"
early_state="$(job_states "${early%%;*}")"
[ "$early_state" != "COMPLETED " ] ||
  { echo "slurm-check: a job array without logs/ completed; fix the warning" >&2; exit 1; }
[ ! -e shards ] || { echo "slurm-check: a task without logs/ ran" >&2; exit 1; }
echo "slurm-check: without logs/ the array task ends $early_state(as the sbatch file warns)"

# docs/scale-out.md, "On a Slurm cluster", as written there (from this folder; the config file
# small.json holds the experiment "slurm-check").
started=$SECONDS
mkdir -p logs
array=$(sbatch --parsable --array=1-"$shards" "$repo/docs/slurm/abcirl-array.sbatch" \
  small.json)
array="${array%%;*}"
merge=$(sbatch --parsable --dependency=afterok:"$array" --output=logs/abcirl-merge-%j.out --wrap \
  "build/experiments/abcirl merge --out results/slurm-check shards/small-*/slurm-check")
merge="${merge%%;*}"
echo "slurm-check: array job $array ($shards tasks), merge job $merge"
wait_for "$array" "$merge"
for job in "$array" "$merge"; do
  states="$(job_states "$job")"
  [ "$states" = "COMPLETED " ] || { echo "slurm-check: job $job ended $states" >&2; exit 1; }
done
echo "slurm-check: array and merge jobs COMPLETED in $((SECONDS - started)) s"

# The same experiment in one unsharded process; every file but timings.csv.zst must be identical.
"$abcirl" run small.json --out unsharded --threads "$cpus" --quiet
if ! diff -r --exclude='timings.csv*' unsharded/slurm-check results/slurm-check; then
  echo "slurm-check: the merged result differs from the unsharded run" >&2
  exit 1
fi
files="$(find results/slurm-check -type f | wc -l)"
echo "slurm-check: merged result of $shards shards equals the unsharded run ($files files)"

# docs/scale-out.md's recovery: task 2 failed after finishing one of its runs; rerun it alone
# with N given, then merge again. Shard 2 of N holds runs 1, N + 1, ... (0-based), so run 1,
# ai1-set02, is one of its two.
rm -rf shards/small-2/slurm-check/runs/ai1-set02
rerun=$(sbatch --parsable --array=2 "$repo/docs/slurm/abcirl-array.sbatch" small.json "$shards")
rerun="${rerun%%;*}"
merge=$(sbatch --parsable --dependency=afterok:"$rerun" --output=logs/abcirl-merge-%j.out --wrap \
  "build/experiments/abcirl merge --out results/slurm-check-again shards/small-*/slurm-check")
merge="${merge%%;*}"
wait_for "$rerun" "$merge"
for job in "$rerun" "$merge"; do
  states="$(job_states "$job")"
  [ "$states" = "COMPLETED " ] || { echo "slurm-check: job $job ended $states" >&2; exit 1; }
done
mine=0  # runs of shard 2 among the experiment's 4 (r mod N = 1)
for run in 0 1 2 3; do [ $((run % shards)) -eq 1 ] && mine=$((mine + 1)); done
expected="1 runs computed, $((mine - 1)) reused, $((4 - mine)) left to other shards"
grep -q "$expected" logs/abcirl-"$rerun"_2.out ||
  { echo "slurm-check: the rerun task did not report '$expected'" >&2; exit 1; }
diff -r --exclude='timings.csv*' results/slurm-check results/slurm-check-again ||
  { echo "slurm-check: the merge after the rerun differs" >&2; exit 1; }
echo "slurm-check: task 2 rerun alone computed its missing run only; merged again, same result"
