#include <cmath>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "ascent_planner/environment/tabulated_wind.h"
#include "ascent_planner/io/wind_profile_loader.h"
#include "ascent_planner/io/scenario_loader.h"
#include "ascent_planner/io/trajectory_csv.h"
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
  }
  return "";
}

// A minimal TEXT:LIST sounding with the given data rows (fixed-width 7-character columns).
std::string sounding(const std::vector<std::string>& rows) {
  std::string s =
      "Sounding for TEST\n\n"
      "-----------------------------------------------------------------------------\n"
      "   PRES   HGHT   TEMP   DWPT   RELH   MIXR   DRCT   SKNT   THTA   THTE   THTV\n"
      "    hPa     m      C      C      %    g/kg    deg   knot     K      K      K \n"
      "-----------------------------------------------------------------------------\n";
  for (const auto& r : rows) s += r + "\n";
  return s + "\nStation information and sounding indices\n         Station elevation: 88.0\n";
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
  EXPECT_DOUBLE_EQ(p.reference_altitude_m, 88.0);
  // First level: 88 m, 280 deg, 17 kt -> at the station (0 m), blowing toward 100 deg.
  const double w = 17 * 0.514444, d = deg2rad(280.0);
  EXPECT_DOUBLE_EQ(p.wind.altitude_m[0], 0.0);
  EXPECT_NEAR(p.wind.east_mps[0], -w * std::sin(d), 1e-12);
  EXPECT_NEAR(p.wind.north_mps[0], -w * std::cos(d), 1e-12);
  EXPECT_GT(p.wind.east_mps[0], 8.0);  // from the west: toward the east
  // The 1000 hPa level: 130 m, 273 deg, 22 kt.
  EXPECT_DOUBLE_EQ(p.wind.altitude_m[2], 42.0);
  EXPECT_NEAR(p.wind.east_mps[2], -22 * 0.514444 * std::sin(deg2rad(273.0)), 1e-12);
  EXPECT_NEAR(p.temperature_k[2], 13.2 + 273.15, 1e-9);
  EXPECT_NEAR(p.pressure_pa[2], 100000.0, 1e-9);
  for (std::size_t i = 1; i < p.wind.altitude_m.size(); ++i) ASSERT_GT(p.wind.altitude_m[i], p.wind.altitude_m[i - 1]);
  EXPECT_GT(p.wind.altitude_m.back(), 30000.0);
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
  EXPECT_EQ(t.temperature_k.size(), 2u);
}

TEST(SoundingProfile, SplineIsSmoothWithoutOvershootAndMatchesFiniteDifferences) {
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

TEST(SoundingProfile, APlanWithTheSharedSoundingConvergesOrFailsWithAReason) {
  const auto& cfg = test::defaultConfig();
  const ScenarioSet set = loadScenarios(test::configPath("scenarios.yaml"), cfg);
  Scenario sc = set.get("case2");
  sc.wind = "file:" + kSounding;
  validateScenario(sc, cfg.wind);
  PlanOptions po;
  po.max_time_s = 40.0;
  const PlanResult r = planAscent(AirshipDynamics(cfg.model, makeWind(cfg.wind, sc.wind)), sc, po);
  EXPECT_FALSE(r.message.empty());
  if (r.success) EXPECT_LE(r.verification.terminal_position_error_m, 0.1);
}

TEST(SoundingProfile, AProfileBelowTheTargetNeedsHold) {
  const auto& cfg = test::defaultConfig();
  const std::string path = testing::TempDir() + "/short_profile.csv";
  std::ofstream(path) << "altitude_m,wind_east_mps,wind_north_mps\n0,1,0\n10000,10,0\n";
  Scenario sc = loadScenarios(test::configPath("scenarios.yaml"), cfg).get("case2");
  sc.wind = "file:" + path;
  EXPECT_THROW(validateScenario(sc, cfg.wind), std::invalid_argument);
  sc.hold_wind_above_profile = true;
  EXPECT_NO_THROW(validateScenario(sc, cfg.wind));
}
