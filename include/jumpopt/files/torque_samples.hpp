#pragma once
/// @file
/// A sampled stance torque, the input of `jumpopt simulate --torque FILE.csv`: a header line
/// (t [s], then one name per actuator), then one row of numbers per sample time, the times
/// strictly increasing. Lines starting with '#' and blank lines are skipped, so a file may start
/// with comments. It is a file people write by hand, so its format line
/// ("# format: jumpopt-torque-samples, version 1", files::kTorqueSamplesCsv) is optional: the
/// writer below puts it first, and a file that starts with another format's line (a solution's
/// torque.csv, whose polynomial `simulate --torque` reads by study::setStanceTorqueFile()) is
/// refused saying what it is.
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace jumpopt::files {

struct TorqueSamples {
  std::vector<std::string> columns;  ///< the header: "t [s]", then one name per actuator
  std::vector<double> times;         ///< [s], strictly increasing
  Eigen::MatrixXd torque;            ///< one row per time, one column per actuator [N m]
};

/// The file's samples for a robot with `actuators` actuators. Throws InputError naming the file
/// and the line: unreadable, a header of the wrong width or of numbers, a row of the wrong
/// width or with a word, times that do not increase, no samples.
TorqueSamples readTorqueSamplesCsv(const std::filesystem::path& file, int actuators);

/// The file's text (numbers in their shortest round-trip form).
std::string torqueSamplesCsv(const TorqueSamples& samples);

}  // namespace jumpopt::files
