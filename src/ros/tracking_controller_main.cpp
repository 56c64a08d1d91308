// tracking_controller_node: feed-forward plus time-varying LQR along the plan, with replanning
// (tracking_controller_node.h).
#include <exception>

#include <ros/ros.h>

#include "ascent_planner/ros/tracking_controller_node.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "tracking_controller");
  // Held outside the try: if the node's constructor throws, its handles die with it, and without
  // this one roscpp (and the logger) would shut down before the error is logged.
  ros::NodeHandle keep_alive;
  try {
    ascent_planner::TrackingControllerNode node(ros::NodeHandle(), ros::NodeHandle("~"));
    ros::spin();
  } catch (const std::exception& e) {
    ROS_FATAL_STREAM("tracking_controller: " << e.what());
    return 1;
  }
  return 0;
}
