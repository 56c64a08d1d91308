/// @file rk4_integrator.h
/// @brief Classical fourth-order Runge-Kutta step (the paper's integrator, Sec. IV.A) with its
///        exact derivatives.
#pragma once

#include "ascent_planner/common/types.h"
#include "ascent_planner/dynamics/airship_dynamics.h"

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

}  // namespace ascent_planner
