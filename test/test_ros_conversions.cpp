// Message conversions of the node (no master): frames, the MultiDOFJointTrajectory against the
// Path and the flight model, the reference, the status mapping, and the action / service match.
#include <cmath>
#include <cstring>
#include <iostream>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "ascent_planner/dynamics/simulation.h"
#include "ascent_planner/io/config_loader.h"
#include "ascent_planner/ros/ros_conversions.h"

using namespace ascent_planner;
namespace rc = ascent_planner::ros_conversions;

namespace {

/// A 20-minute climbing, turning flight in the jet stream: a plan's trajectory and schedule.
struct Flight {
  PlannerConfig config = loadConfig(std::string(ASCENT_TEST_CONFIG_DIR) + "/via200.yaml");
  AirshipDynamics model{config.model, makeWind(config.wind, "jet_stream")};
  PlanResult plan;
  Flight() {
    State x0;
    x0 << 8.0, deg2rad(5.0), deg2rad(270.0), 0.0, 0.0, 9000.0;  // into the jet's lower edge
    Control u0, u1;
    u0 << 1.0, deg2rad(4.0), deg2rad(8.0);
    u1 << 0.7, deg2rad(2.0), deg2rad(-8.0);
    plan.schedule = ControlSchedule({0.0, 1200.0}, {u0, u1});
    plan.trajectory = simulate(model, x0, plan.schedule, 1200);  // 1 s steps
    plan.final_time_s = plan.trajectory.time_s.back();
  }
};

const Flight& flight() {
  static const Flight f;
  return f;
}

Eigen::Vector3d vec(const geometry_msgs::Vector3& v) { return {v.x, v.y, v.z}; }
Eigen::Vector3d vec(const geometry_msgs::Point& p) { return {p.x, p.y, p.z}; }
Eigen::Quaterniond quat(const geometry_msgs::Quaternion& q) { return {q.w, q.x, q.y, q.z}; }

}  // namespace

TEST(RosConversions, OrientationFollowsRep103) {
  State x = State::Zero();
  x(kHeading) = deg2rad(270.0);  // west
  Eigen::Vector3d nose = quat(rc::toEnuOrientation(x)) * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(nose.x(), -1.0, 1e-12);  // ENU -x is west
  x(kHeading) = 0.0;                   // north, climbing at 10 deg
  x(kGamma) = deg2rad(10.0);
  nose = quat(rc::toEnuOrientation(x)) * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(nose.y(), std::cos(deg2rad(10.0)), 1e-12);
  EXPECT_NEAR(nose.z(), std::sin(deg2rad(10.0)), 1e-12);
}

TEST(RosConversions, MultiDofTrajectoryMatchesThePathPoseForPose) {
  const Flight& f = flight();
  const ros::Time start(1000.0);
  const nav_msgs::Path path = rc::toPath(f.plan.trajectory, "map", start);
  const auto m = rc::toMultiDofTrajectory(f.model, f.plan, "map", start);
  EXPECT_EQ(m.header.frame_id, "map");
  EXPECT_EQ(m.header.stamp, path.header.stamp);
  ASSERT_EQ(m.joint_names.size(), 1u);
  ASSERT_EQ(m.points.size(), path.poses.size());
  for (std::size_t k = 0; k < m.points.size(); ++k) {
    const auto& p = m.points[k];
    const auto& pose = path.poses[k];
    ASSERT_EQ(p.transforms.size(), 1u);
    ASSERT_EQ(p.velocities.size(), 1u);
    ASSERT_EQ(p.accelerations.size(), 1u);
    EXPECT_EQ(m.header.stamp + p.time_from_start, pose.header.stamp) << k;
    EXPECT_EQ(p.transforms[0].translation.x, pose.pose.position.x) << k;
    EXPECT_EQ(p.transforms[0].translation.y, pose.pose.position.y) << k;
    EXPECT_EQ(p.transforms[0].translation.z, pose.pose.position.z) << k;
    EXPECT_EQ(p.transforms[0].rotation.w, pose.pose.orientation.w) << k;
    EXPECT_EQ(p.transforms[0].rotation.x, pose.pose.orientation.x) << k;
    EXPECT_EQ(p.transforms[0].rotation.y, pose.pose.orientation.y) << k;
    EXPECT_EQ(p.transforms[0].rotation.z, pose.pose.orientation.z) << k;
  }
}

