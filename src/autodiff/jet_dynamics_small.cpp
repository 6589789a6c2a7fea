// The dynamics instantiated for SmallJet (one file per jet type, so that the two compile in parallel).
#include "jumpopt/autodiff/jet.hpp"
#include "jumpopt/model/dynamics_impl.hpp"

namespace jumpopt {
JUMPOPT_DYNAMICS_INSTANTIATIONS(, SmallJet)
}  // namespace jumpopt
