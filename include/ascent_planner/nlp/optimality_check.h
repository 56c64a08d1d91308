/// @file optimality_check.h
/// @brief First-order (KKT) check of a solver's answer: a feasible point is not always an optimal
///        one, and a solver that stops on a stalled line search can look converged.
#pragma once

#include <Eigen/Core>

#include "ascent_planner/nlp/nlp_problem.h"
#include "ascent_planner/nlp/nlp_solver.h"

namespace ascent_planner {

struct OptimalityReport {
  /// ||grad f + J^T lambda - z_l + z_u|| / ||grad f||: with the backend's multipliers when it
  /// returned them, else with the least-squares multipliers of the rows and bounds within
  /// `active_tol` of their bounds.
  double stationarity = 0.0;
  /// Largest multiplier of an active inequality or bound with the sign that would let the cost
  /// fall by leaving it, relative to the largest multiplier (0 at a KKT point).
  double wrong_sign = 0.0;
  int active_rows = 0;
  bool backend_multipliers = false;
};

/// @param result the solve that produced z (its multipliers are used when present and sized), or
///        nullptr for the least-squares estimate.
OptimalityReport checkOptimality(NlpProblem& problem, const Eigen::VectorXd& z, const SolverResult* result = nullptr,
                                 double active_tol = 1e-6);

}  // namespace ascent_planner
