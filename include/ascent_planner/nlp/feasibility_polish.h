/// @file feasibility_polish.h
/// @brief Gauss-Newton restoration of feasibility after the SQP stalls near a solution.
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

/// SLSQP on this problem can stall at a point whose cost is converged but whose constraints are
/// violated by 1e-5..1e-3 (the per-interval maxima switch their arg-max between iterations). From
/// such a point this applies minimum-norm Newton corrections dz = -A^+ c on the equalities and the
/// violated inequalities (A their Jacobian), kept inside the bounds, with a backtracking line search
/// on the largest violation, until it is below `tolerance` (scaled units). The step is the smallest
/// change of z that restores feasibility, so the cost moves only at second order.
PolishResult polishFeasibility(NlpProblem& problem, const Eigen::VectorXd& z0, double tolerance = 1e-10,
                               int max_iterations = 30);

}  // namespace ascent_planner
