#include "ascent_planner/io/planner_defaults.h"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "yaml_reader.h"

namespace ascent_planner {

namespace {

constexpr int kMinNodes = 3, kMaxNodes = 401;
constexpr int kMaxSteps = 100000;
constexpr int kMinRefine = 1, kMaxRefine = 64;
constexpr double kMaxSolveTimeS = 3600.0;

std::string outside(const std::string& range, const std::string& got) {
  return "must be in " + range + " (got " + got + ")";
}

int integer(const detail::YamlMap& m, const std::string& key) {
  const double v = m.number(key);
  if (v != std::floor(v) || std::fabs(v) > std::numeric_limits<int>::max())
    m.fail("must be an integer (got " + m.require(key).Scalar() + ")", key);
  return static_cast<int>(v);
}

PlanOptions parseNode(const YAML::Node& root, const std::string& source) {
  const detail::YamlMap m(root, "", source);
  m.only({"solver", "nodes", "steps", "refine", "max_solve_time"});
  PlanOptions o;
  try {
    o.backend = parseSolverBackend(m.text("solver"));
  } catch (const std::invalid_argument& e) {
    m.fail(e.what(), "solver");
  }
  o.nodes = integer(m, "nodes");
  o.min_total_steps = integer(m, "steps");
  o.refine_steps_factor = integer(m, "refine");
  o.max_time_s = m.number("max_solve_time");
  const auto check = [&](const std::string& why, const char* key) {
    if (!why.empty()) m.fail(why, key);
  };
  check(checkNodes(o.nodes), "nodes");
  check(checkSteps(o.min_total_steps, o.nodes), "steps");
  check(checkRefine(o.refine_steps_factor), "refine");
  check(checkMaxSolveTime(o.max_time_s), "max_solve_time");
  return o;
}

}  // namespace

std::string checkNodes(int nodes) {
  if (nodes >= kMinNodes && nodes <= kMaxNodes) return "";
  return outside("[" + std::to_string(kMinNodes) + ", " + std::to_string(kMaxNodes) + "]", std::to_string(nodes));
}

std::string checkSteps(int steps, int nodes) {
  if (steps >= nodes - 1 && steps <= kMaxSteps) return "";
  return outside("[nodes - 1, " + std::to_string(kMaxSteps) + "] with nodes = " + std::to_string(nodes),
                 std::to_string(steps));
}

std::string checkRefine(int refine) {
  if (refine >= kMinRefine && refine <= kMaxRefine) return "";
  return outside("[" + std::to_string(kMinRefine) + ", " + std::to_string(kMaxRefine) + "]", std::to_string(refine));
}

std::string checkMaxSolveTime(double seconds) {
  if (std::isfinite(seconds) && seconds > 0.0 && seconds <= kMaxSolveTimeS) return "";
  std::ostringstream got;
  got << seconds;
  return outside("(0, " + std::to_string(static_cast<int>(kMaxSolveTimeS)) + "] s", got.str());
}

PlanOptions loadPlannerDefaults(const std::string& path) { return parseNode(detail::loadYamlFile(path), path); }

PlanOptions parsePlannerDefaults(const std::string& yaml_text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw InputError(source + ": YAML syntax error: " + e.what());
  }
  return parseNode(root, source);
}

}  // namespace ascent_planner
