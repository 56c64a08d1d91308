// rostest integration tests of the ascent_planner node (launched by test/planner_node.test).
#include <atomic>
#include <cmath>
#include <thread>

#include <gtest/gtest.h>
#include <nav_msgs/Path.h>
#include <ros/ros.h>
#include <std_srvs/Trigger.h>
#include <visualization_msgs/MarkerArray.h>

#include "ascent_planner/PlanAscent.h"
#include "ascent_planner/PlanTrajectory.h"
#include "ascent_planner/ReferenceState.h"
#include "ascent_planner/WindProfile.h"

using ascent_planner::PlanAscent;

namespace {

constexpr double kPi = 3.14159265358979323846;

PlanAscent::Request request(const std::string& scenario) {
  PlanAscent::Request r;
  r.scenario = scenario;
  r.nodes = -1;
  return r;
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

/// The first successful case-1 plan, shared by the tests that need one.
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

}  // namespace

TEST(PlannerNode, PlansCase1WithinThePapersTolerances) {
  const PlanAscent::Response& r = case1();
  ASSERT_TRUE(r.success) << r.message;
  EXPECT_EQ(r.status, PlanAscent::Response::STATUS_SUCCESS);
  expectAtTarget(r);
  EXPECT_LE(r.max_violation, 1e-6);
  EXPECT_EQ(r.path.header.frame_id, "map");
  EXPECT_EQ(r.path.poses.size(), r.trajectory.time_from_start.size());
  EXPECT_NEAR((r.path.poses.back().header.stamp - r.path.header.stamp).toSec(), r.final_time, 1e-3);
  for (std::size_t k = 1; k < r.path.poses.size(); ++k)
    ASSERT_GT(r.path.poses[k].header.stamp, r.path.poses[k - 1].header.stamp);
  EXPECT_EQ(r.controls.time_from_start.size(), 41u);
  EXPECT_NEAR(r.controls.time_from_start.back(), r.final_time, 1e-6);
  EXPECT_GT(r.final_time, 3.5 * 3600.0);
  EXPECT_LT(r.final_time, 5.0 * 3600.0);
}

TEST(PlannerNode, PlansCase2WithinThePapersTolerances) {
  PlanAscent::Request req = request("case2");
  req.max_solve_time = 60.0;
  const PlanAscent::Response r = call(req);
  EXPECT_EQ(r.path.header.frame_id, "map");
  EXPECT_FALSE(r.path.header.stamp.isZero());
  ASSERT_TRUE(r.success) << r.message;
  EXPECT_EQ(r.status, PlanAscent::Response::STATUS_SUCCESS);
  expectAtTarget(r);
  EXPECT_LE(r.max_violation, 1e-6);
  // The jet stream carries it east (ENU x) before it turns back (Sec. V).
  double max_east = 0.0;
  for (const auto& p : r.path.poses) max_east = std::max(max_east, p.pose.position.x);
  EXPECT_GT(max_east, 50000.0);
  EXPECT_LE(max_east, 185000.0);
}

struct BadRequest {
  const char* what;
  const char* field;
  std::function<void(PlanAscent::Request&)> edit;
};

TEST(PlannerNode, BadInputGetsAClearAnswerAndTheNodeLivesOn) {
  const std::vector<BadRequest> bad = {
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
      {"zero nodes", "nodes", [](PlanAscent::Request& r) { r.nodes = 0; }},
      {"absurd nodes", "nodes", [](PlanAscent::Request& r) { r.nodes = 100000; }},
      {"unknown wind profile", "wind", [](PlanAscent::Request& r) { r.wind = "profile:monsoon"; }},
  };
  for (const BadRequest& b : bad) {
    PlanAscent::Request req = request("case1");
    b.edit(req);
    const PlanAscent::Response r = call(req);
    EXPECT_FALSE(r.success) << b.what;
    EXPECT_EQ(r.status, PlanAscent::Response::STATUS_INVALID_REQUEST) << b.what;
    EXPECT_NE(r.message.find(b.field), std::string::npos) << b.what << ": " << r.message;
    EXPECT_EQ(r.path.header.frame_id, "map") << b.what;
  }
  // ...and the next good request succeeds.
  const PlanAscent::Response ok = call(request("case1"));
  EXPECT_TRUE(ok.success) << ok.message;
}

TEST(PlannerNode, LatchedTopicsReachALateSubscriber) {
  ASSERT_TRUE(case1().success);
  ros::NodeHandle nh;
  std::atomic<int> paths{0}, trajs{0}, markers{0};
  auto s1 = nh.subscribe<nav_msgs::Path>("/ascent_planner/path", 1, [&](const nav_msgs::Path::ConstPtr& m) {
    if (!m->poses.empty()) ++paths;
  });
  auto s2 = nh.subscribe<ascent_planner::PlanTrajectory>("/ascent_planner/trajectory", 1,
                                                         [&](const ascent_planner::PlanTrajectory::ConstPtr& m) {
                                                           if (!m->altitude.empty()) ++trajs;
                                                         });
  auto s3 = nh.subscribe<visualization_msgs::MarkerArray>("/ascent_planner/markers", 1,
                                                          [&](const visualization_msgs::MarkerArray::ConstPtr& m) {
                                                            if (m->markers.size() >= 3) ++markers;
                                                          });
  const ros::Time until = ros::Time::now() + ros::Duration(10.0);
  while (ros::Time::now() < until && (paths == 0 || trajs == 0 || markers == 0)) ros::Duration(0.05).sleep();
  EXPECT_GT(paths, 0);
  EXPECT_GT(trajs, 0);
  EXPECT_GT(markers, 0);
}

TEST(PlannerNode, ReferencePublishesAtTheRateAskedAndMatchesThePlan) {
  const PlanAscent::Response& plan = case1();
  ASSERT_TRUE(plan.success);
  ros::NodeHandle nh;
  std::vector<ascent_planner::ReferenceState> got;
  std::mutex m;
  auto sub = nh.subscribe<ascent_planner::ReferenceState>("/ascent_planner/reference", 100,
                                                          [&](const ascent_planner::ReferenceState::ConstPtr& r) {
                                                            std::lock_guard<std::mutex> l(m);
                                                            got.push_back(*r);
                                                          });
  ros::Duration(0.5).sleep();
  ros::ServiceClient start = nh.serviceClient<std_srvs::Trigger>("/ascent_planner/start");
  std_srvs::Trigger trig;
  ASSERT_TRUE(start.call(trig));
  ASSERT_TRUE(trig.response.success) << trig.response.message;
  {
    std::lock_guard<std::mutex> l(m);
    got.clear();
  }
  ros::Duration(3.0).sleep();
  std::lock_guard<std::mutex> l(m);
  ASSERT_GE(got.size(), 40u);  // 20 Hz for 3 s: about 60
  EXPECT_LE(got.size(), 80u);
  const double rate = (got.size() - 1) / (got.back().header.stamp - got.front().header.stamp).toSec();
  EXPECT_NEAR(rate, 20.0, 3.0);
  for (const auto& r : got) {
    ASSERT_LT(r.time_from_start, 10.0);
    // Early in the plan: near the start state of Eq. 24 (8.184 m/s, heading west, at the origin).
    EXPECT_NEAR(r.speed, plan.trajectory.speed.front(), 0.05);
    EXPECT_NEAR(r.position.x, -r.speed * r.time_from_start, 5.0);  // flying west (ENU -x)
    EXPECT_NEAR(r.heading, 1.5 * kPi, 0.05);
    EXPECT_NEAR(r.throttle, plan.controls.throttle.front(), 0.05);
  }
}

TEST(PlannerNode, ReplansFromAMidFlightStateToTheTarget) {
  const PlanAscent::Response& plan = case1();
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
}

TEST(PlannerNode, ASecondRequestDuringASolveIsAnsweredBusy) {
  std::atomic<bool> first_done{false};
  PlanAscent::Response first;
  std::thread th([&] {
    first = call(request("case1"));
    first_done = true;
  });
  ros::Duration(1.0).sleep();
  ASSERT_FALSE(first_done) << "the first solve finished too fast to test concurrency";
  const ros::WallTime t0 = ros::WallTime::now();
  const PlanAscent::Response second = call(request("case1"));
  EXPECT_LT((ros::WallTime::now() - t0).toSec(), 2.0);  // answered at once, not after the solve
  EXPECT_FALSE(second.success);
  EXPECT_EQ(second.status, PlanAscent::Response::STATUS_BUSY);
  EXPECT_NE(second.message.find("busy"), std::string::npos);
  th.join();
  EXPECT_TRUE(first.success) << first.message;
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
  ros::AsyncSpinner spinner(2);
  spinner.start();
  return RUN_ALL_TESTS();
}
