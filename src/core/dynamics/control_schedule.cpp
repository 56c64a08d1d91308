#include "ascent_planner/dynamics/control_schedule.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace ascent_planner {

ControlSchedule::ControlSchedule(std::vector<double> times_s, std::vector<Control> controls)
    : times_(std::move(times_s)), controls_(std::move(controls)) {
  if (times_.empty()) throw std::invalid_argument("control schedule: no rows");
  if (times_.size() != controls_.size())
    throw std::invalid_argument("control schedule: times and controls differ in size");
  for (std::size_t i = 0; i < times_.size(); ++i) {
    if (!std::isfinite(times_[i]) || !controls_[i].allFinite())
      throw std::invalid_argument("control schedule: row " + std::to_string(i + 1) + " has a value that is not finite");
    if (i > 0 && !(times_[i] > times_[i - 1]))
      throw std::invalid_argument("control schedule: time must strictly increase (row " + std::to_string(i + 1) + ")");
  }
}

Control ControlSchedule::at(double t) const {
  if (t <= times_.front()) return controls_.front();
  if (t >= times_.back()) return controls_.back();
  const auto it = std::upper_bound(times_.begin(), times_.end(), t);
  const std::size_t k = static_cast<std::size_t>(std::distance(times_.begin(), it)) - 1;
  const double s = (t - times_[k]) / (times_[k + 1] - times_[k]);
  return (1.0 - s) * controls_[k] + s * controls_[k + 1];
}

}  // namespace ascent_planner
