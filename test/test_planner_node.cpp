// rostest integration tests of the ascent_planner node (launched by test/planner_node.test).
//
// Timing: a default plan takes ~1 s on a 2-core machine. Only the busy and cancel tests need a
// solve that lasts: they use slowRequest(), case 1 on 8000 RK4 steps (8x the default; ~4.7 s,
// its coarse solve 106 iterations of ~0.03 s on 1600 steps, measured on 2026-12-24), so that it
// stays seconds long, while an iteration stays short enough for a cancel to be honoured within
// 0.5 s. On 4000 steps it took 3.8 s before the coarse grids' rows were thinned to every second
// step, 1.4 s since: too short for the cancel test's four feedback messages (every 0.5 s). More
// nodes would slow it too, but SLSQP's dense QP makes one iteration take seconds at 201 nodes,
// longer than the cancel may take.
#include <atomic>
#include <cmath>
#include <iostream>
#include <mutex>
#include <thread>

#include <actionlib/client/simple_action_client.h>
#include <diagnostic_msgs/DiagnosticArray.h>
#include <gtest/gtest.h>
#include <nav_msgs/Path.h>
#include <ros/ros.h>
#include <std_srvs/Trigger.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>
#include <trajectory_msgs/MultiDOFJointTrajectory.h>
#include <visualization_msgs/MarkerArray.h>

#include "ascent_planner/PlanAscent.h"
#include "ascent_planner/PlanAscentAction.h"
#include "ascent_planner/PlanTrajectory.h"
#include "ascent_planner/ReferenceState.h"
#include "ascent_planner/WindProfile.h"

using ascent_planner::PlanAscent;
using ascent_planner::PlanAscentAction;
using ascent_planner::PlanAscentFeedback;
using ascent_planner::PlanAscentGoal;
using ascent_planner::PlanAscentResult;
using ascent_planner::ReferenceState;
using Client = actionlib::SimpleActionClient<PlanAscentAction>;
using actionlib::SimpleClientGoalState;
using Response = PlanAscent::Response;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr const char* kAction = "/ascent_planner/plan_ascent";

PlanAscent::Request request(const std::string& scenario) {
  PlanAscent::Request r;
  r.scenario = scenario;  // every other field left out: the node's defaults
  return r;
}

/// A request whose solve lasts (see the file comment); plan_only, so that it never replaces the
/// published plan even if it converges.
PlanAscent::Request slowRequest() {
  PlanAscent::Request r = request("case1");
  r.nodes = 41;
  r.steps = 8000;
  r.plan_only = true;
  return r;
}

/// The goal of the same fields (the node checks that the two definitions agree).
PlanAscentGoal goalOf(const PlanAscent::Request& r) {
  PlanAscentGoal g;
  g.scenario = r.scenario;
  g.override_weights = r.override_weights;
  g.xi = r.xi;
  g.eta = r.eta;
  g.wind = r.wind;
  g.hold_wind = r.hold_wind;
  g.use_initial_state = r.use_initial_state;
  g.initial_speed = r.initial_speed;
  g.initial_gamma = r.initial_gamma;
  g.initial_heading = r.initial_heading;
  g.initial_north = r.initial_north;
  g.initial_east = r.initial_east;
  g.initial_altitude = r.initial_altitude;
  g.use_target = r.use_target;
  g.target_altitude = r.target_altitude;
  g.target_north = r.target_north;
  g.target_east = r.target_east;
  g.target_heading = r.target_heading;
  g.target_gamma = r.target_gamma;
  g.nodes = r.nodes;
  g.steps = r.steps;
  g.max_solve_time = r.max_solve_time;
  g.plan_only = r.plan_only;
  g.solver = r.solver;
  g.site_elevation = r.site_elevation;
  g.airspace_margin = r.airspace_margin;
  return g;
}

PlanAscent::Response call(PlanAscent::Request req) {
  ros::NodeHandle nh;
  EXPECT_TRUE(ros::service::waitForService("plan_ascent", ros::Duration(30.0)));
  ros::ServiceClient client = nh.serviceClient<PlanAscent>("plan_ascent");
  PlanAscent srv;
  srv.request = req;
  EXPECT_TRUE(client.call(srv));
  return srv.response;
}

bool trigger(const std::string& service, std::string* message = nullptr) {
  ros::NodeHandle nh;
  EXPECT_TRUE(ros::service::waitForService(service, ros::Duration(30.0)));
  ros::ServiceClient c = nh.serviceClient<std_srvs::Trigger>(service);
  std_srvs::Trigger t;
  EXPECT_TRUE(c.call(t));
  if (message) *message = t.response.message;
  return t.response.success;
}

