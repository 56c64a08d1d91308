#include "ascent_planner/io/scenario_loader.h"

#include <cmath>
#include <stdexcept>

#include "ascent_planner/environment/tabulated_wind.h"
#include "yaml_reader.h"

namespace ascent_planner {

using detail::YamlMap;

const Scenario& ScenarioSet::get(const std::string& name) const {
  const auto it = scenarios.find(name);
  if (it != scenarios.end()) return it->second;
  std::string known;
  for (const auto& kv : scenarios) known += (known.empty() ? "" : ", ") + kv.first;
  throw InputError("unknown scenario '" + name + "' (known: " + known + ")");
}

namespace {

Scenario readScenario(const YamlMap& m, const std::string& name, const PlannerConfig& base) {
  m.only({"description", "xi", "eta", "wind", "gamma_limit", "power_limit", "target", "initial_state", "constraints"});
  Scenario s;
  s.name = name;
  s.description = m.has("description") ? m.text("description") : "";
  s.xi = m.nonNegative("xi");
  s.eta = m.nonNegative("eta");
  s.wind = m.text("wind");
  s.gamma_limit = m.boolean("gamma_limit");
  s.power_limit = m.boolean("power_limit");
  s.boundary = base.boundary;
  s.bounds = base.bounds;
  if (m.has("target")) {
    const YamlMap t = m.map("target");
    t.only({"altitude_m", "north_m", "east_m", "heading_deg", "gamma_deg"});
    if (t.has("altitude_m")) s.boundary.target_altitude_m = t.number("altitude_m");
    if (t.has("north_m")) s.boundary.target_north_m = t.number("north_m");
    if (t.has("east_m")) s.boundary.target_east_m = t.number("east_m");
    if (t.has("heading_deg")) s.boundary.target_heading_rad = deg2rad(t.number("heading_deg"));
    if (t.has("gamma_deg")) s.boundary.target_gamma_rad = deg2rad(t.number("gamma_deg"));
  }
  if (m.has("initial_state")) {
    const YamlMap t = m.map("initial_state");
    t.only({"speed_mps", "gamma_deg", "heading_deg", "north_m", "east_m", "altitude_m"});
    State& x = s.boundary.initial;
    if (t.has("speed_mps")) x(kSpeed) = t.positive("speed_mps");
    if (t.has("gamma_deg")) x(kGamma) = deg2rad(t.number("gamma_deg"));
    if (t.has("heading_deg")) x(kHeading) = deg2rad(t.number("heading_deg"));
    if (t.has("north_m")) x(kNorth) = t.number("north_m");
    if (t.has("east_m")) x(kEast) = t.number("east_m");
    if (t.has("altitude_m")) x(kAltitude) = t.number("altitude_m");
  }
  if (m.has("constraints")) {
    const YamlMap c = m.map("constraints");
    c.only({"altitude_min_m", "altitude_max_m", "speed_max_mps", "climb_rate_max_mps", "north_min_m", "north_max_m",
            "east_min_m", "east_max_m", "gamma_max_deg", "propulsive_power_max_w"});
    ConstraintBounds& b = s.bounds;
    if (c.has("altitude_min_m")) b.altitude_min_m = c.number("altitude_min_m");
    if (c.has("altitude_max_m")) b.altitude_max_m = c.number("altitude_max_m");
    if (c.has("speed_max_mps")) b.speed_max_mps = c.positive("speed_max_mps");
    if (c.has("climb_rate_max_mps")) b.climb_rate_max_mps = c.positive("climb_rate_max_mps");
    if (c.has("north_min_m")) b.north_min_m = c.number("north_min_m");
    if (c.has("north_max_m")) b.north_max_m = c.number("north_max_m");
    if (c.has("east_min_m")) b.east_min_m = c.number("east_min_m");
    if (c.has("east_max_m")) b.east_max_m = c.number("east_max_m");
    if (c.has("gamma_max_deg")) b.gamma_max_rad = deg2rad(c.positive("gamma_max_deg"));
    if (c.has("propulsive_power_max_w")) b.propulsive_power_max_w = c.positive("propulsive_power_max_w");
  }
  try {
    validateScenario(s, base.wind);
  } catch (const std::exception& e) {
    m.fail(e.what());
  }
  return s;
}

}  // namespace

ScenarioSet parseScenarioNode(const YAML::Node& root, const PlannerConfig& base, const std::string& source) {
  const YamlMap top(root, "", source);
  top.only({"default", "scenarios"});
  ScenarioSet set;
  const YamlMap list = top.map("scenarios");
  for (const auto& kv : list.node()) {
    const std::string name = kv.first.as<std::string>();
    set.scenarios[name] = readScenario(list.map(name), name, base);
  }
  if (set.scenarios.empty()) list.fail("no scenario defined");
  set.default_name = top.text("default");
  if (!set.scenarios.count(set.default_name)) top.fail("names no scenario: '" + set.default_name + "'", "default");
  return set;
}

ScenarioSet loadScenarios(const std::string& path, const PlannerConfig& base) {
  return parseScenarioNode(detail::loadYamlFile(path), base, path);
}

ScenarioSet parseScenarios(const std::string& yaml_text, const PlannerConfig& base, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw InputError(source + ": YAML syntax error: " + e.what());
  }
  return parseScenarioNode(root, base, source);
}

