/// @file flight_conversions.h
/// @brief Every conversion of the closed loop (simulator, tracking controller) between the core's
///        types and ROS messages, in one place; the pose and orientation in ENU come from
///        ros_conversions.h.
#pragma once

#include <string>

#include <nav_msgs/Odometry.h>
#include <ros/time.h>

#include "ascent_planner/AirshipState.h"
#include "ascent_planner/ControlCommand.h"
#include "ascent_planner/FeedbackGains.h"
#include "ascent_planner/FlightSummary.h"
#include "ascent_planner/PlanTrajectory.h"
#include "ascent_planner/control/tracking_lqr.h"
#include "ascent_planner/dynamics/airship_dynamics.h"
#include "ascent_planner/dynamics/trajectory.h"
#include "ascent_planner/sim/flight_outcome.h"

namespace ascent_planner {
namespace flight_conversions {

/// The simulated state, the wind of `truth` at the airship and the applied command.
AirshipState toAirshipState(const AirshipDynamics& truth, const State& x, const Control& applied,
                            const ros::Time& stamp, const std::string& frame_id, bool flight_ended);
State toState(const AirshipState& m);

/// REP 103 odometry: pose in `frame_id` (ENU at the launch site; x east, y north, z up,
/// yaw = pi/2 - psi, pitch = gamma), twist (air-relative velocity plus wind) in the body frame
/// `child_frame_id` (x along the air-relative velocity, z up out of the roof).
nav_msgs::Odometry toOdometry(const AirshipDynamics& truth, const State& x, const ros::Time& stamp,
                              const std::string& frame_id, const std::string& child_frame_id);

ControlCommand toCommand(const Control& u, const ros::Time& state_stamp, bool final);
Control toControl(const ControlCommand& m);

/// The plan's samples (time from its start, states, controls).
/// @throws std::invalid_argument if the arrays differ in length (TrackingLqr checks the values).
Trajectory toTrajectory(const PlanTrajectory& m);

FeedbackGains toFeedbackGains(const TrackingLqr& lqr, const LqrWeights& weights, const ros::Time& plan_start,
                              const std::string& frame_id, const std::string& scenario);

FlightSummary toFlightSummaryMsg(const FlightOutcome& s, double wall_time_s, const std::string& csv,
                                 const ros::Time& stamp);

}  // namespace flight_conversions
}  // namespace ascent_planner
