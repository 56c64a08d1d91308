#include "ascent_planner/ros/flight_conversions.h"

#include <cmath>
#include <stdexcept>

#include <Eigen/Geometry>

#include "ascent_planner/ros/ros_conversions.h"

namespace ascent_planner {
namespace flight_conversions {

AirshipState toAirshipState(const AirshipDynamics& truth, const State& x, const Control& applied,
                            const ros::Time& stamp, const std::string& frame_id, bool flight_ended) {
  AirshipState m;
  m.header = ros_conversions::header(stamp, frame_id);
  m.speed = x(kSpeed);
  m.gamma = x(kGamma);
  m.heading = x(kHeading);
  m.north = x(kNorth);
  m.east = x(kEast);
  m.altitude = x(kAltitude);
  const FlightQuantities q = truth.quantities(x, applied);
  m.wind_north = q.wind.north_mps;
  m.wind_east = q.wind.east_mps;
  m.throttle = applied(kThrottle);
  m.alpha = applied(kAlpha);
  m.bank = applied(kBank);
  m.thrust = q.thrust_n;
  m.flight_ended = flight_ended;
  return m;
}

State toState(const AirshipState& m) {
  State x;
  x << m.speed, m.gamma, m.heading, m.north, m.east, m.altitude;
  return x;
}

nav_msgs::Odometry toOdometry(const AirshipDynamics& truth, const State& x, const ros::Time& stamp,
                              const std::string& frame_id, const std::string& child_frame_id) {
  nav_msgs::Odometry o;
  o.header = ros_conversions::header(stamp, frame_id);
  o.child_frame_id = child_frame_id;
  o.pose.pose.position = ros_conversions::toEnuPoint(x);
  o.pose.pose.orientation = ros_conversions::toEnuOrientation(x);
  const FlightQuantities q = truth.quantities(x, Control::Zero());
  const Eigen::Vector3d v_enu(q.inertial_velocity_east_mps, q.inertial_velocity_north_mps, q.inertial_velocity_up_mps);
  const geometry_msgs::Quaternion& g = o.pose.pose.orientation;
  const Eigen::Quaterniond body_to_enu(g.w, g.x, g.y, g.z);
  const Eigen::Vector3d v_body = body_to_enu.conjugate() * v_enu;
  o.twist.twist.linear.x = v_body.x();
  o.twist.twist.linear.y = v_body.y();
  o.twist.twist.linear.z = v_body.z();
  return o;
}

ControlCommand toCommand(const Control& u, const ros::Time& state_stamp, bool final) {
  ControlCommand m;
  m.header.stamp = state_stamp;
  m.throttle = u(kThrottle);
  m.alpha = u(kAlpha);
  m.bank = u(kBank);
  m.final = final;
  return m;
}

Control toControl(const ControlCommand& m) { return Control(m.throttle, m.alpha, m.bank); }

Trajectory toTrajectory(const PlanTrajectory& m) {
  const std::size_t n = m.time_from_start.size();
  const std::size_t sizes[] = {m.speed.size(),    m.gamma.size(),    m.heading.size(), m.north.size(), m.east.size(),
                               m.altitude.size(), m.throttle.size(), m.alpha.size(),   m.bank.size()};
  for (std::size_t s : sizes)
    if (s != n)
      throw std::invalid_argument("plan arrays differ in length (" + std::to_string(n) + " times, " +
                                  std::to_string(s) + " values)");
  Trajectory t;
  for (std::size_t k = 0; k < n; ++k) {
    t.time_s.push_back(m.time_from_start[k]);
    State x;
    x << m.speed[k], m.gamma[k], m.heading[k], m.north[k], m.east[k], m.altitude[k];
    t.states.push_back(x);
    t.controls.push_back(Control(m.throttle[k], m.alpha[k], m.bank[k]));
  }
  return t;
}

FeedbackGains toFeedbackGains(const TrackingLqr& lqr, const LqrWeights& w, const ros::Time& plan_start,
                              const std::string& frame_id, const std::string& scenario) {
  FeedbackGains m;
  m.header = ros_conversions::header(plan_start, frame_id);
  m.scenario = scenario;
  m.time_from_start.assign(lqr.times().begin(), lqr.times().end() - 1);
  m.gains.reserve(lqr.gains().size() * kControlDim * kStateDim);
  for (const FeedbackGain& K : lqr.gains())
    for (int r = 0; r < kControlDim; ++r)
      for (int c = 0; c < kStateDim; ++c) m.gains.push_back(K(r, c));
  m.state_scale.assign(w.state_scale.data(), w.state_scale.data() + kStateDim);
  m.control_scale.assign(w.control_scale.data(), w.control_scale.data() + kControlDim);
  m.terminal_weight_s = w.terminal_weight_s;
  return m;
}

FlightSummary toFlightSummaryMsg(const FlightOutcome& s, double wall_time_s, const std::string& csv,
                                 const ros::Time& stamp) {
  FlightSummary m;
  m.header.stamp = stamp;
  m.final_time = s.final_time_s;
  m.final_position_error = s.final_position_error_m;
  m.final_altitude_error = s.final_altitude_error_m;
  m.final_heading_error = s.final_heading_error_deg;
  m.max_airspace_excursion = s.max_airspace_excursion_m;
  m.wall_time = wall_time_s;
  m.csv = csv;
  return m;
}

}  // namespace flight_conversions
}  // namespace ascent_planner
