#pragma once
// What a term family builds its terms from, and where it puts them (internal).
#include <memory>
#include <string>
#include <vector>

#include "../layout.hpp"
#include "jumpopt/trajopt/jump_task.hpp"
#include "term.hpp"

namespace jumpopt::trajopt::detail {

/// The constraint rows of the NLP, numbered in the order they are added.
struct RowTable {
  std::vector<std::string> names;
  std::vector<double> lower, upper;

  int add(const std::string& name, double low, double up) {
    names.push_back(name);
    lower.push_back(low);
    upper.push_back(up);
    return size() - 1;
  }
  int size() const { return static_cast<int>(names.size()); }
};

/// The task, where its variables live, and the rows and terms made so far. The families of
/// families.hpp add to it in their order, which is the order of the rows.
class TermAssembly {
 public:
  /// `task` with its model at the initial design; all three are referenced, not copied.
  TermAssembly(const JumpTask& task, const ConstraintSet& constraints, const Layout& layout);

  const JumpTask& task() const { return task_; }
  const Model& model() const { return task_.model; }
  const ConstraintSet& constraints() const { return constraints_; }
  const Layout& layout() const { return layout_; }
  const std::vector<std::string>& coordinateNames() const { return coordinate_names_; }
  /// The label of each constraint row ("foot.x"), for row and variable names.
  const std::vector<std::string>& rowLabels() const { return row_labels_; }
  /// Joint of actuator a.
  const Joint<double>& actuatorJoint(int a) const {
    return task_.model.joints[task_.model.actuatedJoints()[a]];
  }

  /// A new constraint row; returns its index.
  int addRow(const std::string& name, double lower, double upper) {
    return rows_.add(name, lower, upper);
  }
  void add(std::unique_ptr<Term> term) { terms_.push_back(std::move(term)); }

  /// Appends the free link lengths to a term's nonlinear inputs (a term whose value depends on
  /// the geometry); returns where they start, or -1 without free link lengths.
  int addLengthInputs(std::vector<int>& nonlinear) const;
  /// T as the next nonlinear input if it is free, else held at its value.
  DurationInput addDurationInput(std::vector<int>& nonlinear) const;

  /// "[k]" of a knot, "[k.5]" of a midpoint.
  static std::string pointLabel(PathPoint p) {
    return "[" + std::to_string(p.k) + (p.midpoint ? ".5]" : "]");
  }

  const RowTable& rows() const { return rows_; }
  const std::vector<std::unique_ptr<Term>>& terms() const { return terms_; }

 private:
  const JumpTask& task_;
  const ConstraintSet& constraints_;
  const Layout& layout_;
  std::vector<std::string> coordinate_names_, row_labels_;
  RowTable rows_;
  std::vector<std::unique_ptr<Term>> terms_;
};

}  // namespace jumpopt::trajopt::detail
