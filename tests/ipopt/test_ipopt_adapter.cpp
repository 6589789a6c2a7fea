// The IPOPT adapter (jumpopt::ipopt) and the derivative checker on small problems with known
// answers: Hock-Schittkowski problem 71, an infeasible problem, and deliberately broken callbacks.

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <ostream>
#include <stdexcept>
#include <string>

#include <sys/resource.h>

#include <gtest/gtest.h>

#include <coin/IpUtils.hpp>

#include "ipopt_process.hpp"
#include "jumpopt/solve/derivative_check.hpp"
#include "jumpopt/solve/ipopt_solver.hpp"
#include "jumpopt/solve/nlp.hpp"
#include "jumpopt/solve/result.hpp"
#include "jumpopt/solve/solver_options.hpp"

namespace jumpopt {

// Lets GoogleTest print statuses by name.
void PrintTo(SolveStatus status, std::ostream* out) { *out << toString(status); }

namespace {

using Eigen::VectorXd;
constexpr double kInf = std::numeric_limits<double>::infinity();

/// Ways to break HS071 on purpose.
struct Faults {
  bool exact_hessian = true;
  double gradient_error = 0.0;       ///< added to df/dx2
  double jacobian_error = 0.0;       ///< added to dg1/dx1
  double hessian_error = 0.0;        ///< added to the Hessian entry (3, 0)
  bool drop_jacobian_entry = false;  ///< leave dg2/dx4 out of the pattern
  bool nan_objective = false;
  bool nan_jacobian = false;
  int throw_after_constraint_evals = -1;  ///< -1: never throw
};

/// Hock-Schittkowski 71:
///   min x1 x4 (x1 + x2 + x3) + x3   s.t.  x1 x2 x3 x4 >= 25,  sum x_i^2 = 40,  1 <= x <= 5,
/// from x0 = (1, 5, 5, 1). Optimum x* = (1, 4.74299964, 3.82114998, 1.37940829), f* = 17.0140173.
class Hs071 : public NlpProblem {
 public:
  explicit Hs071(Faults faults = {}) : faults_(faults) {}

  double product_lower = 25.0;  ///< lower bound of the product constraint
  double sum_upper = 40.0;      ///< value of the sum-of-squares equality
  int constraint_evals = 0;
  int finalize_calls = 0;
  SolveStatus finalized_status = SolveStatus::NotSolved;

 protected:
  int DoNumVariables() const override { return 4; }
  int DoNumConstraints() const override { return 2; }
  void DoVariableBounds(Ref lower, Ref upper) const override {
    lower.setConstant(1.0);
    upper.setConstant(5.0);
  }
  void DoConstraintBounds(Ref lower, Ref upper) const override {
    lower << product_lower, sum_upper;
    upper << kInf, sum_upper;
  }
  void DoInitialPoint(Ref x) const override { x << 1.0, 5.0, 5.0, 1.0; }

  double DoObjective(const ConstRef& x) override {
    if (faults_.nan_objective) return std::numeric_limits<double>::quiet_NaN();
    return x[0] * x[3] * (x[0] + x[1] + x[2]) + x[2];
  }
  void DoObjectiveGradient(const ConstRef& x, Ref grad) override {
    grad[0] = x[3] * (2 * x[0] + x[1] + x[2]);
    grad[1] = x[0] * x[3] + faults_.gradient_error;
    grad[2] = x[0] * x[3] + 1.0;
    grad[3] = x[0] * (x[0] + x[1] + x[2]);
  }
  void DoConstraints(const ConstRef& x, Ref g) override {
    if (faults_.throw_after_constraint_evals >= 0 &&
        constraint_evals >= faults_.throw_after_constraint_evals) {
      throw std::runtime_error("constraint model exploded");
    }
    ++constraint_evals;
    g[0] = x.prod();
    g[1] = x.squaredNorm();
  }
  SparsityPattern DoJacobianSparsity() const override {
    SparsityPattern pattern;
    for (int row = 0; row < 2; ++row) {
      for (int col = 0; col < 4; ++col) {
        if (!(faults_.drop_jacobian_entry && row == 1 && col == 3)) pattern.add(row, col);
      }
    }
    return pattern;
  }
  void DoJacobianValues(const ConstRef& x, Ref values) override {
    values[0] = x[1] * x[2] * x[3] + faults_.jacobian_error;
    values[1] = x[0] * x[2] * x[3];
    values[2] = x[0] * x[1] * x[3];
    values[3] = x[0] * x[1] * x[2];
    for (int i = 0; i < (faults_.drop_jacobian_entry ? 3 : 4); ++i) values[4 + i] = 2 * x[i];
    if (faults_.nan_jacobian) values[1] = std::numeric_limits<double>::quiet_NaN();
  }