/// The first case-1 plan of a request with only `scenario` set, shared by the tests that need one.
const PlanAscent::Response& case1() {
  static const PlanAscent::Response r = call(request("case1"));
  return r;
}

void expectAtTarget(const PlanAscent::Response& r) {
  ASSERT_FALSE(r.path.poses.empty());
  const auto& p = r.path.poses.back().pose.position;  // ENU: x east, y north, z up
  EXPECT_NEAR(p.x, 0.0, 0.1);
  EXPECT_NEAR(p.y, 0.0, 0.1);
  EXPECT_NEAR(p.z, 20000.0, 0.1);
  const auto& t = r.trajectory;
  ASSERT_FALSE(t.gamma.empty());
  EXPECT_NEAR(t.gamma.back() * 180.0 / kPi, 0.0, 0.1);
  EXPECT_NEAR(std::remainder(t.heading.back() - 1.5 * kPi, 2 * kPi) * 180.0 / kPi, 0.0, 0.1);
}

/// The latest message on a topic (latched ones reach this late subscriber), or nothing in 10 s.
template <class M>
boost::shared_ptr<const M> latest(const std::string& topic, double wait_s = 10.0) {
  ros::NodeHandle nh;
  std::mutex m;
  boost::shared_ptr<const M> got;
  auto sub = nh.subscribe<M>(topic, 1, [&](const boost::shared_ptr<const M>& msg) {
    std::lock_guard<std::mutex> l(m);
    got = msg;
  });
  const ros::WallTime until = ros::WallTime::now() + ros::WallDuration(wait_s);
  while (ros::WallTime::now() < until) {
    {
      std::lock_guard<std::mutex> l(m);
      if (got) return got;
    }
    ros::WallDuration(0.02).sleep();
  }
  return got;
}

/// Collects messages of a topic while alive.
template <class M>
class Recorder {
 public:
  explicit Recorder(const std::string& topic) {
    sub_ = nh_.subscribe<M>(topic, 1000, [this](const boost::shared_ptr<const M>& msg) {
      std::lock_guard<std::mutex> l(m_);
      got_.push_back(*msg);
    });
  }
  std::vector<M> take() {
    std::lock_guard<std::mutex> l(m_);
    std::vector<M> out;
    out.swap(got_);
    return out;
  }

 private:
  ros::NodeHandle nh_;
  std::mutex m_;
  std::vector<M> got_;
  ros::Subscriber sub_;
};

/// The planner's status in /diagnostics: key -> value, and its message in "summary".
std::map<std::string, std::string> diagnostics(double wait_s = 5.0) {
  std::map<std::string, std::string> out;
  const ros::WallTime until = ros::WallTime::now() + ros::WallDuration(wait_s);
  while (out.empty() && ros::WallTime::now() < until) {
    const auto msg = latest<diagnostic_msgs::DiagnosticArray>("/diagnostics", 3.0);
    if (!msg) continue;
    for (const auto& s : msg->status) {
      if (s.name != "ascent_planner: planner") continue;
      out["summary"] = s.message;
      out["level"] = std::to_string(static_cast<int>(s.level));
      for (const auto& kv : s.values) out[kv.key] = kv.value;
    }
  }
  return out;
}

/// Waits until the node reports `state` in /diagnostics (or, with `negate`, any other state).
bool waitForState(const std::string& state, double wait_s, bool negate = false) {
  const ros::WallTime until = ros::WallTime::now() + ros::WallDuration(wait_s);
  while (ros::WallTime::now() < until) {
    const std::string now = diagnostics()["state"];
    if (!now.empty() && (now == state) != negate) return true;
  }
  return false;
}

}  // namespace

TEST(PlannerNode, ACallWithOnlyTheScenarioPlansCase1WithinThePapersTolerances) {
  const PlanAscent::Response& r = case1();  // nodes, steps, max_solve_time left at 0
  ASSERT_TRUE(r.success) << r.message;
  EXPECT_EQ(r.status, Response::STATUS_SUCCESS);
  expectAtTarget(r);
  EXPECT_LE(r.max_violation, 1e-6);
  EXPECT_EQ(r.path.header.frame_id, "map");
  EXPECT_EQ(r.path.poses.size(), r.trajectory.time_from_start.size());
  EXPECT_NEAR((r.path.poses.back().header.stamp - r.path.header.stamp).toSec(), r.final_time, 1e-3);
  for (std::size_t k = 1; k < r.path.poses.size(); ++k)
    ASSERT_GT(r.path.poses[k].header.stamp, r.path.poses[k - 1].header.stamp);
  EXPECT_EQ(r.controls.time_from_start.size(), 41u);  // config/planner.yaml's nodes
  EXPECT_EQ(r.path.poses.size(), 8u * 1000u + 1u);    // refine x steps RK4 steps
  EXPECT_NEAR(r.controls.time_from_start.back(), r.final_time, 1e-6);
  EXPECT_GT(r.final_time, 3.5 * 3600.0);
  EXPECT_LT(r.final_time, 5.0 * 3600.0);
}

