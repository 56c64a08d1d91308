/// @file trajectory.h
/// @brief A sampled state and control history.
#pragma once

#include <vector>

#include "ascent_planner/common/types.h"

namespace ascent_planner {

/// Samples (t_k, x_k, u_k), one per integration step, k = 0..K.
struct Trajectory {
  std::vector<double> time_s;
  std::vector<State> states;
  std::vector<Control> controls;

  std::size_t size() const { return time_s.size(); }
  bool empty() const { return time_s.empty(); }
  double finalTime() const { return time_s.empty() ? 0.0 : time_s.back() - time_s.front(); }
};

}  // namespace ascent_planner
