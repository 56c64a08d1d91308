/// @file trajectory_csv.h
/// @brief The trajectory CSV every command writes, and the control-schedule CSV `simulate` reads.
#pragma once

#include <iosfwd>
#include <stdexcept>
#include <string>

#include "ascent_planner/dynamics/airship_dynamics.h"
#include "ascent_planner/dynamics/rk4_integrator.h"
#include "ascent_planner/dynamics/trajectory.h"

namespace ascent_planner {

/// The public header of the trajectory CSV (one row per integration step).
extern const char* const kTrajectoryCsvHeader;

/// Thrown for an unreadable or malformed input file; the message names the file and line.
class InputFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Writes the trajectory with thrust and wind evaluated by `model` at each row.
void writeTrajectoryCsv(std::ostream& out, const AirshipDynamics& model, const Trajectory& traj);
/// @throws InputFileError if the file cannot be written.
void writeTrajectoryCsv(const std::string& path, const AirshipDynamics& model, const Trajectory& traj);

/// Reads `time_s,throttle,alpha_rad,bank_rad` (header required, columns in any order).
/// @throws InputFileError naming the line for a missing column, a non-numeric field, a short row
///         or times that do not increase.
ControlSchedule readControlScheduleCsv(const std::string& path);

}  // namespace ascent_planner
