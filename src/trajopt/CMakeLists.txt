# jumpopt::trajopt — the trajectory optimizer: the jumping NLP (direct collocation with exact
# derivatives through second-order jets), task files, and the solve driver on IPOPT.
add_library(jumpopt_trajopt
  ../autodiff/jet_dynamics_small.cpp
  ../autodiff/jet_dynamics_large.cpp
  layout.cpp
  design.cpp
  initial_guess.cpp
  jump_problem.cpp
  jump_solver.cpp
  start_processes.cpp
  sweep.cpp
  ../files/solution_files.cpp
  ../study/verified_solve.cpp
  ../study/sweep_runner.cpp
  ../study/task_settings.cpp
  ../study/solve_summary.cpp
  ../io/task_file.cpp
)
add_library(jumpopt::trajopt ALIAS jumpopt_trajopt)
set_target_properties(jumpopt_trajopt PROPERTIES EXPORT_NAME trajopt OUTPUT_NAME jumpopt_trajopt)
target_include_directories(jumpopt_trajopt PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# Jets of 24 directions make 16 x 16 fixed-capacity matrices of 650 kB: above Eigen's 128 kB
# stack-object check (they live on the stack of one term evaluation, 2-4 MB for the quadruped).
target_compile_definitions(jumpopt_trajopt PRIVATE EIGEN_STACK_ALLOCATION_LIMIT=0)
target_link_libraries(jumpopt_trajopt PUBLIC jumpopt::core jumpopt::ipopt
  PRIVATE yaml-cpp fmt::fmt $<BUILD_INTERFACE:nlohmann_json::nlohmann_json> jumpopt_warnings)
install(TARGETS jumpopt_trajopt EXPORT jumpoptTargets)
