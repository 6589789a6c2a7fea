#include "assembly.hpp"

namespace jumpopt::trajopt::detail {

TermAssembly::TermAssembly(const JumpTask& task, const ConstraintSet& constraints,
                           const Layout& layout)
    : task_(task), constraints_(constraints), layout_(layout) {
  for (const auto& c : task.model.coordinateNames()) coordinate_names_.push_back(c);
  for (const auto& row : constraints.rows()) row_labels_.push_back(row.label(task.model));
}

int TermAssembly::addLengthInputs(std::vector<int>& nonlinear) const {
  const std::vector<int>& lengths = layout_.freeLinkLengths();
  if (lengths.empty()) return -1;
  const int offset = static_cast<int>(nonlinear.size());
  nonlinear.insert(nonlinear.end(), lengths.begin(), lengths.end());
  return offset;
}

DurationInput TermAssembly::addDurationInput(std::vector<int>& nonlinear) const {
  DurationInput out;
  out.held = task_.duration.initial;
  if (layout_.duration() >= 0) {
    out.input = static_cast<int>(nonlinear.size());
    nonlinear.push_back(layout_.duration());
  }
  return out;
}

}  // namespace jumpopt::trajopt::detail
