#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "ascent_planner/dynamics/rk4_integrator.h"

namespace ascent_planner {

State rk4Step(const AirshipDynamics& model, const State& x, const Control& ua, const Control& um, const Control& ub,
              double dt, Rk4StepJacobian* jac) {
  if (!jac) {
    const State k1 = model.rates(x, ua);
    const State k2 = model.rates(x + 0.5 * dt * k1, um);
    const State k3 = model.rates(x + 0.5 * dt * k2, um);
    const State k4 = model.rates(x + dt * k3, ub);
    return x + dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  const StateMatrix I = StateMatrix::Identity();
  StateMatrix A;
  ControlMatrix B;
  // Stage 1
  const State k1 = model.rates(x, ua, A, B);
  const StateMatrix K1x = A;
  const ControlMatrix K1a = B;
  // Stage 2: argument x + dt/2 k1
  const State k2 = model.rates(x + 0.5 * dt * k1, um, A, B);
  const StateMatrix K2x = A * (I + 0.5 * dt * K1x);
  const ControlMatrix K2a = A * (0.5 * dt * K1a);
  const ControlMatrix K2m = B;
  const State K2t = A * (0.5 * k1);
  // Stage 3: argument x + dt/2 k2
  const State k3 = model.rates(x + 0.5 * dt * k2, um, A, B);
  const StateMatrix K3x = A * (I + 0.5 * dt * K2x);
  const ControlMatrix K3a = A * (0.5 * dt * K2a);
  const ControlMatrix K3m = A * (0.5 * dt * K2m) + B;
  const State K3t = A * (0.5 * k2 + 0.5 * dt * K2t);
  // Stage 4: argument x + dt k3
  const State k4 = model.rates(x + dt * k3, ub, A, B);
  const StateMatrix K4x = A * (I + dt * K3x);
  const ControlMatrix K4a = A * (dt * K3a);
  const ControlMatrix K4m = A * (dt * K3m);
  const ControlMatrix K4b = B;
  const State K4t = A * (k3 + dt * K3t);

  const double c = dt / 6.0;
  jac->dx = I + c * (K1x + 2.0 * K2x + 2.0 * K3x + K4x);
  jac->du_start = c * (K1a + 2.0 * K2a + 2.0 * K3a + K4a);
  jac->du_mid = c * (2.0 * K2m + 2.0 * K3m + K4m);
  jac->du_end = c * K4b;
  jac->ddt = (k1 + 2.0 * k2 + 2.0 * k3 + k4) / 6.0 + c * (2.0 * K2t + 2.0 * K3t + K4t);
  return x + c * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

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

Trajectory simulate(const AirshipDynamics& model, const State& x0, const ControlSchedule& schedule, int steps) {
  if (steps < 1) throw std::invalid_argument("simulate: steps must be at least 1");
  Trajectory traj;
  const double t0 = schedule.startTime(), dt = (schedule.endTime() - t0) / steps;
  traj.time_s.reserve(steps + 1);
  traj.states.reserve(steps + 1);
  traj.controls.reserve(steps + 1);
  State x = x0;
  for (int k = 0; k <= steps; ++k) {
    const double t = t0 + k * dt;
    traj.time_s.push_back(t);
    traj.states.push_back(x);
    traj.controls.push_back(schedule.at(t));
    if (k == steps) break;
    x = rk4Step(model, x, schedule.at(t), schedule.at(t + 0.5 * dt), schedule.at(t + dt), dt);
  }
  return traj;
}

}  // namespace ascent_planner
