#!/usr/bin/env bash
# Compiler and linker launcher that appends one line per build step to ${JUMPOPT_CPU_LOG}:
# user and system CPU seconds, wall seconds, and the step's output. On a shared machine the
# wall times of .ninja_log grow with the load; the CPU times do not, so their sum is what two
# builds are compared by (bench/README.md, "Build time (CI)"). Use:
#   cmake ... -DCMAKE_CXX_COMPILER_LAUNCHER=$PWD/bench/cpu_time_launcher.sh \
#             -DCMAKE_CXX_LINKER_LAUNCHER=$PWD/bench/cpu_time_launcher.sh
#   JUMPOPT_CPU_LOG=$PWD/cpu.log cmake --build build
#   awk '{s += $1 + $2} END {print NR, s}' cpu.log
set -euo pipefail
log=${JUMPOPT_CPU_LOG:-/dev/null}
output=?
previous=
for argument in "$@"; do
  [[ ${previous} == -o ]] && output=${argument}
  previous=${argument}
done
exec /usr/bin/time -a -o "${log}" -f "%U %S %e ${output}" "$@"
