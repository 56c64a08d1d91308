/// @file airship_simulator.h
/// @brief The "truth" airship: the core model in the simulator's own wind, integrated by RK4 with
///        a fixed step under a held, saturated command; records every step.
#pragma once

#include <memory>

#include "ascent_planner/control/control_limits.h"
#include "ascent_planner/dynamics/airship_dynamics.h"
#include "ascent_planner/dynamics/trajectory.h"
#include "ascent_planner/problem/constraint_bounds.h"

namespace ascent_planner {

class AirshipSimulator {
 public:
  /// @param truth the model in the simulated wind; @param step_s the RK4 step, s.
  /// @throws std::invalid_argument for a null model, a step that is not positive or a state that
  ///         is not finite.
  AirshipSimulator(std::shared_ptr<const AirshipDynamics> truth, const ConstraintBounds& bounds, const State& x0,
                   double step_s, double t0_s = 0.0);

  /// Flies `command`, saturated to the control bounds and held, for duration_s (RK4 steps of at
  /// most step_s). Returns what the saturation clipped. @throws std::invalid_argument for a
  /// command that is not finite or a duration that is not positive.
  SaturationFlags advance(const Control& command, double duration_s);

  double time() const { return t_; }
  const State& state() const { return x_; }
  /// The last command applied (after saturation); zero before the first.
  const Control& appliedCommand() const { return u_; }
  /// Every RK4 step so far, each with the command applied from it, and the current state last
  /// (with the last command).
  Trajectory flown() const;
  const AirshipDynamics& model() const { return *truth_; }

 private:
  std::shared_ptr<const AirshipDynamics> truth_;
  ConstraintBounds bounds_;
  double step_s_, t_;
  State x_;
  Control u_ = Control::Zero();
  Trajectory history_;
};

}  // namespace ascent_planner
