/// @file interval_rollout.h
/// @brief One shooting segment of the transcription (Sec. IV.A): RK4 steps from the segment's
///        start state under controls linear between the two nodes of its control interval, with
///        the exact sensitivities of every step to the segment's local decision variables.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "ascent_planner/common/types.h"
#include "ascent_planner/dynamics/airship_dynamics.h"

namespace ascent_planner {

/// Local variables of a segment, in the NLP's scaled units: the start state (6), the controls at
/// the first (3) and last (3) node of its control interval, and the final time (1).
constexpr int kLocalDim = 13;
constexpr int kLocalState = 0, kLocalControlA = 6, kLocalControlB = 9, kLocalTime = 12;
using LocalJacobian = Eigen::Matrix<double, kStateDim, kLocalDim>;
using LocalVector = Eigen::Matrix<double, kLocalDim, 1>;
using LocalRow = Eigen::Matrix<double, 1, kLocalDim>;

/// Scales between the NLP's variables and physical units: x = state .* z_x, u = control .* z_u,
/// t_f = time * z_t.
struct VariableScales {
  State state;
  Control control;
  double time = 1.0;
};

/// Where a segment lies on the grids: it starts `first_step` RK4 steps into its control
/// interval, which has `steps_per_interval` steps; the horizon has `intervals` control intervals.
struct SegmentGrid {
  int first_step = 0;
  int steps = 1;  ///< RK4 steps of the segment
  int steps_per_interval = 1;
  int intervals = 1;
  /// Position of step j of the segment within its control interval, in [0, 1].
  double fraction(int j) const { return double(first_step + j) / steps_per_interval; }
};

/// States, controls and (optionally) sensitivities at the segment's steps j = 0..steps.
struct IntervalRollout {
  std::vector<State> x;          ///< x[0] is the start state
  std::vector<Control> u;        ///< controls at the steps (linear between the interval's nodes)
  std::vector<LocalJacobian> S;  ///< dx[j]/d(local variables), with derivatives only
};

/// Integrates the segment from x0 with step dt = t_f / (intervals * steps_per_interval) under
/// u(f) = (1 - f) u_a + f u_b, filling `out`. Throws std::runtime_error on a non-finite state.
void rolloutInterval(const AirshipDynamics& model, const State& x0, const Control& u_a, const Control& u_b, double dt,
                     const SegmentGrid& grid, const VariableScales& scales, bool derivatives, IntervalRollout& out);

}  // namespace ascent_planner
