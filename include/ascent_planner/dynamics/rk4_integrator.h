/// @file rk4_integrator.h
/// @brief Classical fourth-order Runge-Kutta step (the paper's integrator, Sec. IV.A) with its
///        exact derivatives, and the propagation of a control schedule.
#pragma once

#include <vector>

#include "ascent_planner/common/types.h"
#include "ascent_planner/dynamics/airship_dynamics.h"
#include "ascent_planner/dynamics/trajectory.h"

namespace ascent_planner {

/// Derivatives of one RK4 step x+ = Phi(x, u_a, u_m, u_b, dt), u_a, u_m, u_b being the controls at
/// the start, middle and end of the step.
struct Rk4StepJacobian {
  StateMatrix dx;          ///< dPhi/dx
  ControlMatrix du_start;  ///< dPhi/du_a
  ControlMatrix du_mid;    ///< dPhi/du_m
  ControlMatrix du_end;    ///< dPhi/du_b
  State ddt;               ///< dPhi/d(dt)
};

/// One RK4 step: k1 = f(x, u_a), k2 = f(x + dt/2 k1, u_m), k3 = f(x + dt/2 k2, u_m),
/// k4 = f(x + dt k3, u_b), x+ = x + dt/6 (k1 + 2 k2 + 2 k3 + k4). With jac != nullptr, also the
/// exact derivatives of x+ (chain rule through the four stages).
State rk4Step(const AirshipDynamics& model, const State& x, const Control& u_start, const Control& u_mid,
              const Control& u_end, double dt, Rk4StepJacobian* jac = nullptr);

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

/// Integrates x0 under the schedule from its start to its end in `steps` equal RK4 steps and
/// returns every step (steps + 1 samples).
Trajectory simulate(const AirshipDynamics& model, const State& x0, const ControlSchedule& schedule, int steps);

}  // namespace ascent_planner
