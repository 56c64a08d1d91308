// config/planner.yaml and its loader: the one source of the planner defaults (CLI, node, launch).
#include <fstream>
#include <regex>
#include <sstream>

#include <gtest/gtest.h>

#include "ascent_planner/io/planner_defaults.h"
#include "test_helpers.h"

using namespace ascent_planner;

namespace {

std::string fileText() {
  std::ifstream f(test::configPath("planner.yaml"));
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

/// The file with one key's value replaced (or the key removed when value is empty).
std::string withKey(const std::string& key, const std::string& value) {
  const std::regex line("(^|\\n)" + key + ":[^\\n]*");
  return std::regex_replace(fileText(), line, value.empty() ? "$1" : "$1" + key + ": " + value);
}

std::string errorOf(const std::string& yaml) {
  try {
    parsePlannerDefaults(yaml, "planner.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(PlannerDefaults, TheFileGivesTheDocumentedDefaults) {
  const PlanOptions o = loadPlannerDefaults(test::configPath("planner.yaml"));
  EXPECT_EQ(o.backend, SolverBackend::kIpopt);
  EXPECT_TRUE(o.exact_hessian);
  EXPECT_EQ(o.nodes, 41);
  EXPECT_EQ(o.min_total_steps, 1000);
  EXPECT_EQ(o.refine_steps_factor, 8);
  EXPECT_DOUBLE_EQ(o.max_time_s, 180.0);
  EXPECT_NO_THROW(validate(o));
  // PlanOptions itself has no usable defaults for these: the file is their one source.
  EXPECT_THROW(validate(PlanOptions()), std::invalid_argument);
}

TEST(PlannerDefaults, EachKeyIsRead) {
  EXPECT_EQ(parsePlannerDefaults(withKey("solver", "slsqp")).backend, SolverBackend::kSlsqp);
  EXPECT_FALSE(parsePlannerDefaults(withKey("hessian", "limited-memory")).exact_hessian);
  EXPECT_EQ(parsePlannerDefaults(withKey("nodes", "81")).nodes, 81);
  EXPECT_EQ(parsePlannerDefaults(withKey("steps", "4000")).min_total_steps, 4000);
  EXPECT_EQ(parsePlannerDefaults(withKey("refine", "1")).refine_steps_factor, 1);
  EXPECT_DOUBLE_EQ(parsePlannerDefaults(withKey("max_solve_time", "12.5")).max_time_s, 12.5);
}

TEST(PlannerDefaults, BadFilesNameTheFileAndTheKey) {
  struct Case {
    std::string yaml, expected;
  };
  const std::vector<Case> cases = {
      {withKey("nodes", ""), "planner.yaml: missing key 'nodes'"},
      {fileText() + "node: 41\n", "planner.yaml: unknown key 'node'"},
      {withKey("solver", "cplex"), "planner.yaml: solver: "},
      {withKey("nodes", "41.5"), "planner.yaml: nodes: must be an integer"},
      {withKey("nodes", "2"), "planner.yaml: nodes: must be in [3, 401] (got 2)"},
      {withKey("nodes", "many"), "planner.yaml: nodes: must be a number"},
      {withKey("steps", "10"), "planner.yaml: steps: must be in [nodes - 1, 100000]"},
      {withKey("refine", "0"), "planner.yaml: refine: must be in [1, 64] (got 0)"},
      {withKey("max_solve_time", "-1"), "planner.yaml: max_solve_time: must be in (0, 3600] s (got -1)"},
      {withKey("max_solve_time", ".nan"), "planner.yaml: max_solve_time: must be finite"},
      {"nodes: [41\n", "planner.yaml: YAML syntax error"},
  };
  for (const Case& c : cases) {
    const std::string e = errorOf(c.yaml);
    EXPECT_EQ(e.rfind(c.expected, 0), 0u) << "expected '" << c.expected << "', got '" << e << "'";
  }
  try {
    loadPlannerDefaults("/nonexistent/planner.yaml");
    ADD_FAILURE() << "a missing file must throw";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/planner.yaml: cannot open file"), std::string::npos);
  }
}

TEST(PlannerDefaults, RangeChecksAcceptTheirBoundsAndNameTheValueOutside) {
  EXPECT_EQ(checkNodes(3), "");
  EXPECT_EQ(checkNodes(401), "");
  EXPECT_EQ(checkNodes(402), "must be in [3, 401] (got 402)");
  EXPECT_EQ(checkSteps(40, 41), "");
  EXPECT_EQ(checkSteps(100000, 41), "");
  EXPECT_NE(checkSteps(39, 41), "");
  EXPECT_NE(checkSteps(100001, 41), "");
  EXPECT_EQ(checkRefine(64), "");
  EXPECT_NE(checkRefine(65), "");
  EXPECT_EQ(checkMaxSolveTime(3600.0), "");
  EXPECT_NE(checkMaxSolveTime(0.0), "");
  EXPECT_NE(checkMaxSolveTime(std::numeric_limits<double>::infinity()), "");
  EXPECT_EQ(checkStageTimeLimits(StageTimeLimits{}), "");
  StageTimeLimits zero_solve;
  zero_solve.solve_s = 0.0;
  EXPECT_EQ(checkStageTimeLimits(zero_solve), "solve_s must be in (0, 3600] s (got 0)");
  PlanOptions o = PlanOptions{};
  o.nodes = 41, o.min_total_steps = 1000, o.refine_steps_factor = 8, o.max_time_s = 60.0;
  EXPECT_NO_THROW(validate(o));
  o.stage_time_limits.warm_s = std::numeric_limits<double>::quiet_NaN();
  try {
    validate(o);
    ADD_FAILURE() << "accepted a NaN stage limit";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).rfind("stage_time_limits: warm_s must be in", 0), 0u) << e.what();
  }
}
