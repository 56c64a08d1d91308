/// @file model_report.h
/// @brief The model the ascent_plan command line loads and the report `ascent_plan report` prints
///        (not part of the library API).
#pragma once

#include <ostream>
#include <string>

#include "ascent_planner/dynamics/airship_dynamics.h"
#include "ascent_planner/io/config_loader.h"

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

}  // namespace cli
}  // namespace ascent_planner
