#include <fstream>
#include <regex>
#include <sstream>

#include <gtest/gtest.h>

#include "ascent_planner/io/config_loader.h"
#include "test_helpers.h"

using namespace ascent_planner;

namespace {
std::string defaultYaml() {
  std::ifstream f(test::configPath());
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}
std::string errorOf(const std::string& yaml) {
  try {
    parseConfig(yaml, "test.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(Config, DefaultFileLoadsTablesOneAndTwo) {
  const PlannerConfig& c = test::defaultConfig();
  EXPECT_DOUBLE_EQ(c.model.airship.mass_kg, 21726.0);
  EXPECT_DOUBLE_EQ(c.model.airship.volume_m3, 265746.0);
  EXPECT_DOUBLE_EQ(c.bounds.speed_max_mps, 30.81);
  EXPECT_NEAR(rad2deg(c.boundary.initial(kHeading)), 270.0, 1e-12);
  EXPECT_EQ(c.wind.default_model, "jet_stream");
  EXPECT_EQ(c.wind.profiles.count("paper_fall_2km"), 1u);
}

TEST(Config, MissingKeyIsNamed) {
  const std::string y = std::regex_replace(defaultYaml(), std::regex("\\n  volume_m3:[^\\n]*"), "");
  EXPECT_NE(errorOf(y).find("missing key 'airship.volume_m3'"), std::string::npos) << errorOf(y);
}

TEST(Config, NanIsRejectedWithItsKey) {
  const std::string y = std::regex_replace(defaultYaml(), std::regex("speed_max_mps: 30.81"), "speed_max_mps: .nan");
  EXPECT_NE(errorOf(y).find("constraints.speed_max_mps"), std::string::npos) << errorOf(y);
  EXPECT_NE(errorOf(y).find("finite"), std::string::npos);
}

TEST(Config, NegativeVolumeIsRejectedWithItsKey) {
  const std::string y = std::regex_replace(defaultYaml(), std::regex("volume_m3: 265746.0"), "volume_m3: -5");
  EXPECT_NE(errorOf(y).find("airship.volume_m3"), std::string::npos) << errorOf(y);
  EXPECT_NE(errorOf(y).find("positive"), std::string::npos);
}

TEST(Config, TextInANumberIsRejectedWithItsKey) {
  const std::string y = std::regex_replace(defaultYaml(), std::regex("mass_kg: 21726.0"), "mass_kg: heavy");
  EXPECT_NE(errorOf(y).find("airship.mass_kg"), std::string::npos) << errorOf(y);
}

TEST(Config, UnknownKeyAndUnknownWindAreRejected) {
  const std::string y1 = std::regex_replace(defaultYaml(), std::regex("\\n  mass_kg:"), "\n  masss_kg: 1\n  mass_kg:");
  EXPECT_NE(errorOf(y1).find("unknown key 'airship.masss_kg'"), std::string::npos) << errorOf(y1);
  const std::string y2 = std::regex_replace(defaultYaml(), std::regex("default: jet_stream"), "default: typhoon");
  EXPECT_NE(errorOf(y2).find("wind.default"), std::string::npos) << errorOf(y2);
  EXPECT_NE(errorOf(y2).find("typhoon"), std::string::npos);
}

TEST(Config, UnreadableFileIsReported) {
  EXPECT_THROW(loadConfig("/nonexistent/via200.yaml"), InputError);
  EXPECT_NE(errorOf("airship: [1, 2").find("YAML syntax error"), std::string::npos);
}
