#pragma once
/// @file
/// What a verified solve found, as labelled lines of text: `jumpopt solve` prints them, a script
/// may print or log them too. Each line is a label ("h_max", "simulated", ...) and its text; the
/// gait check's continuation lines have an empty label.
#include <string>
#include <vector>

#include "jumpopt/io/task_file.hpp"
#include "jumpopt/study/verified_solve.hpp"

namespace jumpopt::study {

struct SummaryLine {
  std::string label;
  std::string text;
};

/// The task and its transcription, the solver's status, the objective, the predicted h_max, the
/// design values, the energy (and η), the multistart's spread, the verification and its verdict
/// ("verdict": verified, or contradicted with the reason), the gait check and the warnings.
std::vector<SummaryLine> summaryLines(const TaskFile& file, const VerifiedSolve& solve);

}  // namespace jumpopt::study
