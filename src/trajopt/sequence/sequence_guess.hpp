#pragma once
// The guess of a contact sequence from its phases (internal; SequenceProblem::guess).
#include <Eigen/Core>

#include "jumpopt/trajopt/sequence_problem.hpp"
#include "sequence_layout.hpp"

namespace jumpopt::trajopt::detail {

/// Every variable of the sequence's NLP guessed from its phases (sequence_guess.cpp), before
/// the variables' bounds are applied.
Eigen::VectorXd sequenceGuess(const JumpTask& task, const SequenceLayout& layout,
                              const SequenceGuessOptions& options);

}  // namespace jumpopt::trajopt::detail
