// ascent_planner node: holds the optimizer and the wind model behind the PlanAscent service and action.
#include <ros/ros.h>

#include "ascent_planner/ros/planner_node.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "ascent_planner");
  // Outlives the node: roscpp shuts down (and stops logging) when the last NodeHandle goes, which
  // would swallow the message of a constructor that throws.
  ros::NodeHandle nh, pnh("~");
  try {
    ascent_planner::PlannerNode node(nh, pnh);
    // A service solve holds one thread (an action goal solves on the node's own worker thread);
    // the others answer BUSY, ~start, ~stop, cancels and run the reference, feedback and
    // diagnostics timers meanwhile.
    ros::AsyncSpinner spinner(4);
    spinner.start();
    ros::waitForShutdown();
  } catch (const std::exception& e) {
    ROS_FATAL_STREAM_NAMED("startup", "ascent_planner: " << e.what());
    return 1;
  }
  return 0;
}