  bool DoHasExactHessian() const override { return faults_.exact_hessian; }
  SparsityPattern DoHessianSparsity() const override {
    SparsityPattern pattern;  // the full lower triangle, row-wise
    for (int row = 0; row < 4; ++row) {
      for (int col = 0; col <= row; ++col) pattern.add(row, col);
    }
    return pattern;
  }
  void DoHessianValues(const ConstRef& x, double s, const ConstRef& l, Ref h) override {
    h[0] = s * 2 * x[3] + l[1] * 2;                                                    // (0, 0)
    h[1] = s * x[3] + l[0] * x[2] * x[3];                                              // (1, 0)
    h[2] = l[1] * 2;                                                                   // (1, 1)
    h[3] = s * x[3] + l[0] * x[1] * x[3];                                              // (2, 0)
    h[4] = l[0] * x[0] * x[3];                                                         // (2, 1)
    h[5] = l[1] * 2;                                                                   // (2, 2)
    h[6] = s * (2 * x[0] + x[1] + x[2]) + l[0] * x[1] * x[2] + faults_.hessian_error;  // (3, 0)
    h[7] = s * x[0] + l[0] * x[0] * x[2];                                              // (3, 1)
    h[8] = s * x[0] + l[0] * x[0] * x[1];                                              // (3, 2)
    h[9] = l[1] * 2;                                                                   // (3, 3)
  }

  void DoFinalizeSolution(const SolveResult& result) override {
    ++finalize_calls;
    finalized_status = result.status;
  }

 private:
  Faults faults_;
};

const VectorXd& hs071Optimum() {
  static const VectorXd x = (VectorXd(4) << 1.0, 4.74299964, 3.82114998, 1.37940829).finished();
  return x;
}
constexpr double kHs071Objective = 17.0140173;

/// min x^2  s.t.  x^2 + 1 = 0: no real solution.
class Infeasible : public NlpProblem {
 public:
  int finalize_calls = 0;

