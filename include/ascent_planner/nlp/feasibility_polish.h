/// @file feasibility_polish.h
/// @brief Least-norm Gauss-Newton restoration of feasibility: from a nearly feasible point (a
///        solve on a coarser grid, a solver stopped within its tolerance) to one within a tight
///        tolerance, moving z as little as possible so that the cost changes only at second order.
#pragma once

#include <Eigen/Core>

#include "ascent_planner/nlp/nlp_problem.h"

namespace ascent_planner {

struct PolishResult {
  Eigen::VectorXd z;
  double initial_violation = 0.0;
  double final_violation = 0.0;
  int iterations = 0;
  bool converged = false;
};

/// Each iteration takes the minimum-norm step dz with c_i + J_i dz = b_i for the equality rows and
/// for every inequality row that is violated or that the step would push over a bound (b_i that
/// bound: an active-set loop), with variables the step would push out of their box fixed at the
/// box, solved sparsely through the quasi-definite system [I J^T; J -d I]; then a
/// backtracking line search on the largest violation. Rows inside their bounds stay free to move
/// inward. Stops when the largest violation (scaled units) is below `tolerance`.
PolishResult polishFeasibility(NlpProblem& problem, const Eigen::VectorXd& z0, double tolerance,
                               int max_iterations = 20);

}  // namespace ascent_planner