TEST(PlannerNode, PlansCase2WithinThePapersTolerances) {
  PlanAscent::Request req = request("case2");
  req.nodes = -1;  // the old alias of the default
  req.max_solve_time = 60.0;
  const PlanAscent::Response r = call(req);
  EXPECT_EQ(r.path.header.frame_id, "map");
  EXPECT_FALSE(r.path.header.stamp.isZero());
  ASSERT_TRUE(r.success) << r.message;
  EXPECT_EQ(r.status, Response::STATUS_SUCCESS);
  expectAtTarget(r);
  EXPECT_LE(r.max_violation, 1e-6);
  // The jet stream carries it east (ENU x) before it turns back (Sec. V).
  double max_east = 0.0;
  for (const auto& p : r.path.poses) max_east = std::max(max_east, p.pose.position.x);
  EXPECT_GT(max_east, 50000.0);
  EXPECT_LE(max_east, 185000.0);
}

// airspace_margin moves the north and east bounds inward: case 2's plan, carried 146 km east by the
// jet stream, keeps 70 km inside the 185 km bound (a flight that stays in the airspace in a jet
// 20 % stronger than the forecast, docs/RESULTS.md "Flying the plan"), at a longer t_f.
TEST(PlannerNode, AnAirspaceMarginKeepsThePlanThatFarInside) {
  PlanAscent::Request req = request("case2");
  req.plan_only = true;
  req.max_solve_time = 60.0;
  req.airspace_margin = 70000.0;
  const PlanAscent::Response r = call(req);
  ASSERT_TRUE(r.success) << r.message;
  expectAtTarget(r);
  double max_east = 0.0;
  for (const auto& p : r.path.poses) max_east = std::max(max_east, p.pose.position.x);
  EXPECT_LE(max_east, 185000.0 - 70000.0 + 1.0);
  EXPECT_GT(max_east, 50000.0);
  EXPECT_GT(r.final_time, 5.2 * 3600.0);  // case 2's own plan: 5.17 h
}

struct BadRequest {
  const char* what;
  const char* field;
  std::function<void(PlanAscent::Request&)> edit;
};

const std::vector<BadRequest>& badRequests() {
  static const std::vector<BadRequest> bad = {
      {"unknown scenario", "scenario", [](PlanAscent::Request& r) { r.scenario = "case9"; }},
      {"NaN weight", "xi",
       [](PlanAscent::Request& r) {
         r.override_weights = true;
         r.xi = NAN;
         r.eta = 0;
       }},
      {"negative weight", "eta",
       [](PlanAscent::Request& r) {
         r.override_weights = true;
         r.xi = 1;
         r.eta = -1;
       }},
      {"target above the ceiling", "target.altitude_m",
       [](PlanAscent::Request& r) {
         r.use_target = true;
         r.target_altitude = 25000;
         r.target_heading = 1.5 * kPi;
       }},
      {"target outside the airspace", "target.east_m",
       [](PlanAscent::Request& r) {
         r.use_target = true;
         r.target_altitude = 20000;
         r.target_east = 300000;
       }},
      {"initial state outside the bounds", "initial_state.altitude_m",
       [](PlanAscent::Request& r) {
         r.use_initial_state = true;
         r.initial_speed = 10;
         r.initial_heading = 1.5 * kPi;
         r.initial_altitude = 30000;
       }},
      {"negative nodes", "nodes", [](PlanAscent::Request& r) { r.nodes = -2; }},
      {"absurd nodes", "nodes", [](PlanAscent::Request& r) { r.nodes = 100000; }},
      {"fewer steps than intervals", "steps",
       [](PlanAscent::Request& r) {
         r.nodes = 101;
         r.steps = 50;
       }},
      {"negative solve time", "max_solve_time", [](PlanAscent::Request& r) { r.max_solve_time = -5; }},
      {"unknown solver", "solver", [](PlanAscent::Request& r) { r.solver = "cplex"; }},
      {"NaN site elevation", "site_elevation", [](PlanAscent::Request& r) { r.site_elevation = NAN; }},
      {"site elevation in orbit", "site_elevation", [](PlanAscent::Request& r) { r.site_elevation = 4e5; }},
      {"unknown wind profile", "wind", [](PlanAscent::Request& r) { r.wind = "profile:monsoon"; }},
      {"negative airspace margin", "airspace_margin", [](PlanAscent::Request& r) { r.airspace_margin = -1.0; }},
      {"NaN airspace margin", "airspace_margin", [](PlanAscent::Request& r) { r.airspace_margin = NAN; }},
      {"airspace margin past the launch site", "airspace_margin",
       [](PlanAscent::Request& r) { r.airspace_margin = 200000.0; }},
  };
  return bad;
}

