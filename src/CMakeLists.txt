# jumpopt::core — robot model, kinematics, dynamics, simulation, file input. No solver headers here.
add_library(jumpopt_core
  model/dynamics.cpp
  sim/controllers.cpp
  sim/simulator.cpp
  sim/grid_search.cpp
  sim/gait.cpp
  io/robot_file.cpp
  io/yaml_reader.cpp
  io/number_text.cpp
  io/atomic_file.cpp
  files/simulation_files.cpp
  files/search_files.cpp
  files/torque_samples.cpp
  study/search.cpp
  study/simulate_run.cpp
  files/result_folder.cpp
  files/format.cpp
  io/csv.cpp
  io/text.cpp
  io/child_process.cpp
  io/process_pool.cpp
)
add_library(jumpopt::core ALIAS jumpopt_core)
set_target_properties(jumpopt_core PROPERTIES EXPORT_NAME core OUTPUT_NAME jumpopt_core)
target_include_directories(jumpopt_core PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(jumpopt_core PUBLIC Eigen3::Eigen PRIVATE yaml-cpp fmt::fmt Boost::headers jumpopt_warnings)
# nlohmann_json is header-only and private (result files): BUILD_INTERFACE keeps it out of the
# installed package's link interface, so consumers need not find it.
find_package(nlohmann_json 3 REQUIRED)
target_link_libraries(jumpopt_core PRIVATE $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)
install(TARGETS jumpopt_core jumpopt_warnings EXPORT jumpoptTargets)

if(JUMPOPT_BUILD_IPOPT)
  add_subdirectory(solve/ipopt)
  add_subdirectory(trajopt)
endif()

# jumpopt_report — figures (gnuplot, run as a subprocess) and the HTML report of a result folder.
# Used by the CLI; not part of the installed package.
add_library(jumpopt_report STATIC
  report/results.cpp
  report/drawing.cpp
  report/figures.cpp
  report/gnuplot.cpp
  report/html_page.cpp
  report/report.cpp
)
add_library(jumpopt::report ALIAS jumpopt_report)
target_link_libraries(jumpopt_report PUBLIC jumpopt_core
  PRIVATE fmt::fmt nlohmann_json::nlohmann_json jumpopt_warnings)
jumpopt_sanitized_driver(jumpopt_report)  # figures and HTML: driver code, see CMakeLists.txt
