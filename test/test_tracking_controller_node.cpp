// rostest of tracking_controller_node (test/tracking_controller.test): the test publishes the plan
// and the states and checks the commands against the core's TrackingController, the gains, the
// rejection of bad plans and what happens when the state stops arriving.
#include <atomic>
#include <mutex>
#include <vector>

#include <gtest/gtest.h>
#include <ros/ros.h>

#include "ascent_planner/AirshipState.h"
#include "ascent_planner/ControlCommand.h"
#include "ascent_planner/FeedbackGains.h"
#include "ascent_planner/PlanTrajectory.h"
#include "ascent_planner/TrackingStatus.h"
#include "ascent_planner/control/tracking_controller.h"
#include "ascent_planner/dynamics/simulation.h"
#include "ascent_planner/io/scenario_loader.h"
#include "ascent_planner/io/trajectory_csv.h"
#include "flight_test_messages.h"

using namespace ascent_planner;

namespace {

struct Fixture {
  PlannerConfig config = loadConfig(std::string(ASCENT_TEST_CONFIG_DIR) + "/via200.yaml");
  Scenario scenario = loadScenarios(std::string(ASCENT_TEST_CONFIG_DIR) + "/scenarios.yaml", config).get("case2");
  std::shared_ptr<const AirshipDynamics> model =
      std::make_shared<AirshipDynamics>(config.model, makeWind(config.wind, "jet_stream"));
  Trajectory plan = simulate(*model, scenario.boundary.initial, readControlScheduleCsv(ASCENT_TEST_PLAN_CSV), 8000);
};

Fixture& fixture() {
  static Fixture f;
  return f;
}

class Harness {
 public:
  Harness() {
    state_pub_ = nh_.advertise<AirshipState>("state", 10);
    plan_pub_ = nh_.advertise<PlanTrajectory>("plan", 1, true);
    spinner_.start();
    for (int i = 0; i < 100 && (state_pub_.getNumSubscribers() == 0 || cmd_sub_.getNumPublishers() == 0); ++i)
      ros::WallDuration(0.1).sleep();
  }
  template <typename Pred>
  bool waitFor(Pred pred, double seconds = 10.0) {
    return test::waitFor(&mutex_, pred, seconds);
  }
  /// Publishes a state and returns the command that answers it.
  std::optional<ControlCommand> answer(double t, const State& x) {
    state_pub_.publish(test::stateMessage(*fixture().model, t, x));
    std::optional<ControlCommand> c;
    waitFor([&] {
      if (const ControlCommand* m = test::stampedAt(commands_, t)) c = *m;
      return c.has_value();
    });
    return c;
  }
  int commandsFor(double t) {
    std::lock_guard<std::mutex> lock(mutex_);
    int n = 0;
    for (const auto& m : commands_) n += m.header.stamp == ros::Time(t);
    return n;
  }

  ros::NodeHandle nh_;
  ros::Publisher state_pub_, plan_pub_;
  std::mutex mutex_;
  std::vector<ControlCommand> commands_;
  std::vector<FeedbackGains> gains_;
  std::vector<TrackingStatus> status_;
  std::vector<std::string> log_;

 private:
  ros::Subscriber cmd_sub_ = test::record(nh_, "tracking_controller/command", mutex_, commands_);
  ros::Subscriber gains_sub_ = test::record(nh_, "tracking_controller/feedback_gains", mutex_, gains_, 10);
  ros::Subscriber status_sub_ = test::record(nh_, "tracking_controller/status", mutex_, status_);
  ros::Subscriber log_sub_ = test::recordLog(nh_, "tracking_controller", mutex_, log_);
  ros::AsyncSpinner spinner_{2};
};

void expectSameCommand(const ControlCommand& m, const Control& u) {
  EXPECT_NEAR(m.throttle, u(kThrottle), 1e-9);
  EXPECT_NEAR(m.alpha, u(kAlpha), 1e-9);
  EXPECT_NEAR(m.bank, u(kBank), 1e-9);
}

}  // namespace

