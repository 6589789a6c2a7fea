#pragma once
/// @file
/// A contact sequence's plan (sequence.json, files/sequence_data.hpp) in the report: its knots
/// as the solution the time plots and the animation draw, its phases as their bands, and its
/// summary table (what it optimized: distance, flight, apex, energy, each phase's duration).
#include <vector>

#include "jumpopt/files/sequence_data.hpp"
#include "jumpopt/report/summary.hpp"
#include "jumpopt/report/timeline.hpp"

namespace jumpopt::report {

/// The plan's knots (t, q, q̇, τ) with its robot, task, status and objective, as the figures
/// read a solution; no predicted apex, forces or motors (a sequence's file has none).
SolutionData sequenceAsSolution(const files::SequenceData& sequence);

/// The folder's sequence as a solution (sequenceAsSolution) when it has a sequence and no
/// solution.json, else nothing: what the figures and the animation draw.
std::optional<SolutionData> sequencePlanOf(const ResultFolder& folder);

/// One band per phase: kind "stance" or "flight", labelled by the phase's name and feet.
std::vector<PhaseInterval> sequencePhaseIntervals(const files::SequenceData& sequence);

/// The sequence's table: status, objective, distance, flight time, apex, energy, iterations and
/// time, the starts that converged; a row per phase (its feet, start and duration).
SummaryTable sequenceTable(const files::SequenceData& sequence);

}  // namespace jumpopt::report
