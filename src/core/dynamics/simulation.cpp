#include "ascent_planner/dynamics/simulation.h"

#include <stdexcept>

#include "ascent_planner/dynamics/rk4_integrator.h"

namespace ascent_planner {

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
