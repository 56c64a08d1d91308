// Shared pieces of the ascent_plan command line (not part of the library API).
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ascent_planner/dynamics/airship_dynamics.h"
#include "ascent_planner/io/config_loader.h"
#include "ascent_planner/io/scenario_loader.h"
#include "ascent_planner/planner/ascent_planner.h"

namespace ascent_planner {
namespace cli {

/// The package's config directory (build-time default, overridable by ASCENT_PLANNER_CONFIG_DIR).
std::string defaultConfigDir();

/// Config plus a model in the chosen wind.
struct Loaded {
  PlannerConfig config;
  AirshipDynamics model;
};
Loaded loadModel(const std::string& config_path, const std::string& wind_name);

/// The model report printed by `ascent_plan report` and scripts/demo.
void printModelReport(const Loaded& loaded, std::ostream& out);

/// The JSON object `solve` prints (keys are a public interface).
nlohmann::json planJson(const PlanResult& r);

/// `ascent_plan sweep`: what to generate and where to write the rows.
struct SweepOptions {
  int count = 60;
  unsigned seed = 1;
  std::vector<std::string> soundings;
  std::string csv;
  bool progress = true;  ///< a line per request on stderr (off with --quiet)
};
/// Generates the requests, plans each (`options` as given, a warm start for the replans), prints
/// the Markdown summary and the failures on `out`; returns 1 when a plan that claimed success
/// failed its re-check, else 0 (a request that does not plan is a result, not an error).
int runSweep(const PlannerConfig& config, const ScenarioSet& scenarios, const PlanOptions& options,
             const SweepOptions& sweep, std::ostream& out);

/// Progress on a stream at most twice a second: iteration, cost, violation, elapsed time.
std::function<bool(const IterationInfo&)> progressPrinter(std::ostream& out);

}  // namespace cli
}  // namespace ascent_planner
