#!/usr/bin/env bash
# One shard of a jumpopt study, as one task of a Slurm job array (docs/cluster.md).
#
#   sbatch --array=1-N [--cpus-per-task=C] scripts/slurm/study.sbatch TASK [OPTIONS...]
#
# Array task i runs `jumpopt COMMAND TASK OPTIONS... --shard i/N -o OUT/shards/shard-i-of-N
# --resume --processes C`: every N-th point of the study from the i-th, in a folder of its own.
# A task that is run again (requeued, or resubmitted with --array=i) resumes its folder: the points
# it finished stay. scripts/slurm/submit_study.sh submits this array and the merge job after it.
#
# Environment (sbatch passes the submitter's environment to the job):
#   JUMPOPT_OUTPUT   the study's folder (required); shards go to OUT/shards/, merge.sbatch joins
#                    them into OUT/merged/. It must be on a file system every node sees.
#   JUMPOPT          the jumpopt executable (default: jumpopt on PATH)
#   JUMPOPT_COMMAND  the subcommand that takes --shard, -o and --resume (default: study)
#   JUMPOPT_SHARDS   the number of shards N (default: the array's task count). Set it when
#                    resubmitting some tasks only, so that --array=3 stays shard 3 of N, not 1 of 1.
#SBATCH --job-name=jumpopt-shard
#SBATCH --ntasks=1
set -euo pipefail

die() {
  echo "study.sbatch: $*" >&2
  exit 2
}

[[ -n ${SLURM_ARRAY_TASK_ID:-} ]] || die "not an array task: submit with sbatch --array=1-N"
[[ -n ${JUMPOPT_OUTPUT:-} ]] || die "JUMPOPT_OUTPUT (the study's folder) is not set"
[[ $# -ge 1 ]] || die "no task file: sbatch --array=1-N study.sbatch TASK [OPTIONS...]"

jumpopt=${JUMPOPT:-jumpopt}
command=${JUMPOPT_COMMAND:-study}
shards=${JUMPOPT_SHARDS:-${SLURM_ARRAY_TASK_COUNT:-}}
shard=${SLURM_ARRAY_TASK_ID}
[[ ${shards} =~ ^[1-9][0-9]*$ ]] || die "JUMPOPT_SHARDS: expected a positive count, got '${shards}'"
((shard >= 1 && shard <= shards)) ||
  die "array task ${shard} is not a shard of ${shards}: use --array=1-${shards}"

# Worker processes: the CPUs Slurm gave this task, not the node's cores (jumpopt's default counts
# the node's cores, which oversubscribes a shared node). The caller's own --processes wins.
processes=()
[[ " $* " == *" --processes "* ]] || processes=(--processes "${SLURM_CPUS_PER_TASK:-1}")

folder="${JUMPOPT_OUTPUT}/shards/shard-${shard}-of-${shards}"
echo "study.sbatch: job ${SLURM_JOB_ID:-?} (array ${SLURM_ARRAY_JOB_ID:-?})," \
  "shard ${shard}/${shards} on $(hostname) into ${folder}"
# --resume on a folder without results starts the shard; on a killed or failed task's folder it
# continues it. exec: Slurm's signals (scancel, the time limit's SIGTERM) reach jumpopt, which
# stops after the point it is solving and keeps what it finished.
exec "${jumpopt}" "${command}" "$@" --shard "${shard}/${shards}" -o "${folder}" --resume \
  "${processes[@]}"
