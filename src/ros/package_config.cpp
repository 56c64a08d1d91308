#include "ascent_planner/ros/package_config.h"

#include <stdexcept>

#include <ros/package.h>

namespace ascent_planner {

std::string packageConfigDir() {
  const std::string share = ros::package::getPath("ascent_planner");
  if (share.empty())
    throw std::invalid_argument(
        "the package ascent_planner is not on ROS_PACKAGE_PATH (source its setup.bash) or set ~config_file, "
        "~scenarios_file and ~planner_file");
  return share + "/config";
}

std::string packageConfigFile(const std::string& name) { return packageConfigDir() + "/" + name; }

}  // namespace ascent_planner
