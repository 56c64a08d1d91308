/// @file scenario_loader.h
/// @brief Reads config/scenarios.yaml on top of the model configuration.
#pragma once

#include <map>
#include <string>

#include "ascent_planner/io/config_loader.h"
#include "ascent_planner/problem/scenario.h"

namespace ascent_planner {

struct ScenarioSet {
  std::string default_name;
  std::map<std::string, Scenario> scenarios;
  /// @throws InputError listing the known names.
  const Scenario& get(const std::string& name) const;
};

/// @throws InputError naming the file and key.
ScenarioSet loadScenarios(const std::string& path, const PlannerConfig& base);
ScenarioSet parseScenarios(const std::string& yaml_text, const PlannerConfig& base,
                           const std::string& source = "<string>");

/// Checks a scenario before planning and wraps its headings into [0, 2 pi): weights finite and >= 0
/// (not both 0); every angle finite, headings within +-kMaxInputAngleRad, flight path angles within
/// +-90 deg (and the gamma limit when it is on); the wind known and, for a profile that stops below
/// the target, hold_wind set; the site plausible; target and initial state inside the bounds, the
/// altitudes in [constraints.altitude_min_m, constraints.altitude_max_m - site elevation] (the
/// ceiling is above sea level, the planner's altitudes above the site).
/// @throws std::invalid_argument naming the field.
void validateScenario(Scenario& s, const PlannerConfig& config);

/// The horizontal box of Eq. 26 (north and east bounds) moved margin_m inward on every side: a
/// plan that keeps clear of the bounds (PlanAscent's airspace_margin, e.g. for a wind stronger
/// than the forecast). @throws std::invalid_argument naming airspace_margin when the margin is not
/// finite and >= 0, or leaves the initial state or the station outside.
void tightenAirspace(Scenario& s, double margin_m);

/// The environment the scenario flies in: makeEnvironment(config, s.wind, s.site_elevation_m).
/// @throws InputError for an unknown wind or a bad file, std::invalid_argument for a bad site.
FlightEnvironment makeEnvironment(const PlannerConfig& config, const Scenario& s);

}  // namespace ascent_planner
