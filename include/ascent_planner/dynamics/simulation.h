/// @file simulation.h
/// @brief Propagation of a control schedule through the flight model with fixed RK4 steps.
#pragma once

#include "ascent_planner/dynamics/airship_dynamics.h"
#include "ascent_planner/dynamics/control_schedule.h"
#include "ascent_planner/dynamics/trajectory.h"

namespace ascent_planner {

/// Integrates x0 under the schedule from its start to its end in `steps` equal RK4 steps and
/// returns every step (steps + 1 samples).
Trajectory simulate(const AirshipDynamics& model, const State& x0, const ControlSchedule& schedule, int steps);

}  // namespace ascent_planner
