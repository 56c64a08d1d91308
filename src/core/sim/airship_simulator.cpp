#include "ascent_planner/sim/airship_simulator.h"

#include <cmath>
#include <stdexcept>

#include "ascent_planner/dynamics/rk4_integrator.h"

namespace ascent_planner {

AirshipSimulator::AirshipSimulator(std::shared_ptr<const AirshipDynamics> truth, const ConstraintBounds& bounds,
                                   const State& x0, double step_s, double t0_s)
    : truth_(std::move(truth)), bounds_(bounds), step_s_(step_s), t_(t0_s), x_(x0) {
  if (!truth_) throw std::invalid_argument("AirshipSimulator: no model");
  if (!(std::isfinite(step_s_) && step_s_ > 0.0)) throw std::invalid_argument("simulator step must be positive");
  if (!x_.allFinite() || !std::isfinite(t_)) throw std::invalid_argument("simulator initial state must be finite");
}

SaturationFlags AirshipSimulator::advance(const Control& command, double duration_s) {
  if (!(std::isfinite(duration_s) && duration_s > 0.0))
    throw std::invalid_argument("simulator: duration must be positive");
  SaturationFlags flags;
  u_ = saturate(command, bounds_, &flags);
  const int n = static_cast<int>(std::ceil(duration_s / step_s_ - 1e-9));
  const double dt = duration_s / n;
  const double t_start = t_;
  for (int i = 0; i < n; ++i) {
    history_.time_s.push_back(t_);
    history_.states.push_back(x_);
    history_.controls.push_back(u_);
    x_ = rk4Step(*truth_, x_, u_, u_, u_, dt);
    t_ = t_start + (i + 1) * dt;
  }
  return flags;
}

Trajectory AirshipSimulator::flown() const {
  Trajectory t = history_;
  t.time_s.push_back(t_);
  t.states.push_back(x_);
  t.controls.push_back(u_);
  return t;
}

}  // namespace ascent_planner
