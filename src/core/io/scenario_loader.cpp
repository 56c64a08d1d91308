#include "ascent_planner/io/scenario_loader.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "ascent_planner/environment/tabulated_wind.h"
#include "ascent_planner/math/angles.h"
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
    validateScenario(s, base);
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

FlightEnvironment makeEnvironment(const PlannerConfig& config, const Scenario& s) {
  return makeEnvironment(config, s.wind, s.site_elevation_m);
}

void tightenAirspace(Scenario& s, double margin) {
  if (!std::isfinite(margin) || margin < 0.0) throw std::invalid_argument("airspace_margin must be finite and >= 0");
  ConstraintBounds& b = s.bounds;
  b.north_min_m += margin;
  b.north_max_m -= margin;
  b.east_min_m += margin;
  b.east_max_m -= margin;
  const BoundaryConditions& bc = s.boundary;
  const auto inside = [&b](double north, double east) {
    return north >= b.north_min_m && north <= b.north_max_m && east >= b.east_min_m && east <= b.east_max_m;
  };
  if (!inside(bc.initial(kNorth), bc.initial(kEast)) || !inside(bc.target_north_m, bc.target_east_m))
    throw std::invalid_argument("airspace_margin: " + std::to_string(margin) +
                                " m leaves the initial state or the station outside the airspace");
}

void validateScenario(Scenario& s, const PlannerConfig& config) {
  auto fail = [](const std::string& what) { throw std::invalid_argument(what); };
  auto num = [](double v) {
    std::ostringstream o;
    o << v;
    return o.str();
  };
  if (!std::isfinite(s.xi) || s.xi < 0.0) fail("xi must be finite and >= 0");
  if (!std::isfinite(s.eta) || s.eta < 0.0) fail("eta must be finite and >= 0");
  if (s.xi == 0.0 && s.eta == 0.0) fail("xi and eta cannot both be 0 (the cost would be zero)");
  const ConstraintBounds& b = s.bounds;
  BoundaryConditions& bc = s.boundary;
  State& x = bc.initial;
  // Angles first: a non-finite or absurd angle must not reach the arithmetic below or the solver.
  auto heading = [&](double& a, const char* field) {
    if (!std::isfinite(a) || std::abs(a) > kMaxInputAngleRad)
      fail(std::string(field) + " = " + num(a) +
           " rad is not a plausible heading (finite, |heading| <= " + num(kMaxInputAngleRad) + " rad)");
    a = wrapToTwoPi(a);
  };
  heading(bc.target_heading_rad, "target.heading");
  heading(x(kHeading), "initial_state.heading");
  auto gamma = [&](double a, const char* field) {
    if (!std::isfinite(a) || std::abs(a) >= kPi / 2.0)
      fail(std::string(field) + " = " + num(a) + " rad must be finite and within +-90 deg");
    if (s.gamma_limit && std::abs(a) > b.gamma_max_rad + 1e-12)
      fail(std::string(field) + " = " + num(rad2deg(a)) + " deg is outside the flight-path-angle limit +-" +
           num(rad2deg(b.gamma_max_rad)) + " deg");
  };
  gamma(bc.target_gamma_rad, "target.gamma");
  gamma(x(kGamma), "initial_state.gamma");
  if (!x.allFinite()) fail("initial_state has a value that is not finite");

  FlightEnvironment env;
  try {
    env = makeEnvironment(config, s);
  } catch (const InputError& e) {
    fail(std::string("wind: ") + e.what());
  } catch (const std::invalid_argument& e) {
    fail(e.what());
  }
  const double site = env.site_elevation_m;
  if (const auto* table = dynamic_cast<const TabulatedWind*>(env.wind.get()))
    if (table->maxAltitude() < bc.target_altitude_m + site && !s.hold_wind_above_profile)
      fail("wind: profile " + s.wind + " ends at " + num(table->maxAltitude()) +
           " m above sea level, below the target (" + num(bc.target_altitude_m + site) +
           " m); allow holding its last value (hold_wind) or use a longer profile");
  // The ceiling is above sea level; the planner's altitudes are above the site.
  const double ceiling = b.altitude_max_m - site;
  const std::string range = "[" + num(b.altitude_min_m) + ", " + num(ceiling) +
                            "] m above the site (the ceiling constraints.altitude_max_m = " + num(b.altitude_max_m) +
                            " m above sea level, less the site elevation " + num(site) + " m)";
  if (!std::isfinite(bc.target_altitude_m) || bc.target_altitude_m < b.altitude_min_m || bc.target_altitude_m > ceiling)
    fail("target.altitude_m = " + num(bc.target_altitude_m) + " is outside " + range);
  if (!std::isfinite(bc.target_north_m) || bc.target_north_m < b.north_min_m || bc.target_north_m > b.north_max_m)
    fail("target.north_m is outside the airspace");
  if (!std::isfinite(bc.target_east_m) || bc.target_east_m < b.east_min_m || bc.target_east_m > b.east_max_m)
    fail("target.east_m is outside the airspace");
  if (x(kSpeed) <= b.speed_min_mps || x(kSpeed) > b.speed_max_mps)
    fail("initial_state.speed_mps is outside (speed_min, speed_max]");
  if (x(kAltitude) < b.altitude_min_m || x(kAltitude) > ceiling)
    fail("initial_state.altitude_m = " + num(x(kAltitude)) + " is outside " + range);
  if (x(kNorth) < b.north_min_m || x(kNorth) > b.north_max_m) fail("initial_state.north_m is outside the airspace");
  if (x(kEast) < b.east_min_m || x(kEast) > b.east_max_m) fail("initial_state.east_m is outside the airspace");
  if (std::abs(x(kSpeed) * std::sin(x(kGamma))) > b.climb_rate_max_mps)
    fail("initial_state climb rate exceeds climb_rate_max_mps");
}

}  // namespace ascent_planner