TEST(PlannerNode, BadInputGetsAClearAnswerAndTheNodeLivesOn) {
  for (const BadRequest& b : badRequests()) {
    PlanAscent::Request req = request("case1");
    b.edit(req);
    const PlanAscent::Response r = call(req);
    EXPECT_FALSE(r.success) << b.what;
    EXPECT_EQ(r.status, Response::STATUS_INVALID_REQUEST) << b.what;
    EXPECT_EQ(r.message.rfind(b.field, 0), 0u) << b.what << ": " << r.message;  // the message starts with it
    EXPECT_EQ(r.path.header.frame_id, "map") << b.what;
  }
  // ...and the next good request succeeds.
  const PlanAscent::Response ok = call(request("case1"));
  EXPECT_TRUE(ok.success) << ok.message;
}

TEST(PlannerNode, BadGoalsAreRejectedWithTheServicesMessages) {
  Client ac(kAction, false);
  ASSERT_TRUE(ac.waitForServer(ros::Duration(30.0)));
  for (const BadRequest& b : badRequests()) {
    PlanAscent::Request req = request("case1");
    b.edit(req);
    ac.sendGoal(goalOf(req));
    ASSERT_TRUE(ac.waitForResult(ros::Duration(10.0))) << b.what;
    EXPECT_EQ(ac.getState(), SimpleClientGoalState::REJECTED) << b.what;
    const auto res = ac.getResult();
    EXPECT_EQ(res->status, PlanAscentResult::STATUS_INVALID_REQUEST) << b.what;
    EXPECT_EQ(res->message.rfind(b.field, 0), 0u) << b.what << ": " << res->message;
    EXPECT_EQ(ac.getState().getText(), res->message) << b.what;
  }
}

TEST(PlannerNode, LatchedTopicsReachALateSubscriber) {
  ASSERT_TRUE(case1().success);
  const auto path = latest<nav_msgs::Path>("/ascent_planner/path");
  const auto traj = latest<ascent_planner::PlanTrajectory>("/ascent_planner/trajectory");
  const auto multi = latest<trajectory_msgs::MultiDOFJointTrajectory>("/ascent_planner/multi_dof_trajectory");
  const auto markers = latest<visualization_msgs::MarkerArray>("/ascent_planner/markers");
  ASSERT_TRUE(path && traj && multi && markers);
  EXPECT_FALSE(path->poses.empty());
  EXPECT_FALSE(traj->altitude.empty());
  EXPECT_FALSE(multi->points.empty());
  EXPECT_GE(markers->markers.size(), 3u);
}

TEST(PlannerNode, MultiDofTrajectoryMatchesThePathPoseByPose) {
  ASSERT_TRUE(case1().success);
  const auto path = latest<nav_msgs::Path>("/ascent_planner/path");
  const auto multi = latest<trajectory_msgs::MultiDOFJointTrajectory>("/ascent_planner/multi_dof_trajectory");
  const auto traj = latest<ascent_planner::PlanTrajectory>("/ascent_planner/trajectory");
  ASSERT_TRUE(path && multi && traj);
  EXPECT_EQ(multi->header.frame_id, path->header.frame_id);
  EXPECT_EQ(multi->header.stamp, path->header.stamp);
  EXPECT_EQ(traj->header.stamp, path->header.stamp);
  ASSERT_EQ(multi->joint_names, std::vector<std::string>{"ascent_reference"});
  ASSERT_EQ(multi->points.size(), path->poses.size());
  ASSERT_EQ(multi->points.size(), traj->time_from_start.size());
  for (std::size_t k = 0; k < multi->points.size(); ++k) {
    const auto& p = multi->points[k];
    const auto& pose = path->poses[k].pose;
    ASSERT_EQ(multi->header.stamp + p.time_from_start, path->poses[k].header.stamp) << k;
    ASSERT_EQ(p.transforms.at(0).translation.x, pose.position.x) << k;
    ASSERT_EQ(p.transforms[0].translation.y, pose.position.y) << k;
    ASSERT_EQ(p.transforms[0].translation.z, pose.position.z) << k;
    ASSERT_EQ(p.transforms[0].rotation.x, pose.orientation.x) << k;
    ASSERT_EQ(p.transforms[0].rotation.y, pose.orientation.y) << k;
    ASSERT_EQ(p.transforms[0].rotation.z, pose.orientation.z) << k;
    ASSERT_EQ(p.transforms[0].rotation.w, pose.orientation.w) << k;
    // Inertial velocity: the air-relative climb rate plus no wind in case 1.
    ASSERT_NEAR(p.velocities.at(0).linear.z, traj->climb_rate[k], 1e-9) << k;
    ASSERT_EQ(p.accelerations.size(), 1u) << k;
  }
}

