# CTest install_and_find_package: installs the build tree into a fresh prefix, builds the project
# in this directory against it with find_package(jumpopt COMPONENTS ...), and runs it: a robot
# file, the verified solve of the paper's task and a resumed sweep, in-process.
# Fails (FATAL_ERROR) at the first step that fails.
#
#   cmake -DBUILD_DIR=<jumpopt build> -DSOURCE_DIR=<jumpopt source> -DWORK_DIR=<scratch>
#         [-DCONFIG=<config>] [-DGENERATOR=<generator>] [-DCXX_COMPILER=<compiler>]
#         -P run_consumer_test.cmake
cmake_minimum_required(VERSION 3.25)

foreach(var BUILD_DIR SOURCE_DIR WORK_DIR)
  if(NOT DEFINED ${var} OR "${${var}}" STREQUAL "")
    message(FATAL_ERROR "run_consumer_test.cmake: -D${var}=... is required")
  endif()
endforeach()
if(NOT DEFINED CONFIG OR "${CONFIG}" STREQUAL "")
  set(CONFIG Release)
endif()

set(prefix "${WORK_DIR}/consumer-prefix")
set(consumer_build "${WORK_DIR}/consumer-build")
file(REMOVE_RECURSE "${prefix}" "${consumer_build}")

function(run_step name)
  list(JOIN ARGN " " command_line)
  message(STATUS "[install_and_find_package] ${name}: ${command_line}")
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "[install_and_find_package] ${name} failed (${rc}):\n${out}\n${err}")
  endif()
  set(step_output "${out}" PARENT_SCOPE)
endfunction()

run_step(install "${CMAKE_COMMAND}" --install "${BUILD_DIR}" --prefix "${prefix}" --config "${CONFIG}")

set(configure_args -S "${SOURCE_DIR}/tests/consumer" -B "${consumer_build}"
    "-DCMAKE_PREFIX_PATH=${prefix}" "-DCMAKE_BUILD_TYPE=${CONFIG}"
    # Only the fresh prefix: neither the user's nor the system's package registry.
    -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF -DCMAKE_FIND_USE_SYSTEM_PACKAGE_REGISTRY=OFF)
if(DEFINED GENERATOR AND NOT "${GENERATOR}" STREQUAL "")
  list(APPEND configure_args -G "${GENERATOR}")
endif()
if(DEFINED CXX_COMPILER AND NOT "${CXX_COMPILER}" STREQUAL "")
  list(APPEND configure_args "-DCMAKE_CXX_COMPILER=${CXX_COMPILER}")
endif()
run_step(configure "${CMAKE_COMMAND}" ${configure_args})

# The package must have come from the fresh prefix, not from somewhere else on the machine.
file(STRINGS "${consumer_build}/CMakeCache.txt" found_dir REGEX "^jumpopt_DIR:")
string(REGEX REPLACE "^jumpopt_DIR:[A-Z]+=" "" found_dir "${found_dir}")
file(REAL_PATH "${found_dir}" found_dir)
file(REAL_PATH "${prefix}" real_prefix)
string(FIND "${found_dir}" "${real_prefix}/" at)
if(NOT at EQUAL 0)
  message(FATAL_ERROR "[install_and_find_package] jumpopt was found in ${found_dir}, "
                      "not in the fresh prefix ${real_prefix}")
endif()

run_step(build "${CMAKE_COMMAND}" --build "${consumer_build}" --config "${CONFIG}")

find_program(consumer jumpopt_consumer PATHS "${consumer_build}" "${consumer_build}/${CONFIG}"
             NO_DEFAULT_PATH REQUIRED)
run_step(run "${consumer}" "${SOURCE_DIR}/robots/single_dof_leg.yaml"
         "${SOURCE_DIR}/examples/tasks/single_leg_max_height.yaml" "${WORK_DIR}/consumer-run")
message(STATUS "[install_and_find_package] consumer output:\n${step_output}")
foreach(expected "(^|\n)dof 4\n" "ok     the verified solve reproduces"
                 "ok     the resumed sweep's rows equal")
  if(NOT step_output MATCHES "${expected}")
    message(FATAL_ERROR "[install_and_find_package] expected \"${expected}\" in the output, got:\n"
                        "${step_output}")
  endif()
endforeach()

# The installed package ships the robot files as well.
if(NOT EXISTS "${prefix}/share/jumpopt/robots/single_dof_leg.yaml")
  message(FATAL_ERROR "[install_and_find_package] ${prefix}/share/jumpopt/robots/"
                      "single_dof_leg.yaml was not installed")
endif()
message(STATUS "[install_and_find_package] passed")
