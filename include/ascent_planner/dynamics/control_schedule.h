/// @file control_schedule.h
/// @brief A control history given at increasing times, linear in time between rows.
#pragma once

#include <vector>

#include "ascent_planner/common/types.h"

namespace ascent_planner {

/// Controls given at increasing times, linear in time between rows and held outside them.
class ControlSchedule {
 public:
  ControlSchedule() = default;
  /// @throws std::invalid_argument if sizes differ, times do not strictly increase or a value is
  ///         not finite.
  ControlSchedule(std::vector<double> times_s, std::vector<Control> controls);
  Control at(double t) const;
  double startTime() const { return times_.front(); }
  double endTime() const { return times_.back(); }
  const std::vector<double>& times() const { return times_; }
  const std::vector<Control>& controls() const { return controls_; }

 private:
  std::vector<double> times_;
  std::vector<Control> controls_;
};

}  // namespace ascent_planner
