/// @file ros_conversions.h
/// @brief Every conversion between the core library's types and ROS messages, in one place.
#pragma once

#include <cstdint>
#include <string>

#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/Path.h>
#include <ros/time.h>
#include <std_msgs/Header.h>
#include <trajectory_msgs/MultiDOFJointTrajectory.h>
#include <visualization_msgs/MarkerArray.h>

#include "ascent_planner/PlanAscent.h"
#include "ascent_planner/PlanAscentAction.h"
#include "ascent_planner/PlanControls.h"
#include "ascent_planner/PlanTrajectory.h"
#include "ascent_planner/ReferenceState.h"
#include "ascent_planner/dynamics/airship_dynamics.h"
#include "ascent_planner/planner/ascent_planner.h"

namespace ascent_planner {
namespace ros_conversions {

/// The tf2 frame broadcast along the reference (parent ~frame_id), and the joint name of the
/// MultiDOFJointTrajectory messages.
constexpr const char* kReferenceFrame = "ascent_reference";

/// Paper frame (north, east, altitude) to REP 103 ENU: x = east, y = north, z = up.
geometry_msgs::Point toEnuPoint(const State& x);
/// Orientation: yaw_ENU = pi/2 - psi, pitch = gamma (nose up positive), roll = 0.
geometry_msgs::Quaternion toEnuOrientation(const State& x);

/// A message header: stamp and frame.
std_msgs::Header header(const ros::Time& stamp, const std::string& frame_id);

/// One pose per RK4 step; header.stamp = plan start + time from start. Header set even if empty.
nav_msgs::Path toPath(const Trajectory& traj, const std::string& frame_id, const ros::Time& start);
PlanControls toPlanControls(const AirshipDynamics& model, const PlanResult& plan);
/// The plan's states, controls and the model's quantities along them (wind, thrust, climb rate).
PlanTrajectory toTrajectory(const AirshipDynamics& model, const PlanResult& plan, const std::string& frame_id,
                            const ros::Time& start);
/// The same for a bare trajectory `tr` of scenario `scenario`.
PlanTrajectory toTrajectory(const AirshipDynamics& model, const Trajectory& tr, const std::string& scenario,
                            const std::string& frame_id, const ros::Time& start);

/// One point of a MultiDOFJointTrajectory at (x, u), time_from_start t: the ENU pose of toPath,
/// the inertial velocity (air velocity plus wind) and acceleration in ENU, and the angular
/// velocity of that orientation (from gamma-dot and psi-dot of Eqs. 4 and 9); the angular
/// acceleration is not planned and left 0.
trajectory_msgs::MultiDOFJointTrajectoryPoint toMultiDofPoint(const AirshipDynamics& model, const State& x,
                                                              const Control& u, double t);
/// The plan pose for pose with toPath (header.stamp = start; point k at time_from_start t_k).
trajectory_msgs::MultiDOFJointTrajectory toMultiDofTrajectory(const AirshipDynamics& model, const PlanResult& plan,
                                                              const std::string& frame_id, const ros::Time& start);

/// The airspace box of Eq. 26, the target, and the path coloured by throttle.
visualization_msgs::MarkerArray toMarkers(const PlanResult& plan, const std::string& frame_id, const ros::Time& stamp);

/// The planned state and control at time t since the start: states linear between steps, the
/// controls of the schedule; t clamped to the plan. The plan's trajectory must not be empty.
void sampleAt(const PlanResult& plan, double t, State& x, Control& u);
/// The planned state, feed-forward controls and inertial velocity at time t since the start.
ReferenceState toReference(const AirshipDynamics& model, const PlanResult& plan, double t, const std::string& frame_id,
                           const ros::Time& stamp);
/// The same instant as a one-point trajectory: header.stamp = stamp (now), the point at
/// time_from_start 0, i.e. a setpoint for the stamp's time.
trajectory_msgs::MultiDOFJointTrajectory toReferenceSetpoint(const AirshipDynamics& model, const PlanResult& plan,
                                                             double t, const std::string& frame_id,
                                                             const ros::Time& stamp);
/// The reference pose as the transform ref.header.frame_id -> kReferenceFrame.
geometry_msgs::TransformStamped toReferenceTransform(const ReferenceState& ref);
/// An arrow at the reference position along the air-relative velocity, for RViz.
visualization_msgs::Marker toReferenceMarker(const ReferenceState& ref);

/// The STATUS_* of a finished plan (the same constants in the service and the action). The one
/// place that reads PlanResult::status.
std::uint8_t planStatus(const PlanResult& plan);
/// "SUCCESS", "INVALID_REQUEST", ... for logs and diagnostics.
const char* statusName(std::uint8_t status);

/// The response of a plan: status, plan messages stamped from `start`, figures.
PlanAscent::Response toResponse(const AirshipDynamics& model, const PlanResult& plan, const std::string& frame_id,
                                const ros::Time& start);
/// The response of a request that was not planned (INVALID_REQUEST, BUSY): header set, no plan.
PlanAscent::Response notPlanned(std::uint8_t status, const std::string& message, const std::string& frame_id,
                                const ros::Time& stamp);

/// The action's goal and result have the service's request and response fields, field for field
/// (the same MD5 sums, checked here and by test_ros_conversions), so each converts to the other
/// through its serialized bytes. @throws std::logic_error when the definitions have drifted.
PlanAscent::Request toRequest(const PlanAscentGoal& goal);
PlanAscentResult toResult(const PlanAscent::Response& response);

}  // namespace ros_conversions
}  // namespace ascent_planner
