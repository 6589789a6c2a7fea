#!/usr/bin/env bash
# The Slurm recipe (scripts/slurm/) on a real single-node cluster: starts munged, slurmctld and
# slurmd on localhost (2 CPUs) from a generated slurm.conf in a temporary folder, submits a small
# design study as a 2-task array plus its merge job through scripts/slurm/submit_study.sh, waits
# for the three jobs, and checks that the merged study.csv has the rows of a one-process run of
# the same study. The daemons are stopped and the folder removed whatever happens (trap).
#
#   tests/slurm/run_slurm_test.sh [JUMPOPT]     (default: build/apps/jumpopt/jumpopt)
#
# Exit status: 0 passed, 1 failed, 77 skipped (Slurm cannot run here: not root, a package
# missing, a daemon that does not start), with a line "SKIPPED: <reason>"; scripts/test.sh reports
# a skip in its output and goes on. SLURM_TEST_TIMEOUT (seconds, default 600) bounds each wait for
# the jobs, so that a stuck cluster fails the test instead of hanging CI.
# Needs root: slurmd runs jobs as their submitter and must be able to. See docs/cluster.md.
set -euo pipefail

repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
jumpopt=$(realpath -m "${1:-${repo}/build/apps/jumpopt/jumpopt}")
timeout=${SLURM_TEST_TIMEOUT:-600}
task=${repo}/examples/tasks/single_leg_max_height.yaml
# A 3 x 2 design study (issue 23): six points, two of them invalid (a negative friction: failed
# rows the merge must keep). --cold: every point starts from the default guess, so a point's
# result does not depend on which shard solved it and the merged rows must equal the one-process
# rows digit for digit (warm-started shards start from other neighbours and agree only to the
# solver's tolerance; tests/trajopt/test_design_study.cpp checks that). N = 20: the valid points
# solve and pass the simulation check (N = 10 plans are contradicted by the simulator).
study_args=(--vary "guide_friction=0,-1,2" --vary "gear_ratio=20,30" --knots 20 --cold --no-report)
# The subcommand and its table: the recipe runs any subcommand with --shard, --resume and merge
# (`sweep` and sweep.csv work the same way).
command=study table=study.csv
start=${SECONDS}

log() { echo "run_slurm_test.sh: $*"; }
skip() {
  log "SKIPPED: $*"
  exit 77
}
fail() {
  log "FAILED: $*"
  show_logs
  exit 1
}

