# jumpopt::trajopt — the trajectory optimizer: the jumping NLP (direct collocation with exact
# derivatives through second-order jets), task files, and the solve driver on IPOPT.

# The NLP's term families (docs/nlp_terms.md): one file each, the only files that instantiate
# their evaluation for double and the jets.
set(jumpopt_term_sources
  terms/assembly.cpp
  terms/evaluator.cpp
  terms/linear_rows.cpp
  terms/dynamics.cpp
  terms/trapezoidal_defects.cpp
  terms/hermite_simpson.cpp
  terms/take_off.cpp
  terms/motor_envelope.cpp
  terms/contact.cpp
  terms/energy.cpp
  terms/gait.cpp
  terms/cost_of_transport.cpp
  terms/torque_regularization.cpp
  terms/joint_clearance.cpp
)
add_library(jumpopt_trajopt
  ../autodiff/jet_dynamics_small.cpp
  ../autodiff/jet_dynamics_large.cpp
  contact_phases.cpp
  sequence/sequence_layout.cpp
  sequence/sequence_terms.cpp
  sequence/sequence_midpoints.cpp
  sequence/sequence_flight.cpp
  sequence/sequence_goals.cpp
  sequence/sequence_guess.cpp
  sequence/sequence_warm_start.cpp
  sequence/sequence_rows.cpp
  sequence/sequence_terrain.cpp
  sequence/sequence_touch_down.cpp
  sequence/sequence_joint_clearance.cpp
  sequence/sequence_support.cpp
  sequence/sequence_stance_feedback.cpp
  sequence/sequence_forces.cpp
  sequence/sequence_tracking.cpp
  sequence/sequence_problem.cpp
  sequence/sequence_verification.cpp
  sequence/sequence_verification_checks.cpp
  sequence/sequence_solver.cpp
  layout.cpp
  design.cpp
  initial_guess.cpp
  variable_bounds.cpp
  jump_problem.cpp
  ${jumpopt_term_sources}
  jump_solver.cpp
  verification_verdict.cpp
  start_processes.cpp
  sweep.cpp
  ../files/solution_files.cpp
  ../files/sequence_files.cpp
  ../files/sequence_warm_start.cpp
  ../study/verified_solve.cpp
  ../study/sweep_runner.cpp
  ../study/design_points.cpp
  ../study/design_study.cpp
  ../study/task_settings.cpp
  ../study/solve_summary.cpp
  ../study/sequence_solve.cpp
  ../io/task_file.cpp
  ../io/task_terrain.cpp
)
add_library(jumpopt::trajopt ALIAS jumpopt_trajopt)
# The term families compile as one translation unit: apart, each compiles Eigen and the jets'
# arithmetic for itself, 108 s of CPU instead of 38 s (docs/nlp_terms.md, "Build time"). Names
# in their anonymous namespaces must therefore differ between the files.
set_target_properties(jumpopt_trajopt PROPERTIES UNITY_BUILD ON UNITY_BUILD_MODE GROUP)
set_source_files_properties(${jumpopt_term_sources} PROPERTIES UNITY_GROUP terms)
set_target_properties(jumpopt_trajopt PROPERTIES EXPORT_NAME trajopt OUTPUT_NAME jumpopt_trajopt)
target_include_directories(jumpopt_trajopt PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# Jets of 24 directions make 16 x 16 fixed-capacity matrices of 650 kB: above Eigen's 128 kB
# stack-object check (they live on the stack of one term evaluation, 2-4 MB for the quadruped).
target_compile_definitions(jumpopt_trajopt PRIVATE EIGEN_STACK_ALLOCATION_LIMIT=0)
target_link_libraries(jumpopt_trajopt PUBLIC jumpopt::core jumpopt::ipopt
  PRIVATE yaml-cpp fmt::fmt $<BUILD_INTERFACE:nlohmann_json::nlohmann_json> jumpopt_warnings
  Boost::headers)  # boost/random/sobol.hpp (study/design_points.cpp)
install(TARGETS jumpopt_trajopt EXPORT jumpoptTargets)
