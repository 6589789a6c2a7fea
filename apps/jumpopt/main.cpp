// jumpopt: the command-line interface. Thin subcommands over the library; see commands.hpp.
//
// Exit codes: 0 success, 1 invalid input or failed work (the message goes to stderr),
// 2 command-line usage error; `solve` also 3, a plan the simulation contradicts
// (solve_command.cpp), and `sweep` 130, interrupted.

#include <exception>
#include <iostream>
#include <new>

#include <CLI/CLI.hpp>

#include "commands.hpp"
#include "jumpopt/input_error.hpp"

namespace {

constexpr int kExitFailure = 1;
constexpr int kExitUsage = 2;

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"jumpopt: optimal jumping trajectories for planar legged robots"};
  app.require_subcommand(1);
  jumpopt::cli::Action action;
  try {
    jumpopt::cli::addModelCommands(app, action);
    jumpopt::cli::addSimulateCommand(app, action);
    jumpopt::cli::addSearchCommand(app, action);
    jumpopt::cli::addReportCommand(app, action);
    jumpopt::cli::addSolveCommand(app, action);
    jumpopt::cli::addSweepCommand(app, action);
    jumpopt::cli::addValidateCommand(app, action);
    jumpopt::cli::addExportCommand(app, action);
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);  // prints help, or the error and a usage hint
    return code == 0 ? 0 : kExitUsage;
  } catch (const std::exception& e) {
    std::cerr << "jumpopt: error: " << e.what() << "\n";
    return kExitFailure;
  }
  if (!action) {
    std::cerr << "jumpopt: error: no command given (see --help)\n";
    return kExitUsage;
  }
  try {
    return action();
  } catch (const jumpopt::InputError& e) {
    std::cerr << "jumpopt: error: " << e.what() << "\n";
  } catch (const std::bad_alloc&) {
    std::cerr << "jumpopt: error: out of memory\n";
  } catch (const std::exception& e) {
    std::cerr << "jumpopt: error: " << e.what() << "\n";
  } catch (...) {
    std::cerr << "jumpopt: error: unknown failure\n";
  }
  return kExitFailure;
}
