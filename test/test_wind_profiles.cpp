#include <cmath>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "ascent_planner/environment/sounding_atmosphere.h"
#include "ascent_planner/environment/tabulated_wind.h"
#include "ascent_planner/io/scenario_loader.h"
#include "ascent_planner/io/trajectory_csv.h"
#include "ascent_planner/io/wind_profile_loader.h"
#include "ascent_planner/planner/ascent_planner.h"
#include "test_helpers.h"

using namespace ascent_planner;

namespace {
const std::string kSounding = std::string(ASCENT_TEST_DATA_DIR) + "/soundings/camborne-03808-2012-06-22-12Z.txt";

std::string readFile(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

// A minimal TEXT:LIST sounding with the given data rows (fixed-width 7-character columns).
std::string sounding(const std::vector<std::string>& rows, const std::string& elevation = "88.0") {
  std::string s =
      "Sounding for TEST\n\n"
      "-----------------------------------------------------------------------------\n"
      "   PRES   HGHT   TEMP   DWPT   RELH   MIXR   DRCT   SKNT   THTA   THTE   THTV\n"
      "    hPa     m      C      C      %    g/kg    deg   knot     K      K      K \n"
      "-----------------------------------------------------------------------------\n";
  for (const auto& r : rows) s += r + "\n";
  return s + "\nStation information and sounding indices\n         Station elevation: " + elevation + "\n";
}

// One row of the shared sounding by its pressure, split into its 7-character columns by hand.
std::vector<double> soundingRow(const std::string& pres) {
  std::istringstream in(readFile(kSounding));
  std::string line;
  while (std::getline(in, line))
    if (line.substr(0, 7) == pres) {
      std::vector<double> v;
      for (int c = 0; c < 11; ++c) v.push_back(std::stod(line.substr(7 * c, 7)));
      return v;
    }
  ADD_FAILURE() << "no row " << pres;
  return std::vector<double>(11, NAN);
}

std::string writeTemp(const std::string& name, const std::string& text) {
  const std::string path = testing::TempDir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

Scenario case2In(const std::string& wind) {
  Scenario sc = loadScenarios(test::configPath("scenarios.yaml"), test::defaultConfig()).get("case2");
  sc.wind = wind;
  return sc;
}

std::string scenarioError(Scenario sc) {
  try {
    validateScenario(sc, test::defaultConfig());
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(Sounding, ParsesTheSharedCamborneSounding) {
  const LoadedWindProfile p = loadWindProfile(kSounding);
  // Every data row between the second dashed line and the blank line is a level or is counted as
  // skipped (the last, 8.0 hPa, has no height).
  std::istringstream in(readFile(kSounding));
  std::string line;
  int dashes = 0, rows = 0;
  while (std::getline(in, line)) {
    if (line.rfind("-----", 0) == 0) {
      ++dashes;
      continue;
    }
    if (dashes == 2 && line.find_first_not_of(" \r") == std::string::npos) break;
    if (dashes == 2) ++rows;
  }
  EXPECT_EQ(rows, 153);
  EXPECT_EQ(static_cast<int>(p.wind.altitude_m.size()) + p.skipped_rows + p.duplicate_rows, rows);
  EXPECT_EQ(p.skipped_rows, 1);
  ASSERT_TRUE(p.station_elevation_m.has_value());
  EXPECT_DOUBLE_EQ(*p.station_elevation_m, 88.0);
  EXPECT_TRUE(p.altitudes_above_sea_level);
  // First level: 88 m, 280 deg, 17 kt: at the station, blowing toward 100 deg.
  const double w = 17 * 0.514444, d = deg2rad(280.0);
  EXPECT_DOUBLE_EQ(p.wind.altitude_m[0], 88.0);
  EXPECT_NEAR(p.wind.east_mps[0], -w * std::sin(d), 1e-12);
  EXPECT_NEAR(p.wind.north_mps[0], -w * std::cos(d), 1e-12);
  EXPECT_GT(p.wind.east_mps[0], 8.0);  // from the west: toward the east
  // The 1000 hPa level: 130 m, 273 deg, 22 kt, 13.2 C, dew point 10.2 C.
  EXPECT_DOUBLE_EQ(p.wind.altitude_m[2], 130.0);
  EXPECT_NEAR(p.wind.east_mps[2], -22 * 0.514444 * std::sin(deg2rad(273.0)), 1e-12);
  // Every row with HGHT, PRES and TEMP is an air level (here the same 152 rows).
  ASSERT_EQ(p.air.size(), 152u);
  EXPECT_DOUBLE_EQ(p.air.altitude_m[2], 130.0);
  EXPECT_NEAR(p.air.temperature_k[2], 13.2 + 273.15, 1e-9);
  EXPECT_NEAR(p.air.dew_point_k[2], 10.2 + 273.15, 1e-9);
  EXPECT_NEAR(p.air.pressure_pa[2], 100000.0, 1e-9);
  EXPECT_TRUE(std::isnan(p.air.dew_point_k.back()));  // above 29 km the sounding has no dew point
  for (std::size_t i = 1; i < p.wind.altitude_m.size(); ++i) ASSERT_GT(p.wind.altitude_m[i], p.wind.altitude_m[i - 1]);
  EXPECT_GT(p.wind.altitude_m.back(), 30000.0);
}

TEST(Sounding, DensityIsPressureOverRTimesTheVirtualTemperatureAtTheSharedFilesRows) {
  const auto& cfg = test::defaultConfig();
  const FlightEnvironment env = makeEnvironment(cfg, "file:" + kSounding);
  EXPECT_EQ(env.site_elevation_m, 88.0);  // the station elevation, as no site was requested
  EXPECT_NE(env.atmosphere->name().find("sounding:"), std::string::npos);
  const double R = 287.05;
  for (const char* pres : {" 1000.0", "  500.0", "  100.0"}) {
    const std::vector<double> r = soundingRow(pres);  // PRES HGHT TEMP DWPT ... THTV
    const double p = r[0] * 100.0, h = r[1], T = r[2] + 273.15, Td = r[3] + 273.15, thtv = r[10];
    const double rho = env.atmosphere->at(h).density_kgpm3, dry = p / (R * T);
    // Moist air is lighter than dry air at the same p and T, by half a percent at most here
    // (7.9 g/kg of water vapour at 1000 hPa).
    EXPECT_LE(rho, dry) << pres;
    EXPECT_GT(rho, 0.994 * dry) << pres;
    EXPECT_NEAR(rho, p / (R * virtualTemperature(T, p, Td)), 1e-12) << pres;
    // The file's own virtual temperature, THTV (p / 1000 hPa)^(R/c_p), gives the same density.
    EXPECT_NEAR(rho, p / (R * thtv * std::pow(r[0] / 1000.0, 0.2857)), 1e-3 * rho) << pres;
  }
  // The planner sees it at h = HGHT - station elevation.
  const AirshipDynamics m(cfg.model, env);
  const std::vector<double> r = soundingRow("  850.0");
  EXPECT_NEAR(m.atmosphere().at(r[1] - 88.0).pressure_pa, r[0] * 100.0, 1e-6);
}

TEST(SoundingProfile, SmoothedProfileStaysNearTheRawRowsWithAContinuousDerivative) {
  const auto& cfg = test::defaultConfig();
  const double scale = cfg.wind.smoothing_scale_m;
  ASSERT_GT(scale, 0.0);
  const LoadedWindProfile p = loadWindProfile(kSounding);
  const auto w = std::dynamic_pointer_cast<const TabulatedWind>(makeWind(cfg.wind, "file:" + kSounding));
  ASSERT_TRUE(w);
  EXPECT_EQ(w->smoothingScale(), scale);
  const std::vector<double>& h = p.wind.altitude_m;
  double worst = 0.0, raw_shear = 0.0, shear = 0.0;
  for (std::size_t k = 0; k < h.size(); ++k) {
    // Bounded difference: within the range the raw rows span one smoothing scale either side.
    double lo = 1e9, hi = -1e9;
    for (std::size_t j = 0; j < h.size(); ++j)
      if (std::abs(h[j] - h[k]) <= scale) lo = std::min(lo, p.wind.east_mps[j]), hi = std::max(hi, p.wind.east_mps[j]);
    const WindSample s = w->at(h[k]);
    EXPECT_GE(s.east_mps, lo - 1.0) << h[k];
    EXPECT_LE(s.east_mps, hi + 1.0) << h[k];
    worst = std::max(worst, std::hypot(s.east_mps - p.wind.east_mps[k], s.north_mps - p.wind.north_mps[k]));
    EXPECT_EQ(w->rawAt(h[k]).east_mps, p.wind.east_mps[k]);  // raw: through the rows
  }
  EXPECT_LT(worst, 8.0);  // m/s, the largest departure from a row (docs/WINDS.md)
  for (double q = h.front(); q <= 24088.0; q += 10.0) {
    raw_shear = std::max(raw_shear, std::hypot(w->rawAt(q).deast_dh, w->rawAt(q).dnorth_dh));
    shear = std::max(shear, std::hypot(w->at(q).deast_dh, w->at(q).dnorth_dh));
  }
  EXPECT_LT(shear, raw_shear / 2.5);
  // Continuous first derivative at every level and matching finite differences, the top included.
  for (std::size_t k = 0; k < h.size(); ++k) {
    EXPECT_NEAR(w->at(h[k] - 1e-6).deast_dh, w->at(h[k] + 1e-6).deast_dh, 1e-7) << h[k];
    EXPECT_NEAR(w->at(h[k] - 1e-6).dnorth_dh, w->at(h[k] + 1e-6).dnorth_dh, 1e-7) << h[k];
  }
  for (double q = 150.0; q < h.back() + 2000.0; q += 997.0) {
    const double d = 1e-3;
    EXPECT_NEAR(w->at(q).dnorth_dh, (w->at(q + d).north_mps - w->at(q - d).north_mps) / (2 * d), 1e-7) << q;
    EXPECT_NEAR(w->at(q).d2east_dh2, (w->at(q + d).deast_dh - w->at(q - d).deast_dh) / (2 * d), 1e-7) << q;
  }
}

TEST(Sounding, WindFromTheWestBlowsTowardTheEast) {
  const LoadedWindProfile p =
      parseSounding(sounding({" 1000.0    100   10.0    5.0     70   5.00    270     20  283.0  298.0  284.0",
                              "  900.0   1000    5.0    0.0     70   4.00    180     10  287.0  299.0  288.0"}),
                    "t");
  EXPECT_NEAR(p.wind.east_mps[0], 20 * 0.514444, 1e-9);
  EXPECT_NEAR(p.wind.north_mps[0], 0.0, 1e-9);
  EXPECT_NEAR(p.wind.north_mps[1], 10 * 0.514444, 1e-9);  // from the south: toward the north
}

TEST(Sounding, MalformedFilesAreRejectedWithTheirLineNumber) {
  const std::string ok1 = " 1000.0    100   10.0    5.0     70   5.00    270     20  283.0  298.0  284.0";
  // Text in a numeric column (line 8 is the second data row).
  EXPECT_NE(errorOf([&] {
              parseSounding(
                  sounding({ok1, "  900.0   1000    5.0    0.0     70   4.00    abc     10  287.0  299.0  288.0"}),
                  "t");
            }).find("t:8: column DRCT"),
            std::string::npos);
  // A truncated row.
  EXPECT_NE(errorOf([&] {
              parseSounding(sounding({ok1, "  900.0   1000    5.0    0.0     70   4.0"}), "t");
            }).find("t:8: truncated"),
            std::string::npos);
  // Decreasing heights.
  EXPECT_NE(errorOf([&] {
              parseSounding(
                  sounding({ok1, "  900.0     50    5.0    0.0     70   4.00    180     10  287.0  299.0  288.0"}),
                  "t");
            }).find("t:8: heights must increase"),
            std::string::npos);
  // An empty file.
  EXPECT_NE(errorOf([&] { parseSounding("", "t"); }).find("no sounding header"), std::string::npos);
  EXPECT_NE(errorOf([&] { parseCsvProfile("", "c"); }).find("empty file"), std::string::npos);
}

TEST(CsvProfile, ParsesSkipsAndRejects) {
  const LoadedWindProfile p =
      parseCsvProfile("altitude_m,wind_east_mps,wind_north_mps\n0,1,2\n1000,,3\n2000,5,6\n2000,5,6\n3000,7,8\n", "c");
  EXPECT_EQ(p.wind.altitude_m.size(), 3u);
  EXPECT_EQ(p.skipped_rows, 1);
  EXPECT_EQ(p.duplicate_rows, 1);
  EXPECT_DOUBLE_EQ(p.wind.north_mps[2], 8.0);
  EXPECT_NE(
      errorOf([] { parseCsvProfile("altitude_m,wind_east_mps,wind_north_mps\n0,1,2\n1000,x,3\n", "c"); }).find("c:3:"),
      std::string::npos);
  EXPECT_NE(
      errorOf([] { parseCsvProfile("altitude_m,wind_east_mps,wind_north_mps\n0,1,2\n1000,3\n", "c"); }).find("c:3:"),
      std::string::npos);
  EXPECT_NE(errorOf([] {
              parseCsvProfile("altitude_m,wind_east_mps,wind_north_mps\n1000,1,2\n0,3,4\n", "c");
            }).find("c:3: heights must increase"),
            std::string::npos);
  const LoadedWindProfile t = parseCsvProfile(
      "altitude_m,wind_east_mps,wind_north_mps,temperature_k,pressure_pa\n0,1,2,288,101325\n500,2,2,285,95000\n", "c");
  EXPECT_EQ(t.air.size(), 2u);
  EXPECT_FALSE(t.altitudes_above_sea_level);
  EXPECT_FALSE(t.station_elevation_m.has_value());
}

TEST(SoundingProfile, RawSplineIsSmoothWithoutOvershootAndMatchesFiniteDifferences) {
  const LoadedWindProfile p = loadWindProfile(kSounding);
  const TabulatedWind w("s", p.wind.altitude_m, p.wind.east_mps, p.wind.north_mps);
  for (std::size_t k = 1; k + 1 < p.wind.altitude_m.size(); ++k) {
    const double h = p.wind.altitude_m[k];
    EXPECT_NEAR(w.at(h - 1e-6).deast_dh, w.at(h + 1e-6).deast_dh, 1e-6) << h;  // C1 at every level
    const double lo = std::min(p.wind.east_mps[k], p.wind.east_mps[k + 1]),
                 hi = std::max(p.wind.east_mps[k], p.wind.east_mps[k + 1]);
    const double mid = w.at(0.5 * (h + p.wind.altitude_m[k + 1])).east_mps;
    EXPECT_GE(mid, lo - 1e-9);
    EXPECT_LE(mid, hi + 1e-9);
  }
  for (double h = 50.0; h < 25000.0; h += 997.0) {
    const double d = 1e-3;
    EXPECT_NEAR(w.at(h).dnorth_dh, (w.at(h + d).north_mps - w.at(h - d).north_mps) / (2 * d), 1e-6);
  }
}

TEST(SoundingProfile, AProfileBelowTheTargetNeedsHold) {
  const std::string path =
      writeTemp("short_profile.csv", "altitude_m,wind_east_mps,wind_north_mps\n0,1,0\n10000,10,0\n");
  Scenario sc = case2In("file:" + path);
  EXPECT_NE(scenarioError(sc).find("hold_wind"), std::string::npos);
  sc.hold_wind_above_profile = true;
  EXPECT_EQ(scenarioError(sc), "");
  // Above the site: a profile to 20 km above a 1,300 m site reaches the target, ASL or not.
  const std::string tall = writeTemp("tall.csv", "altitude_m,wind_east_mps,wind_north_mps\n0,1,0\n20000,10,0\n");
  sc = case2In("file:" + tall);
  sc.site_elevation_m = 1300.0;
  EXPECT_EQ(scenarioError(sc), "");
}

// ---------------------------------------------------------------------------------------------
// The launch site: resolution, the ceiling, and the bad inputs.

TEST(LaunchSite, TheRequestBeatsTheSoundingsStationWhichBeatsTheConfig) {
  PlannerConfig cfg = test::defaultConfig();
  cfg.site.elevation_m = 250.0;
  EXPECT_EQ(resolveSiteElevation(std::nullopt, std::nullopt, cfg), 250.0);
  EXPECT_EQ(resolveSiteElevation(std::nullopt, 88.0, cfg), 88.0);
  EXPECT_EQ(resolveSiteElevation(1300.0, 88.0, cfg), 1300.0);
  EXPECT_EQ(resolveSiteElevation(0.0, 88.0, cfg), 0.0);  // a requested sea level is a value, not "unset"
  EXPECT_THROW(resolveSiteElevation(1e300, 88.0, cfg), std::invalid_argument);
  EXPECT_THROW(resolveSiteElevation(NAN, std::nullopt, cfg), std::invalid_argument);
  EXPECT_EQ(makeEnvironment(cfg, "file:" + kSounding).site_elevation_m, 88.0);
  EXPECT_EQ(makeEnvironment(cfg, "jet_stream").site_elevation_m, 250.0);
  EXPECT_EQ(makeEnvironment(cfg, "file:" + kSounding, 1300.0).site_elevation_m, 1300.0);
  EXPECT_EQ(makeEnvironment(cfg, "jet_stream").atmosphere->name(), "isa");
}

TEST(LaunchSite, TheCeilingAboveTheSiteIsTheCeilingAboveSeaLevelLessTheElevation) {
  Scenario sc = case2In("jet_stream");  // target 20 km, ceiling 24 km above sea level
  sc.site_elevation_m = 3900.0;
  EXPECT_EQ(scenarioError(sc), "");  // 20 + 3.9 <= 24 km
  sc.site_elevation_m = 4100.0;
  const std::string e = scenarioError(sc);
  EXPECT_NE(e.find("target.altitude_m = 20000 is outside [0, 19900] m above the site"), std::string::npos) << e;
  EXPECT_NE(e.find("constraints.altitude_max_m"), std::string::npos) << e;
  sc = case2In("jet_stream");
  sc.site_elevation_m = 1300.0;
  sc.boundary.target_altitude_m = 15000.0;
  sc.boundary.initial(kAltitude) = 22800.0;
  EXPECT_NE(scenarioError(sc).find("initial_state.altitude_m = 22800 is outside [0, 22700]"), std::string::npos)
      << scenarioError(sc);
  // From a sounding at a 1,300 m station the same target is out of reach without a request.
  const std::string high = writeTemp(
      "high_station.txt", sounding({"  870.0   1300   15.0    5.0     50   5.00    270     10  300.0  315.0  301.0",
                                    "   30.0  23500  -50.0  -80.0      5   0.01    270     20  700.0  700.0  700.0"},
                                   "1300.0"));
  sc = case2In("file:" + high);
  sc.hold_wind_above_profile = true;
  sc.boundary.target_altitude_m = 23000.0;
  EXPECT_NE(scenarioError(sc).find("target.altitude_m = 23000 is outside [0, 22700]"), std::string::npos)
      << scenarioError(sc);
  sc.site_elevation_m = 0.0;  // the request wins
  EXPECT_EQ(scenarioError(sc), "");
  sc.site_elevation_m = 7000.0;
  EXPECT_NE(scenarioError(sc).find("site_elevation_m must be finite and in [-500, 6000]"), std::string::npos)
      << scenarioError(sc);
}

TEST(ScenarioValidation, AnglesMustBeFiniteAndAreWrapped) {
  Scenario sc = case2In("jet_stream");
  sc.boundary.target_heading_rad = 1e300;
  EXPECT_NE(scenarioError(sc).find("target.heading = 1e+300 rad is not a plausible heading"), std::string::npos)
      << scenarioError(sc);
  sc = case2In("jet_stream");
  sc.boundary.initial(kHeading) = NAN;
  EXPECT_NE(scenarioError(sc).find("initial_state.heading = nan"), std::string::npos) << scenarioError(sc);
  sc = case2In("jet_stream");
  sc.boundary.initial(kGamma) = INFINITY;
  EXPECT_NE(scenarioError(sc).find("initial_state.gamma"), std::string::npos) << scenarioError(sc);
  sc = case2In("jet_stream");
  sc.boundary.target_gamma_rad = NAN;
  EXPECT_NE(scenarioError(sc).find("target.gamma"), std::string::npos) << scenarioError(sc);
  sc = case2In("jet_stream");
  sc.gamma_limit = false;
  sc.boundary.target_gamma_rad = 2.0;  // beyond 90 deg even without the limit
  EXPECT_NE(scenarioError(sc).find("within +-90 deg"), std::string::npos) << scenarioError(sc);
  // Finite headings are wrapped into [0, 2 pi) on input.
  sc = case2In("jet_stream");
  sc.boundary.target_heading_rad = 7.0;
  sc.boundary.initial(kHeading) = -1.0;
  validateScenario(sc, test::defaultConfig());
  EXPECT_NEAR(sc.boundary.target_heading_rad, 7.0 - 2 * kPi, 1e-15);
  EXPECT_NEAR(sc.boundary.initial(kHeading), 2 * kPi - 1.0, 1e-15);
}

// PlanAscent's airspace_margin: the north and east bounds move inward by the margin on every side,
// and a margin that leaves the launch point or the station outside is refused naming the field.
TEST(ScenarioValidation, AnAirspaceMarginMovesTheHorizontalBoundsInward) {
  Scenario sc = case2In("jet_stream");
  const ConstraintBounds before = sc.bounds;
  tightenAirspace(sc, 70000.0);
  EXPECT_EQ(sc.bounds.east_max_m, before.east_max_m - 70000.0);
  EXPECT_EQ(sc.bounds.east_min_m, before.east_min_m + 70000.0);
  EXPECT_EQ(sc.bounds.north_max_m, before.north_max_m - 70000.0);
  EXPECT_EQ(sc.bounds.north_min_m, before.north_min_m + 70000.0);
  EXPECT_EQ(sc.bounds.altitude_max_m, before.altitude_max_m);  // the vertical bounds stay
  EXPECT_EQ(scenarioError(sc), "");
  for (const double bad : {-1.0, double(NAN), double(INFINITY), 190000.0}) {
    Scenario t = case2In("jet_stream");
    try {
      tightenAirspace(t, bad);
      ADD_FAILURE() << bad << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_EQ(std::string(e.what()).rfind("airspace_margin", 0), 0u) << e.what();
    }
  }
}

TEST(Sounding, ImplausibleValuesAreRejectedWithTheirLine) {
  const std::string ok1 = " 1000.0    100   10.0    5.0     70   5.00    270     20  283.0  298.0  284.0";
  auto err = [&](const std::string& row2) { return errorOf([&] { parseSounding(sounding({ok1, row2}), "t"); }); };
  EXPECT_NE(err("  900.0   1000    5.0    0.0     70   4.00    270    300  287.0  299.0  288.0")
                .find("t:8: SKNT 300 kt = 154.333 m/s is outside +-150 m/s"),
            std::string::npos)
      << err("  900.0   1000    5.0    0.0     70   4.00    270    300  287.0  299.0  288.0");
  EXPECT_NE(err(" 1000.0   1000    5.0    0.0     70   4.00    180     10  287.0  299.0  288.0")
                .find("t:8: PRES must decrease with height"),
            std::string::npos);
  EXPECT_NE(err("  900.0   1000  500.0    0.0     70   4.00    180     10  287.0  299.0  288.0").find("t:8: TEMP"),
            std::string::npos);
  EXPECT_NE(err("  900.0   1000    5.0    9.0     70   4.00    180     10  287.0  299.0  288.0").find("t:8: DWPT"),
            std::string::npos);
  EXPECT_NE(
      errorOf([&] {
        parseSounding(
            sounding({ok1, "  900.0   1000    5.0    0.0     70   4.00    180     10  287.0  299.0  288.0"}, "1e300"),
            "t");
      }).find("Station elevation"),
      std::string::npos);
  // Without a station elevation line the first level is the station.
  std::string text = sounding({ok1, "  900.0   1000    5.0    0.0     70   4.00    180     10  287.0  299.0  288.0"});
  text = text.substr(0, text.find("         Station elevation"));
  EXPECT_DOUBLE_EQ(*parseSounding(text, "t").station_elevation_m, 100.0);
}

TEST(CsvProfile, ImplausibleWindsAndHalfAnAtmosphereAreRejectedWithTheirLine) {
  const std::string head = "altitude_m,wind_east_mps,wind_north_mps\n0,1,2\n";
  EXPECT_NE(errorOf([&] {
              parseCsvProfile(head + "1000,1e300,3\n", "c");
            }).find("c:3: wind_east_mps = 1e+300 m/s is outside +-150 m/s"),
            std::string::npos);
  EXPECT_NE(errorOf([&] { parseCsvProfile(head + "1000,3,-151\n", "c"); }).find("c:3: wind_north_mps"),
            std::string::npos);
  // An altitude no profile reaches (the fuzzer's 20,002 km): rejected, not smoothed onto 2e4 knots.
  EXPECT_NE(errorOf([&] {
              parseCsvProfile(head + "31,0,4\n20002000,5,6\n", "c");
            }).find("c:4: altitude 2.0002e+07 m is outside +-100000 m"),
            std::string::npos);
  EXPECT_THROW(TabulatedWind("t", {0.0, 2.0e7}, {0.0, 0.0}, {0.0, 0.0}, 1000.0), std::invalid_argument);
  EXPECT_NE(errorOf([&] {
              parseCsvProfile("altitude_m,wind_east_mps,wind_north_mps,temperature_k\n0,1,2,288\n", "c");
            }).find("c:1: temperature_k and pressure_pa come together"),
            std::string::npos);
  EXPECT_NE(errorOf([&] {
              parseCsvProfile(
                  "altitude_m,wind_east_mps,wind_north_mps,temperature_k,pressure_pa\n0,1,2,288,101325\n500,2,2,285,"
                  "1e9\n",
                  "c");
            }).find("c:3: pressure_pa must lie in (0, 110000] Pa"),
            std::string::npos);
}

TEST(CsvProfile, PressureAndTemperatureMakeTheAtmosphereAboveTheSite) {
  // A CSV profile's altitudes are above the site; its air is raised with them.
  const std::string path = writeTemp(
      "thermo.csv",
      "altitude_m,wind_east_mps,wind_north_mps,temperature_k,pressure_pa,dew_point_k\n0,1,2,285,86000,280\n5000,"
      "2,2,255,52000,\n20000,3,1,217,5500,\n");
  const FlightEnvironment env = makeEnvironment(test::defaultConfig(), "file:" + path, 1300.0);
  const AirshipDynamics m(test::defaultConfig().model, env);
  EXPECT_NEAR(m.atmosphere().at(5000.0).pressure_pa, 52000.0, 1e-6);
  EXPECT_NEAR(m.atmosphere().at(5000.0).density_kgpm3, 52000.0 / (287.05 * 255.0), 1e-12);
  EXPECT_NEAR(m.wind().at(5000.0).east_mps, 2.0, 0.2);
}

TEST(ConfigWinds, ImplausibleProfilesJetStreamsSitesAndScalesAreRejectedWithTheirKey) {
  std::ifstream f(test::configPath());
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string yaml = ss.str();
  auto err = [&](const std::string& from, const std::string& to) {
    const std::size_t at = yaml.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    std::string y = yaml;
    y.replace(at, from.size(), to);
    return errorOf([&] { parseConfig(y, "test.yaml"); });
  };
  EXPECT_EQ(err("elevation_m: 0.0", "elevation_m: 1300.0"), "");
  EXPECT_NE(err("elevation_m: 0.0", "elevation_m: 1e300").find("test.yaml: site.elevation_m must be finite"),
            std::string::npos);
  EXPECT_NE(err("  elevation_m: 0.0", "  elevation: 0.0").find("unknown key 'site.elevation'"), std::string::npos);
  EXPECT_NE(err("\nsite:", "\nsite_:").find("unknown key 'site_'"), std::string::npos);
  EXPECT_NE(err("smoothing_scale_m: ", "smoothing_scale_m: -").find("wind.smoothing_scale_m"), std::string::npos);
  EXPECT_NE(err("east_mps: [-0.413,", "east_mps: [-200.0,")
                .find("wind.profiles.paper_fall_2km: east_mps[0] = -200 m/s is outside +-150 m/s"),
            std::string::npos)
      << err("east_mps: [-0.413,", "east_mps: [-200.0,");
  EXPECT_NE(err("east_coefficients: [42.6254,", "east_coefficients: [4262.54,")
                .find("wind.jet_stream: the polynomial reaches"),
            std::string::npos);
  const PlannerConfig c = parseConfig(yaml, "test.yaml");
  EXPECT_EQ(c.site.elevation_m, 0.0);
  EXPECT_GT(c.wind.smoothing_scale_m, 0.0);
}