TEST(PlannerNode, StartRestampsThePlanAndTheReferenceFollowsItAtTheRateAsked) {
  const PlanAscent::Response& plan = case1();
  ASSERT_TRUE(plan.success);
  Recorder<ReferenceState> refs("/ascent_planner/reference");
  Recorder<trajectory_msgs::MultiDOFJointTrajectory> setpoints("/ascent_planner/reference_setpoint");
  Recorder<nav_msgs::Path> paths("/ascent_planner/path");
  tf2_ros::Buffer tf_buffer;
  tf2_ros::TransformListener tf_listener(tf_buffer);
  ros::Duration(0.5).sleep();
  paths.take();
  ASSERT_TRUE(trigger("/ascent_planner/start"));
  refs.take();
  setpoints.take();
  ros::Duration(3.0).sleep();
  const auto got = refs.take();
  const auto sps = setpoints.take();
  const auto republished = paths.take();
  ASSERT_GE(got.size(), 40u);  // 20 Hz for 3 s: about 60
  EXPECT_LE(got.size(), 80u);
  const double rate = (got.size() - 1) / (got.back().header.stamp - got.front().header.stamp).toSec();
  EXPECT_NEAR(rate, 20.0, 3.0);
  // ~path is republished, stamped at the stream's start: stamp + time_from_start = now.
  ASSERT_EQ(republished.size(), 1u);
  for (const auto& r : got)
    EXPECT_NEAR((r.header.stamp - republished[0].header.stamp).toSec(), r.time_from_start, 1e-6);
  for (const auto& r : got) {
    ASSERT_LT(r.time_from_start, 10.0);
    // Early in the plan: near the start state of Eq. 24 (8.184 m/s, heading west, at the origin).
    EXPECT_NEAR(r.speed, plan.trajectory.speed.front(), 0.05);
    EXPECT_NEAR(r.position.x, -r.speed * r.time_from_start, 5.0);  // flying west (ENU -x)
    EXPECT_NEAR(r.heading, 1.5 * kPi, 0.05);
    EXPECT_NEAR(r.throttle, plan.controls.throttle.front(), 0.05);
    // ENU orientation: yaw from east = pi/2 - psi, i.e. the nose points west.
    const auto& q = r.orientation;
    EXPECT_NEAR(1.0 - 2.0 * (q.y * q.y + q.z * q.z), std::cos(r.gamma) * std::cos(kPi / 2 - r.heading), 1e-9);
  }
  // The setpoint stream: one point each, the reference's pose and velocity at its stamp.
  ASSERT_GE(sps.size(), 40u);
  for (const auto& sp : sps) {
    ASSERT_EQ(sp.points.size(), 1u);
    EXPECT_EQ(sp.points[0].time_from_start, ros::Duration(0.0));
    EXPECT_NEAR(sp.points[0].velocities.at(0).linear.x, -plan.trajectory.speed.front(), 0.05);
  }
  for (const auto& sp : sps) {  // ...the same instant as a ReferenceState of the same stamp
    for (const auto& r : got)
      if (r.header.stamp == sp.header.stamp) {
        EXPECT_EQ(sp.points[0].transforms[0].translation.x, r.position.x);
        EXPECT_EQ(sp.points[0].transforms[0].rotation.z, r.orientation.z);
      }
  }
  // The tf2 frame ascent_reference follows the reference, under ~frame_id, sample for sample.
  const ReferenceState& last = got.back();
  const geometry_msgs::TransformStamped tf =
      tf_buffer.lookupTransform("map", "ascent_reference", last.header.stamp, ros::Duration(2.0));
  EXPECT_NEAR(tf.transform.translation.x, last.position.x, 1e-9);
  EXPECT_NEAR(tf.transform.translation.y, last.position.y, 1e-9);
  EXPECT_NEAR(tf.transform.translation.z, last.position.z, 1e-9);
  EXPECT_NEAR(tf.transform.rotation.z, last.orientation.z, 1e-9);
  EXPECT_NEAR(tf.transform.rotation.w, last.orientation.w, 1e-9);
}

