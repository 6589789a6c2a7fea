#pragma once
/// @file
/// The outcome of a solve: a value, never an exception. A failed solve still carries the last
/// iterate, the best point the solver evaluated, and a message that says what went wrong.

#include <limits>
#include <string>
#include <string_view>

#include <Eigen/Core>

namespace jumpopt {

/// How a solve ended. Solver-specific codes are mapped onto these; the original code is kept in
/// SolveResult::solver_status.
enum class SolveStatus {
  NotSolved,          ///< no solve has run (default-constructed result)
  Success,            ///< converged to the requested tolerance
  AcceptableLevel,    ///< converged only to the "acceptable" tolerance
  Infeasible,         ///< converged to a point of locally minimal constraint violation
  IterationLimit,     ///< maximum number of iterations reached
  TimeLimit,          ///< maximum (wall or CPU) time reached
  NumericalError,     ///< NaN/Inf in an evaluation, or the step computation failed
  RestorationFailed,  ///< the feasibility restoration phase failed
  StepTooSmall,       ///< the search direction became too small to make progress
  Diverging,          ///< the iterates became too large
  InvalidProblem,     ///< the problem definition is inconsistent (sizes, bounds, sparsity)
  InvalidOption,      ///< an option name or value was rejected
  UserStop,           ///< stopped on request (not by one of the reasons above)
  CallbackError,      ///< a problem callback threw an exception
  InternalError       ///< anything else (solver exception, out of memory)
};

/// The enumerator's name, for example "Infeasible".
std::string_view toString(SolveStatus status);

/// A point of the variable space with its objective and its constraint violation.
struct Iterate {
  Eigen::VectorXd x;  ///< empty when no point is known
  double objective = std::numeric_limits<double>::quiet_NaN();
  /// Largest violation of a constraint bound or a variable bound at x (0 when feasible).
  double constraint_violation = std::numeric_limits<double>::quiet_NaN();
};

/// Everything a solve returns.
///
/// Multipliers use the convention of the Lagrangian L = sigma_f f(x) + lambda^T g(x): at a
/// solution, grad f + J^T lambda - z_lower + z_upper = 0 with z_lower, z_upper >= 0.
struct SolveResult {
  SolveStatus status = SolveStatus::NotSolved;
  /// Human-readable explanation: what happened and, for failures, why (including the message of
  /// a callback exception or where a NaN/Inf appeared).
  std::string message;
  /// The solver's own return code, for example "Infeasible_Problem_Detected (LOCAL_INFEASIBILITY)".
  std::string solver_status;

  int iterations = 0;    ///< iterations taken
  double wall_time = 0;  ///< wall-clock time of the whole solve call [s]

  /// Final primal point (the last iterate when the solve failed; empty if the solver never
  /// produced one). objective and constraint_violation are evaluated by jumpopt at this x, not
  /// taken from the solver.
  Eigen::VectorXd x;
  double objective = std::numeric_limits<double>::quiet_NaN();
  double constraint_violation = std::numeric_limits<double>::quiet_NaN();
  Eigen::VectorXd constraint_values;  ///< g(x)
  Eigen::VectorXd lambda;             ///< constraint multipliers, size m
  Eigen::VectorXd z_lower;            ///< multipliers of the variable lower bounds, size n
  Eigen::VectorXd z_upper;            ///< multipliers of the variable upper bounds, size n

  /// The best point evaluated during the solve: the feasible one (violation within the solver's
  /// constraint tolerance) of least objective, or, if none was feasible, the one of least
  /// violation. Useful when the solve failed; equal to or close to x when it succeeded.
  Iterate best;

  /// True for Success and AcceptableLevel. Check `status == SolveStatus::Success` for the strict
  /// test.
  bool success() const {
    return status == SolveStatus::Success || status == SolveStatus::AcceptableLevel;
  }
};

inline std::string_view toString(SolveStatus status) {
  switch (status) {
    case SolveStatus::NotSolved:
      return "NotSolved";
    case SolveStatus::Success:
      return "Success";
    case SolveStatus::AcceptableLevel:
      return "AcceptableLevel";
    case SolveStatus::Infeasible:
      return "Infeasible";
    case SolveStatus::IterationLimit:
      return "IterationLimit";
    case SolveStatus::TimeLimit:
      return "TimeLimit";
    case SolveStatus::NumericalError:
      return "NumericalError";
    case SolveStatus::RestorationFailed:
      return "RestorationFailed";
    case SolveStatus::StepTooSmall:
      return "StepTooSmall";
    case SolveStatus::Diverging:
      return "Diverging";
    case SolveStatus::InvalidProblem:
      return "InvalidProblem";
    case SolveStatus::InvalidOption:
      return "InvalidOption";
    case SolveStatus::UserStop:
      return "UserStop";
    case SolveStatus::CallbackError:
      return "CallbackError";
    case SolveStatus::InternalError:
      return "InternalError";
  }
  return "Unknown";
}

}  // namespace jumpopt
