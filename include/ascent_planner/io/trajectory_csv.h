/// @file trajectory_csv.h
/// @brief The trajectory CSV every command writes, and the control-schedule CSV `simulate` reads.
#pragma once

#include <iosfwd>
#include <string>

#include "ascent_planner/dynamics/airship_dynamics.h"
#include "ascent_planner/dynamics/control_schedule.h"
#include "ascent_planner/dynamics/simulation.h"
#include "ascent_planner/dynamics/trajectory.h"
#include "ascent_planner/io/input_error.h"

namespace ascent_planner {

/// The public header of the trajectory CSV (one row per integration step).
extern const char* const kTrajectoryCsvHeader;

/// Writes the trajectory with thrust and wind evaluated by `model` at each row.
void writeTrajectoryCsv(std::ostream& out, const AirshipDynamics& model, const Trajectory& traj);
/// @throws InputError if the file cannot be written.
void writeTrajectoryCsv(const std::string& path, const AirshipDynamics& model, const Trajectory& traj);

/// Reads `time_s,throttle,alpha_rad,bank_rad` (header required, columns in any order).
/// @throws InputError naming the line for a missing column, a non-numeric field, a short row
///         or times that do not increase.
ControlSchedule readControlScheduleCsv(const std::string& path);

}  // namespace ascent_planner