TEST(PlannerNode, StopEndsTheStreamAndDiagnosticsFollowTheState) {
  ASSERT_TRUE(case1().success);
  Recorder<ReferenceState> refs("/ascent_planner/reference");
  ASSERT_TRUE(trigger("/ascent_planner/start"));
  ros::Duration(1.0).sleep();
  EXPECT_GE(refs.take().size(), 10u);
  std::map<std::string, std::string> d = diagnostics();
  ASSERT_FALSE(d.empty()) << "no ascent_planner status on /diagnostics";
  EXPECT_EQ(d["state"], "streaming");
  EXPECT_EQ(d["last result"], "SUCCESS");
  EXPECT_GE(std::stod(d["last result age (s)"]), 0.0);
  EXPECT_NEAR(std::stod(d["reference rate (Hz)"]), 20.0, 3.0);
  EXPECT_EQ(std::stod(d["reference rate target (Hz)"]), 20.0);

  std::string message;
  ASSERT_TRUE(trigger("/ascent_planner/stop", &message));
  EXPECT_NE(message.find("stopped"), std::string::npos) << message;
  ros::Duration(0.3).sleep();  // one in flight at most
  refs.take();
  ros::Duration(1.5).sleep();
  EXPECT_EQ(refs.take().size(), 0u);
  EXPECT_TRUE(trigger("/ascent_planner/stop", &message));  // stopping a stopped stream is harmless
  EXPECT_NE(message.find("not running"), std::string::npos) << message;
  EXPECT_TRUE(waitForState("idle", 10.0));
}

TEST(PlannerNode, ReplansFromAMidFlightStateToTheTarget) {
  const PlanAscent::Response plan = call(request("case1"));  // the node's current plan now
  ASSERT_TRUE(plan.success);
  const auto& t = plan.trajectory;
  const std::size_t k = t.time_from_start.size() / 2;
  PlanAscent::Request req = request("case1");
  req.use_initial_state = true;
  req.initial_speed = t.speed[k];
  req.initial_gamma = t.gamma[k];
  req.initial_heading = t.heading[k];
  req.initial_north = t.north[k];
  req.initial_east = t.east[k];
  req.initial_altitude = t.altitude[k];
  const PlanAscent::Response r = call(req);
  ASSERT_TRUE(r.success) << r.message;
  expectAtTarget(r);
  EXPECT_NEAR(r.path.poses.front().pose.position.z, t.altitude[k], 1e-6);
  // Bellman: the rest of an optimal plan cannot be beaten by much, nor much worse.
  EXPECT_NEAR(r.final_time, plan.final_time - t.time_from_start[k], 0.1 * plan.final_time);
  // Warm-started from the published plan on its mesh: its nodes from the middle one on.
  const std::size_t nodes = plan.controls.time_from_start.size();
  EXPECT_EQ(r.controls.time_from_start.size(), nodes - (nodes - 1) / 2);
  EXPECT_NEAR(r.controls.time_from_start[1], plan.controls.time_from_start[1], 1.0);
  // A request that sets `nodes` gets them (the plan re-meshed).
  req.nodes = static_cast<int>(nodes);
  const PlanAscent::Response again = call(req);
  ASSERT_TRUE(again.success) << again.message;
  EXPECT_EQ(again.controls.time_from_start.size(), nodes);
}

TEST(PlannerNode, APlanOnlyGoalLeavesThePublishedPlanAndTheStream) {
  ASSERT_TRUE(case1().success);
  ASSERT_TRUE(trigger("/ascent_planner/start"));
  const ros::Time stream_start = ros::Time::now();
  const auto before = latest<nav_msgs::Path>("/ascent_planner/path");  // restamped by ~start
  ASSERT_TRUE(before);
  Client ac(kAction, false);
  ASSERT_TRUE(ac.waitForServer(ros::Duration(30.0)));
  // A what-if unlike the published plan: the rest of case 1's flight from half-way up (as
  // ReplansFromAMidFlightState), or, if that is what is published, case 1 from the ground.
  const bool published_from_ground = before->poses.front().pose.position.z < 1.0;
  const auto& t = case1().trajectory;
  const std::size_t k = t.time_from_start.size() / 2;
  PlanAscentGoal g;
  g.scenario = "case1";
  g.plan_only = true;
  if (published_from_ground) {
    g.use_initial_state = true;
    g.initial_speed = t.speed[k];
    g.initial_gamma = t.gamma[k];
    g.initial_heading = t.heading[k];
    g.initial_north = t.north[k];
    g.initial_east = t.east[k];
    g.initial_altitude = t.altitude[k];
  }
  ac.sendGoal(g);
  ASSERT_TRUE(ac.waitForResult(ros::Duration(300.0)));
  ASSERT_EQ(ac.getState(), SimpleClientGoalState::SUCCEEDED) << ac.getState().getText();
  const auto res = ac.getResult();
  ASSERT_TRUE(res->success) << res->message;
  EXPECT_EQ(res->status, PlanAscentResult::STATUS_SUCCESS);
  EXPECT_NEAR(res->path.poses.front().pose.position.z, published_from_ground ? t.altitude[k] : 0.0, 1e-6);
  // The published plan is the one before, with its stamp; the stream went on from its start.
  const auto after = latest<nav_msgs::Path>("/ascent_planner/path");
  ASSERT_TRUE(after);
  EXPECT_EQ(after->header.stamp, before->header.stamp);
  ASSERT_EQ(after->poses.size(), before->poses.size());
  EXPECT_EQ(after->poses.front().pose.position.z, before->poses.front().pose.position.z);
  EXPECT_EQ(after->poses.back().header.stamp, before->poses.back().header.stamp);
  const auto ref = latest<ReferenceState>("/ascent_planner/reference");
  ASSERT_TRUE(ref);
  EXPECT_NEAR(ref->time_from_start, (ros::Time::now() - stream_start).toSec(), 1.0);
  // ...on the published plan: the reference is where that plan is at its time.
  const ros::Time at = before->header.stamp + ros::Duration(ref->time_from_start);
  std::size_t j = 0;
  while (j + 1 < before->poses.size() && before->poses[j + 1].header.stamp <= at) ++j;
  EXPECT_NEAR(ref->position.x, before->poses[j].pose.position.x, 50.0);
  EXPECT_NEAR(ref->position.z, before->poses[j].pose.position.z, 50.0);
  ASSERT_TRUE(trigger("/ascent_planner/stop"));
}

