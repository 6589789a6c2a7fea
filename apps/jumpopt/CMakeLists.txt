find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
# main.cpp parses the command line; each *_commands.cpp holds one family of subcommands.
add_executable(jumpopt main.cpp model_commands.cpp
  simulate_command.cpp search_command.cpp report_command.cpp solve_command.cpp solve_sequence.cpp sweep_command.cpp study_command.cpp
  text_parsing.cpp option_conflicts.cpp validate_command.cpp model_export_command.cpp urdf_flags.cpp
  export_command.cpp stop_signals.cpp)
target_link_libraries(jumpopt PRIVATE jumpopt::core jumpopt::trajopt jumpopt::report jumpopt::urdf CLI11::CLI11 fmt::fmt
  nlohmann_json::nlohmann_json jumpopt_warnings)
if(TARGET jumpopt::mujoco)  # `jumpopt validate` and `model export --mjcf` (src/CMakeLists.txt)
  target_link_libraries(jumpopt PRIVATE jumpopt::mujoco)
  target_compile_definitions(jumpopt PRIVATE JUMPOPT_HAVE_MUJOCO)
endif()
if(TARGET jumpopt::mat)  # `jumpopt export DIR --mat`, --mat on solve and sweep
  target_link_libraries(jumpopt PRIVATE jumpopt::mat)
  target_compile_definitions(jumpopt PRIVATE JUMPOPT_HAVE_MATIO)
endif()
jumpopt_sanitized_driver(jumpopt)
install(TARGETS jumpopt)
