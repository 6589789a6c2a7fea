// IPOPT's return codes: their names, and what each means as a SolveStatus.

#include <utility>

#include "ipopt_internal.hpp"

namespace jumpopt::ipopt_internal {

const char* applicationStatusName(Ipopt::ApplicationReturnStatus status) {
  switch (status) {
    case Ipopt::Solve_Succeeded:
      return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level:
      return "Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected:
      return "Infeasible_Problem_Detected";
    case Ipopt::Search_Direction_Becomes_Too_Small:
      return "Search_Direction_Becomes_Too_Small";
    case Ipopt::Diverging_Iterates:
      return "Diverging_Iterates";
    case Ipopt::User_Requested_Stop:
      return "User_Requested_Stop";
    case Ipopt::Feasible_Point_Found:
      return "Feasible_Point_Found";
    case Ipopt::Maximum_Iterations_Exceeded:
      return "Maximum_Iterations_Exceeded";
    case Ipopt::Restoration_Failed:
      return "Restoration_Failed";
    case Ipopt::Error_In_Step_Computation:
      return "Error_In_Step_Computation";
    case Ipopt::Maximum_CpuTime_Exceeded:
      return "Maximum_CpuTime_Exceeded";
    case Ipopt::Not_Enough_Degrees_Of_Freedom:
      return "Not_Enough_Degrees_Of_Freedom";
    case Ipopt::Invalid_Problem_Definition:
      return "Invalid_Problem_Definition";
    case Ipopt::Invalid_Option:
      return "Invalid_Option";
    case Ipopt::Invalid_Number_Detected:
      return "Invalid_Number_Detected";
    case Ipopt::Unrecoverable_Exception:
      return "Unrecoverable_Exception";
    case Ipopt::NonIpopt_Exception_Thrown:
      return "NonIpopt_Exception_Thrown";
    case Ipopt::Insufficient_Memory:
      return "Insufficient_Memory";
    case Ipopt::Internal_Error:
      return "Internal_Error";
  }
  return "unknown ApplicationReturnStatus";
}

const char* solverReturnName(Ipopt::SolverReturn status) {
  switch (status) {
    case Ipopt::SUCCESS:
      return "SUCCESS";
    case Ipopt::MAXITER_EXCEEDED:
      return "MAXITER_EXCEEDED";
    case Ipopt::CPUTIME_EXCEEDED:
      return "CPUTIME_EXCEEDED";
    case Ipopt::STOP_AT_TINY_STEP:
      return "STOP_AT_TINY_STEP";
    case Ipopt::STOP_AT_ACCEPTABLE_POINT:
      return "STOP_AT_ACCEPTABLE_POINT";
    case Ipopt::LOCAL_INFEASIBILITY:
      return "LOCAL_INFEASIBILITY";
    case Ipopt::USER_REQUESTED_STOP:
      return "USER_REQUESTED_STOP";
    case Ipopt::FEASIBLE_POINT_FOUND:
      return "FEASIBLE_POINT_FOUND";
    case Ipopt::DIVERGING_ITERATES:
      return "DIVERGING_ITERATES";
    case Ipopt::RESTORATION_FAILURE:
      return "RESTORATION_FAILURE";
    case Ipopt::ERROR_IN_STEP_COMPUTATION:
      return "ERROR_IN_STEP_COMPUTATION";
    case Ipopt::INVALID_NUMBER_DETECTED:
      return "INVALID_NUMBER_DETECTED";
    case Ipopt::TOO_FEW_DEGREES_OF_FREEDOM:
      return "TOO_FEW_DEGREES_OF_FREEDOM";
    case Ipopt::INVALID_OPTION:
      return "INVALID_OPTION";
    case Ipopt::OUT_OF_MEMORY:
      return "OUT_OF_MEMORY";
    case Ipopt::INTERNAL_ERROR:
      return "INTERNAL_ERROR";
    case Ipopt::UNASSIGNED:
      return "UNASSIGNED";
  }
  return "unknown SolverReturn";
}

/// IPOPT's return code as a SolveStatus with a one-line explanation.
std::pair<SolveStatus, const char*> mapStatus(Ipopt::ApplicationReturnStatus status) {
  switch (status) {
    case Ipopt::Solve_Succeeded:
      return {SolveStatus::Success, "converged to the requested tolerance"};
    case Ipopt::Solved_To_Acceptable_Level:
      return {SolveStatus::AcceptableLevel, "converged to the acceptable tolerance only"};
    case Ipopt::Infeasible_Problem_Detected:
      return {SolveStatus::Infeasible,
              "the constraints appear locally infeasible: the solver converged to a point that "
              "minimizes the constraint violation"};
    case Ipopt::Search_Direction_Becomes_Too_Small:
      return {SolveStatus::StepTooSmall, "the search direction became too small to make progress"};
    case Ipopt::Diverging_Iterates:
      return {SolveStatus::Diverging, "the iterates diverged (the problem may be unbounded)"};
    case Ipopt::User_Requested_Stop:
      return {SolveStatus::UserStop, "stopped on request"};
    case Ipopt::Feasible_Point_Found:
      return {SolveStatus::UserStop, "stopped at a feasible point (square problem mode)"};
    case Ipopt::Maximum_Iterations_Exceeded:
      return {SolveStatus::IterationLimit, "the iteration limit was reached"};
    case Ipopt::Restoration_Failed:
      return {SolveStatus::RestorationFailed,
              "the feasibility restoration phase failed (the problem may be infeasible or badly "
              "scaled, or a derivative may be wrong)"};
    case Ipopt::Error_In_Step_Computation:
      return {SolveStatus::NumericalError,
              "the step computation failed (singular or ill-conditioned KKT system)"};
    case Ipopt::Maximum_CpuTime_Exceeded:
      return {SolveStatus::TimeLimit, "the CPU time limit was reached"};
    case Ipopt::Not_Enough_Degrees_Of_Freedom:
      return {SolveStatus::InvalidProblem,
              "too few degrees of freedom (more equality constraints than free variables)"};
    case Ipopt::Invalid_Problem_Definition:
      return {SolveStatus::InvalidProblem, "the solver rejected the problem definition"};
    case Ipopt::Invalid_Option:
      return {SolveStatus::InvalidOption, "the solver rejected an option"};
    case Ipopt::Invalid_Number_Detected:
      return {SolveStatus::NumericalError, "a NaN or Inf appeared in a function or derivative"};
    case Ipopt::Unrecoverable_Exception:
      return {SolveStatus::InternalError, "the solver raised an unrecoverable exception"};
    case Ipopt::NonIpopt_Exception_Thrown:
      return {SolveStatus::InternalError, "an exception was thrown inside the solver"};
    case Ipopt::Insufficient_Memory:
      return {SolveStatus::InternalError, "out of memory"};
    case Ipopt::Internal_Error:
      return {SolveStatus::InternalError, "internal solver error"};
  }
  return {SolveStatus::InternalError, "unknown solver return code"};
}

}  // namespace jumpopt::ipopt_internal
