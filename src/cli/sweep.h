/// @file sweep.h
/// @brief `ascent_plan sweep`: generated requests planned and re-checked, success rate and time
///        distribution (not part of the library API).
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "ascent_planner/io/config_loader.h"
#include "ascent_planner/io/scenario_loader.h"
#include "ascent_planner/planner/ascent_planner.h"

namespace ascent_planner {
namespace cli {

/// What to generate and where to write the rows.
struct SweepOptions {
  int count = 60;
  unsigned seed = 1;
  /// The scenario the generated stations start from: its xi, gamma and power limits, constraints
  /// and initial state; each station draws its wind, eta, target and launch heading.
  std::string scenario = "case2";
  std::vector<std::string> soundings;
  std::string csv;
  bool progress = true;  ///< a line per request on stderr (off with --quiet)
};
/// Generates the requests, plans each (`options` as given, a warm start for the replans), prints
/// the Markdown summary and the failures on `out`; returns 1 when a plan that claimed success
/// failed its re-check, else 0 (a request that does not plan is a result, not an error).
int runSweep(const PlannerConfig& config, const ScenarioSet& scenarios, const PlanOptions& options,
             const SweepOptions& sweep, std::ostream& out);

}  // namespace cli
}  // namespace ascent_planner
