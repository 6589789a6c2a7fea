#!/usr/bin/env bash
# Sets up the machine and runs every test: first the formatting check (clang-format, the repo's
# .clang-format, on every C++ file git tracks), then three stages:
#   1. Release build in build/ (g++; tests at -O1, benchmarks and the Python package), ctest (with
#      the pytest suite, python/tests/), then the Slurm recipe on a single-node cluster
#      (tests/slurm/run_slurm_test.sh; reported as SKIPPED where Slurm cannot start);
#   2. AddressSanitizer + UBSan build in build-asan/ (benchmarks off), ctest without the tests
#      labelled "long" (minutes-long NLP regressions; the Release stage runs them), the browser
#      test and the packaging test (tests/CMakeLists.txt: they check nothing instrumented). Debug at -O1 -g1:
#      asserts are on, reports have file and line, and -g1 compiles about 40 % faster than -g; the
#      CLI and the test files at -O0 (jumpopt_sanitized_driver in CMakeLists.txt);
#   3. the libFuzzer harnesses (fuzz/, clang, ASan + UBSan) in build-fuzz/, each run for
#      FUZZ_SECONDS (default 3) on its seed corpus; any crash fails (docs/fuzzing.md).
# Fails at the first failing step. Re-runs reuse the build directories (incremental).
# JOBS sets the build and ctest parallelism (default 2).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

jobs=${JOBS:-2}
start=${SECONDS}
stage_start=${SECONDS}
stage() {
  echo
  echo "==== test.sh: $* ===="
  stage_start=${SECONDS}
}
stage_done() {
  echo "==== test.sh: $1 done in $((SECONDS - stage_start)) s ===="
}

stage "setup (scripts/setup.sh)"
bash scripts/setup.sh
stage_done setup

stage "format: clang-format --dry-run -Werror on every tracked C++ file"
git ls-files -z '*.cpp' '*.hpp' | xargs -0 clang-format --dry-run -Werror
stage_done "format"

stage "stage 1/3: Release build in build/"
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DJUMPOPT_BUILD_TESTS=ON -DJUMPOPT_BUILD_BENCHMARKS=ON -DJUMPOPT_BUILD_IPOPT=ON \
  -DJUMPOPT_SANITIZE=OFF
cmake --build build -j "${jobs}"
stage_done "Release build"

stage "stage 1/3: Release tests (ctest --test-dir build)"
ctest --test-dir build --output-on-failure -j "${jobs}"
stage_done "Release tests"

stage "stage 1/3: Slurm recipe on a single-node cluster (tests/slurm/run_slurm_test.sh)"
slurm_status=0
bash tests/slurm/run_slurm_test.sh build/apps/jumpopt/jumpopt || slurm_status=$?
if [[ ${slurm_status} -eq 77 ]]; then
  slurm_note=" (the Slurm test was SKIPPED: its reason is above)"
  echo "==== test.sh: Slurm test SKIPPED (reason above) ===="
elif [[ ${slurm_status} -ne 0 ]]; then
  exit "${slurm_status}"
fi
stage_done "Slurm test"

stage "stage 2/3: sanitized build (ASan + UBSan, Debug -O1 -g1) in build-asan/"
cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g1" \
  -DJUMPOPT_BUILD_TESTS=ON -DJUMPOPT_BUILD_BENCHMARKS=OFF -DJUMPOPT_BUILD_EXAMPLES=OFF -DJUMPOPT_BUILD_IPOPT=ON \
  -DJUMPOPT_BUILD_PYTHON=OFF -DJUMPOPT_SANITIZE=ON
cmake --build build-asan -j "${jobs}"
stage_done "sanitized build"

stage "stage 2/3: sanitized tests (ctest --test-dir build-asan)"
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
# -LE long: the NLP regressions that take minutes under the sanitizers (see tests/CMakeLists.txt).
ctest --test-dir build-asan --output-on-failure -j "${jobs}" -LE long
stage_done "sanitized tests"

stage "stage 3/3: fuzz harnesses (clang, libFuzzer + ASan + UBSan) in build-fuzz/"
cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g1" \
  -DCMAKE_CXX_COMPILER=clang++ -DJUMPOPT_BUILD_FUZZERS=ON -DJUMPOPT_BUILD_TESTS=OFF \
  -DJUMPOPT_BUILD_BENCHMARKS=OFF -DJUMPOPT_BUILD_EXAMPLES=OFF -DJUMPOPT_BUILD_IPOPT=ON \
  -DJUMPOPT_BUILD_PYTHON=OFF
cmake --build build-fuzz -j "${jobs}" --target jumpopt_fuzzers
bash fuzz/run_fuzzers.sh build-fuzz "${FUZZ_SECONDS:-3}"
stage_done "fuzz"

echo
echo "==== test.sh: all stages passed in $((SECONDS - start)) s${slurm_note:-} ===="
