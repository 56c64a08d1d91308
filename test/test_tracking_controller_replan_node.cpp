// rostest of tracking_controller_node's replanning (test/tracking_controller_replan.test): the test
// answers /plan_ascent itself, so it sees every request, decides when the answer comes, and checks
// that the controller keeps flying while a request runs, holds the state a replan is due at until
// the answer is in, keeps its plan on a failure, ignores the topic echo of its own plan, forwards a
// new wind profile to the planner and replans in the measured wind.
#include <atomic>
#include <condition_variable>
#include <mutex>
#include <vector>

#include <gtest/gtest.h>
#include <ros/ros.h>

#include "ascent_planner/AirshipState.h"
#include "ascent_planner/ControlCommand.h"
#include "ascent_planner/FeedbackGains.h"
#include "ascent_planner/PlanAscent.h"
#include "ascent_planner/PlanTrajectory.h"
#include "ascent_planner/TrackingStatus.h"
#include "ascent_planner/WindProfile.h"
#include "ascent_planner/dynamics/simulation.h"
#include "ascent_planner/io/scenario_loader.h"
#include "ascent_planner/io/trajectory_csv.h"
#include "ascent_planner/io/wind_profile_loader.h"
#include "flight_test_messages.h"

using namespace ascent_planner;

namespace {

/// The planner as the test plays it: requests are recorded and answered when the test says so.
class FakePlanner {
 public:
  explicit FakePlanner(ros::NodeHandle& nh) {
    srv_ = nh.advertiseService("/plan_ascent", &FakePlanner::plan, this);
    plan_pub_ = nh.advertise<PlanTrajectory>("/ascent_planner/trajectory", 1, true);
    wind_sub_ = test::record(nh, "/ascent_planner/wind_profile", mutex_, winds_, 1);
  }
  /// Lets the oldest waiting request return `response` (publishing its plan first, as the planner does).
  void answer(const PlanAscent::Response& response) {
    std::lock_guard<std::mutex> lock(mutex_);
    answers_.push_back(response);
    cv_.notify_all();
  }
  std::vector<PlanAscent::Request> requests() {
    std::lock_guard<std::mutex> lock(mutex_);
    return requests_;
  }
  std::vector<WindProfile> winds() {
    std::lock_guard<std::mutex> lock(mutex_);
    return winds_;
  }

 private:
  bool plan(PlanAscent::Request& req, PlanAscent::Response& res) {
    std::unique_lock<std::mutex> lock(mutex_);
    requests_.push_back(req);
    cv_.wait(lock, [&] { return !answers_.empty(); });
    res = answers_.front();
    answers_.erase(answers_.begin());
    if (res.success) plan_pub_.publish(res.trajectory);  // the echo the controller must ignore
    return true;
  }
  ros::ServiceServer srv_;
  ros::Publisher plan_pub_;
  ros::Subscriber wind_sub_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::vector<PlanAscent::Request> requests_;
  std::vector<PlanAscent::Response> answers_;
  std::vector<WindProfile> winds_;
};

class Harness {
 public:
  explicit Harness(const AirshipDynamics& model) : model_(model) {
    state_pub_ = nh_.advertise<AirshipState>("state", 10);
    wind_pub_ = nh_.advertise<WindProfile>("tracking_controller/wind_profile", 1, true);
    spinner_.start();
    for (int i = 0; i < 100 && state_pub_.getNumSubscribers() == 0; ++i) ros::WallDuration(0.1).sleep();
  }
  template <typename Pred>
  bool waitFor(Pred pred, double seconds = 10.0) {
    return test::waitFor(nullptr, pred, seconds);
  }
  void state(double t, const State& x, double wind_east = 3.0, double wind_north = -1.0) {
    state_pub_.publish(test::stateMessage(model_, t, x, wind_east, wind_north));
  }
  bool commanded(double t) {
    std::lock_guard<std::mutex> lock(mutex_);
    return test::stampedAt(commands_, t) != nullptr;
  }
  std::size_t gains() {
    std::lock_guard<std::mutex> lock(mutex_);
    return gains_.size();
  }
  TrackingStatus lastStatus() {
    std::lock_guard<std::mutex> lock(mutex_);
    return status_.empty() ? TrackingStatus() : status_.back();
  }

  ros::NodeHandle nh_;
  ros::Publisher state_pub_, wind_pub_;

 private:
  const AirshipDynamics& model_;
  std::mutex mutex_;
  std::vector<ControlCommand> commands_;
  std::vector<FeedbackGains> gains_;
  std::vector<TrackingStatus> status_;
  ros::Subscriber cmd_sub_ = test::record(nh_, "tracking_controller/command", mutex_, commands_);
  ros::Subscriber gains_sub_ = test::record(nh_, "tracking_controller/feedback_gains", mutex_, gains_, 10);
  ros::Subscriber status_sub_ = test::record(nh_, "tracking_controller/status", mutex_, status_);
  ros::AsyncSpinner spinner_{3};
};

}  // namespace

