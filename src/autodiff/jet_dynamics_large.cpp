// The dynamics instantiated for LargeJet (one file per jet type, so that the two compile in parallel).
#include "jumpopt/autodiff/jet.hpp"
#include "jumpopt/model/dynamics_impl.hpp"

namespace jumpopt {
JUMPOPT_DYNAMICS_INSTANTIATIONS(, LargeJet)
}  // namespace jumpopt
