# The CLI's files compile as two unity sources instead of one translation unit each: every
# command file includes <CLI/CLI.hpp> (commands.hpp), and CLI11 2.3 is header-only with no
# compiled mode in Debian's package, so each file paid about 12 s of CPU for CLI11 alone
# (bench/README.md, "Build time (CI)"). Two groups, not one, keep both cores busy. Names in the
# files' anonymous namespaces must differ within a group: the groups below keep apart the files
# that share such names (setupFrom: search/simulate; printSummary and kExitInterrupted:
# study/sweep; ExportArgs: export/model_export). A file in no group compiles on its own, so a
# new command file builds either way.
if(NOT JUMPOPT_UNITY_CLI)
  return()
endif()
set_target_properties(jumpopt PROPERTIES UNITY_BUILD ON UNITY_BUILD_MODE GROUP)
set(jumpopt_cli_group_a main.cpp model_commands.cpp search_command.cpp report_command.cpp
    solve_command.cpp study_command.cpp validate_command.cpp text_parsing.cpp export_command.cpp)
set(jumpopt_cli_group_b simulate_command.cpp solve_sequence.cpp sweep_command.cpp
    option_conflicts.cpp model_export_command.cpp urdf_flags.cpp stop_signals.cpp)
list(TRANSFORM jumpopt_cli_group_a PREPEND ${PROJECT_SOURCE_DIR}/apps/jumpopt/)
list(TRANSFORM jumpopt_cli_group_b PREPEND ${PROJECT_SOURCE_DIR}/apps/jumpopt/)
set_source_files_properties(${jumpopt_cli_group_a} TARGET_DIRECTORY jumpopt
                            PROPERTIES UNITY_GROUP cli_a)
set_source_files_properties(${jumpopt_cli_group_b} TARGET_DIRECTORY jumpopt
                            PROPERTIES UNITY_GROUP cli_b)
