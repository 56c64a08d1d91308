/// @file planner_defaults.h
/// @brief The planner's defaults (config/planner.yaml), one source for the command line, the
///        node and the launch file, and the ranges every caller checks those settings against.
#pragma once

#include <string>

#include "ascent_planner/io/input_error.h"
#include "ascent_planner/planner/ascent_planner.h"

namespace ascent_planner {

/// The accepted range of each setting, shared by the file, the node's parameters and requests.
/// Each returns "" for an accepted value, else why not, e.g. "must be in [3, 401] (got 0)"; the
/// caller prefixes the name it knows the setting by.
std::string checkNodes(int nodes);              ///< [3, 401]
std::string checkSteps(int steps, int nodes);   ///< [nodes - 1, 100000]: at least one step per interval
std::string checkRefine(int refine);            ///< [1, 64]
std::string checkMaxSolveTime(double seconds);  ///< (0, 3600] s

/// Reads `solver`, `nodes`, `steps`, `refine` and `max_solve_time` into PlanOptions::backend,
/// nodes, min_total_steps, refine_steps_factor and max_time_s; every other field keeps its
/// PlanOptions default. Every key is required and an unknown key is rejected.
/// @throws InputError naming the file and the key, e.g. "planner.yaml: nodes: must be an integer".
PlanOptions loadPlannerDefaults(const std::string& path);
/// The same from YAML text; `source` names it in messages.
PlanOptions parsePlannerDefaults(const std::string& yaml_text, const std::string& source = "<string>");

}  // namespace ascent_planner
