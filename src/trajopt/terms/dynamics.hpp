#pragma once
// The dynamics family (internal): M q̈ + C − Q_friction − B τ − Jᵀ d = 0 and the contact
// kinematics at acceleration, position and velocity level, at the knots (and, through
// makeDynamicsTerm, at the Hermite–Simpson midpoints).
#include <memory>
#include <vector>

#include "assembly.hpp"

namespace jumpopt::trajopt::detail {

/// The local rows of a dynamics term's blocks; -1 for a block it does not have.
struct DynamicsRows {
  int dynamics = 0, acceleration = -1, position = -1, velocity = -1;
};

/// What a linear input of a dynamics term multiplies.
struct DynamicsInput {
  enum class Kind {
    Acceleration,  ///< q̈_index
    Force,         ///< contributes `weight` · d_index
    Torque,        ///< contributes `weight` · τ_index
    FootX,         ///< the x of stance foot `index` (position rows)
  };
  Kind kind = Kind::Acceleration;
  int index = 0;
  double weight = 1.0;
};

/// A dynamics term: `shape` has the rows of `rows`' blocks, the nonlinear inputs q, q̇ (then the
/// free link lengths from `length_offset`, -1 for none), one linear input per `inputs` entry.
std::unique_ptr<Term> makeDynamicsTerm(const TermAssembly& assembly, TermShape shape,
                                       DynamicsRows rows, std::vector<DynamicsInput> inputs,
                                       int length_offset);

}  // namespace jumpopt::trajopt::detail