TEST(PlannerNode, ASecondRequestDuringAServiceSolveIsAnsweredBusy) {
  PlanAscent::Request slow = slowRequest();
  slow.max_solve_time = 3.0;  // the planner's own limit ends it
  std::atomic<bool> first_done{false};
  PlanAscent::Response first;
  std::thread th([&] {
    first = call(slow);
    first_done = true;
  });
  ASSERT_TRUE(waitForState("solving", 10.0));
  ASSERT_FALSE(first_done) << "the first solve finished too fast to test concurrency";
  const ros::WallTime t0 = ros::WallTime::now();
  const PlanAscent::Response second = call(request("case1"));
  EXPECT_LT((ros::WallTime::now() - t0).toSec(), 2.0);  // answered at once, not after the solve
  EXPECT_FALSE(second.success);
  EXPECT_EQ(second.status, Response::STATUS_BUSY);
  EXPECT_NE(second.message.find("busy"), std::string::npos);
  // The same rule for a goal: rejected with BUSY.
  Client ac(kAction, false);
  ASSERT_TRUE(ac.waitForServer(ros::Duration(30.0)));
  ac.sendGoal(goalOf(request("case1")));
  ASSERT_TRUE(ac.waitForResult(ros::Duration(5.0)));
  EXPECT_EQ(ac.getState(), SimpleClientGoalState::REJECTED);
  EXPECT_EQ(ac.getResult()->status, PlanAscentResult::STATUS_BUSY);
  th.join();
  // The time limit holds (the planner's wind-down after it is short).
  EXPECT_TRUE(first.success || first.status == Response::STATUS_TIMEOUT) << first.status << ": " << first.message;
  EXPECT_LT(first.solve_time, slow.max_solve_time + 2.0);
}

