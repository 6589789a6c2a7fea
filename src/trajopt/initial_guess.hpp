#pragma once
// Initial guesses of a JumpProblem and reading a trajectory back from its variables (internal).
#include <Eigen/Core>

#include "jumpopt/trajopt/jump_problem.hpp"
#include "layout.hpp"

namespace jumpopt::trajopt::detail {

/// A simulated maximum-torque push from the crouched posture to take-off, sampled at the knots;
/// if that push does not take off, the crouched posture held still at static equilibrium.
Eigen::VectorXd defaultInitialGuess(const JumpTask& task, const ConstraintSet& constraints,
                                    const Layout& layout);

/// A previous trajectory resampled at this problem's knots (its τ and d refitted if needed).
Eigen::VectorXd guessFromTrajectory(const JumpTask& task, const ConstraintSet& constraints,
                                    const Layout& layout, const JumpTrajectory& previous);

JumpTrajectory extractTrajectory(const JumpTask& task, const ConstraintSet& constraints,
                                 const Layout& layout, const Eigen::Ref<const Eigen::VectorXd>& x);

/// The crouched posture of the task (feet on the ground at their x, body at its initial height).
/// Throws InputError when the inverse kinematics does not converge.
DofVector<double> crouchedPosture(const JumpTask& task);

}  // namespace jumpopt::trajopt::detail
