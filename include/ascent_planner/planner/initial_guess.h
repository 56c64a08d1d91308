/// @file initial_guess.h
/// @brief Where a solve starts: a guidance law flown through the model for a cold start, or a
///        previous plan shifted to a new start for a replan.
#pragma once

#include <vector>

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

/// Other cold starts, for a request whose guidanceGuess drifts with a wind stronger than the
/// airship out of the airspace or never arrives: the same law after a leg flown first, low (level
/// at the start's altitude to a point upwind of the station by the climb's own drift, then the
/// climb) or at a cruise altitude above the station (where the airship gains most on the wind, to
/// a point upwind by the descent's drift, then the descent; after a low leg that keeps the climb
/// inside the airspace, if it leaves it). One per route that arrives within 12 h and scores better
/// than guidanceGuess (leaving the airspace counted as a miss of that distance), best first; none
/// when guidanceGuess arrives inside the airspace.
std::vector<InitialGuess> upwindGuesses(const AirshipDynamics& model, const Scenario& scenario);

}  // namespace ascent_planner
