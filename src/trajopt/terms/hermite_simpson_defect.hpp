#pragma once
// Hermite–Simpson's interval rows in the compressed form (internal), shared by the single stance
// (hermite_simpson.cpp) and a contact sequence's phases (sequence/sequence_midpoints.cpp).
#include <utility>
#include <vector>

#include "interval_states.hpp"
#include "term.hpp"

namespace jumpopt::trajopt::detail {

/// The rows of interval k → k + 1, h = T / (N − 1), n each:
///   q_m − (q_k + q_{k+1}) / 2 − h/8 (q̇_k − q̇_{k+1}) = 0        (the Hermite midpoint state)
///   q̇_m − (q̇_k + q̇_{k+1}) / 2 − h/8 (q̈_k − q̈_{k+1}) = 0
///   q_{k+1} − q_k − h/6 (q̇_k + 4 q̇_m + q̇_{k+1}) = 0             (the Simpson defects)
///   q̇_{k+1} − q̇_k − h/6 (q̈_k + 4 q̈_m + q̈_{k+1}) = 0
/// Every variable enters linearly; only T (the nonlinear input, if free) multiplies some.
/// `simpson[i]`: coordinate i's place among the Simpson rows, -1 for none (a sequence's free
/// flight: the CoM rows integrate its body x and z, sequence_flight.cpp); empty: every
/// coordinate in order, 4 n rows.
class HermiteSimpsonDefect final : public TermOf<HermiteSimpsonDefect> {
 public:
  HermiteSimpsonDefect(TermShape shape, std::vector<DefectInput> inputs, DurationInput duration,
                       int knots, std::vector<int> simpson = {})
      : TermOf(std::move(shape)),
        inputs_(std::move(inputs)),
        duration_(duration),
        knots_(knots),
        simpson_(std::move(simpson)) {}

  template <class S>
  void compute(Evaluation<S>& e, const S* u, S* /*f*/, S* G) const {
    const int n = e.model().dof();
    const int lin = linearCount();
    const S step = duration_.at(u) * (1.0 / (knots_ - 1));
    const S eighth = step * 0.125;
    const S sixth = step * (1.0 / 6.0);
    const int c = simpson_.empty() ? n : simpsonCount();
    const int interp_q = 0, interp_v = n, defect_q = 2 * n, defect_v = 2 * n + c;
    const auto g = [&](int row, int j) -> S& { return G[row * lin + j]; };
    using K = DefectInput::Kind;
    for (int j = 0; j < lin; ++j) {
      const DefectInput& input = inputs_[j];
      const int i = input.index;
      const int s = simpson_.empty() ? i : simpson_[i];  // -1: no Simpson rows
      switch (input.kind) {
        case K::Q0:
        case K::Q1:
          g(interp_q + i, j) = S(-0.5);
          if (s >= 0) g(defect_q + s, j) = S(input.kind == K::Q1 ? 1.0 : -1.0);
          break;
        case K::V0:
        case K::V1:
          g(interp_q + i, j) = input.kind == K::V0 ? -eighth : eighth;
          g(interp_v + i, j) = S(-0.5);
          if (s < 0) break;
          g(defect_q + s, j) = -sixth;
          g(defect_v + s, j) = S(input.kind == K::V1 ? 1.0 : -1.0);
          break;
        case K::A0:
        case K::A1:
          g(interp_v + i, j) = input.kind == K::A0 ? -eighth : eighth;
          if (s >= 0) g(defect_v + s, j) = -sixth;
          break;
        case K::QM:
          g(interp_q + i, j) = S(1.0);
          break;
        case K::VM:
          g(interp_v + i, j) = S(1.0);
          if (s >= 0) g(defect_q + s, j) = sixth * -4.0;
          break;
        case K::AM:
          if (s >= 0) g(defect_v + s, j) = sixth * -4.0;
          break;
        default:
          break;
      }
    }
  }

 private:
  int simpsonCount() const {
    int count = 0;
    for (const int s : simpson_) count += s >= 0 ? 1 : 0;
    return count;
  }

  std::vector<DefectInput> inputs_;
  DurationInput duration_;
  int knots_ = 2;
  std::vector<int> simpson_;
};

}  // namespace jumpopt::trajopt::detail
