/// @file plan_json.h
/// @brief What `ascent_plan solve` prints: the plan as JSON on stdout and progress on stderr
///        (not part of the library API).
#pragma once

#include <functional>
#include <ostream>

#include <nlohmann/json.hpp>

#include "ascent_planner/planner/ascent_planner.h"

namespace ascent_planner {
namespace cli {

/// The JSON object `solve` prints (keys are a public interface).
nlohmann::json planJson(const PlanResult& r);

/// Progress on a stream at most twice a second: iteration, cost, violation, elapsed time.
std::function<bool(const IterationInfo&)> progressPrinter(std::ostream& out);

}  // namespace cli
}  // namespace ascent_planner
