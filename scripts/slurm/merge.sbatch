#!/usr/bin/env bash
# Joins the shard folders of a jumpopt study into one (docs/cluster.md): the job that
# scripts/slurm/submit_study.sh submits with --dependency=afterok on the shards' array.
#
#   sbatch scripts/slurm/merge.sbatch [MERGE OPTIONS...]   (e.g. --no-report, --mat)
#
# Runs `jumpopt COMMAND merge OUT/merged OUT/shards/shard-1-of-N ... --overwrite`; --overwrite
# because the merged folder is derived data: merging again after a resumed shard replaces it.
# Environment: JUMPOPT_OUTPUT, JUMPOPT, JUMPOPT_COMMAND as for study.sbatch; JUMPOPT_SHARDS, the
# number of shards N (required: the merge job is not an array).
#SBATCH --job-name=jumpopt-merge
#SBATCH --ntasks=1
set -euo pipefail

die() {
  echo "merge.sbatch: $*" >&2
  exit 2
}

[[ -n ${JUMPOPT_OUTPUT:-} ]] || die "JUMPOPT_OUTPUT (the study's folder) is not set"
shards=${JUMPOPT_SHARDS:-}
[[ ${shards} =~ ^[1-9][0-9]*$ ]] || die "JUMPOPT_SHARDS: expected a positive count, got '${shards}'"

jumpopt=${JUMPOPT:-jumpopt}
command=${JUMPOPT_COMMAND:-study}
folders=()
for ((i = 1; i <= shards; i++)); do
  folders+=("${JUMPOPT_OUTPUT}/shards/shard-${i}-of-${shards}")
done
echo "merge.sbatch: job ${SLURM_JOB_ID:-?} joins ${shards} shards into ${JUMPOPT_OUTPUT}/merged"
exec "${jumpopt}" "${command}" merge "${JUMPOPT_OUTPUT}/merged" "${folders[@]}" --overwrite "$@"
