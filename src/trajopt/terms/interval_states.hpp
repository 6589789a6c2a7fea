#pragma once
// The linear inputs of the defect terms (internal), shared by the trapezoidal and the
// Hermite–Simpson families.
#include <utility>
#include <vector>

#include "../layout.hpp"

namespace jumpopt::trajopt::detail {

/// What a linear input of a defect term is.
struct DefectInput {
  enum class Kind {
    // q, q̇, q̈ of coordinate `index` at the interval's start (0) or end (1)
    Q0,
    Q1,
    V0,
    V1,
    A0,
    A1,
    // q, q̇, q̈ of coordinate `index` at the interval's midpoint
    QM,
    VM,
    AM,
    // the projection slacks of constraint row `index` (q and q̇ defects)
    SlackQ,
    SlackV
  };
  Kind kind = Kind::Q0;
  int index = 0;
};

/// Appends the linear inputs q, q̇, q̈ of both ends of interval k, per coordinate.
inline void addIntervalStates(const Layout& layout, int k, std::vector<int>& linear,
                              std::vector<DefectInput>& inputs) {
  using Kind = DefectInput::Kind;
  for (int i = 0; i < layout.dof(); ++i) {
    const std::pair<int, Kind> states[] = {{layout.q(k, i), Kind::Q0},
                                           {layout.q(k + 1, i), Kind::Q1},
                                           {layout.qd(k, i), Kind::V0},
                                           {layout.qd(k + 1, i), Kind::V1},
                                           {layout.qdd(k, i), Kind::A0},
                                           {layout.qdd(k + 1, i), Kind::A1}};
    for (const auto& [var, kind] : states) {
      linear.push_back(var);
      inputs.push_back({kind, i});
    }
  }
}

}  // namespace jumpopt::trajopt::detail
