// airship_sim_node: the simulated airship of the closed loop (airship_sim_node.h).
#include <exception>

#include <ros/ros.h>

#include "ascent_planner/ros/airship_sim_node.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "airship_sim");
  // Held outside the try: if the node's constructor throws, its handles die with it, and without
  // this one roscpp (and the logger) would shut down before the error is logged.
  ros::NodeHandle keep_alive;
  try {
    ascent_planner::AirshipSimNode node(ros::NodeHandle(), ros::NodeHandle("~"));
    node.run();
  } catch (const std::exception& e) {
    ROS_FATAL_STREAM("airship_sim: " << e.what());
    return 1;
  }
  return 0;
}