 protected:
  int DoNumVariables() const override { return 1; }
  int DoNumConstraints() const override { return 1; }
  void DoVariableBounds(Ref lower, Ref upper) const override {
    lower.setConstant(-kInf);
    upper.setConstant(kInf);
  }
  void DoConstraintBounds(Ref lower, Ref upper) const override {
    lower.setZero();
    upper.setZero();
  }
  void DoInitialPoint(Ref x) const override { x << 1.5; }
  double DoObjective(const ConstRef& x) override { return x[0] * x[0]; }
  void DoObjectiveGradient(const ConstRef& x, Ref grad) override { grad[0] = 2 * x[0]; }
  void DoConstraints(const ConstRef& x, Ref g) override { g[0] = x[0] * x[0] + 1.0; }
  SparsityPattern DoJacobianSparsity() const override { return {{0}, {0}}; }
  void DoJacobianValues(const ConstRef& x, Ref values) override { values[0] = 2 * x[0]; }
  bool DoHasExactHessian() const override { return true; }
  SparsityPattern DoHessianSparsity() const override { return {{0}, {0}}; }
  void DoHessianValues(const ConstRef&, double s, const ConstRef& l, Ref h) override {
    h[0] = 2 * s + 2 * l[0];
  }
  void DoFinalizeSolution(const SolveResult&) override { ++finalize_calls; }
};

void expectHs071Optimum(const SolveResult& result, double tolerance) {
  ASSERT_EQ(result.x.size(), 4) << result.message;
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(result.x[i], hs071Optimum()[i], tolerance) << "x[" << i << "]";
  }
  EXPECT_NEAR(result.objective, kHs071Objective, tolerance);
}

// --- HS071 --------------------------------------------------------------------------------------

TEST(IpoptAdapter, Hs071ExactHessianConverges) {
  Hs071 problem;
  const SolveResult result = solveWithIpopt(problem);
  ASSERT_EQ(result.status, SolveStatus::Success) << result.message;
  EXPECT_TRUE(result.success());
  expectHs071Optimum(result, 1e-6);
  EXPECT_GT(result.iterations, 0);
  EXPECT_LT(result.iterations, 30);
  EXPECT_GT(result.wall_time, 0.0);
  EXPECT_LT(result.constraint_violation, 1e-7);
  EXPECT_NE(result.message.find("Success"), std::string::npos) << result.message;
  EXPECT_NE(result.solver_status.find("Solve_Succeeded"), std::string::npos);
  // The best point is the optimum as well.
  ASSERT_EQ(result.best.x.size(), 4);
  EXPECT_NEAR(result.best.objective, kHs071Objective, 1e-6);
  EXPECT_LT(result.best.constraint_violation, 1e-4);
  // The problem's finalize hook saw the result once.
  EXPECT_EQ(problem.finalize_calls, 1);
  EXPECT_EQ(problem.finalized_status, SolveStatus::Success);
}

TEST(IpoptAdapter, Hs071MultipliersSatisfyStationarity) {
  Hs071 problem;
  const SolveResult result = solveWithIpopt(problem);
  ASSERT_TRUE(result.success()) << result.message;
  ASSERT_EQ(result.lambda.size(), 2);
  ASSERT_EQ(result.z_lower.size(), 4);
  ASSERT_EQ(result.z_upper.size(), 4);
  // grad f + J^T lambda - z_lower + z_upper = 0 (the documented sign convention).
  VectorXd grad(4), jac(8);
  problem.objectiveGradient(result.x, grad);
  problem.jacobianValues(result.x, jac);
  VectorXd residual = grad - result.z_lower + result.z_upper;
  const SparsityPattern& pattern = problem.jacobianSparsity();
  for (int k = 0; k < pattern.size(); ++k) {
    residual[pattern.cols[k]] += result.lambda[pattern.rows[k]] * jac[k];
  }
  EXPECT_LT(residual.lpNorm<Eigen::Infinity>(), 1e-6) << residual.transpose();
  EXPECT_EQ(result.constraint_values.size(), 2);
  EXPECT_NEAR(result.constraint_values[1], 40.0, 1e-7);
}

TEST(IpoptAdapter, Hs071LimitedMemoryConverges) {
  Hs071 problem(Faults{.exact_hessian = false});
  SolverOptions options;
  options.hessian = HessianMode::LimitedMemory;
  const SolveResult result = solveWithIpopt(problem, options);
  ASSERT_EQ(result.status, SolveStatus::Success) << result.message;
  expectHs071Optimum(result, 1e-6);
  EXPECT_GT(result.iterations, 0);
}

TEST(IpoptAdapter, ExactHessianWithoutOneIsAnOptionError) {
  Hs071 problem(Faults{.exact_hessian = false});
  const SolveResult result = solveWithIpopt(problem);  // default: HessianMode::Exact
  EXPECT_EQ(result.status, SolveStatus::InvalidOption);
  EXPECT_FALSE(result.success());
  EXPECT_NE(result.message.find("LimitedMemory"), std::string::npos) << result.message;
}

TEST(IpoptAdapter, UnknownPassthroughOptionIsReported) {
  Hs071 problem;
  IpoptOptions options;
  options.string_options["no_such_ipopt_option"] = "yes";
  options.numeric_options["tol"] = -1.0;  // out of range
  const SolveResult result = solveWithIpopt(problem, {}, options);
  EXPECT_EQ(result.status, SolveStatus::InvalidOption);
  EXPECT_NE(result.message.find("no_such_ipopt_option"), std::string::npos) << result.message;
  EXPECT_NE(result.message.find("tol"), std::string::npos) << result.message;
}

TEST(IpoptAdapter, PassthroughOptionsReachIpopt) {
  Hs071 problem;
  IpoptOptions options;
  options.integer_options["max_iter"] = 1;  // overrides max_iterations
  const SolveResult result = solveWithIpopt(problem, {}, options);
  EXPECT_EQ(result.status, SolveStatus::IterationLimit) << result.message;
}

TEST(IpoptAdapter, IterationLimitReturnsLastAndBestPoint) {
  Hs071 problem;
  SolverOptions options;
  options.max_iterations = 2;
  const SolveResult result = solveWithIpopt(problem, options);
  EXPECT_EQ(result.status, SolveStatus::IterationLimit) << result.message;
  EXPECT_FALSE(result.success());
  EXPECT_EQ(result.iterations, 2);
  ASSERT_EQ(result.x.size(), 4);
  // The violation is computed by the adapter on the final x.
  const double product_violation = std::max(0.0, 25.0 - result.x.prod());
  const double sum_violation = std::abs(result.x.squaredNorm() - 40.0);
  EXPECT_NEAR(result.constraint_violation, std::max(product_violation, sum_violation), 1e-12);
  ASSERT_EQ(result.best.x.size(), 4);
  EXPECT_TRUE(std::isfinite(result.best.objective));
  EXPECT_LE(result.best.constraint_violation, result.constraint_violation + 1e-12);
}

TEST(IpoptAdapter, WallTimeLimitStopsTheSolve) {
  Hs071 problem;
  SolverOptions options;
  options.max_wall_time = 0.0;
  const SolveResult result = solveWithIpopt(problem, options);
  EXPECT_EQ(result.status, SolveStatus::TimeLimit) << result.message;
  EXPECT_FALSE(result.success());
}

TEST(IpoptAdapter, InvalidBoundsAreAnInvalidProblem) {
  Hs071 problem;
  problem.product_lower = 100.0;                                 // feasible as bounds ...
  problem.sum_upper = std::numeric_limits<double>::quiet_NaN();  // ... but NaN is not
  const SolveResult result = solveWithIpopt(problem);
  EXPECT_EQ(result.status, SolveStatus::InvalidProblem) << result.message;
  EXPECT_NE(result.message.find("constraint 1"), std::string::npos) << result.message;
}

// --- failures -----------------------------------------------------------------------------------

TEST(IpoptAdapter, AKnotSolveRetriedOnMumpsIsFinalizedOnce) {
  // The knot solver's Infeasible is retried on MUMPS; the problem hears of the solve once, with
  // the result returned (NlpProblem::finalizeSolution: "once at the end of every solve").
  Infeasible problem;
  IpoptOptions ipopt;
  ipopt.linear_solver = LinearSolver::Knot;
  const SolveResult result = solveWithIpopt(problem, {}, ipopt);
  EXPECT_EQ(result.status, SolveStatus::Infeasible) << result.message;
  EXPECT_NE(result.message.find("solved again with MUMPS"), std::string::npos) << result.message;
  EXPECT_EQ(problem.finalize_calls, 1);
}

TEST(IpoptAdapter, InfeasibleProblemIsReportedNotSuccess) {
  Infeasible problem;
  const SolveResult result = solveWithIpopt(problem);
  EXPECT_FALSE(result.success()) << result.message;
  EXPECT_EQ(result.status, SolveStatus::Infeasible) << result.message;
  EXPECT_NE(result.message.find("infeasible"), std::string::npos) << result.message;
  // Closest the constraint can get is x = 0, violation 1.
  EXPECT_NEAR(result.constraint_violation, 1.0, 1e-6);
  ASSERT_EQ(result.best.x.size(), 1);
  EXPECT_NEAR(result.best.constraint_violation, 1.0, 1e-6);
}

TEST(IpoptAdapter, NanObjectiveIsANumericalError) {
  Hs071 problem(Faults{.nan_objective = true});
  const SolveResult result = solveWithIpopt(problem);
  EXPECT_FALSE(result.success());
  EXPECT_EQ(result.status, SolveStatus::NumericalError) << result.message;
  EXPECT_NE(result.message.find("objective"), std::string::npos) << result.message;
}

TEST(IpoptAdapter, NanJacobianIsAFailure) {
  Hs071 problem(Faults{.nan_jacobian = true});
  const SolveResult result = solveWithIpopt(problem);
  EXPECT_FALSE(result.success());
  EXPECT_EQ(result.status, SolveStatus::NumericalError) << result.message;
  EXPECT_NE(result.message.find("jacobianValues[1]"), std::string::npos) << result.message;
}

TEST(IpoptAdapter, ThrowingCallbackIsReportedNotPropagated) {
  for (int after : {0, 5}) {  // at the starting point, and in the middle of the iterations
    Hs071 problem(Faults{.throw_after_constraint_evals = after});
    SolveResult result;
    ASSERT_NO_THROW(result = solveWithIpopt(problem));
    EXPECT_EQ(result.status, SolveStatus::CallbackError) << result.message;
    EXPECT_NE(result.message.find("constraint model exploded"), std::string::npos)
        << result.message;
    EXPECT_NE(result.message.find("constraints"), std::string::npos) << result.message;
    EXPECT_EQ(problem.finalize_calls, 1);
  }
}

TEST(IpoptAdapter, StrayOptionFileInWorkingDirectoryIsIgnored) {
  namespace fs = std::filesystem;
  const fs::path previous = fs::current_path();
  const fs::path dir =
      fs::temp_directory_path() /
      ("jumpopt_ipopt_opt_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()));
  fs::create_directories(dir);
  {
    // Each line alone would change the outcome if the file were read.
    std::ofstream file(dir / "ipopt.opt");
    file << "max_iter 1\nprint_level 12\nthis_option_does_not_exist 3\n";
  }
  fs::current_path(dir);
  Hs071 problem;
  const SolveResult result = solveWithIpopt(problem);
  fs::current_path(previous);
  fs::remove_all(dir);
  ASSERT_EQ(result.status, SolveStatus::Success) << result.message;
  expectHs071Optimum(result, 1e-6);
}

// --- warm start ---------------------------------------------------------------------------------

TEST(IpoptAdapter, ResolveFromTheSolutionTakesFewIterations) {
  Hs071 problem;
  IpoptSolver solver;
  const SolveResult cold = solver.solve(problem);
  ASSERT_TRUE(cold.success()) << cold.message;
  const SolveResult warm = solver.resolve(problem);
  ASSERT_EQ(warm.status, SolveStatus::Success) << warm.message;
  EXPECT_LE(warm.iterations, 3);
  expectHs071Optimum(warm, 1e-6);
  EXPECT_EQ(solver.lastResult().iterations, warm.iterations);
}

TEST(IpoptAdapter, ResolveAfterADataChangeMatchesAColdSolve) {
  Hs071 problem;
  IpoptSolver solver;
  ASSERT_TRUE(solver.solve(problem).success());
  problem.product_lower = 26.0;  // same structure, new bound
  const SolveResult warm = solver.resolve(problem);
  ASSERT_TRUE(warm.success()) << warm.message;

  Hs071 reference;
  reference.product_lower = 26.0;
  const SolveResult cold = solveWithIpopt(reference);
  ASSERT_TRUE(cold.success()) << cold.message;
  EXPECT_LT((warm.x - cold.x).lpNorm<Eigen::Infinity>(), 1e-6);
  EXPECT_LT(warm.iterations, cold.iterations);
  EXPECT_NEAR(warm.x.prod(), 26.0, 1e-6);
}

TEST(IpoptAdapter, ResolveAfterAStructureChangeStillWorks) {
  Hs071 problem;
  IpoptSolver solver;
  ASSERT_TRUE(solver.solve(problem).success());
  problem.product_lower = -kInf;  // the row loses its bound: IPOPT's structure changes
  const SolveResult warm = solver.resolve(problem);
  ASSERT_TRUE(warm.success()) << warm.message;
  Hs071 reference;
  reference.product_lower = -kInf;
  const SolveResult cold = solveWithIpopt(reference);
  ASSERT_TRUE(cold.success()) << cold.message;
  EXPECT_NEAR(warm.objective, cold.objective, 1e-6);
}

TEST(IpoptAdapter, WarmStartOptionWithMultipliers) {
  Hs071 first;
  const SolveResult cold = solveWithIpopt(first);
  ASSERT_TRUE(cold.success());

  /// HS071 starting at the known solution.
  class StartAtSolution : public Hs071 {
   public:
    explicit StartAtSolution(VectorXd x) : x_(std::move(x)) {}

   protected:
    void DoInitialPoint(Ref x) const override { x = x_; }

   private:
    VectorXd x_;
  };
  StartAtSolution problem(cold.x);
  SolverOptions options;
  options.warm_start = true;
  options.warm_start_lambda = cold.lambda;
  options.warm_start_z_lower = cold.z_lower;
  options.warm_start_z_upper = cold.z_upper;
  const SolveResult warm = solveWithIpopt(problem, options);
  ASSERT_EQ(warm.status, SolveStatus::Success) << warm.message;
  EXPECT_LE(warm.iterations, 3);
  expectHs071Optimum(warm, 1e-6);

  options.warm_start_lambda = VectorXd::Zero(5);  // wrong size
  EXPECT_EQ(solveWithIpopt(problem, options).status, SolveStatus::InvalidOption);
}

TEST(IpoptAdapter, SolverRecoversAfterARejectedOption) {
  Hs071 problem;
  IpoptSolver solver;
  ASSERT_TRUE(solver.solve(problem).success());
  IpoptOptions bad;
  bad.string_options["no_such_ipopt_option"] = "1";
  solver.setIpoptOptions(bad);
  problem.product_lower = -kInf;  // structure change: a new IPOPT problem is set up, then rejected
  EXPECT_EQ(solver.resolve(problem).status, SolveStatus::InvalidOption);
  solver.setIpoptOptions(IpoptOptions{});
  problem.product_lower = 25.0;
  const SolveResult again = solver.resolve(problem);
  ASSERT_EQ(again.status, SolveStatus::Success) << again.message;
  expectHs071Optimum(again, 1e-6);
  EXPECT_EQ(solver.solve(problem).status, SolveStatus::Success);
}

// Which barrier a start gets: an invalid value is rejected by IPOPT exactly when it is used.
TEST(IpoptAdapter, APrimalWarmStartStartsAtItsOwnBarrier) {
  Hs071 problem;
  IpoptOptions ipopt;
  ipopt.primal_warm_start_mu_init = -1.0;
  SolverOptions options;
  EXPECT_EQ(solveWithIpopt(problem, options, ipopt).status, SolveStatus::Success);
  options.primal_warm_start = true;
  const SolveResult primal = solveWithIpopt(problem, options, ipopt);
  EXPECT_EQ(primal.status, SolveStatus::InvalidOption);
  EXPECT_NE(primal.message.find("mu_init"), std::string::npos) << primal.message;
  options.warm_start = true;  // with multipliers: the warm start's barrier, not the primal one
  EXPECT_NE(solveWithIpopt(problem, options, ipopt).status, SolveStatus::InvalidOption);
}

TEST(IpoptAdapter, TheNlpSolverInterfaceIsTheAdapterWithItsIpoptOptions) {
  Hs071 problem;
  const SolveResult direct = solveWithIpopt(problem);
  const IpoptNlpSolver plain;
  const NlpSolver& solver = plain;
  const SolveResult through = solver.solve(problem, SolverOptions{});
  ASSERT_EQ(through.status, SolveStatus::Success) << through.message;
  EXPECT_EQ(through.iterations, direct.iterations);
  EXPECT_EQ(through.x, direct.x);  // the same solve, to the last bit
  IpoptOptions one_iteration;
  one_iteration.integer_options["max_iter"] = 1;
  const IpoptNlpSolver limited(one_iteration);
  EXPECT_EQ(limited.solve(problem, SolverOptions{}).status, SolveStatus::IterationLimit);
  EXPECT_EQ(limited.ipoptOptions().integer_options.at("max_iter"), 1);
}

TEST(IpoptAdapter, ResolveWithAnotherSizeThrows) {
  Hs071 hs071;
  Infeasible other;
  IpoptSolver solver;
  ASSERT_TRUE(solver.solve(hs071).success());
  EXPECT_THROW(solver.resolve(other), std::invalid_argument);
}

// --- derivative checker -------------------------------------------------------------------------

VectorXd checkPoint() { return (VectorXd(4) << 1.3, 4.1, 3.7, 1.9).finished(); }

// --- The coarse CPU clock that replaces IPOPT's timers (ipopt_process.cpp) ---------------------

TEST(IpoptProcess, IpoptsTimersReadTheLibrarysCoarseClock) {
  Hs071 problem;
  const ipopt_process::ClockCounts before = ipopt_process::clockCounts();
  const SolveResult result = solveWithIpopt(problem);
  ASSERT_TRUE(result.success()) << result.message;
  const ipopt_process::ClockCounts after = ipopt_process::clockCounts();
  const std::int64_t requests = after.requests - before.requests;
  const std::int64_t kernel_reads = after.kernel_reads - before.kernel_reads;
  // IPOPT times every callback and every phase of its iterations at their start and end: if
  // its calls did not reach this library's definitions (no interposition), there would be none.
  EXPECT_GT(requests, 4 * result.iterations);
  // At most one kernel reading per refresh interval of the solve's wall time, plus the first.
  EXPECT_LE(kernel_reads, 2 + result.wall_time / ipopt_process::kClockRefreshSeconds);
  EXPECT_LT(kernel_reads, requests);
}

double kernelCpuSeconds() {
  rusage r{};
  getrusage(RUSAGE_SELF, &r);
  return static_cast<double>(r.ru_utime.tv_sec + r.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(r.ru_utime.tv_usec + r.ru_stime.tv_usec);
}

TEST(IpoptProcess, CoarseCpuTimeIsTheKernelsToTheRefreshInterval) {
  const double coarse_start = Ipopt::CpuTime() + Ipopt::SysTime();
  const double kernel_start = kernelCpuSeconds();
  volatile double sink = 0.0;
  while (kernelCpuSeconds() - kernel_start < 0.03) sink = sink + std::sqrt(sink + 1.0);
  const double coarse_elapsed = Ipopt::CpuTime() + Ipopt::SysTime() - coarse_start;
  const double kernel_elapsed = kernelCpuSeconds() - kernel_start;
  // Each end may be a reading up to one refresh interval old, in which this single thread ran
  // for at most that long; the kernel's times have microsecond resolution.
  EXPECT_NEAR(coarse_elapsed, kernel_elapsed, 2 * ipopt_process::kClockRefreshSeconds + 1e-5);
  EXPECT_GT(coarse_elapsed, 0.0);
}

TEST(DerivativeCheck, Hs071DerivativesPass) {
  Hs071 problem;
  const DerivativeCheckReport report = checkDerivatives(problem, checkPoint(), 1e-6);
  EXPECT_TRUE(report.gradient.checked);
  EXPECT_TRUE(report.jacobian.checked);
  EXPECT_TRUE(report.hessian.checked);
  EXPECT_TRUE(report.passes(1e-6)) << report.summary();
  EXPECT_EQ(report.jacobian.outside_pattern, 0);
  EXPECT_EQ(report.hessian.outside_pattern, 0);
}

TEST(DerivativeCheck, WithoutExactHessianSkipsTheHessian) {
  Hs071 problem(Faults{.exact_hessian = false});
  const DerivativeCheckReport report = checkDerivatives(problem, checkPoint());
  EXPECT_FALSE(report.hessian.checked);
  EXPECT_TRUE(report.passes(1e-6)) << report.summary();
}

TEST(DerivativeCheck, WrongGradientIsFlagged) {
  Hs071 problem(Faults{.gradient_error = 0.01});
  const DerivativeCheckReport report = checkDerivatives(problem, checkPoint());
  EXPECT_GT(report.gradient.max_error, 1e-4) << report.summary();
  EXPECT_EQ(report.gradient.col, 1);
  EXPECT_FALSE(report.passes(1e-6));
  EXPECT_LT(report.jacobian.worst(), 1e-6) << report.summary();
}

TEST(DerivativeCheck, WrongJacobianIsFlagged) {
  Hs071 problem(Faults{.jacobian_error = 0.5});
  const DerivativeCheckReport report = checkDerivatives(problem, checkPoint());
  EXPECT_GT(report.jacobian.max_error, 1e-3) << report.summary();
  EXPECT_EQ(report.jacobian.row, 0);
  EXPECT_EQ(report.jacobian.col, 0);
  EXPECT_FALSE(report.passes(1e-6));
  EXPECT_LT(report.gradient.worst(), 1e-6);
}

TEST(DerivativeCheck, EntryMissingFromThePatternIsFlagged) {
  Hs071 problem(Faults{.drop_jacobian_entry = true});
  const DerivativeCheckReport report = checkDerivatives(problem, checkPoint());
  EXPECT_EQ(report.jacobian.outside_pattern, 1) << report.summary();
  EXPECT_EQ(report.jacobian.outside_row, 1);
  EXPECT_EQ(report.jacobian.outside_col, 3);
  EXPECT_NEAR(report.jacobian.max_outside, 2 * checkPoint()[3], 1e-6);
  EXPECT_LT(report.jacobian.max_error, 1e-6);  // the declared entries are right
  EXPECT_FALSE(report.passes(1e-6));
  EXPECT_NE(report.summary().find("outside the pattern"), std::string::npos);
}

TEST(DerivativeCheck, WrongHessianIsFlagged) {
  Hs071 problem(Faults{.hessian_error = 0.1});
  const DerivativeCheckReport report = checkDerivatives(problem, checkPoint());
  EXPECT_GT(report.hessian.max_error, 1e-3) << report.summary();
  EXPECT_EQ(report.hessian.row, 3);
  EXPECT_EQ(report.hessian.col, 0);
  EXPECT_LT(report.gradient.worst(), 1e-6);
  EXPECT_LT(report.jacobian.worst(), 1e-6);
}

TEST(DerivativeCheck, SizeMismatchThrows) {
  Hs071 problem;
  EXPECT_THROW(checkDerivatives(problem, VectorXd::Zero(3)), std::invalid_argument);
}

}  // namespace
}  // namespace jumpopt
