/// @file airship_sim_node.h
/// @brief The airship simulator as a roscpp node: the core model in a wind of its own (sim_wind.h),
///        RK4 with a fixed step, simulated time on /clock, the state as AirshipState and
///        nav_msgs/Odometry, commands saturated to the model's limits.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include <ros/ros.h>

#include "ascent_planner/ControlCommand.h"
#include "ascent_planner/problem/scenario.h"
#include "ascent_planner/sim/airship_simulator.h"

namespace ascent_planner {

/// Topics: /clock (rosgraph_msgs/Clock, the simulated time), ~state (AirshipState), ~odometry
/// (nav_msgs/Odometry, ENU), ~flight_summary (FlightSummary, latched, when the flight ends);
/// subscribes `command` (ControlCommand).
/// Private parameters:
///   ~config_file, ~scenarios_file, ~scenario (case2): the model, the initial state, the target and
///     the bounds (commands are saturated to them; the summary measures against them)
///   ~sim_wind (jet_stream): none | jet_stream | profile:<name> | file:<path>; ~wind_scale (1.0);
///     ~turbulence (0 m/s RMS: off) and ~seed (0) of the frozen turbulence
///   ~step (1 s): RK4 step; ~control_period (1 s): a state is published and a command taken every period
///   ~lockstep (true): each period waits for the command that answers the state just published
///     (its header stamp); false: free-running at ~time_factor with the latest command
///   ~time_factor (0): at most this many simulated seconds per wall second (0: as fast as
///     lockstep allows; must be positive without lockstep)
///   ~command_timeout (300 s wall): lockstep only; after this without an answer the last command
///     is held and the clock moves on (said once)
///   ~resend_period (0.5 s wall): an unanswered state is published again after this
///   ~max_flight_time (43200 s): the flight ends here if no command ends it first
///   ~csv (""): where to write the flown trajectory CSV when the flight ends
///   ~frame_id (map), ~child_frame_id (airship)
/// The flight starts with the first command and ends at a command with `final` set.
class AirshipSimNode {
 public:
  AirshipSimNode(ros::NodeHandle nh, ros::NodeHandle pnh);
  /// Runs the flight, then keeps the node alive (the summary stays latched) until shutdown.
  void run();

 private:
  void onCommand(const ControlCommand::ConstPtr& m);
  void publishState();
  void endFlight(const std::string& why);
  Control admissible(const ControlCommand& m);

  ros::NodeHandle nh_, pnh_;
  Scenario scenario_;
  std::unique_ptr<AirshipSimulator> sim_;
  double control_period_s_ = 1.0, time_factor_ = 0.0, command_timeout_s_ = 300.0, resend_period_s_ = 0.5;
  double max_flight_time_s_ = 43200.0;
  bool lockstep_ = true, ended_ = false;
  std::string csv_, frame_id_, child_frame_id_;

  ros::Publisher clock_pub_, state_pub_, odom_pub_, summary_pub_;
  ros::Subscriber command_sub_;
  ControlCommand::ConstPtr latest_;
  std::optional<ros::WallTime> flight_start_wall_;
  bool warned_throttle_ = false, warned_alpha_ = false, warned_bank_ = false, warned_nonfinite_ = false;
  bool warned_timeout_ = false, degraded_ = false;
};

}  // namespace ascent_planner
