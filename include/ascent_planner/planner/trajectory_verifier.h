/// @file trajectory_verifier.h
/// @brief Independent re-check of a plan: re-integrates the control schedule and tests Eqs. 25-26
///        at every step in physical units, evaluating the same constraint set as the
///        transcription. A solver's own status is never trusted alone.
#pragma once

#include <string>

#include "ascent_planner/dynamics/airship_dynamics.h"
#include "ascent_planner/dynamics/control_schedule.h"
#include "ascent_planner/dynamics/simulation.h"
#include "ascent_planner/dynamics/trajectory.h"
#include "ascent_planner/problem/scenario.h"

namespace ascent_planner {

/// The paper's tolerances (Sec. V: 0.1 m in position, 0.1 deg in angle) and the path tolerance.
struct VerificationTolerances {
  double position_m = 0.1;
  double angle_deg = 0.1;
  double path = 1e-6;  ///< m, m/s, rad; the power bound relative to its limit
};

struct VerificationReport {
  Trajectory trajectory;                   ///< the re-integrated trajectory
  double terminal_position_error_m = 0.0;  ///< horizontal distance to the target
  double terminal_altitude_error_m = 0.0;
  double terminal_gamma_error_deg = 0.0;
  double terminal_heading_error_deg = 0.0;  ///< modulo 360 deg
  double max_violation = 0.0;               ///< largest path or control-bound violation
  std::string worst_constraint;             ///< name of that constraint ("" when none is violated)
  double worst_time_s = 0.0;
  double max_north_m = 0.0, min_north_m = 0.0, max_east_m = 0.0, min_east_m = 0.0, max_altitude_m = 0.0;
  double max_climb_rate_mps = 0.0, max_descent_rate_mps = 0.0, max_speed_mps = 0.0, min_speed_mps = 0.0;
  double max_abs_gamma_deg = 0.0, max_power_w = 0.0;
  bool terminal_ok = false;
  bool path_ok = false;
  bool ok() const { return terminal_ok && path_ok; }
  std::string summary() const;  ///< one line: what failed, or "verified"
};

/// Re-integrates `schedule` from the scenario's initial state in `steps` RK4 steps and checks the
/// terminal conditions (Eq. 25) and every path constraint (Eq. 26, plus the scenario's options)
/// at every step, and the control bounds at every schedule row.
VerificationReport verifyPlan(const AirshipDynamics& model, const Scenario& scenario, const ControlSchedule& schedule,
                              int steps, const VerificationTolerances& tol = VerificationTolerances());

}  // namespace ascent_planner