void validateScenario(const Scenario& s, const WindConfig& winds) {
  auto fail = [](const std::string& what) { throw std::invalid_argument(what); };
  if (!std::isfinite(s.xi) || s.xi < 0.0) fail("xi must be finite and >= 0");
  if (!std::isfinite(s.eta) || s.eta < 0.0) fail("eta must be finite and >= 0");
  if (s.xi == 0.0 && s.eta == 0.0) fail("xi and eta cannot both be 0 (the cost would be zero)");
  WindModelPtr wind;
  try {
    wind = makeWind(winds, s.wind);
  } catch (const std::exception& e) {
    fail(std::string("wind: ") + e.what());
  }
  if (const auto* table = dynamic_cast<const TabulatedWind*>(wind.get()))
    if (table->maxAltitude() < s.boundary.target_altitude_m && !s.hold_wind_above_profile)
      fail("wind: profile " + s.wind + " ends at " + std::to_string(table->maxAltitude()) +
           " m, below the target altitude; allow holding its last value (hold_wind) or use a longer profile");
  const ConstraintBounds& b = s.bounds;
  const BoundaryConditions& bc = s.boundary;
  if (!std::isfinite(bc.target_altitude_m) || bc.target_altitude_m < b.altitude_min_m ||
      bc.target_altitude_m > b.altitude_max_m)
    fail("target.altitude_m " + std::to_string(bc.target_altitude_m) + " is outside [" +
         std::to_string(b.altitude_min_m) + ", " + std::to_string(b.altitude_max_m) +
         "] m (the ceiling is constraints.altitude_max_m)");
  if (!std::isfinite(bc.target_north_m) || bc.target_north_m < b.north_min_m || bc.target_north_m > b.north_max_m)
    fail("target.north_m is outside the airspace");
  if (!std::isfinite(bc.target_east_m) || bc.target_east_m < b.east_min_m || bc.target_east_m > b.east_max_m)
    fail("target.east_m is outside the airspace");
  if (!std::isfinite(bc.target_heading_rad)) fail("target.heading_deg must be finite");
  if (!std::isfinite(bc.target_gamma_rad) || (s.gamma_limit && std::abs(bc.target_gamma_rad) > b.gamma_max_rad))
    fail("target.gamma_deg is outside the flight-path-angle limit");
  const State& x = bc.initial;
  if (!x.allFinite()) fail("initial_state has a value that is not finite");
  if (x(kSpeed) <= b.speed_min_mps || x(kSpeed) > b.speed_max_mps)
    fail("initial_state.speed_mps is outside (speed_min, speed_max]");
  if (x(kAltitude) < b.altitude_min_m || x(kAltitude) > b.altitude_max_m)
    fail("initial_state.altitude_m is outside the altitude bounds");
  if (x(kNorth) < b.north_min_m || x(kNorth) > b.north_max_m) fail("initial_state.north_m is outside the airspace");
  if (x(kEast) < b.east_min_m || x(kEast) > b.east_max_m) fail("initial_state.east_m is outside the airspace");
  if (std::abs(x(kSpeed) * std::sin(x(kGamma))) > b.climb_rate_max_mps)
    fail("initial_state climb rate exceeds climb_rate_max_mps");
  if (s.gamma_limit && std::abs(x(kGamma)) > b.gamma_max_rad + 1e-12)
    fail("initial_state.gamma_deg is outside the flight-path-angle limit");
}

}  // namespace ascent_planner