TEST(TrackingControllerNode, ReplansAsynchronouslyAndHoldsTheClockOnlyAtTheSwitch) {
  const PlannerConfig config = loadConfig(std::string(ASCENT_TEST_CONFIG_DIR) + "/via200.yaml");
  const Scenario scenario = loadScenarios(std::string(ASCENT_TEST_CONFIG_DIR) + "/scenarios.yaml", config).get("case2");
  const AirshipDynamics model(config.model, makeWind(config.wind, "jet_stream"));
  const Trajectory plan =
      simulate(model, scenario.boundary.initial, readControlScheduleCsv(ASCENT_TEST_PLAN_CSV), 8000);
  Harness h(model);
  FakePlanner planner(h.nh_);

  // The first state asks for the first plan, from that state; no command before it is in.
  const State x0 = scenario.boundary.initial;
  h.state(0.0, x0);
  ASSERT_TRUE(h.waitFor([&] { return planner.requests().size() == 1; }));
  PlanAscent::Request r = planner.requests()[0];
  EXPECT_TRUE(r.use_initial_state);
  EXPECT_EQ(r.scenario, "case2");
  EXPECT_EQ(r.nodes, -1);
  EXPECT_DOUBLE_EQ(r.max_solve_time, 60.0);  // the replan lead time: a later plan is of no use
  EXPECT_EQ(r.wind, "");                     // nothing measured yet: the scenario's wind
  EXPECT_DOUBLE_EQ(r.initial_speed, x0(kSpeed));
  EXPECT_DOUBLE_EQ(r.initial_heading, x0(kHeading));
  ros::WallDuration(0.3).sleep();
  EXPECT_FALSE(h.commanded(0.0));
  PlanAscent::Response ok;
  ok.success = true;
  ok.status_text = "FTOL_REACHED";
  ok.trajectory = test::planMessage(model, plan, ros::Time(0.0));
  planner.answer(ok);
  ASSERT_TRUE(h.waitFor([&] { return h.commanded(0.0); }));
  ros::WallDuration(0.5).sleep();
  EXPECT_EQ(h.gains(), 1u);  // the plan's topic echo is not adopted a second time
  EXPECT_EQ(h.lastStatus().plans, 1u);

  // A new wind profile: forwarded to the planner and a replan forced at the next state, in the
  // measured wind (3 m/s toward the east, 1 toward the south at the levels flown).
  WindProfile w;
  w.source = "test";
  w.altitude = {0.0, 26000.0};
  w.wind_east = {0.0, 0.0};
  w.wind_north = {0.0, 0.0};
  h.wind_pub_.publish(w);
  ASSERT_TRUE(h.waitFor([&] { return planner.winds().size() == 1; }));
  h.state(1.0, plan.states[0]);
  ASSERT_TRUE(h.waitFor([&] { return planner.requests().size() == 2; }));
  r = planner.requests()[1];
  EXPECT_TRUE(r.use_initial_state);
  ASSERT_EQ(r.wind.rfind("file:", 0), 0u) << r.wind;
  const LoadedWindProfile measured = loadWindProfile(r.wind.substr(5));
  EXPECT_NEAR(measured.wind.east_mps.front(), 3.0, 1e-9);
  EXPECT_NEAR(measured.wind.north_mps.front(), -1.0, 1e-9);
  EXPECT_NEAR(measured.wind.east_mps.back(), 0.0, 1e-9);  // far above: the new profile (the prior)

  // While the planner works the controller keeps flying: states up to the switch are answered.
  EXPECT_TRUE(h.waitFor([&] { return h.commanded(1.0); }));
  for (double t = 2.0; t <= 60.0; t += 1.0) h.state(t, plan.states[0]);
  EXPECT_TRUE(h.waitFor([&] { return h.commanded(60.0); }));
  // The replan starts at t = 61 s (60 s of lead): that state waits for the answer.
  h.state(61.0, plan.states[0]);
  ros::WallDuration(0.5).sleep();
  EXPECT_FALSE(h.commanded(61.0));
  EXPECT_TRUE(h.lastStatus().replan_pending);
  PlanAscent::Response failed;
  failed.success = false;
  failed.status_text = "FTOL_REACHED";
  failed.message = "verification failed";
  planner.answer(failed);
  ASSERT_TRUE(h.waitFor([&] { return h.commanded(61.0); }));  // answered with the plan it kept
  ASSERT_TRUE(h.waitFor([&] { return h.lastStatus().replan_failures == 1; }));
  EXPECT_EQ(h.lastStatus().plans, 1u);
  EXPECT_EQ(h.lastStatus().replans, 0u);
}

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_tracking_controller_replan");
  return RUN_ALL_TESTS();
}
