/// @file planner_defaults.h
/// @brief The planner's defaults (config/planner.yaml), one source for the command line, the
///        node and the launch file (the ranges they are checked against are ascent_planner.h's).
#pragma once

#include <string>

#include "ascent_planner/io/input_error.h"
#include "ascent_planner/planner/ascent_planner.h"

namespace ascent_planner {

/// Reads `solver`, `hessian`, `nodes`, `steps`, `refine` and `max_solve_time` into
/// PlanOptions::backend, exact_hessian, nodes, min_total_steps, refine_steps_factor and max_time_s;
/// every other field keeps its PlanOptions default. Every key is required and an unknown key is rejected.
/// @throws InputError naming the file and the key, e.g. "planner.yaml: nodes: must be an integer".
PlanOptions loadPlannerDefaults(const std::string& path);
/// The same from YAML text; `source` names it in messages.
PlanOptions parsePlannerDefaults(const std::string& yaml_text, const std::string& source = "<string>");

}  // namespace ascent_planner
