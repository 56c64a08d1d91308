/// @file nlp_solver.h
/// @brief The project's solver interface: options with explicit tolerances, a result that carries
///        the solver's status as text. No solver library header appears here.
#pragma once

#include <functional>
#include <string>

#include <Eigen/Core>

#include "ascent_planner/nlp/nlp_problem.h"

namespace ascent_planner {

/// Progress report, emitted after each major iteration (an evaluation with gradients).
struct IterationInfo {
  std::string stage;  ///< the planning phase reporting, e.g. "solve" or "refine"
  int iteration = 0;
  int evaluations = 0;
  double objective = 0.0;
  double max_violation = 0.0;  ///< max(|c_E|, max(c_I, 0)), in the problem's scaled units
  double elapsed_s = 0.0;
};

/// The NLP backends the planner can use.
enum class SolverBackend { kIpopt, kSlsqp };
/// "ipopt" or "slsqp". @throws std::invalid_argument naming the accepted values.
SolverBackend parseSolverBackend(const std::string& name);
const char* toString(SolverBackend backend);

struct SolverOptions {
  /// Stop when a feasible step changes f by less than this fraction (SLSQP's only optimality
  /// test in NLopt, checked after each line search). 1e-10: far below the 0.1 m / 0.1 deg
  /// terminal tolerances once scaled, so stopping is never premature.
  double ftol_rel = 1e-10;
  double ftol_abs = 0.0;
  /// Stop when a feasible step moves every variable by less than this fraction.
  double xtol_rel = 1e-10;
  /// Feasibility tolerance of each scaled equality / inequality (NLopt counts a point feasible
  /// within these; the planner re-checks the trajectory itself in physical units).
  double equality_tolerance = 1e-7;
  double inequality_tolerance = 1e-9;
  /// Largest scaled violation (maxViolation) at which the final SQP iterate is returned. NLopt
  /// itself returns the best point within the tolerances above, which from a feasible start is the
  /// start point however far SQP went (nlopt 2.7.1, slsqp.c): the wrapper returns the last major
  /// iterate instead when it is within this violation and its objective is no worse than NLopt's
  /// pick, and the planner's feasibility polish closes the remaining gap. 1e-4: 10 cm of terminal
  /// position, 1e-4 rad of gamma, 1 m of segment continuity; the polish moves such a point by that.
  double acceptable_violation = 1e-4;
  int max_evaluations = 5000;
  double max_time_s = 60.0;
  /// Called after every major iteration; returning false stops the solve (status FORCED_STOP).
  std::function<bool(const IterationInfo&)> on_iteration;
};

struct SolverResult {
  Eigen::VectorXd z;  ///< the returned point (SolverOptions::acceptable_violation says which)
  double objective = 0.0;
  bool solver_converged = false;  ///< the solver itself reports convergence (not yet verified)
  int code = 0;                   ///< the library's numeric status
  std::string status;             ///< e.g. "XTOL_REACHED", "MAXTIME_REACHED"
  std::string message;            ///< human-readable explanation
  int iterations = 0;             ///< evaluations with gradients (SLSQP major iterations)
  int evaluations = 0;            ///< all objective evaluations (incl. line search)
  double solve_time_s = 0.0;
};

class NlpSolver {
 public:
  virtual ~NlpSolver() = default;
  virtual SolverResult solve(NlpProblem& problem, const Eigen::VectorXd& z0, const SolverOptions& options) = 0;
  virtual std::string name() const = 0;
};

}  // namespace ascent_planner
