#include "ascent_planner/io/config_loader.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <sstream>

#include "ascent_planner/environment/sounding_atmosphere.h"
#include "ascent_planner/environment/tabulated_wind.h"
#include "ascent_planner/io/wind_profile_loader.h"
#include "yaml_reader.h"

namespace ascent_planner {

namespace {

using detail::YamlMap;

template <std::size_t N>
std::array<double, N> toArray(const std::vector<double>& v) {
  std::array<double, N> a{};
  std::copy(v.begin(), v.end(), a.begin());
  return a;
}

void readAirship(const YamlMap& m, AirshipParameters& a) {
  m.only({"mass_kg", "volume_m3", "buoyancy_to_weight", "added_mass_per_density_m3", "thrust_power_w",
          "propeller_efficiency", "motor_efficiency", "gravity_mps2"});
  a.mass_kg = m.positive("mass_kg");
  a.volume_m3 = m.positive("volume_m3");
  a.buoyancy_to_weight = m.positive("buoyancy_to_weight");
  if (a.buoyancy_to_weight >= 1.0)
    m.fail("must be below 1 (a heavy airship; B/W >= 1 cannot descend)", "buoyancy_to_weight");
  const auto added = m.numbers("added_mass_per_density_m3", 3);
  for (double v : added)
    if (v < 0.0) m.fail("entries must not be negative", "added_mass_per_density_m3");
  a.added_mass_per_density_m3 = toArray<3>(added);
  a.thrust_power_w = m.positive("thrust_power_w");
  a.propeller_efficiency = m.positive("propeller_efficiency");
  a.motor_efficiency = m.positive("motor_efficiency");
  if (a.propeller_efficiency > 1.0) m.fail("must not exceed 1", "propeller_efficiency");
  if (a.motor_efficiency > 1.0) m.fail("must not exceed 1", "motor_efficiency");
  a.gravity_mps2 = m.positive("gravity_mps2");
}

void readBounds(const YamlMap& m, ConstraintBounds& b) {
  m.only({"altitude_min_m", "altitude_max_m", "speed_min_mps", "speed_max_mps", "climb_rate_max_mps", "throttle_min",
          "throttle_max", "alpha_max_deg", "bank_max_deg", "north_min_m", "north_max_m", "east_min_m", "east_max_m",
          "gamma_max_deg", "propulsive_power_max_w"});
  b.altitude_min_m = m.number("altitude_min_m");
  b.altitude_max_m = m.number("altitude_max_m");
  b.speed_min_mps = m.nonNegative("speed_min_mps");
  b.speed_max_mps = m.positive("speed_max_mps");
  b.climb_rate_max_mps = m.positive("climb_rate_max_mps");
  b.throttle_min = m.nonNegative("throttle_min");
  b.throttle_max = m.positive("throttle_max");
  b.alpha_max_rad = deg2rad(m.positive("alpha_max_deg"));
  b.bank_max_rad = deg2rad(m.positive("bank_max_deg"));
  b.north_min_m = m.number("north_min_m");
  b.north_max_m = m.number("north_max_m");
  b.east_min_m = m.number("east_min_m");
  b.east_max_m = m.number("east_max_m");
  b.gamma_max_rad = deg2rad(m.positive("gamma_max_deg"));
  b.propulsive_power_max_w = m.positive("propulsive_power_max_w");
  auto ordered = [&](double lo, double hi, const char* key) {
    if (!(hi > lo)) m.fail("must exceed the matching minimum", key);
  };
  ordered(b.altitude_min_m, b.altitude_max_m, "altitude_max_m");
  ordered(b.speed_min_mps, b.speed_max_mps, "speed_max_mps");
  ordered(b.throttle_min, b.throttle_max, "throttle_max");
  ordered(b.north_min_m, b.north_max_m, "north_max_m");
  ordered(b.east_min_m, b.east_max_m, "east_max_m");
  if (b.throttle_max > 1.0) m.fail("must not exceed 1 (Tr is a fraction of T_max)", "throttle_max");
}

WindProfileData readProfile(const YamlMap& m, const std::string& name) {
  m.only({"altitude_m", "east_mps", "north_mps"});
  WindProfileData p{name, m.numbers("altitude_m"), m.numbers("east_mps"), m.numbers("north_mps")};
  try {
    validateWindProfile(p.altitude_m, p.east_mps, p.north_mps);
  } catch (const std::invalid_argument& e) {
    m.fail(e.what());
  }
  return p;
}

/// Eq. 16 must stay plausible over its fit range (coefficients with a typo can reach any value).
void checkJetStream(const YamlMap& m, const JetStreamParameters& j) {
  const JetStreamWind w(j);
  for (double h = j.valid_min_m; h <= j.valid_max_m; h += 10.0) {
    const WindSample s = w.at(h);
    const double v = std::max(std::abs(s.east_mps), std::abs(s.north_mps));
    if (v > kMaxPlausibleWindMps) {
      std::ostringstream msg;
      msg << "the polynomial reaches " << v << " m/s at " << h << " m, outside +-" << kMaxPlausibleWindMps << " m/s";
      m.fail(msg.str());
    }
  }
}

std::shared_ptr<TabulatedWind> table(const WindProfileData& p, double raise_m, double smoothing_scale_m) {
  std::vector<double> h = p.altitude_m;
  for (double& v : h) v += raise_m;
  return std::make_shared<TabulatedWind>(p.name, h, p.east_mps, p.north_mps, smoothing_scale_m);
}

/// A profile file's wind over altitude above sea level.
std::shared_ptr<TabulatedWind> fileWind(const LoadedWindProfile& p, const std::string& path, double site_m,
                                        double smoothing_scale_m) {
  try {
    return table(p.wind, p.altitudes_above_sea_level ? 0.0 : site_m, smoothing_scale_m);
  } catch (const std::invalid_argument& e) {
    throw InputError(path + ": " + e.what());
  }
}

}  // namespace

PlannerConfig parseConfigNode(const YAML::Node& root, const std::string& source) {
  PlannerConfig c;
  const YamlMap top(root, "", source);
  top.only({"airship", "aerodynamics", "atmosphere", "thrust_table", "wind", "site", "constraints", "initial_state",
            "target"});
  readAirship(top.map("airship"), c.model.airship);

  const YamlMap aero = top.map("aerodynamics");
  aero.only({"lift_coefficients", "drag_coefficients"});
  c.model.aerodynamics.lift = toArray<5>(aero.numbers("lift_coefficients", 5));
  c.model.aerodynamics.drag = toArray<5>(aero.numbers("drag_coefficients", 5));

  const YamlMap atm = top.map("atmosphere");
  atm.only({"sea_level_temperature_k", "sea_level_pressure_pa", "gas_constant_j_per_kg_k"});
  c.model.atmosphere.sea_level_temperature_k = atm.positive("sea_level_temperature_k");
  c.model.atmosphere.sea_level_pressure_pa = atm.positive("sea_level_pressure_pa");
  c.model.atmosphere.gas_constant_j_per_kg_k = atm.positive("gas_constant_j_per_kg_k");
  c.model.atmosphere.gravity_mps2 = c.model.airship.gravity_mps2;

  const YamlMap tt = top.map("thrust_table");
  tt.only({"altitude_min_m", "altitude_max_m", "altitude_step_m", "gamma_min_deg", "gamma_max_deg", "gamma_step_deg"});
  auto& g = c.model.thrust_table;
  g.altitude_min_m = tt.number("altitude_min_m");
  g.altitude_max_m = tt.number("altitude_max_m");
  g.altitude_step_m = tt.positive("altitude_step_m");
  g.gamma_min_deg = tt.number("gamma_min_deg");
  g.gamma_max_deg = tt.number("gamma_max_deg");
  g.gamma_step_deg = tt.positive("gamma_step_deg");
  if (!(g.altitude_max_m > g.altitude_min_m)) tt.fail("must exceed altitude_min_m", "altitude_max_m");
  if (!(g.gamma_max_deg > g.gamma_min_deg)) tt.fail("must exceed gamma_min_deg", "gamma_max_deg");

  const YamlMap wind = top.map("wind");
  wind.only({"default", "jet_stream", "profiles", "smoothing_scale_m"});
  const YamlMap js = wind.map("jet_stream");
  js.only(
      {"mean_altitude_m", "std_altitude_m", "valid_min_m", "valid_max_m", "east_coefficients", "north_coefficients"});
  auto& j = c.wind.jet_stream;
  j.mean_altitude_m = js.number("mean_altitude_m");
  j.std_altitude_m = js.positive("std_altitude_m");
  j.valid_min_m = js.number("valid_min_m");
  j.valid_max_m = js.number("valid_max_m");
  if (!(j.valid_max_m > j.valid_min_m)) js.fail("must exceed valid_min_m", "valid_max_m");
  j.east = toArray<8>(js.numbers("east_coefficients", 8));
  j.north = toArray<8>(js.numbers("north_coefficients", 8));
  checkJetStream(js, j);
  c.wind.smoothing_scale_m = wind.nonNegative("smoothing_scale_m");
  if (c.wind.smoothing_scale_m > 10000.0) wind.fail("must not exceed 10000 m", "smoothing_scale_m");
  if (wind.has("profiles") && !wind.require("profiles").IsNull()) {
    const YamlMap profiles = wind.map("profiles");
    for (const auto& kv : profiles.node()) {
      const std::string name = kv.first.as<std::string>();
      c.wind.profiles[name] = readProfile(profiles.map(name), name);
    }
  }
  c.wind.default_model = wind.text("default");

  const YamlMap site = top.map("site");
  site.only({"elevation_m"});
  c.site.elevation_m = site.number("elevation_m");
  try {
    checkSiteElevation(c.site.elevation_m, site.qualified("elevation_m"));
  } catch (const std::invalid_argument& e) {
    throw InputError(source + ": " + e.what());
  }

  const YamlMap cons = top.map("constraints");
  readBounds(cons, c.bounds);

  const YamlMap init = top.map("initial_state");
  init.only({"speed_mps", "gamma_deg", "heading_deg", "north_m", "east_m", "altitude_m"});
  c.boundary.initial << init.positive("speed_mps"), deg2rad(init.number("gamma_deg")),
      deg2rad(init.number("heading_deg")), init.number("north_m"), init.number("east_m"), init.number("altitude_m");

  const YamlMap tgt = top.map("target");
  tgt.only({"altitude_m", "north_m", "east_m", "heading_deg", "gamma_deg"});
  c.boundary.target_altitude_m = tgt.number("altitude_m");
  c.boundary.target_north_m = tgt.number("north_m");
  c.boundary.target_east_m = tgt.number("east_m");
  c.boundary.target_heading_rad = deg2rad(tgt.number("heading_deg"));
  c.boundary.target_gamma_rad = deg2rad(tgt.number("gamma_deg"));

  try {
    validate(c.model);
  } catch (const std::invalid_argument& e) {
    throw InputError(source + ": " + e.what());
  }
  try {
    makeWind(c.wind, c.wind.default_model);
  } catch (const std::exception& e) {
    throw InputError(source + ": wind.default: " + e.what());
  }
  return c;
}

PlannerConfig loadConfig(const std::string& path) { return parseConfigNode(detail::loadYamlFile(path), path); }

PlannerConfig parseConfig(const std::string& yaml_text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw InputError(source + ": YAML syntax error: " + e.what());
  }
  return parseConfigNode(root, source);
}

