// The layout of an NlpProblem as IPOPT sees it, and the TNLP adapter that IPOPT calls back.

#include <algorithm>
#include <cmath>
#include <exception>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

#include "ipopt_internal.hpp"

namespace jumpopt::ipopt_internal {
namespace {

/// Index of the first NaN or Inf in values, -1 if there is none.
Index indexOfNonFinite(const Number* values, Index size) {
  for (Index i = 0; i < size; ++i) {
    if (!std::isfinite(values[i])) return i;
  }
  return -1;
}

void checkBounds(const char* what, const VectorXd& lower, const VectorXd& upper) {
  for (Eigen::Index i = 0; i < lower.size(); ++i) {
    if (std::isnan(lower[i]) || std::isnan(upper[i]) || lower[i] > upper[i]) {
      throw std::invalid_argument(std::string(what) + " " + std::to_string(i) + ": bounds [" +
                                  formatNumber(lower[i]) + ", " + formatNumber(upper[i]) +
                                  "] are NaN or empty");
    }
  }
}

unsigned char boundCode(double lower, double upper) {
  return static_cast<unsigned char>((lower > -kIpoptInfinity / 10 ? 1 : 0) |
                                    (upper < kIpoptInfinity / 10 ? 2 : 0) |
                                    (lower == upper ? 4 : 0));
}

}  // namespace

double seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

std::string formatNumber(double value) {
  std::ostringstream out;
  out.precision(6);
  out << value;
  return out.str();
}

double boundViolation(const Eigen::Ref<const VectorXd>& value, const VectorXd& lower,
                      const VectorXd& upper) {
  double worst = 0.0;
  for (Eigen::Index i = 0; i < value.size(); ++i) {
    if (std::isnan(value[i])) return std::numeric_limits<double>::quiet_NaN();
    worst = std::max({worst, lower[i] - value[i], value[i] - upper[i]});
  }
  return worst;
}

Layout readLayout(const NlpProblem& problem, bool exact_hessian) {
  Layout layout;
  layout.n = problem.numVariables();
  layout.m = problem.numConstraints();
  if (layout.n < 0 || layout.m < 0) {
    throw std::invalid_argument("negative problem size (n = " + std::to_string(layout.n) +
                                ", m = " + std::to_string(layout.m) + ")");
  }
  layout.x_lower.resize(layout.n);
  layout.x_upper.resize(layout.n);
  layout.g_lower.resize(layout.m);
  layout.g_upper.resize(layout.m);
  problem.variableBounds(layout.x_lower, layout.x_upper);
  problem.constraintBounds(layout.g_lower, layout.g_upper);
  checkBounds("variable", layout.x_lower, layout.x_upper);
  checkBounds("constraint", layout.g_lower, layout.g_upper);
  layout.exact_hessian = exact_hessian;
  // Reading the patterns validates them (the problem caches them from now on).
  layout.jacobian = problem.jacobianSparsity();
  if (exact_hessian) layout.hessian = problem.hessianSparsity();
  layout.signature.reserve(layout.n + layout.m);
  for (int i = 0; i < layout.n; ++i) {
    layout.signature.push_back(boundCode(layout.x_lower[i], layout.x_upper[i]));
  }
  for (int i = 0; i < layout.m; ++i) {
    layout.signature.push_back(boundCode(layout.g_lower[i], layout.g_upper[i]));
  }
  return layout;
}

void TnlpAdapter::beginSolve(Layout layout, StartPoint start, double feasibility_tolerance,
                             double max_wall_time, Clock::time_point start_time) {
  layout_ = std::move(layout);
  start_ = std::move(start);
  feasibility_tolerance_ = feasibility_tolerance;
  max_wall_time_ = max_wall_time;
  start_time_ = start_time;
  callback_error_.clear();
  nonfinite_.clear();
  nonfinite_count_ = 0;
  time_limit_hit_ = false;
  last_iteration_ = -1;
  best_ = Iterate{};
  have_f_ = false;
  have_g_ = false;
  finalized_ = false;
}

void TnlpAdapter::considerBest(const Eigen::Ref<const VectorXd>& x, double f, double g_violation) {
  if (!std::isfinite(f) || !std::isfinite(g_violation)) return;
  const double x_violation = boundViolation(x, layout_.x_lower, layout_.x_upper);
  if (!std::isfinite(x_violation)) return;
  const double violation = std::max(g_violation, x_violation);
  bool better = false;
  if (best_.x.size() == 0) {
    better = true;
  } else if (violation <= feasibility_tolerance_ &&
             best_.constraint_violation <= feasibility_tolerance_) {
    better = f < best_.objective;
  } else {
    better = violation < best_.constraint_violation;
  }
  if (better) {
    best_.x = x;
    best_.objective = f;
    best_.constraint_violation = violation;
  }
}

bool TnlpAdapter::get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                               IndexStyleEnum& index_style) {
  return guarded("get_nlp_info", [&] {
    n = layout_.n;
    m = layout_.m;
    nnz_jac_g = problem_.jacobianSparsity().size();
    nnz_h_lag = layout_.exact_hessian ? problem_.hessianSparsity().size() : 0;
    index_style = C_STYLE;
    return true;
  });
}

