#include "jumpopt/solve/derivative_check.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace jumpopt {
namespace {

using Eigen::VectorXd;

double entryError(double analytic, double numeric) {
  return std::abs(analytic - numeric) / std::max({1.0, std::abs(analytic), std::abs(numeric)});
}

void recordDeclared(DerivativeBlockError& block, int row, int col, double analytic,
                    double numeric) {
  double error = entryError(analytic, numeric);
  if (std::isnan(error)) error = std::numeric_limits<double>::infinity();
  if (error > block.max_error) {
    block.max_error = error;
    block.row = row;
    block.col = col;
    block.analytic = analytic;
    block.numeric = numeric;
  }
}

void recordOutside(DerivativeBlockError& block, int row, int col, double numeric,
                   double zero_tolerance) {
  const double magnitude =
      std::isnan(numeric) ? std::numeric_limits<double>::infinity() : std::abs(numeric);
  if (magnitude <= zero_tolerance) return;
  ++block.outside_pattern;
  if (magnitude > block.max_outside) {
    block.max_outside = magnitude;
    block.outside_row = row;
    block.outside_col = col;
  }
}

/// Entries of a triplet matrix grouped by column, duplicates summed, rows sorted.
std::vector<std::vector<std::pair<int, double>>> byColumn(const SparsityPattern& pattern,
                                                          const VectorXd& values, int num_cols) {
  std::vector<std::vector<std::pair<int, double>>> columns(num_cols);
  for (int k = 0; k < pattern.size(); ++k) {
    columns[pattern.cols[k]].emplace_back(pattern.rows[k], values[k]);
  }
  for (auto& column : columns) {
    std::sort(column.begin(), column.end(),
              [](const auto& a, const auto& b) { return a.first < b.first; });
    std::vector<std::pair<int, double>> merged;
    for (const auto& entry : column) {
      if (!merged.empty() && merged.back().first == entry.first) {
        merged.back().second += entry.second;
      } else {
        merged.push_back(entry);
      }
    }
    column = std::move(merged);
  }
  return columns;
}

/// Compares one finite-difference column with the declared entries of the same column; rows
/// below first_row are skipped (upper triangle of the Hessian).
void compareColumn(DerivativeBlockError& block, int col, const VectorXd& numeric,
                   const std::vector<std::pair<int, double>>& declared, int first_row,
                   double zero_tolerance, std::vector<char>& mark) {
  for (const auto& [row, value] : declared) {
    recordDeclared(block, row, col, value, numeric[row]);
    mark[row] = 1;
  }
  for (int row = first_row; row < numeric.size(); ++row) {
    if (!mark[row]) recordOutside(block, row, col, numeric[row], zero_tolerance);
  }
  for (const auto& entry : declared) mark[entry.first] = 0;
}

/// sigma_f grad f(x) + J(x)^T lambda.
VectorXd lagrangianGradient(NlpProblem& problem, const VectorXd& x, double sigma_f,
                            const VectorXd& lambda, VectorXd& gradient, VectorXd& jacobian) {
  problem.objectiveGradient(x, gradient);
  problem.jacobianValues(x, jacobian);
  VectorXd result = sigma_f * gradient;
  const SparsityPattern& pattern = problem.jacobianSparsity();
  for (int k = 0; k < pattern.size(); ++k) {
    result[pattern.cols[k]] += lambda[pattern.rows[k]] * jacobian[k];
  }
  return result;
}

std::string describe(const char* name, const DerivativeBlockError& block) {
  std::ostringstream out;
  out.precision(3);
  out << name << ": ";
  if (!block.checked) {
    out << "not checked";
    return out.str();
  }
  out << "max error " << block.max_error;
  if (block.row >= 0 || block.col >= 0) {
    out << " at (" << block.row << ", " << block.col << "): analytic " << block.analytic
        << ", finite difference " << block.numeric;
  }
  if (block.outside_pattern > 0) {
    out << "; " << block.outside_pattern << " entries outside the pattern, largest |"
        << block.max_outside << "| at (" << block.outside_row << ", " << block.outside_col << ")";
  }
  return out.str();
}

}  // namespace