WindModelPtr makeWind(const WindConfig& config, const std::string& name, double site_elevation_m) {
  if (name == "none" || name == "calm") return std::make_shared<CalmWind>();
  if (name == "jet_stream") return std::make_shared<JetStreamWind>(config.jet_stream);
  if (name.rfind("file:", 0) == 0) {  // a sounding or CSV profile file (wind_profile_loader.h)
    const std::string path = name.substr(5);
    return fileWind(loadWindProfile(path), path, site_elevation_m, config.smoothing_scale_m);
  }
  const std::string key = name.rfind("profile:", 0) == 0 ? name.substr(8) : name;
  const auto it = config.profiles.find(key);
  if (it == config.profiles.end()) {
    std::string known = "none, jet_stream, file:<path>";
    for (const auto& kv : config.profiles) known += ", profile:" + kv.first;
    throw InputError("unknown wind model '" + name + "' (known: " + known + ")");
  }
  try {
    return table(it->second, site_elevation_m, config.smoothing_scale_m);
  } catch (const std::invalid_argument& e) {
    throw InputError("wind profile '" + key + "': " + e.what());
  }
}

double resolveSiteElevation(std::optional<double> requested_m, std::optional<double> station_elevation_m,
                            const PlannerConfig& config) {
  if (requested_m) {
    checkSiteElevation(*requested_m);
    return *requested_m;
  }
  if (station_elevation_m) return *station_elevation_m;
  return config.site.elevation_m;
}

