/// @file flight_outcome.h
/// @brief How a flown ascent ended: distances to the station (Eq. 25) and the largest excursion
///        outside the airspace box of Eq. 26.
#pragma once

#include "ascent_planner/dynamics/trajectory.h"
#include "ascent_planner/problem/constraint_bounds.h"

namespace ascent_planner {

struct FlightOutcome {
  double final_time_s = 0.0;              ///< last sample's time
  double final_position_error_m = 0.0;    ///< horizontal distance of the last state to the target
  double final_altitude_error_m = 0.0;    ///< |h - h_target| at the last state
  double final_heading_error_deg = 0.0;   ///< |psi - psi_target| wrapped to [0, 180] deg
  double max_airspace_excursion_m = 0.0;  ///< 0 when every sample is inside the box
};

/// Distance outside the box 0 <= h <= 24 km, north and east bounds (0 inside), m.
double airspaceExcursion(const State& x, const ConstraintBounds& bounds);

/// @throws std::invalid_argument for an empty trajectory.
FlightOutcome flightOutcome(const Trajectory& flown, const BoundaryConditions& target, const ConstraintBounds& bounds);

}  // namespace ascent_planner
