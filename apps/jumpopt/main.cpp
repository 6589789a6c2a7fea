// jumpopt: the command-line interface. Thin subcommands over the library; see commands.hpp.
//
// Exit codes: 0 success, 1 invalid input or failed work (the message goes to stderr),
// 2 command-line usage error; `solve` also 3, a plan the simulation contradicts
// (solve_command.cpp), and `sweep` 130, interrupted. An error message may quote a file's bytes: it
// is printed through io::terminalText(), so no escape sequence reaches the terminal.

#include <exception>
#include <iostream>
#include <new>
#include <string>

#include <CLI/CLI.hpp>

#include "commands.hpp"
#include "jumpopt/input_error.hpp"
#include "jumpopt/io/escape.hpp"

namespace {

constexpr int kExitFailure = 1;
constexpr int kExitUsage = 2;

/// CLI11 answers a word that names no command with "A subcommand is required". The first word
/// of the command line (after the commands it names) that names none of the commands of a
/// command that needs one gets its own message, with the commands there are; "" if none.
std::string unknownCommand(const CLI::App& app, int argc, char** argv) {
  const CLI::App* command = &app;
  std::string path = "jumpopt";
  for (int i = 1; i < argc; ++i) {
    const std::string word = argv[i];
    if (word.empty() || word[0] == '-' || command->get_require_subcommand_min() == 0) return {};
    const auto named =
        command->get_subcommands([&](const CLI::App* sub) { return sub->check_name(word); });
    if (named.empty()) {
      std::string names;
      for (const CLI::App* sub : command->get_subcommands({}))
        if (!sub->get_name().empty())  // option groups are nameless subcommands
          names += (names.empty() ? "" : ", ") + sub->get_name();
      return "unknown command '" + word + "' for " + path + "; the commands are: " + names;
    }
    command = named.front();
    path += " " + word;
  }
  return {};
}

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
    jumpopt::cli::addStudyCommand(app, action);
    jumpopt::cli::addValidateCommand(app, action);
    jumpopt::cli::addExportCommand(app, action);
    if (const std::string unknown = unknownCommand(app, argc, argv); !unknown.empty()) {
      std::cerr << "jumpopt: error: " << unknown << "\nRun with --help for more information.\n";
      return kExitUsage;
    }
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);  // prints help, or the error and a usage hint
    return code == 0 ? 0 : kExitUsage;
  } catch (const std::exception& e) {
    std::cerr << "jumpopt: error: " << jumpopt::io::terminalText(e.what()) << "\n";
    return kExitFailure;
  }
  if (!action) {
    std::cerr << "jumpopt: error: no command given (see --help)\n";
    return kExitUsage;
  }
  try {
    return action();
  } catch (const jumpopt::InputError& e) {
    std::cerr << "jumpopt: error: " << jumpopt::io::terminalText(e.what()) << "\n";
  } catch (const std::bad_alloc&) {
    std::cerr << "jumpopt: error: out of memory\n";
  } catch (const std::exception& e) {
    std::cerr << "jumpopt: error: " << jumpopt::io::terminalText(e.what()) << "\n";
  } catch (...) {
    std::cerr << "jumpopt: error: unknown failure\n";
  }
  return kExitFailure;
}