bool TnlpAdapter::get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l,
                                  Number* g_u) {
  return guarded("get_bounds_info", [&] {
    for (Index i = 0; i < n; ++i) {
      x_l[i] = std::max(layout_.x_lower[i], -kIpoptInfinity);
      x_u[i] = std::min(layout_.x_upper[i], kIpoptInfinity);
    }
    for (Index i = 0; i < m; ++i) {
      g_l[i] = std::max(layout_.g_lower[i], -kIpoptInfinity);
      g_u[i] = std::min(layout_.g_upper[i], kIpoptInfinity);
    }
    return true;
  });
}

bool TnlpAdapter::get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number* z_L,
                                     Number* z_U, Index m, bool init_lambda, Number* lambda) {
  return guarded("get_starting_point", [&] {
    if (init_x) Eigen::Map<VectorXd>(x, n) = start_.x;
    if (init_z) {
      if (start_.with_multipliers) {
        Eigen::Map<VectorXd>(z_L, n) = start_.z_lower;
        Eigen::Map<VectorXd>(z_U, n) = start_.z_upper;
      } else {
        Eigen::Map<VectorXd>(z_L, n).setZero();
        Eigen::Map<VectorXd>(z_U, n).setZero();
      }
    }
    if (init_lambda) {
      if (start_.with_multipliers) {
        Eigen::Map<VectorXd>(lambda, m) = start_.lambda;
      } else {
        Eigen::Map<VectorXd>(lambda, m).setZero();
      }
    }
    return true;
  });
}

bool TnlpAdapter::eval_f(Index n, const Number* x, bool new_x, Number& obj_value) {
  notePoint(new_x);
  return guarded("objective", [&] {
    obj_value = problem_.objective(Eigen::Map<const VectorXd>(x, n));
    if (!std::isfinite(obj_value)) {
      noteNonFinite("objective", -1, obj_value);
      return false;
    }
    f_ = obj_value;
    have_f_ = true;
    offerCurrentPoint(x, n);
    return true;
  });
}

bool TnlpAdapter::eval_grad_f(Index n, const Number* x, bool new_x, Number* grad_f) {
  notePoint(new_x);
  return guarded("objectiveGradient", [&] {
    Eigen::Map<VectorXd> gradient(grad_f, n);
    problem_.objectiveGradient(Eigen::Map<const VectorXd>(x, n), gradient);
    return checkFinite("objectiveGradient", grad_f, n);
  });
}

bool TnlpAdapter::eval_g(Index n, const Number* x, bool new_x, Index m, Number* g) {
  notePoint(new_x);
  return guarded("constraints", [&] {
    Eigen::Map<VectorXd> values(g, m);
    problem_.constraints(Eigen::Map<const VectorXd>(x, n), values);
    if (!checkFinite("constraints", g, m)) return false;
    g_violation_ = boundViolation(values, layout_.g_lower, layout_.g_upper);
    have_g_ = true;
    offerCurrentPoint(x, n);
    return true;
  });
}

bool TnlpAdapter::eval_jac_g(Index n, const Number* x, bool new_x, Index /*m*/, Index nele_jac,
                             Index* iRow, Index* jCol, Number* values) {
  notePoint(new_x);
  return guarded("jacobianValues", [&] {
    if (values == nullptr) {
      const SparsityPattern& pattern = problem_.jacobianSparsity();
      std::copy(pattern.rows.begin(), pattern.rows.end(), iRow);
      std::copy(pattern.cols.begin(), pattern.cols.end(), jCol);
      return true;
    }
    Eigen::Map<VectorXd> jacobian(values, nele_jac);
    problem_.jacobianValues(Eigen::Map<const VectorXd>(x, n), jacobian);
    return checkFinite("jacobianValues", values, nele_jac);
  });
}

