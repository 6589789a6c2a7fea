find_package(benchmark REQUIRED)
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(source ${bench_sources})
  get_filename_component(name ${source} NAME_WE)
  if(name MATCHES "^bench_(solve|sweep)$" AND NOT TARGET jumpopt::trajopt)
    continue()  # the optimizer needs JUMPOPT_BUILD_IPOPT
  endif()
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE jumpopt::core benchmark::benchmark jumpopt_warnings)
  if(name MATCHES "^bench_(solve|sweep)$")
    target_link_libraries(${name} PRIVATE jumpopt::trajopt)
  endif()
  target_compile_definitions(${name} PRIVATE JUMPOPT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()

# Not a Google Benchmark: a table of IPOPT iterations (bench/README.md, "Warm starts").
if(TARGET jumpopt::trajopt)
  add_executable(warm_start_barrier warm_start_barrier.cpp)
  target_link_libraries(warm_start_barrier PRIVATE jumpopt::trajopt jumpopt_warnings)
  target_compile_definitions(warm_start_barrier PRIVATE JUMPOPT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # Not a Google Benchmark either: iterations under IPOPT options (bench/README.md, "Solver settings").
  add_executable(solver_settings solver_settings.cpp)
  target_link_libraries(solver_settings PRIVATE jumpopt::trajopt jumpopt_warnings)
  target_compile_definitions(solver_settings PRIVATE JUMPOPT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # Nor this: a sequence plan's contact forces at and between its knots (bench/README.md, "The
  # forward jump with the simulator's check", branch forces6).
  add_executable(sequence_forces sequence_forces.cpp)
  target_link_libraries(sequence_forces PRIVATE jumpopt::trajopt jumpopt_warnings)
  # Nor this: the rows a sequence's solve ends on, by name (bench/README.md, "The bipeds'
  # landings").
  add_executable(sequence_rows sequence_rows.cpp)
  target_link_libraries(sequence_rows PRIVATE jumpopt::trajopt jumpopt_warnings)
endif()
