/// @file ros_conversions.h
/// @brief Every conversion between the core library's types and ROS messages, in one place.
#pragma once

#include <string>

#include <nav_msgs/Path.h>
#include <ros/time.h>
#include <visualization_msgs/MarkerArray.h>

#include "ascent_planner/PlanControls.h"
#include "ascent_planner/PlanTrajectory.h"
#include "ascent_planner/ReferenceState.h"
#include "ascent_planner/dynamics/airship_dynamics.h"
#include "ascent_planner/planner/ascent_planner.h"

namespace ascent_planner {
namespace ros_conversions {

/// Paper frame (north, east, altitude) to REP 103 ENU: x = east, y = north, z = up.
geometry_msgs::Point toEnuPoint(const State& x);
/// Orientation: yaw_ENU = pi/2 - psi, pitch = gamma (nose up positive), roll = 0.
geometry_msgs::Quaternion toEnuOrientation(const State& x);

/// One pose per RK4 step; header.stamp = plan start + time from start. Header set even if empty.
nav_msgs::Path toPath(const Trajectory& traj, const std::string& frame_id, const ros::Time& start);
PlanControls toPlanControls(const AirshipDynamics& model, const PlanResult& plan);
PlanTrajectory toTrajectory(const AirshipDynamics& model, const PlanResult& plan, const std::string& frame_id,
                            const ros::Time& start);
/// The airspace box of Eq. 26, the target, and the path coloured by throttle.
visualization_msgs::MarkerArray toMarkers(const PlanResult& plan, const std::string& frame_id, const ros::Time& stamp);
/// The planned state, feed-forward controls and inertial velocity at time t since the start
/// (linear interpolation between steps; clamped to the plan).
ReferenceState toReference(const AirshipDynamics& model, const PlanResult& plan, double t, const std::string& frame_id,
                           const ros::Time& stamp);

/// An arrow at the reference position along the air-relative velocity, for RViz.
visualization_msgs::Marker toReferenceMarker(const ReferenceState& ref);

}  // namespace ros_conversions
}  // namespace ascent_planner