TEST(RosConversions, MultiDofRatesAreTheDerivativesOfTheFlownPoses) {
  // Central differences of the RK4 samples (1 s apart) against the model's rates: velocity,
  // acceleration and angular velocity, all in ENU, through the jet stream's shear.
  const Flight& f = flight();
  const auto m = rc::toMultiDofTrajectory(f.model, f.plan, "map", ros::Time(0.0));
  double max_v = 0.0, max_a = 0.0, max_w = 0.0;
  for (std::size_t k = 1; k + 1 < m.points.size(); k += 7) {
    const auto &a = m.points[k - 1], &b = m.points[k], &c = m.points[k + 1];
    const double dt = (c.time_from_start - a.time_from_start).toSec();
    const Eigen::Vector3d v_fd = (vec(c.transforms[0].translation) - vec(a.transforms[0].translation)) / dt;
    const Eigen::Vector3d a_fd = (vec(c.velocities[0].linear) - vec(a.velocities[0].linear)) / dt;
    // Rotation from a to c in the world frame: q_c q_a^-1 = exp(omega dt).
    const Eigen::AngleAxisd d(quat(c.transforms[0].rotation) * quat(a.transforms[0].rotation).inverse());
    const Eigen::Vector3d w_fd = d.axis() * d.angle() / dt;
    max_v = std::max(max_v, (v_fd - vec(b.velocities[0].linear)).norm());
    max_a = std::max(max_a, (a_fd - vec(b.accelerations[0].linear)).norm() / 1e-3);
    max_w = std::max(max_w, (w_fd - vec(b.velocities[0].angular)).norm() / 1e-5);
  }
  // The second-order error of the differences only (a sign or axis slip would show at the
  // size of the signals below).
  EXPECT_LT(max_v, 1e-4);  // m/s, of speeds ~8-30 m/s
  EXPECT_LT(max_a, 1e-2);  // mm/s^2, of accelerations ~10 mm/s^2
  EXPECT_LT(max_w, 1e-2);  // 1e-5 rad/s, of turn and pitch rates ~10-100e-5 rad/s
  // Not a vacuous comparison: the flight turns, pitches and accelerates.
  double turn = 0.0, pitch = 0.0, accel = 0.0;
  for (const auto& p : m.points) {
    turn = std::max(turn, std::fabs(p.velocities[0].angular.z));
    pitch = std::max(pitch, std::hypot(p.velocities[0].angular.x, p.velocities[0].angular.y));
    accel = std::max(accel, vec(p.accelerations[0].linear).norm());
  }
  EXPECT_GT(turn, 1e-4);
  EXPECT_GT(pitch, 1e-5);
  EXPECT_GT(accel, 1e-2);
  std::cout << "max |v - dx/dt| " << max_v << " m/s, |a - dv/dt| " << max_a << " mm/s^2, |w - dq/dt| " << max_w
            << "e-5 rad/s; largest turn rate " << turn << " rad/s, pitch rate " << pitch << " rad/s, acceleration "
            << accel << " m/s^2\n";
}

TEST(RosConversions, ReferenceSetpointAndTransformAgreeWithTheReference) {
  const Flight& f = flight();
  const ros::Time now(5000.0);
  const double t = 600.5;  // between two steps
  const ReferenceState r = rc::toReference(f.model, f.plan, t, "map", now);
  const auto sp = rc::toReferenceSetpoint(f.model, f.plan, t, "map", now);
  const auto tf = rc::toReferenceTransform(r);
  ASSERT_EQ(sp.points.size(), 1u);
  EXPECT_EQ(sp.header.stamp, now);
  EXPECT_EQ(sp.points[0].time_from_start, ros::Duration(0.0));
  EXPECT_NEAR((vec(sp.points[0].transforms[0].translation) - vec(r.position)).norm(), 0.0, 1e-9);
  EXPECT_NEAR(quat(sp.points[0].transforms[0].rotation).angularDistance(quat(r.orientation)), 0.0, 1e-12);
  EXPECT_NEAR((vec(sp.points[0].velocities[0].linear) - vec(r.inertial_velocity)).norm(), 0.0, 1e-9);
  EXPECT_EQ(tf.header.frame_id, "map");
  EXPECT_EQ(tf.child_frame_id, rc::kReferenceFrame);
  EXPECT_EQ(tf.header.stamp, now);
  EXPECT_NEAR((vec(tf.transform.translation) - vec(r.position)).norm(), 0.0, 1e-12);
  // Between the samples of the path: the reference's orientation is the one of its own state.
  State x = State::Zero();
  x(kGamma) = r.gamma;
  x(kHeading) = r.heading;
  EXPECT_NEAR(quat(rc::toEnuOrientation(x)).angularDistance(quat(r.orientation)), 0.0, 1e-12);
  const std::size_t k = 600;
  EXPECT_NEAR(r.position.z, 0.5 * (f.plan.trajectory.states[k](kAltitude) + f.plan.trajectory.states[k + 1](kAltitude)),
              1e-9);
}

