#!/usr/bin/env bash
# CPU time (user seconds) to compile some of a configured build's translation units, with extra
# compiler flags appended, to compare compile-time choices on a noisy machine: run each variant
# more than once, alternating. Nothing in the build directory changes (objects go to a temporary
# file). Example (the sanitized stage of scripts/test.sh, configured in build-asan/):
#   bash bench/compile_time.sh build-asan ""
#   bash bench/compile_time.sh build-asan "-fsanitize=vptr,null,alignment"
# The default translation units are five of the heaviest of that stage; list others after the flags.
set -euo pipefail
build=${1:?build directory}
extra=${2-}
shift 2 || shift $#
units=("$@")
if [[ ${#units[@]} -eq 0 ]]; then
  units=(src/CMakeFiles/jumpopt_core.dir/sim/simulator.cpp.o src/CMakeFiles/jumpopt_core.dir/sim/gait.cpp.o
         src/CMakeFiles/jumpopt_core.dir/io/robot_file.cpp.o src/trajopt/CMakeFiles/jumpopt_trajopt.dir/jump_problem.cpp.o
         tests/CMakeFiles/test_dynamics.dir/test_dynamics.cpp.o)
fi
object=$(mktemp --suffix=.o)
trap 'rm -f "${object}"' EXIT
total=0
for unit in "${units[@]}"; do
  command=$(ninja -C "${build}" -t commands "${unit}" | tail -1 |
            sed "s| -o [^ ]*| -o ${object}|; s| -MD -MT [^ ]* -MF [^ ]*||")
  seconds=$( { (cd "${build}" && /usr/bin/time -f "%U" bash -c "${command} ${extra}") ; } 2>&1 | tail -1)
  echo "${seconds} s  ${unit}"
  total=$(awk -v a="${total}" -v b="${seconds}" 'BEGIN { print a + b }')
done
echo "total ${total} s user (extra flags: '${extra}')"
