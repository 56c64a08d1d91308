/// @file config_loader.h
/// @brief Reads config/via200.yaml into the parameter structs (the same file for CLI and node).
#pragma once

#include <map>
#include <string>
#include <vector>

#include "ascent_planner/dynamics/airship_dynamics.h"
#include "ascent_planner/environment/jet_stream_wind.h"
#include "ascent_planner/problem/constraint_bounds.h"
#include "ascent_planner/io/input_error.h"

namespace ascent_planner {

/// A tabulated wind profile as given in config or a file.
struct WindProfileData {
  std::string name;
  std::vector<double> altitude_m, east_mps, north_mps;
};

struct WindConfig {
  std::string default_model = "jet_stream";  ///< none | jet_stream | profile:<name>
  JetStreamParameters jet_stream;
  std::map<std::string, WindProfileData> profiles;
};

/// Everything in via200.yaml.
struct PlannerConfig {
  ModelParameters model;
  WindConfig wind;
  ConstraintBounds bounds;
  BoundaryConditions boundary;
};

/// Loads and validates a configuration file. Every key is required, unknown keys are rejected
/// (a typo must not silently fall back to a default), values must be finite and in range.
/// @throws InputError naming the key.
PlannerConfig loadConfig(const std::string& path);
/// The same from YAML text; `source` names it in messages.
PlannerConfig parseConfig(const std::string& yaml_text, const std::string& source = "<string>");

/// Builds a wind model by name: "none", "jet_stream", "profile:<name>" (or a bare profile name)
/// or "file:<path>" (a Wyoming sounding or a CSV profile, wind_profile_loader.h).
/// @throws InputError for an unknown name or a bad file.
WindModelPtr makeWind(const WindConfig& config, const std::string& name);

}  // namespace ascent_planner
