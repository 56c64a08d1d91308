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

}  // namespace ascent_planner
