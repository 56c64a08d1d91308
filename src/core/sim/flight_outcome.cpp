#include "ascent_planner/sim/flight_outcome.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ascent_planner {

double airspaceExcursion(const State& x, const ConstraintBounds& b) {
  return std::max({0.0, b.altitude_min_m - x(kAltitude), x(kAltitude) - b.altitude_max_m, b.north_min_m - x(kNorth),
                   x(kNorth) - b.north_max_m, b.east_min_m - x(kEast), x(kEast) - b.east_max_m});
}

FlightOutcome flightOutcome(const Trajectory& flown, const BoundaryConditions& target, const ConstraintBounds& b) {
  if (flown.empty()) throw std::invalid_argument("flightOutcome: no samples");
  FlightOutcome s;
  const State& x = flown.states.back();
  s.final_time_s = flown.time_s.back();
  s.final_position_error_m = std::hypot(x(kNorth) - target.target_north_m, x(kEast) - target.target_east_m);
  s.final_altitude_error_m = std::abs(x(kAltitude) - target.target_altitude_m);
  s.final_heading_error_deg = std::abs(rad2deg(wrapToPi(x(kHeading) - target.target_heading_rad)));
  for (const State& xi : flown.states)
    s.max_airspace_excursion_m = std::max(s.max_airspace_excursion_m, airspaceExcursion(xi, b));
  return s;
}

}  // namespace ascent_planner
