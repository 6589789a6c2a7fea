#!/usr/bin/env bash
# Submits a jumpopt study to Slurm: a job array of N shards (study.sbatch), then the merge job
# (merge.sbatch) with --dependency=afterok on the array, so that it runs once every shard has
# succeeded. Prints the two job ids and the folder of the merged result (docs/cluster.md).
#
#   scripts/slurm/submit_study.sh -o OUT [-n N] [-c C] [--command study|sweep] [--jumpopt PATH]
#       [--tasks LIST] [--sbatch-arg ARG]... [--merge-arg ARG]... -- TASK [OPTIONS...]
#
#   -o OUT           the study's folder (shards in OUT/shards/, merged in OUT/merged/, Slurm's
#                    logs in OUT/logs/); on a file system every node sees
#   -n N             shards, one array task each (default 2)
#   -c C             CPUs per shard: Slurm's --cpus-per-task, jumpopt's --processes (default 1)
#   --command NAME   the jumpopt subcommand (default: $JUMPOPT_COMMAND, else study)
#   --jumpopt PATH   the executable (default: $JUMPOPT, else jumpopt on PATH, else this
#                    checkout's build/apps/jumpopt/jumpopt)
#   --tasks LIST     the array tasks to run (default 1-N): after a failed shard, the same command
#                    with --tasks 3 runs shard 3 of N again (it resumes its folder) and a new merge
#   --sbatch-arg A   passed to both sbatch calls (--partition=..., --time=..., --account=...)
#   --merge-arg A    passed to the merge command (--no-report, --mat)
#   TASK OPTIONS     the task file and the subcommand's options (--vary ..., --knots ...), without
#                    -o and --shard, which the array sets
# Only sbatch is used: squeue, sacct and scancel follow the jobs as any others.
set -euo pipefail

usage() {
  sed -n '2,/^set -euo/p' "${BASH_SOURCE[0]}" | sed '$d; s/^# \{0,1\}//' >&2
  exit 2
}
die() {
  echo "submit_study.sh: $*" >&2
  exit 2
}

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
output="" tasks="" shards=2 cpus=1 command=${JUMPOPT_COMMAND:-study} jumpopt=${JUMPOPT:-}
sbatch_args=() merge_args=()
while [[ $# -gt 0 ]]; do
  case $1 in
    -o | --output) output=${2:?}; shift 2 ;;
    -n | --shards) shards=${2:?}; shift 2 ;;
    -c | --cpus-per-task) cpus=${2:?}; shift 2 ;;
    --command) command=${2:?}; shift 2 ;;
    --jumpopt) jumpopt=${2:?}; shift 2 ;;
    --tasks) tasks=${2:?}; shift 2 ;;
    --sbatch-arg) sbatch_args+=("${2:?}"); shift 2 ;;
    --merge-arg) merge_args+=("${2:?}"); shift 2 ;;
    -h | --help) usage ;;
    --) shift; break ;;
    *) die "unknown option '$1' (the task and its options go after --)" ;;
  esac
done
[[ -n ${output} ]] || die "-o OUT: the study's folder is required"
[[ $# -ge 1 ]] || die "no task file after --"
[[ ${shards} =~ ^[1-9][0-9]*$ ]] || die "-n: expected a positive number of shards, got '${shards}'"
[[ ${cpus} =~ ^[1-9][0-9]*$ ]] || die "-c: expected a positive number of CPUs, got '${cpus}'"
for arg in "$@"; do
  case ${arg} in
    -o | --output | --output=* | --shard | --shard=*)
      die "'${arg}': the array sets -o and --shard" ;;
  esac
done
command -v sbatch >/dev/null || die "sbatch not found: is this a Slurm login node?"

if [[ -z ${jumpopt} ]]; then
  jumpopt=$(command -v jumpopt || echo "${here}/../../build/apps/jumpopt/jumpopt")
fi
[[ -x ${jumpopt} ]] || die "the jumpopt executable '${jumpopt}' is not there (--jumpopt PATH)"
jumpopt=$(realpath "${jumpopt}")
mkdir -p "${output}/logs"
output=$(realpath "${output}")

# The jobs run in this directory (sbatch's default), so a relative task path means the same there.
# ALL: the jobs also see this shell's environment (PATH, LD_LIBRARY_PATH, ...).
export JUMPOPT=${jumpopt} JUMPOPT_COMMAND=${command} JUMPOPT_OUTPUT=${output}
export JUMPOPT_SHARDS=${shards}
array_job=$(sbatch --parsable --export=ALL "${sbatch_args[@]}" --array="${tasks:-1-${shards}}" \
  --cpus-per-task="${cpus}" --output="${output}/logs/shard-%a.job-%A.log" \
  "${here}/study.sbatch" "$@")
array_job=${array_job%%;*}  # --parsable prints "id;cluster" on a multi-cluster setup
merge_job=$(sbatch --parsable --export=ALL "${sbatch_args[@]}" \
  --dependency="afterok:${array_job}" --kill-on-invalid-dep=yes \
  --output="${output}/logs/merge.job-%j.log" "${here}/merge.sbatch" "${merge_args[@]}")
merge_job=${merge_job%%;*}

echo "array job   ${array_job} (tasks ${tasks:-1-${shards}} of ${shards} shards:" \
  "${output}/shards/shard-I-of-${shards})"
echo "merge job   ${merge_job} (after every shard succeeded)"
echo "merged      ${output}/merged"
echo "logs        ${output}/logs"
