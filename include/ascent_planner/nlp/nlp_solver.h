/// @file nlp_solver.h
/// @brief The solver boundary: one solve(problem) call, options with explicit tolerances, and a
///        result with a neutral status. No solver library header appears here, and no caller sees
///        a backend's own status strings except as `detail`.
#pragma once

#include <functional>
#include <limits>
#include <memory>
#include <string>

#include <Eigen/Core>

#include "ascent_planner/nlp/nlp_problem.h"

namespace ascent_planner {

/// Progress report, emitted after each major iteration.
struct IterationInfo {
  std::string stage;  ///< the planning phase reporting, e.g. "solve" or "refine"
  int iteration = 0;
  int evaluations = 0;
  double objective = 0.0;
  double max_violation = 0.0;  ///< largest violation of the constraint bounds, scaled units
  double elapsed_s = 0.0;      ///< since the start of this solve
};

/// The NLP backends the planner can use.
enum class SolverBackend { kIpopt, kSlsqp };
/// "ipopt" or "slsqp". @throws std::invalid_argument naming the accepted values.
SolverBackend parseSolverBackend(const std::string& name);
const char* toString(SolverBackend backend);

/// How a solve ended, whatever the backend.
enum class SolverStatus {
  kConverged,         ///< a local optimum within the tolerances
  kInfeasible,        ///< the backend found the constraints locally infeasible
  kIterationLimit,    ///< stopped at the iteration or evaluation limit
  kTimeLimit,         ///< stopped at the wall-clock or the CPU-time limit
  kCancelled,         ///< the progress callback asked to stop
  kEvaluationError,   ///< the problem could not be evaluated (e.g. a diverged rollout)
  kNumericalFailure,  ///< the backend failed (line search, restoration, a singular system)
  kInvalidProblem,    ///< bad options or problem dimensions
};
/// "CONVERGED", "INFEASIBLE", "ITERATION_LIMIT", "TIME_LIMIT", "CANCELLED", "EVALUATION_ERROR",
/// "NUMERICAL_FAILURE", "INVALID_PROBLEM".
const char* toString(SolverStatus status);

struct SolverOptions {
  /// Relative first-order optimality tolerance (Ipopt `tol`; SLSQP's relative cost change).
  double optimality_tolerance = 1e-8;
  /// Largest violation of a (scaled) constraint bound at an accepted solution.
  double constraint_tolerance = 1e-9;
  int max_iterations = 3000;
  double max_time_s = 60.0;  ///< wall-clock limit, s
  /// Limit of the solving thread's CPU time (threadCpuSeconds), s: a budget of work that a loaded
  /// machine does not shorten, unlike max_time_s. Either limit ends the solve as kTimeLimit.
  double max_cpu_time_s = std::numeric_limits<double>::infinity();
  /// Ipopt only: successive iterations of its feasibility restoration phase at most (-1: Ipopt's
  /// own limit); more end the solve as a numerical failure. SLSQP has no restoration phase.
  int max_restoration_iterations = -1;
  /// Ipopt only: a (scaled) dual infeasibility beyond this ends the solve as a numerical failure,
  /// "diverging": multipliers without bound on degenerate rows. Converging solves stay below 2e7
  /// (docs/BENCHMARKS.md "Diverging solves", "A lower divergence cut"); one beyond 1e8 is failing,
  /// and its next inertia corrections can take tens of seconds in one iteration (MUMPS growing its
  /// workspace 500-fold), past any time limit, which Ipopt checks only between iterations.
  double max_dual_infeasibility = 1e8;
  /// Use the problem's exact Hessian when it has one; otherwise (or false) a limited-memory
  /// quasi-Newton approximation.
  bool exact_hessian = true;
  /// Ipopt only: start the barrier parameter small and the slacks at the given multipliers,
  /// for a start close to a solution (a replan or a refinement).
  bool warm_start = false;
  /// Ipopt only, with warm_start: the start solves a neighbouring problem (a continuation step),
  /// not this one: the barrier parameter restarts at kNeighbourBarrier (ipopt_solver.h) and falls
  /// monotonically (Fiacco-McCormick) instead of Ipopt's adaptive rule from 1e-6, the setting of a
  /// start near the problem's own solution (docs/BENCHMARKS.md "The barrier of a continuation
  /// step").
  bool warm_from_neighbour = false;
  /// Ipopt only, without warm_start: the barrier parameter falls monotonically (Fiacco-McCormick)
  /// from Ipopt's own mu_init 0.1 instead of following Ipopt's adaptive rule, whose first
  /// iterations far from feasible can pick a tiny barrier and then diverge (the planner's last
  /// retry of a cold solve, docs/BENCHMARKS.md "A monotone barrier for a cold start that diverges").
  bool monotone_barrier = false;
  /// Ipopt only: MUMPS' relative pivot tolerance (0: Ipopt's own, 1e-6). Ipopt raises it itself,
  /// up to its mumps_pivtolmax, when a factorization is not accurate enough.
  double pivot_tolerance = 0.0;
  /// Multipliers for a warm start: of the constraint rows and of the variable bounds (z_l, z_u),
  /// in SolverResult's convention; each may be empty.
  Eigen::VectorXd warm_multipliers, warm_lower_multipliers, warm_upper_multipliers;
  /// Called after every major iteration; returning false stops the solve (kCancelled).
  std::function<bool(const IterationInfo&)> on_iteration;
  std::string stage;  ///< copied into IterationInfo::stage
};

struct SolverResult {
  Eigen::VectorXd z;  ///< the returned point
  double objective = 0.0;
  double max_violation = 0.0;  ///< of the returned point, scaled units
  SolverStatus status = SolverStatus::kNumericalFailure;
  std::string detail;   ///< the backend's own words (e.g. Ipopt's return code), for messages only
  int iterations = 0;   ///< major iterations
  int evaluations = 0;  ///< objective evaluations (incl. line search)
  double solve_time_s = 0.0;
  double solve_cpu_s = 0.0;  ///< the solving thread's CPU time (threadCpuSeconds)
  /// Multipliers of the constraint rows and of the variable bounds (z_l, z_u >= 0), when the
  /// backend returns them (Ipopt does; empty otherwise). Sign: the Lagrangian is
  /// f + lambda^T c - z_l^T (z - l) + z_u^T (z - u).
  Eigen::VectorXd constraint_multipliers, lower_bound_multipliers, upper_bound_multipliers;
  bool converged() const { return status == SolverStatus::kConverged; }
};

class NlpSolver {
 public:
  virtual ~NlpSolver() = default;
  virtual SolverResult solve(NlpProblem& problem, const Eigen::VectorXd& z0, const SolverOptions& options) = 0;
  virtual SolverBackend backend() const = 0;
};

/// The backend of that name (each lives in its own file: ipopt_solver.cpp, slsqp_solver.cpp).
std::unique_ptr<NlpSolver> makeSolver(SolverBackend backend);

}  // namespace ascent_planner
