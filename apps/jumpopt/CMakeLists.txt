find_package(CLI11 REQUIRED)
# main.cpp parses the command line; each *_commands.cpp holds one family of subcommands.
add_executable(jumpopt main.cpp model_commands.cpp)
target_link_libraries(jumpopt PRIVATE jumpopt::core CLI11::CLI11 fmt::fmt jumpopt_warnings)
install(TARGETS jumpopt)
