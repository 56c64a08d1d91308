/// @file scenario.h
/// @brief One optimal-ascent problem (Eqs. 23-26): cost weights, wind, options, boundary
///        conditions and bounds.
#pragma once

#include <optional>
#include <string>

#include "ascent_planner/problem/constraint_bounds.h"

namespace ascent_planner {

struct Scenario {
  std::string name;
  std::string description;
  double xi = 1.0;                  ///< weight of t_f in Eq. 23
  double eta = 0.0;                 ///< weight of the control energy integral in Eq. 23
  std::string wind = "jet_stream";  ///< none | jet_stream | profile:<name>
  /// |gamma| <= gamma_max along the path: the thrust model's domain (MODEL-NOTES, on in cases 1-4).
  bool gamma_limit = true;
  /// T V <= propulsive_power_max_w along the path (MODEL-NOTES, off in cases 1-4).
  bool power_limit = false;
  /// A tabulated wind that stops below the target altitude is refused unless this is set; then
  /// its last value is held above the table.
  bool hold_wind_above_profile = false;
  /// Height of the launch site above sea level, m, when the request (or a command-line flag) sets
  /// it; empty: the sounding's station elevation or config site.elevation_m (resolveSiteElevation,
  /// io/config_loader.h). Planner altitudes h are above the site; the atmosphere, the ceiling and
  /// the wind lookup use h + the resolved elevation (AirshipDynamics::siteElevation()).
  std::optional<double> site_elevation_m;
  BoundaryConditions boundary;
  ConstraintBounds bounds;
};

}  // namespace ascent_planner