TEST(PlannerNode, ActionFeedbackArrivesAndACancelEndsTheSolveWithinHalfASecond) {
  ASSERT_TRUE(case1().success);
  const auto before = latest<nav_msgs::Path>("/ascent_planner/path");
  ASSERT_TRUE(before);
  ASSERT_TRUE(waitForState("solving", 30.0, true));

  Client ac(kAction, false);
  ASSERT_TRUE(ac.waitForServer(ros::Duration(30.0)));
  std::mutex m;
  std::vector<std::pair<ros::WallTime, PlanAscentFeedback>> feedback;
  std::atomic<bool> done{false};
  ros::WallTime done_at;
  PlanAscentGoal g = goalOf(slowRequest());
  g.plan_only = false;  // a cancelled plan must not be published even if it would replace the plan
  g.max_solve_time = 600.0;
  ac.sendGoal(
      g,
      [&](const SimpleClientGoalState&, const boost::shared_ptr<const PlanAscentResult>&) {
        done_at = ros::WallTime::now();
        done = true;
      },
      Client::SimpleActiveCallback(),
      [&](const boost::shared_ptr<const PlanAscentFeedback>& f) {
        std::lock_guard<std::mutex> l(m);
        feedback.emplace_back(ros::WallTime::now(), *f);
      });
  // Feedback at least once a second while it solves, with the planner's progress in it.
  const ros::WallTime until = ros::WallTime::now() + ros::WallDuration(60.0);
  while (!done && ros::WallTime::now() < until) {
    {
      std::lock_guard<std::mutex> l(m);
      if (feedback.size() >= 4 && feedback.back().second.iteration > 0) break;
    }
    ros::WallDuration(0.01).sleep();
  }
  ASSERT_FALSE(done) << "the slow request finished before it could be cancelled: " << ac.getState().getText();
  {
    std::lock_guard<std::mutex> l(m);
    ASSERT_GE(feedback.size(), 4u);
    double longest = 0.0;
    for (std::size_t k = 1; k < feedback.size(); ++k) {
      longest = std::max(longest, (feedback[k].first - feedback[k - 1].first).toSec());
      EXPECT_LE((feedback[k].first - feedback[k - 1].first).toSec(), 1.0) << k;
      EXPECT_GE(feedback[k].second.elapsed, feedback[k - 1].second.elapsed) << k;
    }
    std::cout << feedback.size() << " feedback messages, at most " << longest << " s apart, last at iteration "
              << feedback.back().second.iteration << "\n";
    EXPECT_GT(feedback.back().second.iteration, 0);
    EXPECT_FALSE(feedback.back().second.stage.empty());
    EXPECT_GT(feedback.back().second.max_violation, 0.0);
  }
  // The service follows the busy rule during the goal.
  const PlanAscent::Response busy = call(request("case1"));
  EXPECT_EQ(busy.status, Response::STATUS_BUSY);
  EXPECT_EQ(diagnostics()["state"], "solving");

  const ros::WallTime cancelled_at = ros::WallTime::now();
  ac.cancelGoal();
  ASSERT_TRUE(ac.waitForResult(ros::Duration(10.0)));
  ASSERT_TRUE(done);
  EXPECT_LE((done_at - cancelled_at).toSec(), 0.5);
  std::cout << "cancel -> PREEMPTED result: " << (done_at - cancelled_at).toSec() << " s\n";
  EXPECT_EQ(ac.getState(), SimpleClientGoalState::PREEMPTED);
  EXPECT_EQ(ac.getResult()->status, PlanAscentResult::STATUS_CANCELLED);
  EXPECT_FALSE(ac.getResult()->success);
  // The solve stopped (not just the goal): the node is free again well before the 600 s limit.
  EXPECT_TRUE(waitForState("solving", 15.0, true));
  std::cout << "cancel -> node no longer solving (seen on /diagnostics at 1 Hz): <= "
            << (ros::WallTime::now() - cancelled_at).toSec() << " s\n";
  EXPECT_EQ(diagnostics()["last result"], "CANCELLED");
  // The earlier plan is still the latched one.
  const auto after = latest<nav_msgs::Path>("/ascent_planner/path");
  ASSERT_TRUE(after);
  EXPECT_EQ(after->header.stamp, before->header.stamp);
  EXPECT_EQ(after->poses.size(), before->poses.size());
  // Cancelling the goal that has ended is harmless; the node goes on answering.
  ac.cancelGoal();
  ros::Duration(0.5).sleep();
  EXPECT_EQ(ac.getState(), SimpleClientGoalState::PREEMPTED);
  PlanAscent::Request bad = request("case9");
  EXPECT_EQ(call(bad).status, Response::STATUS_INVALID_REQUEST);
}

TEST(PlannerNode, WindProfileTopicChangesTheNextPlanAndABadOneIsIgnored) {
  ros::NodeHandle nh;
  ros::Publisher pub = nh.advertise<ascent_planner::WindProfile>("/ascent_planner/wind_profile", 1, true);
  ascent_planner::WindProfile good;
  good.source = "test: a light breeze toward the east";
  good.altitude = {0.0, 10000.0, 26000.0};
  good.wind_east = {1.0, 1.5, 2.0};
  good.wind_north = {0.0, 0.0, 0.0};
  pub.publish(good);
  ros::Duration(1.0).sleep();
  // A bad profile (decreasing altitudes) must be rejected; the good one stays in effect.
  ascent_planner::WindProfile bad = good;
  bad.source = "test: broken";
  bad.altitude = {0.0, 10000.0, 5000.0};
  pub.publish(bad);
  ros::Duration(1.0).sleep();
  PlanAscent::Request req = request("case1");
  req.wind = "current";
  const PlanAscent::Response r = call(req);
  ASSERT_FALSE(r.trajectory.wind_east.empty()) << r.message;
  EXPECT_NEAR(r.trajectory.wind_east.front(), 1.0, 1e-9);
  double lo = 1e9, hi = -1e9;
  for (double w : r.trajectory.wind_east) lo = std::min(lo, w), hi = std::max(hi, w);
  EXPECT_GE(lo, 1.0 - 1e-9);  // the breeze, monotone between its levels
  EXPECT_LE(hi, 2.0 + 1e-9);
  EXPECT_GT(hi, 1.4);  // it climbed into the stronger part of the profile
  EXPECT_TRUE(r.success) << r.message;
}

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_planner_node");
  ros::AsyncSpinner spinner(4);
  spinner.start();
  return RUN_ALL_TESTS();
}
