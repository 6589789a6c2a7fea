#!/usr/bin/env bash
# Runs every libFuzzer harness of a fuzz build on its seed corpus (fuzz/corpus/NAME/) and fails on
# the first crash, sanitizer report, leak, timeout or out-of-memory (docs/fuzzing.md).
#   fuzz/run_fuzzers.sh BUILD_DIR SECONDS        each harness for SECONDS (scripts/test.sh)
#   fuzz/run_fuzzers.sh BUILD_DIR --runs=N       each harness for N executions (the long run);
#                                                FUZZ_MAX_SECONDS also stops each at that time
# New inputs go to a scratch folder, never into the committed seeds; a crashing input is kept in
# OUT/crashes/ (OUT: $FUZZ_OUT, default a temporary folder, printed) with the harness's log.
# HARNESSES (space-separated names, default all) picks some.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
build=${1:?usage: run_fuzzers.sh BUILD_DIR SECONDS|--runs=N}
budget=${2:?usage: run_fuzzers.sh BUILD_DIR SECONDS|--runs=N}
if [[ ${budget} == --runs=* ]]; then
  limit=("-runs=${budget#--runs=}")
  [[ -z ${FUZZ_MAX_SECONDS:-} ]] || limit+=("-max_total_time=${FUZZ_MAX_SECONDS}")
else
  limit=("-max_total_time=${budget}")
fi
out=${FUZZ_OUT:-$(mktemp -d -t jumpopt-fuzz-run.XXXXXX)}
mkdir -p "${out}/crashes"
# The harnesses write each input to a file under TMPDIR (in memory on /dev/shm when it exists),
# one folder per run, removed at the end.
scratch_parent=/tmp
[[ -d /dev/shm && -w /dev/shm ]] && scratch_parent=/dev/shm
TMPDIR=$(mktemp -d -p "${scratch_parent}" jumpopt-fuzz-scratch.XXXXXX)
export TMPDIR
trap 'rm -rf "${TMPDIR}"' EXIT
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}

names=${HARNESSES:-$(cd "${here}/corpus" && echo *)}
failed=0
for name in ${names}; do
  harness=${build}/fuzz/fuzz_${name}
  [[ -x ${harness} ]] || { echo "run_fuzzers.sh: no harness ${harness}" >&2; exit 1; }
  mkdir -p "${out}/new/${name}"
  log=${out}/${name}.log
  # -timeout: a reader that takes 10 s on one input of a few kB hangs; -rss_limit_mb and
  # -malloc_limit_mb: an input that makes a reader allocate 2 GB is a finding, not a machine
  # brought down.
  if "${harness}" "${limit[@]}" -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=2048 \
       -print_final_stats=1 -artifact_prefix="${out}/crashes/${name}-" \
       "${out}/new/${name}" "${here}/corpus/${name}" >"${log}" 2>&1; then
    runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "${log}")
    speed=$(sed -n 's/^stat::average_exec_per_sec: *//p' "${log}")
    cover=$(grep -o 'cov: [0-9]*' "${log}" | tail -n 1)
    echo "fuzz_${name}: ${runs} runs, ${speed}/s, ${cover}, 0 crashes"
  else
    echo "fuzz_${name}: FAILED (log: ${log}; input: ${out}/crashes/)" >&2
    grep -m 5 -E 'ERROR|runtime error|terminate|uncaught|SUMMARY' "${log}" >&2 || tail -n 20 "${log}" >&2
    failed=1
  fi
done
[[ -n ${FUZZ_OUT:-} ]] || [[ ${failed} -ne 0 ]] || rm -rf "${out}"
exit "${failed}"
