/// @file optimality_check.h
/// @brief First-order (KKT) check of a solver's answer, independent of the solver.
#pragma once

#include <Eigen/Core>

#include "ascent_planner/nlp/nlp_problem.h"

namespace ascent_planner {

struct OptimalityReport {
  /// ||grad f + A^T lambda|| / ||grad f|| over the free variables, with lambda the least-squares
  /// multipliers of the equalities and of the inequalities within `active_tol` of their bound.
  double stationarity = 0.0;
  /// Largest multiplier of an active inequality with the wrong sign (should be >= 0), relative.
  double wrong_sign = 0.0;
  /// Largest component of the Lagrangian gradient that points out of an active bound (a variable
  /// at its upper bound whose decrease would lower the Lagrangian), relative to ||grad f||.
  double bound_sign = 0.0;
  int active_inequalities = 0;
  int free_variables = 0;
};

/// A point where SLSQP stops because its line searches no longer make progress looks converged to
/// NLopt (the cost stopped changing) but is not a KKT point; this tells them apart.
OptimalityReport checkOptimality(NlpProblem& problem, const Eigen::VectorXd& z, double active_tol = 1e-6);

}  // namespace ascent_planner
