# libFuzzer harnesses (docs/fuzzing.md): the robot file, the task file, the URDF importer and
# every result-file reader. Configured with JUMPOPT_BUILD_FUZZERS=ON in a build directory of its
# own, compiled with clang (libFuzzer is clang's); scripts/test.sh builds and runs them.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "JUMPOPT_BUILD_FUZZERS needs clang (libFuzzer): "
                      "-DCMAKE_CXX_COMPILER=clang++ in a build directory of its own")
endif()

find_package(nlohmann_json 3 REQUIRED)
find_package(urdfdom CONFIG REQUIRED)
find_package(tinyxml2 CONFIG REQUIRED)
if(NOT TARGET jumpopt::ipopt)
  message(FATAL_ERROR "JUMPOPT_BUILD_FUZZERS needs JUMPOPT_BUILD_IPOPT=ON (the task file's solver)")
endif()

# Only the sources the readers need, not the libraries' targets: the simulator, the NLP's terms
# and the report's figures are most of the libraries' compile time and no reader calls them.
# A source missing here is a link error, not a silent gap.
set(jumpopt_fuzzed_sources
  io/robot_file.cpp io/yaml_reader.cpp io/number_text.cpp io/names.cpp io/text.cpp io/csv.cpp
  io/atomic_file.cpp io/task_file.cpp io/task_terrain.cpp io/escape.cpp
  model/dynamics.cpp model/terrain.cpp
  files/format.cpp files/csv_table.cpp files/solution_reader.cpp files/simulation_files.cpp
  files/search_files.cpp files/sequence_reader.cpp files/sweep_files.cpp files/torque_samples.cpp
  report/results.cpp
  trajopt/contact_phases.cpp trajopt/design.cpp
  urdf/urdf_import.cpp urdf/planar_tree.cpp urdf/urdf_xml.cpp urdf/import_report.cpp
)
list(TRANSFORM jumpopt_fuzzed_sources PREPEND ${PROJECT_SOURCE_DIR}/src/)

# The library code gets the coverage instrumentation (fuzzer-no-link) and both sanitizers; a
# sanitizer report aborts the run (no recover), which libFuzzer records as a crash.
set(jumpopt_fuzz_flags -fsanitize=address,undefined -fno-sanitize-recover=all
                       -fno-omit-frame-pointer)
# One section per function, and the harnesses link with lld's --gc-sections: a reader's file also
# holds its writer, which calls the simulator; unreached, the writer is dropped with its
# references. (GNU ld keeps every function: the coverage tables, reached through __start_
# symbols, name them all; lld's -z start-stop-gc lets them go.)
add_library(jumpopt_fuzzed STATIC ${jumpopt_fuzzed_sources})
target_compile_options(jumpopt_fuzzed PRIVATE -fsanitize=fuzzer-no-link ${jumpopt_fuzz_flags}
                                              -ffunction-sections -fdata-sections)
target_include_directories(jumpopt_fuzzed PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_include_directories(jumpopt_fuzzed SYSTEM PRIVATE ${urdfdom_INCLUDE_DIRS})
target_link_libraries(jumpopt_fuzzed PUBLIC Eigen3::Eigen
  PRIVATE yaml-cpp fmt::fmt Boost::headers nlohmann_json::nlohmann_json ${urdfdom_LIBRARIES}
          tinyxml2::tinyxml2 jumpopt_warnings)

add_custom_target(jumpopt_fuzzers)

# One harness: fuzz_NAME from SOURCE, with its seed corpus in corpus/NAME/ and the compile
# definitions given after the source.
function(jumpopt_add_fuzzer name source)
  add_executable(fuzz_${name} ${source})
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer ${jumpopt_fuzz_flags})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer ${jumpopt_fuzz_flags} -fuse-ld=lld
                      -Wl,--gc-sections -Wl,-z,start-stop-gc)
  target_link_libraries(fuzz_${name} PRIVATE jumpopt_fuzzed jumpopt_warnings)
  target_compile_definitions(fuzz_${name} PRIVATE ${ARGN})
  add_dependencies(jumpopt_fuzzers fuzz_${name})
endfunction()

jumpopt_add_fuzzer(robot_file fuzz_robot_file.cpp)
jumpopt_add_fuzzer(task_file fuzz_task_file.cpp
  JUMPOPT_FUZZ_TASK_DIR="${PROJECT_SOURCE_DIR}/examples/tasks")
# The task file's reader names the IPOPT adapter (solveOptions()), which no harness calls: the
# project's adapter links as it is, uninstrumented (it is not under test).
target_link_libraries(fuzz_task_file PRIVATE jumpopt::ipopt)
jumpopt_add_fuzzer(urdf fuzz_urdf.cpp)
set(jumpopt_fuzzed_readers solution_json knots_csv midpoints_csv torque_csv simulation_json
    simulation_csv search_json search_csv sweep_csv sweep_summary_json torque_samples_csv
    mujoco_csv sequence_json sequence_knots_csv)
# The reader table compiles once; each harness adds the line naming its reader.
add_library(jumpopt_fuzz_result_file OBJECT fuzz_result_file.cpp)
target_compile_options(jumpopt_fuzz_result_file PRIVATE -fsanitize=fuzzer ${jumpopt_fuzz_flags})
target_compile_definitions(jumpopt_fuzz_result_file PRIVATE
  JUMPOPT_FUZZ_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
target_link_libraries(jumpopt_fuzz_result_file PRIVATE jumpopt_fuzzed jumpopt_warnings)
foreach(reader ${jumpopt_fuzzed_readers})
  jumpopt_add_fuzzer(${reader} fuzz_reader_name.cpp JUMPOPT_FUZZ_READER="${reader}")
  target_link_libraries(fuzz_${reader} PRIVATE jumpopt_fuzz_result_file)
endforeach()
