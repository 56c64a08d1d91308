/// @file package_config.h
/// @brief Where the nodes find their configuration files, and the names they share: one place for
///        the package's config/ directory, the default file names and the default frame.
#pragma once

#include <string>

namespace ascent_planner {

/// The default files of config/: the model (`~config_file`), the scenarios (`~scenarios_file`) and
/// the planner's defaults (`~planner_file`).
constexpr const char* kModelConfigFile = "via200.yaml";
constexpr const char* kScenariosFile = "scenarios.yaml";
constexpr const char* kPlannerDefaultsFile = "planner.yaml";
/// The fixed frame the nodes publish in by default (`~frame_id`).
constexpr const char* kDefaultFrameId = "map";

/// The package's config/ directory: the source tree in a devel space, share/ascent_planner/config
/// in an install space (whichever ROS_PACKAGE_PATH finds).
/// @throws std::invalid_argument when the package is not on ROS_PACKAGE_PATH.
std::string packageConfigDir();
/// `packageConfigDir() + "/" + name`.
std::string packageConfigFile(const std::string& name);

}  // namespace ascent_planner
