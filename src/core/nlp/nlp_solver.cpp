#include "ascent_planner/nlp/nlp_solver.h"

#include <stdexcept>

#include "ascent_planner/nlp/ipopt_solver.h"
#include "ascent_planner/nlp/slsqp_solver.h"

namespace ascent_planner {

SolverBackend parseSolverBackend(const std::string& name) {
  if (name == "ipopt") return SolverBackend::kIpopt;
  if (name == "slsqp") return SolverBackend::kSlsqp;
  throw std::invalid_argument("solver must be 'ipopt' or 'slsqp' (got '" + name + "')");
}

const char* toString(SolverBackend b) { return b == SolverBackend::kIpopt ? "ipopt" : "slsqp"; }

const char* toString(SolverStatus s) {
  switch (s) {
    case SolverStatus::kConverged:
      return "CONVERGED";
    case SolverStatus::kInfeasible:
      return "INFEASIBLE";
    case SolverStatus::kIterationLimit:
      return "ITERATION_LIMIT";
    case SolverStatus::kTimeLimit:
      return "TIME_LIMIT";
    case SolverStatus::kCancelled:
      return "CANCELLED";
    case SolverStatus::kEvaluationError:
      return "EVALUATION_ERROR";
    case SolverStatus::kNumericalFailure:
      return "NUMERICAL_FAILURE";
    case SolverStatus::kInvalidProblem:
      return "INVALID_PROBLEM";
  }
  return "UNKNOWN";
}

std::unique_ptr<NlpSolver> makeSolver(SolverBackend backend) {
  if (backend == SolverBackend::kIpopt) return std::make_unique<IpoptSolver>();
  return std::make_unique<SlsqpSolver>();
}

}  // namespace ascent_planner
