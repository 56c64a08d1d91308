/// @file config_loader.h
/// @brief Reads config/via200.yaml into the parameter structs (the same file for CLI and node).
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "ascent_planner/dynamics/airship_dynamics.h"
#include "ascent_planner/environment/flight_environment.h"
#include "ascent_planner/environment/jet_stream_wind.h"
#include "ascent_planner/io/input_error.h"
#include "ascent_planner/problem/constraint_bounds.h"

namespace ascent_planner {

/// A tabulated wind profile as given in config, a file or a message (altitudes above the launch
/// site, except a sounding's, which are above sea level).
struct WindProfileData {
  std::string name;
  std::vector<double> altitude_m, east_mps, north_mps;
};

struct WindConfig {
  std::string default_model = "jet_stream";  ///< none | jet_stream | profile:<name>
  JetStreamParameters jet_stream;
  std::map<std::string, WindProfileData> profiles;
  /// wind.smoothing_scale_m: the vertical scale every tabulated profile (file, config, topic) is
  /// smoothed over before planning, m: the knot spacing of its least-squares spline
  /// (TabulatedWind); 0 plans in the raw profile. The value in config/via200.yaml is the default,
  /// chosen by measurement (docs/WINDS.md).
  double smoothing_scale_m = 0.0;
};

/// site: the launch site.
struct SiteConfig {
  /// site.elevation_m, m above sea level: used when neither the request nor a sounding gives one.
  double elevation_m = 0.0;
};

/// Everything in via200.yaml.
struct PlannerConfig {
  ModelParameters model;
  WindConfig wind;
  SiteConfig site;
  ConstraintBounds bounds;
  BoundaryConditions boundary;
};

/// Loads and validates a configuration file. Every key is required, unknown keys are rejected
/// (a typo must not silently fall back to a default), values must be finite and in range.
/// @throws InputError naming the key.
PlannerConfig loadConfig(const std::string& path);
/// The same from YAML text; `source` names it in messages.
PlannerConfig parseConfig(const std::string& yaml_text, const std::string& source = "<string>");

/// Builds a wind model over altitude above sea level by name: "none", "jet_stream",
/// "profile:<name>" (or a bare profile name) or "file:<path>" (a Wyoming sounding or a CSV profile,
/// wind_profile_loader.h). Profiles given above the launch site (config, CSV, topic) are raised by
/// site_elevation_m; a sounding's heights are above sea level already. Tabulated profiles are
/// smoothed over config.smoothing_scale_m.
/// @throws InputError for an unknown name or a bad file.
WindModelPtr makeWind(const WindConfig& config, const std::string& name, double site_elevation_m = 0.0);

/// The launch site's elevation above sea level, m: `requested` when set (a request field, a
/// command-line flag), else the sounding's station elevation when the wind is a sounding, else
/// config.site.elevation_m. The one place this rule is written.
/// @throws std::invalid_argument for a requested elevation outside [-500, 6000] m or not finite.
double resolveSiteElevation(std::optional<double> requested_m, std::optional<double> station_elevation_m,
                            const PlannerConfig& config);

/// The environment of a plan: the wind by name (as makeWind), the atmosphere (a sounding's or a CSV
/// profile's pressure and temperature when it has them, SoundingAtmosphere, else the ISA of
/// config.model.atmosphere) and the site (resolveSiteElevation).
/// @throws InputError for an unknown wind or a bad file, std::invalid_argument for a bad site.
FlightEnvironment makeEnvironment(const PlannerConfig& config, const std::string& wind_name,
                                  std::optional<double> site_elevation_m = std::nullopt);

}  // namespace ascent_planner