FlightEnvironment makeEnvironment(const PlannerConfig& config, const std::string& wind_name,
                                  std::optional<double> site_elevation_m) {
  FlightEnvironment e;
  if (wind_name.rfind("file:", 0) == 0) {
    const std::string path = wind_name.substr(5);
    const LoadedWindProfile p = loadWindProfile(path);
    e.site_elevation_m = resolveSiteElevation(site_elevation_m, p.station_elevation_m, config);
    e.wind = fileWind(p, path, e.site_elevation_m, config.wind.smoothing_scale_m);
    if (p.air.size() >= 2) {
      SoundingLevels air = p.air;
      if (!p.altitudes_above_sea_level)
        for (double& h : air.altitude_m) h += e.site_elevation_m;
      try {
        e.atmosphere = std::make_shared<SoundingAtmosphere>(path, air, config.model.atmosphere);
      } catch (const std::invalid_argument& err) {
        throw InputError(path + ": " + err.what());
      }
    }
  } else {
    e.site_elevation_m = resolveSiteElevation(site_elevation_m, std::nullopt, config);
    e.wind = makeWind(config.wind, wind_name, e.site_elevation_m);
  }
  if (!e.atmosphere) e.atmosphere = std::make_shared<StandardAtmosphere>(config.model.atmosphere);
  return e;
}

}  // namespace ascent_planner
