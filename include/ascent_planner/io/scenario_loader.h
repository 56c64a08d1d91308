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

/// Checks a scenario before planning: weights finite and >= 0 (not both 0), target inside the
/// bounds, initial state inside the bounds, wind known. @throws std::invalid_argument naming the field.
void validateScenario(const Scenario& s, const WindConfig& winds);

}  // namespace ascent_planner