bool TnlpAdapter::eval_h(Index n, const Number* x, bool new_x, Number obj_factor, Index m,
                         const Number* lambda, bool /*new_lambda*/, Index nele_hess, Index* iRow,
                         Index* jCol, Number* values) {
  notePoint(new_x);
  return guarded("hessianValues", [&] {
    if (!layout_.exact_hessian) return false;
    if (values == nullptr) {
      const SparsityPattern& pattern = problem_.hessianSparsity();
      std::copy(pattern.rows.begin(), pattern.rows.end(), iRow);
      std::copy(pattern.cols.begin(), pattern.cols.end(), jCol);
      return true;
    }
    Eigen::Map<VectorXd> hessian(values, nele_hess);
    problem_.hessianValues(Eigen::Map<const VectorXd>(x, n), obj_factor,
                           Eigen::Map<const VectorXd>(lambda, m), hessian);
    return checkFinite("hessianValues", values, nele_hess);
  });
}

void TnlpAdapter::finalize_solution(Ipopt::SolverReturn status, Index n, const Number* x,
                                    const Number* z_L, const Number* z_U, Index m,
                                    const Number* /*g*/, const Number* lambda, Number /*obj_value*/,
                                    const Ipopt::IpoptData* /*ip_data*/,
                                    Ipopt::IpoptCalculatedQuantities* /*ip_cq*/) {
  finalized_ = true;
  solver_return_ = status;
  final_x_ = x ? VectorXd(Eigen::Map<const VectorXd>(x, n)) : VectorXd();
  final_z_lower_ = z_L ? VectorXd(Eigen::Map<const VectorXd>(z_L, n)) : VectorXd::Zero(n);
  final_z_upper_ = z_U ? VectorXd(Eigen::Map<const VectorXd>(z_U, n)) : VectorXd::Zero(n);
  final_lambda_ = lambda ? VectorXd(Eigen::Map<const VectorXd>(lambda, m)) : VectorXd::Zero(m);
}

bool TnlpAdapter::intermediate_callback(Ipopt::AlgorithmMode /*mode*/, Index iter,
                                        Number /*obj_value*/, Number /*inf_pr*/, Number /*inf_du*/,
                                        Number /*mu*/, Number /*d_norm*/,
                                        Number /*regularization_size*/, Number /*alpha_du*/,
                                        Number /*alpha_pr*/, Index /*ls_trials*/,
                                        const Ipopt::IpoptData* /*ip_data*/,
                                        Ipopt::IpoptCalculatedQuantities* /*ip_cq*/) {
  last_iteration_ = iter;
  if (!callback_error_.empty()) return false;
  if (seconds(start_time_) > max_wall_time_) {
    time_limit_hit_ = true;
    return false;
  }
  return true;
}

template <class Body>
bool TnlpAdapter::guarded(const char* name, Body&& body) {
  if (!callback_error_.empty()) return false;
  try {
    return body();
  } catch (const std::exception& e) {
    callback_error_ = std::string(name) + " threw: " + e.what();
  } catch (...) {
    callback_error_ = std::string(name) + " threw an exception of unknown type";
  }
  return false;
}

bool TnlpAdapter::checkFinite(const char* name, const Number* values, Index size) {
  const Index i = indexOfNonFinite(values, size);
  if (i < 0) return true;
  noteNonFinite(name, i, values[i]);
  return false;
}

void TnlpAdapter::noteNonFinite(const char* name, Index index, double value) {
  if (nonfinite_count_++ == 0) {
    nonfinite_ = std::string(name) + (index >= 0 ? "[" + std::to_string(index) + "]" : "") + " = " +
                 formatNumber(value) + " at iteration " +
                 std::to_string(std::max(last_iteration_ + 1, 0));
  }
}

void TnlpAdapter::notePoint(bool new_x) {
  if (new_x) {
    have_f_ = false;
    have_g_ = layout_.m == 0;
    g_violation_ = 0.0;
  }
}

void TnlpAdapter::offerCurrentPoint(const Number* x, Index n) {
  if (have_f_ && have_g_) {
    considerBest(Eigen::Map<const VectorXd>(x, n), f_, g_violation_);
    have_f_ = false;  // offer each point once
  }
}

}  // namespace jumpopt::ipopt_internal