work="" munged_pid="" slurmctld_pid="" slurmd_pid=""
show_logs() {
  [[ -n ${work} && -d ${work} ]] || return 0
  local file
  for file in "${work}"/log/*.out "${work}"/log/one-process.log "${work}"/study/logs/*; do
    [[ -f ${file} ]] || continue
    echo "---- ${file#"${work}"/} (last 20 lines)"
    tail -n 20 "${file}"
  done
}

# Stops what this script started, by the PIDs it started: the jobs first (scancel through this
# test's own controller, then `scontrol listpids`, which names the processes of job steps still on
# the node), then the daemons; finally removes the folder.
cleanup() {
  local status=$?
  trap - EXIT INT TERM
  if [[ -n ${slurmctld_pid} ]] && kill -0 "${slurmctld_pid}" 2>/dev/null; then
    local jobs pids
    jobs=$(squeue -h -o %A 2>/dev/null | sort -u || true)
    if [[ -n ${jobs} ]]; then
      # shellcheck disable=SC2086  # one word per job id
      scancel ${jobs} 2>/dev/null || true
      wait_for 15 queue_is_empty || true
    fi
    pids=$(scontrol listpids 2>/dev/null | awk 'NR > 1 && $1 ~ /^[0-9]+$/ { print $1 }' || true)
    # shellcheck disable=SC2086  # one word per process id
    [[ -z ${pids} ]] || kill -KILL ${pids} 2>/dev/null || true
  fi
  stop_pid "${slurmd_pid}"
  stop_pid "${slurmctld_pid}"
  stop_pid "${munged_pid}"
  [[ -z ${work} ]] || rm -rf "${work}"
  exit "${status}"
}

queue_is_empty() { [[ -z $(squeue -h -o %A) ]]; }

# SIGTERM, then SIGKILL after 10 s.
stop_pid() {
  local pid=$1
  [[ -n ${pid} ]] && kill -0 "${pid}" 2>/dev/null || return 0
  kill -TERM "${pid}" 2>/dev/null || true
  for _ in $(seq 20); do
    kill -0 "${pid}" 2>/dev/null || break
    sleep 0.5
  done
  kill -KILL "${pid}" 2>/dev/null || true
  wait "${pid}" 2>/dev/null || true
}

# A TCP port nothing on localhost listens on (bash's /dev/tcp connects or fails at once).
free_port() {
  local port
  for _ in $(seq 50); do
    port=$((20000 + RANDOM % 30000))
    if ! (exec 3<>"/dev/tcp/127.0.0.1/${port}") 2>/dev/null; then
      echo "${port}"
      return 0
    fi
  done
  return 1
}

# Waits up to $1 seconds for the command after it to succeed.
wait_for() {
  local seconds=$1
  shift
  local deadline=$((SECONDS + seconds))
  until "$@" >/dev/null 2>&1; do
    ((SECONDS < deadline)) || return 1
    sleep 0.5
  done
}

check_preconditions() {
  [[ -x ${jumpopt} ]] || fail "no jumpopt executable at ${jumpopt} (build the jumpopt target)"
  [[ ${EUID} -eq 0 ]] || skip "not root: slurmd runs the jobs as their user and needs root"
  export PATH=${PATH}:/usr/sbin  # the daemons, for a root shell without sbin on its PATH
  local tool
  for tool in munged munge unmunge slurmctld slurmd sbatch squeue scontrol scancel sinfo; do
    command -v "${tool}" >/dev/null ||
      skip "${tool} not found: install Debian's slurm-wlm and munge (scripts/setup.sh)"
  done
}

start_munge() {
  mkdir -p "${work}/munge"
  chmod 755 "${work}/munge"  # munged wants its socket's folder searchable by every client
  head -c 1024 /dev/urandom >"${work}/munge/munge.key"
  chmod 400 "${work}/munge/munge.key"
  munged --foreground --force \
    --key-file="${work}/munge/munge.key" --socket="${work}/munge/socket" \
    --pid-file="${work}/munge/munged.pid" --seed-file="${work}/munge/seed" \
    --log-file="${work}/log/munged.log" >"${work}/log/munged.out" 2>&1 &
  munged_pid=$!
  wait_for 20 bash -c "munge -n --socket='${work}/munge/socket' |
                       unmunge --socket='${work}/munge/socket'" ||
    skip "munged did not start ($(tail -n 1 "${work}/log/munged.log" 2>/dev/null))"
}

write_slurm_conf() {
  local controller_port node_port
  controller_port=$(free_port) || skip "no free TCP port on localhost"
  node_port=$(free_port) || skip "no free TCP port on localhost"
  [[ ${node_port} != "${controller_port}" ]] || node_port=$(free_port) || skip "no free port"
  mkdir -p "${work}/state" "${work}/spool"
  # No accounting (sacct has no data: the test follows the jobs with squeue and scontrol); no
  # cgroups (proctrack/linuxproc, task/none): containers like CI's have no cgroup v2 delegation.
  cat >"${work}/slurm.conf" <<EOF
ClusterName=jumpopt-test
SlurmctldHost=localhost
SlurmctldPort=${controller_port}
SlurmdPort=${node_port}
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=${work}/munge/socket
StateSaveLocation=${work}/state
SlurmdSpoolDir=${work}/spool
SlurmctldPidFile=${work}/slurmctld.pid
SlurmdPidFile=${work}/slurmd.pid
SlurmctldLogFile=${work}/log/slurmctld.log
SlurmdLogFile=${work}/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
ReturnToService=2
MailProg=/bin/true
NodeName=localhost CPUs=2 State=UNKNOWN
PartitionName=debug Nodes=localhost Default=YES MaxTime=INFINITE State=UP
EOF
  export SLURM_CONF=${work}/slurm.conf
}

# The node is idle (up), or a daemon has exited (then waiting longer is pointless).
node_is_idle_or_daemon_gone() {
  kill -0 "${slurmctld_pid}" 2>/dev/null && kill -0 "${slurmd_pid}" 2>/dev/null || return 0
  [[ $(sinfo -h -n localhost -o %t) == idle ]]
}

start_slurm() {
  slurmctld -D -f "${SLURM_CONF}" >"${work}/log/slurmctld.out" 2>&1 &
  slurmctld_pid=$!
  slurmd -D -N localhost -f "${SLURM_CONF}" >"${work}/log/slurmd.out" 2>&1 &
  slurmd_pid=$!
  wait_for 60 node_is_idle_or_daemon_gone || true
  if [[ $(sinfo -h -n localhost -o %t 2>/dev/null) != idle ]]; then
    show_logs
    skip "slurmctld and slurmd did not bring node localhost up (their logs above)"
  fi
  log "cluster up: $(sinfo -h -o '%P %D node(s), %c CPUs, %t') (Slurm $(sinfo -V | cut -d' ' -f2))"
}

# The state of every job of ID (an array's tasks each on a line), from the controller's memory
# (it keeps finished jobs MinJobAge = 300 s; there is no accounting database).
job_states() {
  local out
  out=$(scontrol -o show job "$1") || return 1
  grep -o 'JobState=[A-Z_]*' <<<"${out}" | cut -d= -f2
}

# Every state is final (an empty answer, a controller too busy to reply, is not).
all_ended() {
  local states
  states=$(job_states "$1" 2>/dev/null && job_states "$2" 2>/dev/null) || return 1
  [[ -n ${states} ]] || return 1
  ! grep -qvxE 'COMPLETED|FAILED|CANCELLED|TIMEOUT|NODE_FAIL|OUT_OF_MEMORY|BOOT_FAIL|DEADLINE' \
    <<<"${states}"
}

# Waits for array job $1 (with $3 tasks) and merge job $2 to end, and checks they all COMPLETED.
wait_for_jobs() {
  local deadline=$((SECONDS + timeout))
  until all_ended "$1" "$2"; do
    ((SECONDS < deadline)) || fail "jobs $1 and $2 not ended after ${timeout} s: $(squeue)"
    sleep 1
  done
  local array_states merge_state
  array_states=$(job_states "$1" | sort | uniq -c | xargs)
  merge_state=$(job_states "$2")
  log "array job $1: ${array_states}; merge job $2: ${merge_state}"
  [[ ${array_states} == "$3 COMPLETED" ]] || fail "array job $1: expected $3 COMPLETED tasks"
  [[ ${merge_state} == COMPLETED ]] || fail "merge job $2 ended ${merge_state}"
}

# The table without its time_s column (a wall-clock time, different on every run); every other
# field as written, the comment lines (parameter, task fingerprint, point count) included.
without_times() {
  python3 - "$1" <<'EOF'
import csv, sys
with open(sys.argv[1], newline="") as f:
    lines = f.read().splitlines()
comments = [l for l in lines if l.startswith("#")]
rows = list(csv.reader(l for l in lines if not l.startswith("#")))
column = rows[0].index("time_s")
print("\n".join(comments))
for row in rows:
    print(",".join(row[:column] + row[column + 1:]))
EOF
}

compare_tables() {
  local one=$1 merged=$2
  [[ -f ${merged} ]] || fail "no merged table at ${merged}"
  without_times "${one}" >"${work}/one.rows"
  without_times "${merged}" >"${work}/merged.rows"
  local rows
  rows=$(grep -vc '^#' "${work}/one.rows")
  [[ ${rows} -eq 7 ]] || fail "the one-process table has $((rows - 1)) rows, expected 6"
  if ! diff -u "${work}/one.rows" "${work}/merged.rows"; then
    fail "the merged table differs from the one-process table (diff above, time_s left out)"
  fi
  local folder
  for folder in "${work}"/study/shards/shard-{1,2}-of-2; do
    [[ $(grep -vc '^#' "${folder}/${table}") -eq 4 ]] || fail "${folder}: expected 3 rows"
  done
  log "merged table equals the one-process table: 6 rows (4 solved, 2 invalid), time_s aside"
}

# Submits the study through submit_study.sh (tasks $2, all when empty) and waits for its $1
# array tasks and the merge job. Sets array_job and merge_job.
array_job="" merge_job=""
submit_and_wait() {
  local submitted tasks=()
  [[ -z $2 ]] || tasks=(--tasks "$2")
  submitted=$(bash "${repo}/scripts/slurm/submit_study.sh" -o "${work}/study" -n 2 \
    --jumpopt "${jumpopt}" --command "${command}" --merge-arg --no-report "${tasks[@]}" \
    -- "${task}" "${study_args[@]}") || fail "submit_study.sh failed: ${submitted}"
  echo "${submitted}"
  array_job=$(awk '$1 == "array" { print $3 }' <<<"${submitted}")
  merge_job=$(awk '$1 == "merge" { print $3 }' <<<"${submitted}")
  [[ -n ${array_job} && -n ${merge_job} ]] || fail "no job ids in submit_study.sh's output"
  wait_for_jobs "${array_job}" "${merge_job}" "$1"
}

main() {
  check_preconditions
  work=$(mktemp -d /tmp/jumpopt-slurm-test.XXXXXX)
  chmod 755 "${work}"
  mkdir -p "${work}/log"
  trap cleanup EXIT
  trap 'exit 130' INT TERM
  start_munge
  write_slurm_conf
  start_slurm

  "${jumpopt}" "${command}" "${task}" "${study_args[@]}" -o "${work}/one" \
    >"${work}/log/one-process.log" 2>&1 || fail "the one-process run failed"

  submit_and_wait 2 ""
  compare_tables "${work}/one/${table}" "${work}/study/merged/${table}"

  # A shard killed after its second point (study.csv is rewritten after every point, so a killed
  # shard's table is its first rows), run again with the same command and --tasks 2: shard 2 of 2
  # (not 1 of 1, in its one-task array) resumes its folder and solves the point left; a new merge
  # replaces the merged table, with the same rows.
  sed -i '$d' "${work}/study/shards/shard-2-of-2/${table}"
  submit_and_wait 1 2
  grep -q "resuming: 2 of this shard's 3 points already finished" \
    "${work}"/study/logs/shard-2.job-"${array_job}".log ||
    fail "the resubmitted task did not resume shard 2 of 2 (its log is above)"
  compare_tables "${work}/one/${table}" "${work}/study/merged/${table}"
  log "shard 2/2 resubmitted: resumed at its third point; merged again, the same rows"
  log "PASSED in $((SECONDS - start)) s"
}

main
