// ascent_planner node: holds the optimizer and the wind model behind the PlanAscent service.
#include <ros/ros.h>

#include "ascent_planner/ros/planner_node.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "ascent_planner");
  try {
    ascent_planner::PlannerNode node(ros::NodeHandle(), ros::NodeHandle("~"));
    // Two threads: a solve runs in one service callback while the other thread keeps answering
    // (BUSY for a second plan request, ~start, the ~reference timer).
    ros::AsyncSpinner spinner(3);
    spinner.start();
    ros::waitForShutdown();
  } catch (const std::exception& e) {
    ROS_FATAL_STREAM("ascent_planner: " << e.what());
    return 1;
  }
  return 0;
}
