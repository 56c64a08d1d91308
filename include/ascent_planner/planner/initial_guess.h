/// @file initial_guess.h
/// @brief Where a solve starts: a guidance law flown through the model for a cold start, or a
///        previous plan shifted to a new start for a replan.
#pragma once

#include "ascent_planner/dynamics/airship_dynamics.h"
#include "ascent_planner/dynamics/control_schedule.h"
#include "ascent_planner/dynamics/trajectory.h"
#include "ascent_planner/problem/scenario.h"

namespace ascent_planner {

/// Controls (times from 0) and the states they were flown on, which seed the shooting nodes.
struct InitialGuess {
  ControlSchedule controls;
  Trajectory flown;
  double final_time_s = 0.0;
  /// Whether the guidance law reached the station (else `flown` ends at its time limit).
  bool arrived = true;
};

/// The cold-start guess: a feedback guidance law flown through the model itself, the same law for
/// every request (no per-scenario tuning).
InitialGuess guidanceGuess(const AirshipDynamics& model, const Scenario& scenario);

}  // namespace ascent_planner
