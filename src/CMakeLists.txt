# jumpopt::core — robot model, kinematics, dynamics, simulation, file input. No solver headers here.
add_library(jumpopt_core
  model/dynamics.cpp
  model/terrain.cpp
  sim/controllers.cpp
  sim/simulator.cpp
  sim/simulator_events.cpp
  sim/simulator_phases.cpp
  sim/simulator_terrain.cpp
  sim/grid_search.cpp
  sim/gait.cpp
  io/robot_file.cpp
  io/yaml_reader.cpp
  io/number_text.cpp
  io/atomic_file.cpp
  io/folder_lock.cpp
  io/output_folder.cpp
  files/simulation_files.cpp
  files/search_files.cpp
  files/torque_samples.cpp
  study/search.cpp
  study/simulate_run.cpp
  files/result_folder.cpp
  files/format.cpp
  files/sweep_files.cpp
  files/study_files.cpp
  files/csv_table.cpp
  files/solution_reader.cpp
  files/sequence_reader.cpp
  io/csv.cpp
  io/text.cpp
  io/names.cpp
  io/escape.cpp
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

add_subdirectory(urdf)

if(JUMPOPT_BUILD_IPOPT)
  add_subdirectory(solve/kkt)
  add_subdirectory(solve/ipopt)
  add_subdirectory(trajopt)
endif()

# jumpopt::report — figures (gnuplot, run as a subprocess) and the HTML report of a result folder.
add_library(jumpopt_report STATIC
  report/results.cpp
  report/drawing.cpp
  report/figures.cpp
  report/figure_helpers.cpp
  report/figures_jump.cpp
  report/figures_motion.cpp
  report/figures_studies.cpp
  report/figures_design_study.cpp
  report/gnuplot.cpp
  report/html_page.cpp
  report/report.cpp
  report/summary.cpp
  report/summary_gait.cpp
  report/summary_solution.cpp
  report/sequence.cpp
  report/terrain.cpp
  report/timeline.cpp
)
add_library(jumpopt::report ALIAS jumpopt_report)
set_target_properties(jumpopt_report PROPERTIES EXPORT_NAME report OUTPUT_NAME jumpopt_report)
target_link_libraries(jumpopt_report PUBLIC jumpopt_core
  PRIVATE fmt::fmt $<BUILD_INTERFACE:nlohmann_json::nlohmann_json> jumpopt_warnings)
jumpopt_sanitized_driver(jumpopt_report)  # figures and HTML: driver code, see CMakeLists.txt
install(TARGETS jumpopt_report EXPORT jumpoptTargets)

# jumpopt_mujoco — the independent check: MJCF export and replays of plans in MuJoCo
# (docs/mujoco.md). Optional: built when MuJoCo 2.2 and tinyxml2 are found (scripts/setup.sh
# installs them). Not part of the installed package, like the report library it reads through.
find_package(mujoco 2.2 QUIET)
find_package(tinyxml2 QUIET)
if(mujoco_FOUND AND tinyxml2_FOUND)
  add_library(jumpopt_mujoco STATIC
    mujoco/mjcf.cpp
    mujoco/engine.cpp
    mujoco/replay.cpp
    mujoco/validation_files.cpp
  )
  add_library(jumpopt::mujoco ALIAS jumpopt_mujoco)
  target_link_libraries(jumpopt_mujoco PUBLIC jumpopt_core jumpopt_report mujoco::mujoco
    PRIVATE tinyxml2::tinyxml2 fmt::fmt nlohmann_json::nlohmann_json jumpopt_warnings)
  jumpopt_sanitized_driver(jumpopt_mujoco)
else()
  message(STATUS "jumpopt: MuJoCo 2.2 or tinyxml2 not found: no jumpopt::mujoco, no `jumpopt validate`")
endif()

# jumpopt_mat — MATLAB results (solution.mat, sweep.mat; files/mat_files.hpp). Optional: built
# when matio is found (Debian libmatio-dev; scripts/setup.sh installs it); without it the CLI's
# --mat says so. Not part of the installed package (its users would need matio's pkg-config).
option(JUMPOPT_WITH_MATIO "Build the .mat writer (jumpopt::mat) when matio is found" ON)
if(JUMPOPT_WITH_MATIO)
  find_package(PkgConfig QUIET)
  if(PkgConfig_FOUND)
    # GLOBAL: the tests read the files back through matio too.
    pkg_check_modules(MATIO QUIET IMPORTED_TARGET GLOBAL matio)
  endif()
endif()
if(TARGET PkgConfig::MATIO)
  add_library(jumpopt_mat STATIC files/mat_files.cpp files/mat_variables.cpp)
  add_library(jumpopt::mat ALIAS jumpopt_mat)
  target_link_libraries(jumpopt_mat PUBLIC jumpopt_core PRIVATE PkgConfig::MATIO fmt::fmt
    jumpopt_warnings)
else()
  message(STATUS "jumpopt: matio not found (or JUMPOPT_WITH_MATIO=OFF): no jumpopt::mat, no --mat")
endif()
