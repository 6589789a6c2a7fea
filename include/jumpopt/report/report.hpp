#pragma once
/// @file
/// `jumpopt report DIR`: one self-contained HTML page (DIR/report.html) from whatever results a
/// folder holds — simulation.json, search.json (+ search.csv), solution.json, sweep.csv — and,
/// for drawing the robot, DIR/robot.yaml (or ReportOptions::robot).
///
/// The page has the summary table, the static figures (also written as DIR/figures/NAME.svg and
/// NAME.png, rendered by gnuplot; see figures.hpp) and an animation of the robot on a <canvas>
/// with play/pause, speed and a time slider. Everything it shows is inside the file: the
/// figures are embedded as data: URIs, the robot's drawing as JSON points computed here with
/// forwardKinematics(); it fetches nothing, so it works offline and opened from disk.
///
/// Files are written whole or not at all (io::writeFileAtomically()); gnuplot renders into a
/// temporary folder that is removed afterwards.
///
/// The page checks itself once loaded: it counts the drawn pixels of the canvas and of every
/// figure and writes the result into <body data-selfcheck="ok|fail: ..."> (the headless-browser
/// test reads it with --dump-dom).

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "jumpopt/report/terrain.hpp"

namespace jumpopt::report {

struct ReportOptions {
  /// The robot file; empty: DIR/robot.yaml if it exists (else the robot is not drawn).
  std::filesystem::path robot;
  /// The gnuplot executable (see findGnuplot()); empty: $JUMPOPT_GNUPLOT or PATH.
  std::string gnuplot;
  bool png = true;  ///< also write PNG figures (2x the SVG's pixel size)
  /// The ground to draw (steps, platforms, keep-out boxes from a task that has them); empty: the
  /// one the result files describe (folderGround(): simulation.json's slope).
  std::optional<GroundProfile> ground;
};

struct ReportFiles {
  std::filesystem::path html;                  ///< DIR/report.html
  std::vector<std::filesystem::path> figures;  ///< the SVGs and PNGs written
  std::vector<std::string> notes;              ///< what could not be shown, and why
};

/// Builds DIR/report.html (and DIR/figures/). Throws InputError for a folder without results or
/// an unreadable result file, GnuplotMissing without gnuplot, std::runtime_error otherwise.
ReportFiles writeReport(const std::filesystem::path& dir, const ReportOptions& options = {});

}  // namespace jumpopt::report
