#pragma once
/// @file
/// The dynamics of dynamics.hpp instantiated for the second-order jets (SmallJet, LargeJet), so
/// that the NLP differentiates the very functions the simulator integrates. Compiled once in
/// src/autodiff/jet_dynamics_*.cpp; including this header compiles none of the bodies.
#include "jumpopt/autodiff/jet.hpp"
#include "jumpopt/model/dynamics.hpp"

namespace jumpopt {
JUMPOPT_DYNAMICS_INSTANTIATIONS(extern, SmallJet)
JUMPOPT_DYNAMICS_INSTANTIATIONS(extern, LargeJet)
}  // namespace jumpopt
