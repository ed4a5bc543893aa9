#!/usr/bin/env bash
# A real run of `kneesim sweep --slurm-array` on a single-node Slurm cluster started
# here (README "Sweeps", "On a Slurm cluster"):
#   tools/ci-slurm.sh [BUILD_DIR]        (default: build next to the sources; needs BUILD_DIR/kneesim)
# As root. Installs slurm-wlm and munge with apt-get when missing, starts munged,
# slurmctld and slurmd on localhost with everything (configuration, key, sockets,
# state, spool, logs) in a fresh temporary folder and ports of their own, so a Slurm
# or munge already on the machine is neither used nor disturbed. It then generates the
# scripts of a 2x2 sit-down sweep as an array of 2 tasks, submits them with submit.sh,
# waits, and checks that the merged summary equals the same sweep run without Slurm
# (every column but wall_time_s) and that every case completed. The daemons are
# stopped at exit, also on failure; a failure prints squeue, sacct, scontrol, the job
# logs and the daemons' logs, and exits non-zero. It needs about 2 min of CPU (8 sit-down
# cases); 7 min here while other builds shared the 2 cores.
# Environment: SLURM_CI_TIMEOUT seconds to wait for the jobs (default 1200),
# SLURM_CI_PORT slurmctld's port, slurmd's is the next one (default 16817),
# SLURM_CI_KEEP=1 keeps the temporary folder.
set -euo pipefail
src="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="$(cd "${1:-$src/build}" && pwd)"
kneesim="$build/kneesim"
timeout_s="${SLURM_CI_TIMEOUT:-1200}"
port="${SLURM_CI_PORT:-16817}"
start=$(date +%s)
say() { echo "ci-slurm: [$(($(date +%s) - start)) s] $*"; }
die() { echo "ci-slurm: FAILED: $*" >&2; exit 1; }

[ "$(id -u)" = 0 ] || die "run as root (it starts munged, slurmctld and slurmd)"
[ -x "$kneesim" ] || die "$kneesim is not built (cmake --build build)"

# 1. Packages, only those missing (a fresh CI machine has neither).
missing=()
for package in slurm-wlm munge; do
  dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed" || missing+=("$package")