TEST(RosConversions, StatusMappingCoversEveryPlannerOutcome) {
  using R = PlanAscent::Response;
  PlanResult r;
  r.success = true;
  r.status = PlanStatus::kSuccess;
  EXPECT_EQ(rc::planStatus(r), R::STATUS_SUCCESS);
  r.success = false;
  r.status = PlanStatus::kVerificationFailed;
  EXPECT_EQ(rc::planStatus(r), R::STATUS_VERIFICATION_FAILED);
  r.status = PlanStatus::kCancelled;
  EXPECT_EQ(rc::planStatus(r), R::STATUS_CANCELLED);
  r.status = PlanStatus::kTimeout;
  EXPECT_EQ(rc::planStatus(r), R::STATUS_TIMEOUT);
  r.status = PlanStatus::kInvalidRequest;
  EXPECT_EQ(rc::planStatus(r), R::STATUS_INVALID_REQUEST);
  r.status = PlanStatus::kNotConverged;
  EXPECT_EQ(rc::planStatus(r), R::STATUS_NOT_CONVERGED);
  EXPECT_STREQ(rc::statusName(R::STATUS_BUSY), "BUSY");
  EXPECT_STREQ(rc::statusName(R::STATUS_CANCELLED), "CANCELLED");
}

TEST(RosConversions, TheActionHasTheServicesFieldsAndConvertsLosslessly) {
  EXPECT_STREQ(ros::message_traits::md5sum<PlanAscentGoal>(), ros::message_traits::md5sum<PlanAscent::Request>());
  EXPECT_STREQ(ros::message_traits::md5sum<PlanAscentResult>(), ros::message_traits::md5sum<PlanAscent::Response>());
  PlanAscentGoal g;
  g.scenario = "case3";
  g.override_weights = true;
  g.xi = 0.5;
  g.eta = 2.0;
  g.wind = "current";
  g.use_target = true;
  g.target_altitude = 19000.0;
  g.target_gamma = 0.01;
  g.nodes = 61;
  g.steps = 3000;
  g.max_solve_time = 12.5;
  g.plan_only = true;
  g.solver = "ipopt";
  g.site_elevation = 87.0;
  g.airspace_margin = 5000.0;
  const PlanAscent::Request q = rc::toRequest(g);
  EXPECT_EQ(q.scenario, "case3");
  EXPECT_TRUE(q.override_weights);
  EXPECT_EQ(q.xi, 0.5);
  EXPECT_EQ(q.eta, 2.0);
  EXPECT_EQ(q.wind, "current");
  EXPECT_TRUE(q.use_target);
  EXPECT_EQ(q.target_altitude, 19000.0);
  EXPECT_EQ(q.target_gamma, 0.01);
  EXPECT_EQ(q.nodes, 61);
  EXPECT_EQ(q.steps, 3000);
  EXPECT_EQ(q.max_solve_time, 12.5);
  EXPECT_TRUE(q.plan_only);
  EXPECT_EQ(q.solver, "ipopt");
  EXPECT_EQ(q.site_elevation, 87.0);
  EXPECT_EQ(q.airspace_margin, 5000.0);

  const Flight& f = flight();
  PlanResult plan = f.plan;
  plan.success = true;
  plan.status = PlanStatus::kSuccess;
  plan.message = "converged";
  plan.iterations = 42;
  const PlanAscent::Response res = rc::toResponse(f.model, plan, "map", ros::Time(7.0));
  const PlanAscentResult out = rc::toResult(res);
  EXPECT_TRUE(out.success);
  EXPECT_EQ(out.status, PlanAscentResult::STATUS_SUCCESS);
  EXPECT_EQ(out.message, "converged");
  EXPECT_EQ(out.iterations, 42);
  EXPECT_EQ(out.path.poses.size(), plan.trajectory.size());
  EXPECT_EQ(out.path.header.stamp, ros::Time(7.0));
  EXPECT_EQ(out.trajectory.altitude, res.trajectory.altitude);
  EXPECT_EQ(PlanAscentResult::STATUS_CANCELLED, PlanAscent::Response::STATUS_CANCELLED);

  const PlanAscent::Response busy = rc::notPlanned(PlanAscent::Response::STATUS_BUSY, "busy", "map", ros::Time(3.0));
  EXPECT_FALSE(busy.success);
  EXPECT_EQ(busy.status_text, "BUSY");
  EXPECT_EQ(busy.path.header.frame_id, "map");
  EXPECT_EQ(busy.trajectory.header.stamp, ros::Time(3.0));
}
