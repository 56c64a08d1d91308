/// @file feasibility_polish.h
/// @brief Least-norm Gauss-Newton restoration of feasibility: from a nearly feasible point (a
///        solve on a coarser grid, a solver stopped within its tolerance) to one within a tight
///        tolerance, moving z as little as possible so that the cost changes only at second order.
#pragma once

#include <vector>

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

/// Which rows a polish restores.
enum class PolishRows {
  kEqualities,  ///< the equality rows only (inequality rows move by the small step, unchecked)
  /// The equality rows and the violated inequality rows, pinned to their bound; of rows that
  /// share a group (e.g. one path constraint at the steps of one shooting segment, nearly
  /// dependent) only the most violated one per iteration. A group violated again after an
  /// iteration pinned one of its rows is pushed inside its bound by its violation, so that its
  /// other rows follow (without, the violation moves from step to step of the segment and the
  /// polish zig-zags: up to 17 iterations after a replan, 8 with, docs/BENCHMARKS.md).
  kAll,
};

/// Each iteration takes the minimum-norm step dz with c_i + J_i dz = b_i for the rows being
/// restored (b_i the row's bound), with variables the step would push out of their box fixed at
/// the box (an active-set loop), solved sparsely through the quasi-definite system
/// [I J^T; J -d I]; then a backtracking line search on the largest violation of those rows.
/// Rows inside their bounds stay free. Stops when that violation (scaled units) is below
/// `tolerance`; PolishResult reports it.
/// `row_groups`: a group id per row (-1: a group of its own), or nullptr.
PolishResult polishFeasibility(NlpProblem& problem, const Eigen::VectorXd& z0, double tolerance,
                               PolishRows rows = PolishRows::kAll, const std::vector<int>* row_groups = nullptr,
                               int max_iterations = 20);

}  // namespace ascent_planner
