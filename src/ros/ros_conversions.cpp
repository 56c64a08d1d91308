#include "ascent_planner/ros/ros_conversions.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <vector>

#include <ros/serialization.h>

namespace ascent_planner {
namespace ros_conversions {

geometry_msgs::Point toEnuPoint(const State& x) {
  geometry_msgs::Point p;
  p.x = x(kEast);
  p.y = x(kNorth);
  p.z = x(kAltitude);
  return p;
}

geometry_msgs::Quaternion toEnuOrientation(const State& x) {
  // ZYX Euler (yaw, pitch, roll) with ENU yaw = pi/2 - psi and pitch = gamma nose up. In a
  // right-handed ENU body frame (x forward, y left, z up) nose-up is a negative rotation about y.
  const double yaw = kPi / 2.0 - x(kHeading), pitch = -x(kGamma);
  const double cy = std::cos(0.5 * yaw), sy = std::sin(0.5 * yaw), cp = std::cos(0.5 * pitch),
               sp = std::sin(0.5 * pitch);
  geometry_msgs::Quaternion q;
  q.w = cy * cp;
  q.x = -sy * sp;
  q.y = cy * sp;
  q.z = sy * cp;
  return q;
}

std_msgs::Header header(const ros::Time& stamp, const std::string& frame_id) {
  std_msgs::Header h;
  h.stamp = stamp;
  h.frame_id = frame_id;
  return h;
}

nav_msgs::Path toPath(const Trajectory& traj, const std::string& frame_id, const ros::Time& start) {
  nav_msgs::Path path;
  path.header = header(start, frame_id);
  path.poses.reserve(traj.size());
  for (std::size_t k = 0; k < traj.size(); ++k) {
    geometry_msgs::PoseStamped p;
    p.header = header(start + ros::Duration(traj.time_s[k]), frame_id);
    p.pose.position = toEnuPoint(traj.states[k]);
    p.pose.orientation = toEnuOrientation(traj.states[k]);
    path.poses.push_back(p);
  }
  return path;
}

PlanControls toPlanControls(const AirshipDynamics& model, const PlanResult& plan) {
  PlanControls c;
  if (plan.schedule.times().empty()) return c;
  const ControlSchedule& s = plan.schedule;
  for (std::size_t i = 0; i < s.times().size(); ++i) {
    const double t = s.times()[i];
    const Control& u = s.controls()[i];
    // Thrust on the planned trajectory at the node time (nearest step).
    double thrust = 0.0;
    if (!plan.trajectory.empty()) {
      const auto it = std::lower_bound(plan.trajectory.time_s.begin(), plan.trajectory.time_s.end(), t - 1e-9);
      const std::size_t k = std::min<std::size_t>(it - plan.trajectory.time_s.begin(), plan.trajectory.size() - 1);
      const State& x = plan.trajectory.states[k];
      thrust = u(kThrottle) * model.thrust().maxThrust(x(kAltitude), x(kGamma)).thrust_n;
    }
    c.time_from_start.push_back(t);
    c.throttle.push_back(u(kThrottle));
    c.thrust.push_back(thrust);
    c.alpha.push_back(u(kAlpha));
    c.bank.push_back(u(kBank));
  }
  return c;
}

PlanTrajectory toTrajectory(const AirshipDynamics& model, const PlanResult& plan, const std::string& frame_id,
                            const ros::Time& start) {
  return toTrajectory(model, plan.trajectory, plan.scenario.name, frame_id, start);
}

PlanTrajectory toTrajectory(const AirshipDynamics& model, const Trajectory& tr, const std::string& scenario,
                            const std::string& frame_id, const ros::Time& start) {
  PlanTrajectory m;
  m.header = header(start, frame_id);
  m.scenario = scenario;
  for (std::size_t k = 0; k < tr.size(); ++k) {
    const State& x = tr.states[k];
    const Control& u = tr.controls[k];
    const FlightQuantities q = model.quantities(x, u);
    m.time_from_start.push_back(tr.time_s[k]);
    m.speed.push_back(x(kSpeed));
    m.gamma.push_back(x(kGamma));
    m.heading.push_back(x(kHeading));
    m.north.push_back(x(kNorth));
    m.east.push_back(x(kEast));
    m.altitude.push_back(x(kAltitude));
    m.climb_rate.push_back(q.climb_rate_mps);
    m.wind_north.push_back(q.wind.north_mps);
    m.wind_east.push_back(q.wind.east_mps);
    m.wind_variation_x.push_back(q.wind_variation_x);
    m.wind_variation_y.push_back(q.wind_variation_y);
    m.wind_variation_z.push_back(q.wind_variation_z);
    m.throttle.push_back(u(kThrottle));
    m.thrust.push_back(q.thrust_n);
    m.alpha.push_back(u(kAlpha));
    m.bank.push_back(u(kBank));
  }
  return m;
}

trajectory_msgs::MultiDOFJointTrajectoryPoint toMultiDofPoint(const AirshipDynamics& model, const State& x,
                                                              const Control& u, double t) {
  const State xdot = model.rates(x, u);
  const FlightQuantities q = model.quantities(x, u);
  const double V = x(kSpeed), cg = std::cos(x(kGamma)), sg = std::sin(x(kGamma)), cp = std::cos(x(kHeading)),
               sp = std::sin(x(kHeading));
  const double Vd = xdot(kSpeed), gd = xdot(kGamma), pd = xdot(kHeading), hd = xdot(kAltitude);
  trajectory_msgs::MultiDOFJointTrajectoryPoint p;
  geometry_msgs::Transform pose;
  const geometry_msgs::Point pos = toEnuPoint(x);
  pose.translation.x = pos.x;
  pose.translation.y = pos.y;
  pose.translation.z = pos.z;
  pose.rotation = toEnuOrientation(x);
  p.transforms.push_back(pose);
  geometry_msgs::Twist v;
  v.linear.x = q.inertial_velocity_east_mps;
  v.linear.y = q.inertial_velocity_north_mps;
  v.linear.z = q.inertial_velocity_up_mps;
  // The orientation is Rz(pi/2 - psi) Ry(-gamma): omega = -psi_dot z + (-gamma_dot) Rz y, in ENU.
  v.angular.x = gd * cp;
  v.angular.y = -gd * sp;
  v.angular.z = -pd;
  p.velocities.push_back(v);
  // d/dt of the air velocity V (cos g sin psi, cos g cos psi, sin g) (ENU), plus the wind's
  // dW/dh h_dot (the wind depends on altitude only, MODEL-NOTES "Jet stream").
  geometry_msgs::Twist a;
  a.linear.x = Vd * cg * sp - V * gd * sg * sp + V * pd * cg * cp + q.wind.deast_dh * hd;
  a.linear.y = Vd * cg * cp - V * gd * sg * cp - V * pd * cg * sp + q.wind.dnorth_dh * hd;
  a.linear.z = Vd * sg + V * gd * cg;
  p.accelerations.push_back(a);
  p.time_from_start = ros::Duration(t);
  return p;
}

trajectory_msgs::MultiDOFJointTrajectory toMultiDofTrajectory(const AirshipDynamics& model, const PlanResult& plan,
                                                              const std::string& frame_id, const ros::Time& start) {
  trajectory_msgs::MultiDOFJointTrajectory m;
  m.header = header(start, frame_id);
  m.joint_names.push_back(kReferenceFrame);
  const Trajectory& tr = plan.trajectory;
  m.points.reserve(tr.size());
  for (std::size_t k = 0; k < tr.size(); ++k)
    m.points.push_back(toMultiDofPoint(model, tr.states[k], tr.controls[k], tr.time_s[k]));
  return m;
}

visualization_msgs::MarkerArray toMarkers(const PlanResult& plan, const std::string& frame_id, const ros::Time& stamp) {
  visualization_msgs::MarkerArray arr;
  const ConstraintBounds& b = plan.scenario.bounds;
  visualization_msgs::Marker box;
  box.header = header(stamp, frame_id);
  box.ns = "airspace";
  box.id = 0;
  box.type = visualization_msgs::Marker::LINE_LIST;
  box.action = visualization_msgs::Marker::ADD;
  box.pose.orientation.w = 1.0;
  box.scale.x = 500.0;
  box.color.r = 1.0;
  box.color.g = 0.3;
  box.color.a = 0.8;
  const double xs[2] = {b.east_min_m, b.east_max_m}, ys[2] = {b.north_min_m, b.north_max_m},
               zs[2] = {b.altitude_min_m, b.altitude_max_m};
  auto corner = [&](int i, int j, int k) {
    geometry_msgs::Point p;
    p.x = xs[i];
    p.y = ys[j];
    p.z = zs[k];
    return p;
  };
  for (int a = 0; a < 2; ++a)
    for (int c = 0; c < 2; ++c) {  // the 12 edges of the box of Eq. 26
      box.points.push_back(corner(0, a, c)), box.points.push_back(corner(1, a, c));
      box.points.push_back(corner(a, 0, c)), box.points.push_back(corner(a, 1, c));
      box.points.push_back(corner(a, c, 0)), box.points.push_back(corner(a, c, 1));
    }
  arr.markers.push_back(box);

  visualization_msgs::Marker target = box;
  target.ns = "target";
  target.type = visualization_msgs::Marker::SPHERE;
  target.points.clear();
  target.pose.position.x = plan.scenario.boundary.target_east_m;
  target.pose.position.y = plan.scenario.boundary.target_north_m;
  target.pose.position.z = plan.scenario.boundary.target_altitude_m;
  target.scale.x = target.scale.y = target.scale.z = 3000.0;
  target.color.r = 0.1;
  target.color.g = 0.9;
  target.color.b = 0.1;
  target.color.a = 1.0;
  arr.markers.push_back(target);

  visualization_msgs::Marker path = box;
  path.ns = "path";
  path.type = visualization_msgs::Marker::LINE_STRIP;
  path.points.clear();
  path.scale.x = 300.0;
  const Trajectory& tr = plan.trajectory;
  const std::size_t stride = std::max<std::size_t>(1, tr.size() / 2000);
  for (std::size_t k = 0; k < tr.size(); k += stride) {
    path.points.push_back(toEnuPoint(tr.states[k]));
    std_msgs::ColorRGBA col;  // blue at idle, red at full throttle
    col.r = static_cast<float>(tr.controls[k](kThrottle));
    col.g = 0.2f;
    col.b = static_cast<float>(1.0 - tr.controls[k](kThrottle));
    col.a = 1.0f;
    path.colors.push_back(col);
  }
  if (!path.points.empty()) arr.markers.push_back(path);
  return arr;
}

void sampleAt(const PlanResult& plan, double t, State& x, Control& u) {
  const Trajectory& tr = plan.trajectory;
  t = std::max(0.0, std::min(t, tr.time_s.back()));
  const auto it = std::upper_bound(tr.time_s.begin(), tr.time_s.end(), t);
  const std::size_t k1 = std::min<std::size_t>(std::max<std::ptrdiff_t>(it - tr.time_s.begin(), 1), tr.size() - 1),
                    k0 = k1 - 1;
  const double w = tr.time_s[k1] > tr.time_s[k0] ? (t - tr.time_s[k0]) / (tr.time_s[k1] - tr.time_s[k0]) : 0.0;
  x = (1 - w) * tr.states[k0] + w * tr.states[k1];
  u = plan.schedule.at(t);
}

ReferenceState toReference(const AirshipDynamics& model, const PlanResult& plan, double t, const std::string& frame_id,
                           const ros::Time& stamp) {
  ReferenceState r;
  r.header = header(stamp, frame_id);
  const Trajectory& tr = plan.trajectory;
  if (tr.empty()) return r;
  t = std::max(0.0, std::min(t, tr.time_s.back()));
  State x;
  Control u;
  sampleAt(plan, t, x, u);
  const FlightQuantities q = model.quantities(x, u);
  r.time_from_start = t;
  r.speed = x(kSpeed);
  r.gamma = x(kGamma);
  r.heading = x(kHeading);
  r.position = toEnuPoint(x);
  r.orientation = toEnuOrientation(x);
  r.inertial_velocity.x = q.inertial_velocity_east_mps;
  r.inertial_velocity.y = q.inertial_velocity_north_mps;
  r.inertial_velocity.z = q.inertial_velocity_up_mps;
  r.throttle = u(kThrottle);
  r.thrust = q.thrust_n;
  r.alpha = u(kAlpha);
  r.bank = u(kBank);
  r.final = t >= tr.time_s.back();
  return r;
}

trajectory_msgs::MultiDOFJointTrajectory toReferenceSetpoint(const AirshipDynamics& model, const PlanResult& plan,
                                                             double t, const std::string& frame_id,
                                                             const ros::Time& stamp) {
  trajectory_msgs::MultiDOFJointTrajectory m;
  m.header = header(stamp, frame_id);
  m.joint_names.push_back(kReferenceFrame);
  if (plan.trajectory.empty()) return m;
  State x;
  Control u;
  sampleAt(plan, t, x, u);
  m.points.push_back(toMultiDofPoint(model, x, u, 0.0));
  return m;
}

geometry_msgs::TransformStamped toReferenceTransform(const ReferenceState& ref) {
  geometry_msgs::TransformStamped tf;
  tf.header = ref.header;
  tf.child_frame_id = kReferenceFrame;
  tf.transform.translation.x = ref.position.x;
  tf.transform.translation.y = ref.position.y;
  tf.transform.translation.z = ref.position.z;
  tf.transform.rotation = ref.orientation;
  return tf;
}

visualization_msgs::Marker toReferenceMarker(const ReferenceState& ref) {
  visualization_msgs::Marker m;
  m.header = ref.header;
  m.ns = "reference";
  m.id = 0;
  m.type = visualization_msgs::Marker::ARROW;
  m.action = visualization_msgs::Marker::ADD;
  m.pose.position = ref.position;
  State x = State::Zero();
  x(kGamma) = ref.gamma;
  x(kHeading) = ref.heading;
  m.pose.orientation = toEnuOrientation(x);
  m.scale.x = 8000.0;  // an airship of 200 m would be invisible at the scale of the airspace
  m.scale.y = m.scale.z = 1500.0;
  m.color.r = 1.0;
  m.color.g = 1.0;
  m.color.b = 0.2;
  m.color.a = 1.0;
  return m;
}

std::uint8_t planStatus(const PlanResult& plan) {
  using R = PlanAscent::Response;
  switch (plan.status) {
    case PlanStatus::kSuccess:
      return plan.success ? R::STATUS_SUCCESS : R::STATUS_VERIFICATION_FAILED;
    case PlanStatus::kInvalidRequest:
      return R::STATUS_INVALID_REQUEST;
    case PlanStatus::kNotConverged:
      return R::STATUS_NOT_CONVERGED;
    case PlanStatus::kVerificationFailed:
      return R::STATUS_VERIFICATION_FAILED;
    case PlanStatus::kTimeout:
      return R::STATUS_TIMEOUT;
    case PlanStatus::kCancelled:
      return R::STATUS_CANCELLED;
  }
  return R::STATUS_NOT_CONVERGED;
}

const char* statusName(std::uint8_t status) {
  using R = PlanAscent::Response;
  switch (status) {
    case R::STATUS_SUCCESS:
      return "SUCCESS";
    case R::STATUS_INVALID_REQUEST:
      return "INVALID_REQUEST";
    case R::STATUS_NOT_CONVERGED:
      return "NOT_CONVERGED";
    case R::STATUS_VERIFICATION_FAILED:
      return "VERIFICATION_FAILED";
    case R::STATUS_TIMEOUT:
      return "TIMEOUT";
    case R::STATUS_BUSY:
      return "BUSY";
    case R::STATUS_CANCELLED:
      return "CANCELLED";
  }
  return "UNKNOWN";
}

PlanAscent::Response toResponse(const AirshipDynamics& model, const PlanResult& plan, const std::string& frame_id,
                                const ros::Time& start) {
  PlanAscent::Response res;
  res.success = plan.success;
  res.status = planStatus(plan);
  res.status_text = toString(plan.solver_status);
  res.message = plan.message;
  res.path = toPath(plan.trajectory, frame_id, start);
  res.controls = toPlanControls(model, plan);
  res.trajectory = toTrajectory(model, plan, frame_id, start);
  res.final_time = plan.final_time_s;
  res.energy = plan.energy;
  res.cost = plan.cost;
  res.max_violation = plan.verification.max_violation;
  res.iterations = plan.iterations;
  res.solve_time = plan.solve_time_s;
  return res;
}

PlanAscent::Response notPlanned(std::uint8_t status, const std::string& message, const std::string& frame_id,
                                const ros::Time& stamp) {
  PlanAscent::Response res;
  res.success = false;
  res.status = status;
  res.status_text = statusName(status);
  res.message = message;
  res.path.header = res.trajectory.header = header(stamp, frame_id);
  return res;
}

namespace {

/// Copies a message into another type with the same fields (the same MD5) through its bytes.
template <class To, class From>
To sameFields(const From& from) {
  namespace ser = ros::serialization;
  if (std::strcmp(ros::message_traits::md5sum<To>(), ros::message_traits::md5sum<From>()) != 0)
    throw std::logic_error(std::string(ros::message_traits::datatype<From>()) + " and " +
                           ros::message_traits::datatype<To>() +
                           " no longer have the same fields: keep action/PlanAscent.action and srv/PlanAscent.srv "
                           "in step");
  const std::uint32_t n = ser::serializationLength(from);
  std::vector<std::uint8_t> bytes(n);
  ser::OStream out(bytes.data(), n);
  ser::serialize(out, from);
  To to;
  ser::IStream in(bytes.data(), n);
  ser::deserialize(in, to);
  return to;
}

}  // namespace

PlanAscent::Request toRequest(const PlanAscentGoal& goal) { return sameFields<PlanAscent::Request>(goal); }

PlanAscentResult toResult(const PlanAscent::Response& response) { return sameFields<PlanAscentResult>(response); }

}  // namespace ros_conversions
}  // namespace ascent_planner
