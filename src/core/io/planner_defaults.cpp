#include "ascent_planner/io/planner_defaults.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "yaml_reader.h"

namespace ascent_planner {

namespace {

int integer(const detail::YamlMap& m, const std::string& key) {
  const double v = m.number(key);
  if (v != std::floor(v) || std::fabs(v) > std::numeric_limits<int>::max())
    m.fail("must be an integer (got " + m.require(key).Scalar() + ")", key);
  return static_cast<int>(v);
}

PlanOptions parseNode(const YAML::Node& root, const std::string& source) {
  const detail::YamlMap m(root, "", source);
  m.only({"solver", "hessian", "nodes", "steps", "refine", "max_solve_time"});
  PlanOptions o;
  try {
    o.backend = parseSolverBackend(m.text("solver"));
  } catch (const std::invalid_argument& e) {
    m.fail(e.what(), "solver");
  }
  const std::string hessian = m.text("hessian");
  if (hessian != "exact" && hessian != "limited-memory")
    m.fail("must be 'exact' or 'limited-memory' (got '" + hessian + "')", "hessian");
  o.exact_hessian = hessian == "exact";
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