double DerivativeBlockError::worst() const {
  if (!checked) return 0.0;
  const double outside = outside_pattern > 0 ? max_outside / std::max(1.0, max_outside) : 0.0;
  return std::max(max_error, outside);
}

double DerivativeCheckReport::worst() const {
  return std::max({gradient.worst(), jacobian.worst(), hessian.worst()});
}

std::string DerivativeCheckReport::summary() const {
  return describe("gradient", gradient) + "\n" + describe("jacobian", jacobian) + "\n" +
         describe("hessian", hessian);
}

DerivativeCheckReport checkDerivatives(NlpProblem& problem, const Eigen::Ref<const VectorXd>& x0,
                                       const DerivativeCheckOptions& options) {
  const int n = problem.numVariables();
  const int m = problem.numConstraints();
  if (x0.size() != n) {
    throw std::invalid_argument("checkDerivatives: x has size " + std::to_string(x0.size()) +
                                ", expected " + std::to_string(n));
  }
  if (!(options.step > 0.0)) {
    throw std::invalid_argument("checkDerivatives: step must be positive");
  }
  DerivativeCheckReport report;
  const VectorXd x = x0;
  auto stepOf = [&](int j) { return options.step * std::max(1.0, std::abs(x[j])); };

  // Gradient and Jacobian, one column per variable.
  VectorXd gradient(n);
  problem.objectiveGradient(x, gradient);
  const SparsityPattern& jac_pattern = problem.jacobianSparsity();
  VectorXd jac_values(jac_pattern.size());
  problem.jacobianValues(x, jac_values);
  const auto jac_columns = byColumn(jac_pattern, jac_values, n);

  report.gradient.checked = true;
  report.jacobian.checked = true;
  std::vector<char> mark(std::max(n, m), 0);
  VectorXd g_plus(m), g_minus(m), column(m);
  for (int j = 0; j < n; ++j) {
    VectorXd xp = x, xm = x;
    xp[j] += stepOf(j);
    xm[j] -= stepOf(j);
    const double width = xp[j] - xm[j];
    const double df = (problem.objective(xp) - problem.objective(xm)) / width;
    recordDeclared(report.gradient, -1, j, gradient[j], df);
    problem.constraints(xp, g_plus);
    problem.constraints(xm, g_minus);
    column = (g_plus - g_minus) / width;
    compareColumn(report.jacobian, j, column, jac_columns[j], 0, options.zero_tolerance, mark);
  }

  // Hessian of the Lagrangian, from differences of its analytic gradient.
  if (problem.hasExactHessian()) {
    VectorXd lambda = options.lambda;
    if (lambda.size() == 0) {
      lambda.resize(m);
      for (int i = 0; i < m; ++i) lambda[i] = (1.0 + 0.25 * (i % 4)) * (i % 2 == 0 ? 1.0 : -1.0);
    } else if (lambda.size() != m) {
      throw std::invalid_argument("checkDerivatives: lambda has size " +
                                  std::to_string(lambda.size()) + ", expected " +
                                  std::to_string(m));
    }
    const SparsityPattern& hess_pattern = problem.hessianSparsity();
    VectorXd hess_values(hess_pattern.size());
    problem.hessianValues(x, options.sigma_f, lambda, hess_values);
    const auto hess_columns = byColumn(hess_pattern, hess_values, n);

    report.hessian.checked = true;
    VectorXd grad_work(n), jac_work(jac_pattern.size());
    for (int j = 0; j < n; ++j) {
      VectorXd xp = x, xm = x;
      xp[j] += stepOf(j);
      xm[j] -= stepOf(j);
      const double width = xp[j] - xm[j];
      const VectorXd lp =
          lagrangianGradient(problem, xp, options.sigma_f, lambda, grad_work, jac_work);
      const VectorXd lm =
          lagrangianGradient(problem, xm, options.sigma_f, lambda, grad_work, jac_work);
      const VectorXd hcol = (lp - lm) / width;
      compareColumn(report.hessian, j, hcol, hess_columns[j], j, options.zero_tolerance, mark);
    }
  }
  return report;
}

}  // namespace jumpopt
