// Shared fixtures of the unit tests.
#pragma once

#include <random>
#include <string>

#include "ascent_planner/dynamics/airship_dynamics.h"
#include "ascent_planner/io/config_loader.h"
#include "ascent_planner/io/planner_defaults.h"
#include "ascent_planner/io/scenario_loader.h"

namespace ascent_planner {
namespace test {

inline std::string configPath(const std::string& file = "via200.yaml") {
  return std::string(ASCENT_TEST_CONFIG_DIR) + "/" + file;
}

inline const PlannerConfig& defaultConfig() {
  static const PlannerConfig c = loadConfig(configPath());
  return c;
}

/// The planner defaults of config/planner.yaml (their one source).
inline PlanOptions planOptions() {
  static const PlanOptions o = loadPlannerDefaults(configPath("planner.yaml"));
  return o;
}

inline const ScenarioSet& scenarios() {
  static const ScenarioSet s = loadScenarios(configPath("scenarios.yaml"), defaultConfig());
  return s;
}

/// The model of a scenario (its wind, atmosphere and site).
inline AirshipDynamics modelFor(const Scenario& s) {
  return AirshipDynamics(defaultConfig().model, makeEnvironment(defaultConfig(), s));
}

/// A random state inside the flight envelope and a random admissible control.
inline void randomStateControl(std::mt19937& rng, State& x, Control& u) {
  std::uniform_real_distribution<double> U(0.0, 1.0);
  x << 4.0 + 22.0 * U(rng), deg2rad(-12.0 + 24.0 * U(rng)), deg2rad(360.0 * U(rng)), -50e3 + 1e5 * U(rng),
      -50e3 + 1e5 * U(rng), 100.0 + 24800.0 * U(rng);
  u << U(rng), deg2rad(-16.0 + 32.0 * U(rng)), deg2rad(-5.0 + 10.0 * U(rng));
}

}  // namespace test
}  // namespace ascent_planner