done
if [ ${#missing[@]} -gt 0 ]; then
  say "installing ${missing[*]}"
  apt-get update
  DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends "${missing[@]}"
fi
for program in munged slurmctld slurmd sbatch squeue sacct scontrol sinfo; do
  command -v "$program" >/dev/null || die "$program not found after installing slurm-wlm and munge"
done

work="$(mktemp -d /tmp/kneesim-ci-slurm.XXXXXX)"
host="$(hostname -s)"
export SLURM_CONF="$work/slurm.conf"  # for the daemons, sbatch in submit.sh and the queries

# Stops the daemons this script started, by the PIDs in their own PID files.
stop_daemons() {
  local name pid
  for name in slurmd slurmctld munged; do
    [ -s "$work/$name.pid" ] || continue
    pid="$(cat "$work/$name.pid")"
    kill "$pid" 2>/dev/null || continue
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.2; done
    kill -0 "$pid" 2>/dev/null && kill -9 "$pid" 2>/dev/null
  done
  return 0
}
# Cancels the jobs still queued or running on this private cluster (stopping slurmd
# alone would leave their processes running) and waits up to 30 s for them to end.
cancel_jobs() {
  [ -s "$work/slurmctld.pid" ] || return 0
  [ -n "$(timeout 10 squeue -h -o %i 2>/dev/null)" ] || return 0
  echo "ci-slurm: cancelling the jobs left" >&2
  timeout 10 scancel --user="$(id -un)" || true
  for _ in $(seq 30); do
    [ -n "$(timeout 10 squeue -h -o %i 2>/dev/null)" ] || break
    sleep 1
  done
  return 0
}
cleanup() {
  local status=$?
  cancel_jobs
  stop_daemons
  if [ "${SLURM_CI_KEEP:-0}" = 1 ] || [ "$status" != 0 ]; then
    echo "ci-slurm: kept $work" >&2
  else
    rm -rf "$work"
  fi
  echo "ci-slurm: $([ "$status" = 0 ] && echo passed || echo failed) after $(($(date +%s) - start)) s"
}
trap cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM

# What a failure shows: the queue, the accounting (absent without slurmdbd), the jobs,
# their logs and the daemons' logs.
report() {
  if [ -s "$work/slurmctld.pid" ]; then  # each query at most 10 s: the controller may be down
    echo "---- squeue" >&2; timeout 10 squeue -a >&2 || true
    echo "---- sacct" >&2; timeout 10 sacct -a 2>&1 | head -n 20 >&2 || true
    echo "---- scontrol show job" >&2; timeout 10 scontrol show job >&2 || true
    echo "---- sinfo" >&2; timeout 10 sinfo -N -l >&2 || true
  fi
  local log
  for log in "$work"/sweep\ out/slurm/logs/* "$work"/jobcomp.txt; do
    [ -f "$log" ] && { echo "---- $log" >&2; cat "$log" >&2; }
  done
  for log in "$work"/munged.log "$work"/slurmctld.log "$work"/slurmd.log; do
    [ -f "$log" ] && { echo "---- $log (end)" >&2; tail -n 40 "$log" >&2; }
  done
  return 0
}
fail() { report; die "$*"; }

# 2. munge: a key of our own and munged on a socket in the temporary folder.
mkdir -p "$work/munge" "$work/state" "$work/spool"
chmod 755 "$work" "$work/munge"  # munged wants its socket's folders searchable by all
dd if=/dev/urandom of="$work/munge/munge.key" bs=1024 count=1 status=none
chmod 400 "$work/munge/munge.key"
munged --key-file="$work/munge/munge.key" --socket="$work/munge/munge.socket" --pid-file="$work/munged.pid" \
  --log-file="$work/munged.log" --seed-file="$work/munge/munged.seed" || fail "munged did not start"

# 3. Slurm: one node (this machine, as slurmd -C describes it), one partition; no
# cgroups (a container without systemd): processes tracked by their parent ids,
# no task binding, no accounting database. Completed jobs stay visible to scontrol
# for MinJobAge seconds, long enough to check their exit codes.
node_line="$(slurmd -C | head -n 1)"  # NodeName=... CPUs=... RealMemory=...
cat >"$SLURM_CONF" <<EOF
ClusterName=kneesimci
SlurmctldHost=$host(127.0.0.1)
SlurmUser=root
SlurmdUser=root
SlurmctldPort=$port
SlurmdPort=$((port + 1))
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$work/munge/munge.socket
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/slurmctld.log
SlurmdLogFile=$work/slurmd.log
PlugStackConfig=$work/plugstack.conf
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/filetxt
JobCompLoc=$work/jobcomp.txt
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
MpiDefault=none
ReturnToService=2
MinJobAge=900
${node_line/NodeName=* CPUs=/NodeName=$host NodeAddr=127.0.0.1 CPUs=} State=UNKNOWN
PartitionName=ci Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
: >"$work/plugstack.conf"
slurmctld || fail "slurmctld did not start"
slurmd || fail "slurmd did not start"
say "daemons started (slurmctld port $port, slurmd port $((port + 1)), state in $work)"
for _ in $(seq 120); do
  state="$(sinfo -h -n "$host" -o %t 2>/dev/null || true)"
  [ "$state" = idle ] && break
  sleep 0.5
done
[ "$state" = idle ] || fail "node $host is '$state', not idle, after 60 s"
say "node $host idle: $(sinfo -h -n "$host" -o '%c CPUs, %m MB')"

# 4. The sweep as a job array: generate, submit, wait. The folder name has a space and
# the --comment option spaces: both must arrive whole.
sweep=(--activity sit-down --grid patellar_tendon.stiffness_N_per_mm=300,1000 --grid patella.height_offset_mm=-4,4)
dir="$work/sweep out"
comment="kneesim ci-slurm: a 2x2 sweep"
"$kneesim" sweep "${sweep[@]}" --out "$dir" --slurm-array 2 --slurm-option="--comment=$comment" ||
  fail "kneesim sweep --slurm-array did not write the scripts"
[ ! -e "$dir/cases" ] || fail "--slurm-array ran cases"
ids="$(bash "$dir/slurm/submit.sh")" || fail "submit.sh failed"
read -r array_job merge_job <<<"$ids"
[[ "$array_job" =~ ^[0-9]+$ && "$merge_job" =~ ^[0-9]+$ ]] || fail "submit.sh printed '$ids', not two job ids"
say "submitted array job $array_job and merge job $merge_job"
dependency="$(scontrol -o show job "$merge_job" | grep -o 'Dependency=[^ ]*' || true)"
[[ "$dependency" =~ ^Dependency=afterany:${array_job}(_\*)?\( ]] ||
  fail "merge job $merge_job has $dependency, not afterany on array job $array_job"
scontrol show job "$array_job" | grep -qF "Comment=$comment" || fail "the --comment option did not arrive whole"

deadline=$(($(date +%s) + timeout_s))
while [ -n "$(squeue -h -j "$array_job,$merge_job" -o %i 2>/dev/null)" ]; do
  [ "$(date +%s)" -lt "$deadline" ] || fail "jobs not finished after $timeout_s s"
  sleep 2
done
say "jobs finished"

# Every array task and the merge ended with exit code 0.
job_states="$(scontrol -o show job "$array_job"; scontrol -o show job "$merge_job")"
tasks=$(grep -c "ArrayJobId=$array_job ArrayTaskId=" <<<"$job_states" || true)
[ "$tasks" = 2 ] || fail "scontrol shows $tasks array tasks, not 2"
bad=$(grep -v "JobState=COMPLETED .*ExitCode=0:0" <<<"$job_states" | grep -o "JobId=[0-9]* .*JobState=[A-Z]*" || true)
[ -z "$bad" ] || fail "jobs that did not complete with exit code 0: $bad"
grep -q "JobState=COMPLETED" <<<"$(scontrol -o show job "$merge_job")" || fail "the merge job did not complete"

# 5. The same sweep without Slurm, and the comparison.
"$kneesim" sweep "${sweep[@]}" --out "$work/reference" --quiet >/dev/null || fail "the reference sweep failed"
say "reference sweep (no Slurm) done"
# summary.csv without its wall_time_s column (the only one that depends on the run).
without_wall_time() {
  awk -F, 'NR == 1 { for (i = 1; i <= NF; ++i) if ($i == "wall_time_s") skip = i }
           { line = ""; for (i = 1; i <= NF; ++i) if (i != skip) line = line (line == "" ? "" : ",") $i; print line }' "$1"
}
[ -f "$dir/summary.csv" ] || fail "no merged $dir/summary.csv"
head -n 1 "$dir/summary.csv" | tr , '\n' | grep -qx wall_time_s || fail "the merged summary has no wall_time_s column"
if ! diff <(without_wall_time "$work/reference/summary.csv") <(without_wall_time "$dir/summary.csv") >&2; then
  fail "the merged summary differs from the sweep run without Slurm (above: < without, > merged)"
fi
# Four cases, each complete, each with its finished summary.json in its shard.
status_column=$(head -n 1 "$dir/summary.csv" | tr , '\n' | grep -nx status | cut -d: -f1)
key_column=$(head -n 1 "$dir/summary.csv" | tr , '\n' | grep -nx key | cut -d: -f1)
[ "$(($(wc -l <"$dir/summary.csv") - 1))" = 4 ] || fail "the merged summary has not 4 cases"
incomplete=$(tail -n +2 "$dir/summary.csv" | cut -d, -f"$status_column" | grep -vcx complete || true)
[ "$incomplete" = 0 ] || fail "$incomplete cases are not complete"
for key in $(tail -n +2 "$dir/summary.csv" | cut -d, -f"$key_column"); do
  ls "$dir"/shards/*/cases/"$key"/summary.json >/dev/null 2>&1 || fail "case $key has no summary.json in a shard"
done
say "merged summary = summary without Slurm (but for wall_time_s); 4/4 cases complete"
