#pragma once
/// @file
/// MATLAB results: solution.mat and sweep.mat (MAT-file version 5, which MATLAB's `load`,
/// Octave and scipy.io.loadmat read), written from the data of solution.json and sweep.csv as
/// their readers return it, so that a .mat file holds exactly what its folder's files hold.
/// docs/formats.md lists every variable with its unit and shape. Built only with matio
/// (Debian libmatio-dev): the target jumpopt::mat.
///
/// MATLAB conventions: a trajectory is one row per sample and one column per name (plot(t, q)
/// works), text is char (UTF-16, as MATLAB writes it), lists of names are 1×n cell arrays of
/// char, a number the JSON file has as null is NaN.
#include <filesystem>
#include <string_view>
#include <vector>

#include "jumpopt/files/format.hpp"
#include "jumpopt/files/solution_data.hpp"
#include "jumpopt/files/sweep_files.hpp"

namespace jumpopt::files {

/// The formats of the .mat files: each file's variables `format` and `version` hold them.
inline constexpr Format kSolutionMat{"jumpopt-solution-mat", 1};
inline constexpr Format kSweepMat{"jumpopt-sweep-mat", 1};

/// Writes solution.mat (format kSolutionMat) to `file`, atomically (see io::writeFileAtomically).
/// Throws std::runtime_error naming the file if it cannot be written.
void writeSolutionMat(const std::filesystem::path& file, const SolutionData& solution);

/// Writes sweep.mat (format kSweepMat) to `file`, atomically: the struct `sweep` with one
/// column per sweep.csv column, `columns` (their names in sweep.csv's order) and `parameter`.
void writeSweepMat(const std::filesystem::path& file, const SweepTable& table);

/// `jumpopt export DIR --mat`: reads DIR/solution.json (readSolutionJson) and DIR/sweep.csv
/// (readSweepCsv), whichever exist, and writes DIR/solution.mat and DIR/sweep.mat beside them.
/// Returns the files written. Throws InputError naming DIR when it holds neither, and as the
/// readers do for a file they cannot read.
std::vector<std::filesystem::path> exportMatFiles(const std::filesystem::path& dir);

}  // namespace jumpopt::files
