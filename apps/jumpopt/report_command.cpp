// `jumpopt report DIR`: the HTML report of a result folder (see jumpopt/report/report.hpp), and
// the helper the result-writing commands call to write it by default.

#include <iostream>
#include <memory>
#include <string>

#include <fmt/format.h>

#include "commands.hpp"
#include "jumpopt/io/escape.hpp"
#include "jumpopt/report/report.hpp"

namespace jumpopt::cli {

namespace {

struct ReportArgs {
  std::string dir;
  std::string robot;
  std::string gnuplot;
  bool no_png = false;
};

int run(const std::string& dir, const report::ReportOptions& options) {
  const report::ReportFiles files = report::writeReport(dir, options);
  std::size_t svgs = 0;
  for (const auto& f : files.figures) svgs += f.extension() == ".svg";
  for (const std::string& note : files.notes)
    std::cout << "report: not shown: " << io::terminalText(note) << "\n";
  std::cout << fmt::format("report: {} ({} figures in {})\n", io::terminalText(files.html.string()),
                           svgs, io::terminalText((files.html.parent_path() / "figures").string()));
  return 0;
}

}  // namespace

int writeReportFor(const std::string& dir, const std::string& robot) {
  report::ReportOptions options;
  options.robot = robot;
  return run(dir, options);
}

void addReportCommand(CLI::App& app, Action& action) {
  auto args = std::make_shared<ReportArgs>();
  CLI::App* cmd = app.add_subcommand(
      "report",
      "Write DIR/report.html (self-contained, offline) and DIR/figures/*.svg|png from the results "
      "in DIR: simulation.json, search.json, solution.json, sweep.csv");
  cmd->add_option("dir", args->dir, "Result folder")->required();
  cmd->add_option("--robot", args->robot,
                  "Robot file to draw the robot with (default: DIR/robot.yaml if present)");
  cmd->add_option("--gnuplot", args->gnuplot,
                  "gnuplot executable (default: $JUMPOPT_GNUPLOT, else gnuplot on PATH)");
  cmd->add_flag("--no-png", args->no_png, "Write the SVG figures only");
  cmd->callback([&action, args] {
    action = [args] {
      report::ReportOptions options;
      options.robot = args->robot;
      options.gnuplot = args->gnuplot;
      options.png = !args->no_png;
      return run(args->dir, options);
    };
  });
}

}  // namespace jumpopt::cli