// One test in order: the node keeps its plan between steps.
TEST(TrackingControllerNode, FliesAPlanFromTheTopicAndHandlesBadInput) {
  Fixture& f = fixture();
  Harness h;
  TrackingControllerOptions o;
  o.mode = TrackingMode::kLqr;
  TrackingController reference(f.model, f.scenario, o);  // the core law the node must reproduce
  reference.adoptPlan(f.plan, 0.0);

  // No plan yet: a state gets no command.
  h.state_pub_.publish(test::stateMessage(*f.model, 0.0, f.plan.states[0]));
  ros::WallDuration(0.5).sleep();
  EXPECT_EQ(h.commandsFor(0.0), 0);

  // The plan on the topic: its gains are published, 3 x 6 per step, the core's values.
  h.plan_pub_.publish(test::planMessage(*f.model, f.plan));
  ASSERT_TRUE(h.waitFor([&] { return !h.gains_.empty(); }));
  {
    const FeedbackGains g = h.gains_.front();
    const TrackingLqr& lqr = *reference.currentLqr();
    ASSERT_EQ(g.time_from_start.size(), lqr.steps());
    ASSERT_EQ(g.gains.size(), 18 * lqr.steps());
    for (std::size_t k : {0u, 3000u, 7999u})
      for (int i = 0; i < 18; ++i)
        EXPECT_NEAR(g.gains[18 * k + i], lqr.gains()[k](i / 6, i % 6),
                    1e-9 * (1.0 + std::abs(lqr.gains()[k](i / 6, i % 6))));
  }

  // On the plan: the feed-forward. Off the plan: the core's feedback, limited and saturated.
  auto c0 = h.answer(0.0, f.plan.states[0]);
  ASSERT_TRUE(c0);
  expectSameCommand(*c0, f.plan.controls[0]);
  EXPECT_FALSE(c0->final);
  State x = reference.currentLqr()->reference(3000.0);
  x(kAltitude) += 60.0;
  x(kNorth) += 500.0;
  x(kHeading) += 0.05;
  auto c1 = h.answer(3000.0, x);
  ASSERT_TRUE(c1);
  expectSameCommand(*c1, reference.update(3000.0, x).command);
  EXPECT_LT(c1->alpha, reference.currentLqr()->feedForward(3000.0)(kAlpha));  // too high: less lift

  // Bad plans are rejected with a log; the previous plan stays.
  Trajectory one;
  one.time_s = {0.0};
  one.states = {f.plan.states[0]};
  one.controls = {f.plan.controls[0]};
  h.plan_pub_.publish(test::planMessage(*f.model, one));
  PlanTrajectory nan = test::planMessage(*f.model, f.plan);
  nan.speed[100] = std::nan("");
  ros::WallDuration(0.3).sleep();
  h.plan_pub_.publish(nan);
  EXPECT_TRUE(h.waitFor([&] {
    int n = 0;
    for (const auto& l : h.log_) n += l.find("rejected") != std::string::npos;
    return n >= 2;
  }));
  auto c2 = h.answer(3001.0, x);
  ASSERT_TRUE(c2);
  expectSameCommand(*c2, reference.update(3001.0, x).command);
  EXPECT_EQ(h.gains_.size(), 1u);

  // The state stops: the last command is held (sent again) and the node says so.
  EXPECT_TRUE(h.waitFor([&] {
    int n = 0;
    for (const auto& m : h.commands_) n += m.header.stamp == ros::Time(3001.0);
    bool said = false;
    for (const auto& l : h.log_) said = said || l.find("holding the last command") != std::string::npos;
    return n >= 2 && said;
  }));

  // Past the plan's end the command carries `final`.
  auto c3 = h.answer(19000.0, f.plan.states.back());
  ASSERT_TRUE(c3);
  EXPECT_TRUE(c3->final);
  ASSERT_TRUE(h.waitFor([&] { return !h.status_.empty() && h.status_.back().finished; }));
  EXPECT_EQ(h.status_.back().plans, 1u);
  EXPECT_EQ(h.status_.back().controller, "lqr");
}

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_tracking_controller");
  return RUN_ALL_TESTS();
}
