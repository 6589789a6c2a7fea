#pragma once
// The guess of a contact sequence from its phases (internal; SequenceProblem::guess).
#include <vector>

#include <Eigen/Core>

#include "jumpopt/trajopt/sequence_problem.hpp"
#include "sequence_layout.hpp"

namespace jumpopt::trajopt::detail {

/// Every variable of the sequence's NLP guessed from its phases (sequence_guess.cpp), before
/// the variables' bounds are applied.
Eigen::VectorXd sequenceGuess(const JumpTask& task, const SequenceLayout& layout,
                              const SequenceGuessOptions& options);

/// How far flight `phase` carries the body forward in a guess [m]: `flight_speed` times its
/// guessed duration T, unless that lands a foot that stands on a step after the flight short
/// of the step (each foot carried by the same distance from `foot_x`, where it is before the
/// flight). Then the distance nearest to it that puts every such foot 10 % of its step's length
/// in from the step's edges, or the middle of that range's ends when no distance fits them
/// all. A flight that overshoots keeps flight_speed T (the two-DOF leg's platform task solves
/// from its guess beyond the platform).
double guessFlightAdvance(const JumpTask& task, int phase, double flight_speed, double duration,
                          const std::vector<double>& foot_x);

}  // namespace jumpopt::trajopt::detail
