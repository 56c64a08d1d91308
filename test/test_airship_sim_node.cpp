// rostest of airship_sim_node (test/airship_sim.test): the test plays the controller and checks the
// lockstep clock, the integration against the core, saturation (logged once), the end of the flight,
// its summary and the trajectory CSV with the simulated wind.
#include <cmath>
#include <fstream>
#include <mutex>
#include <vector>

#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>

#include "ascent_planner/AirshipState.h"
#include "ascent_planner/ControlCommand.h"
#include "ascent_planner/FlightSummary.h"
#include "ascent_planner/dynamics/rk4_integrator.h"
#include "ascent_planner/io/scenario_loader.h"
#include "ascent_planner/io/trajectory_csv.h"
#include "ascent_planner/sim/sim_wind.h"
#include "flight_test_messages.h"

using namespace ascent_planner;

namespace {

class Harness {
 public:
  Harness() {
    cmd_pub_ = nh_.advertise<ControlCommand>("command", 10);
    spinner_.start();
  }
  template <typename Pred>
  bool waitFor(Pred pred, double seconds = 10.0) {
    return test::waitFor(&mutex_, pred, seconds);
  }
  std::optional<AirshipState> stateAt(double t) {
    std::optional<AirshipState> s;
    waitFor([&] {
      if (const AirshipState* m = test::stampedAt(states_, t)) s = *m;
      return s.has_value();
    });
    return s;
  }
  void command(double stamp, const Control& u, bool final = false) {
    cmd_pub_.publish(flight_conversions::toCommand(u, ros::Time(stamp), final));
  }
  int logCount(const std::string& what) {
    std::lock_guard<std::mutex> lock(mutex_);
    int n = 0;
    for (const auto& l : log_) n += l.find(what) != std::string::npos;
    return n;
  }

  ros::NodeHandle nh_;
  ros::Publisher cmd_pub_;
  std::mutex mutex_;
  std::vector<AirshipState> states_;
  std::vector<nav_msgs::Odometry> odometry_;
  std::vector<rosgraph_msgs::Clock> clock_;
  std::vector<FlightSummary> summary_;
  std::vector<std::string> log_;

 private:
  ros::Subscriber state_sub_ = test::record(nh_, "airship_sim/state", mutex_, states_);
  ros::Subscriber odom_sub_ = test::record(nh_, "airship_sim/odometry", mutex_, odometry_);
  ros::Subscriber clock_sub_ = test::record(nh_, "/clock", mutex_, clock_);
  ros::Subscriber summary_sub_ = test::record(nh_, "airship_sim/flight_summary", mutex_, summary_, 1);
  ros::Subscriber log_sub_ = test::recordLog(nh_, "airship_sim", mutex_, log_);
  ros::AsyncSpinner spinner_{2};
};

using flight_conversions::toState;

}  // namespace

TEST(AirshipSimNode, FliesInLockstepSaturatesAndEndsTheFlight) {
  const PlannerConfig config = loadConfig(std::string(ASCENT_TEST_CONFIG_DIR) + "/via200.yaml");
  const Scenario scenario = loadScenarios(std::string(ASCENT_TEST_CONFIG_DIR) + "/scenarios.yaml", config).get("case2");
  SimWindSpec w;
  w.scale = 1.2;
  const AirshipDynamics truth(config.model, makeSimWind(config.wind, w));
  Harness h;

  // Before the first command the clock stands at 0 and the initial state is published again.
  auto s0 = h.stateAt(0.0);
  ASSERT_TRUE(s0);
  EXPECT_EQ(toState(*s0), scenario.boundary.initial);
  EXPECT_NEAR(s0->wind_east, 1.2 * -0.4127, 1e-3);  // the simulated wind at the airship
  ASSERT_TRUE(h.waitFor([&] { return h.states_.size() >= 2 && !h.odometry_.empty() && !h.clock_.empty(); }));
  EXPECT_DOUBLE_EQ(h.clock_.back().clock.toSec(), 0.0);
  {
    std::lock_guard<std::mutex> lock(h.mutex_);
    const auto& o = h.odometry_.front();
    EXPECT_NEAR(std::abs(o.pose.pose.orientation.z), 1.0, 1e-9);      // heading west: ENU yaw = pi/2 - 3 pi/2
    EXPECT_NEAR(o.twist.twist.linear.x, 8.184 + 1.2 * 0.4127, 1e-3);  // air speed plus the tailwind (w_E < 0)
  }

  // An out-of-range command is saturated (logged once) and flown by RK4 in the simulated wind.
  h.command(0.0, Control(1.5, 0.05, 0.0));
  auto s1 = h.stateAt(1.0);
  ASSERT_TRUE(s1);
  EXPECT_DOUBLE_EQ(s1->throttle, 1.0);
  const Control applied(1.0, 0.05, 0.0);
  const State x1 = rk4Step(truth, scenario.boundary.initial, applied, applied, applied, 1.0);
  EXPECT_LT((toState(*s1) - x1).cwiseAbs().maxCoeff(), 1e-9);
  h.command(1.0, Control(2.0, 0.05, 0.0));
  auto s2 = h.stateAt(2.0);
  ASSERT_TRUE(s2);
  EXPECT_TRUE(h.waitFor([&] { return !h.log_.empty(); }));
  ros::WallDuration(0.3).sleep();
  EXPECT_EQ(h.logCount("saturated (logged once)"), 1);

  // Lockstep: a command that answers another state does not move the clock.
  h.command(7.0, Control(0.5, 0.0, 0.0));
  ros::WallDuration(1.2).sleep();
  EXPECT_FALSE(h.stateAt(3.0).has_value());

  // `final` ends the flight: a summary, the CSV with the simulated wind, the state marked ended.
  h.command(2.0, Control(0.5, 0.0, 0.0), true);
  ASSERT_TRUE(h.waitFor([&] { return !h.summary_.empty(); }));
  const FlightSummary m = h.summary_.front();
  EXPECT_DOUBLE_EQ(m.final_time, 2.0);
  EXPECT_NEAR(m.final_altitude_error, 20000.0 - s2->altitude, 1e-6);
  EXPECT_NEAR(m.final_position_error, std::hypot(s2->north, s2->east), 1e-6);
  EXPECT_DOUBLE_EQ(m.max_airspace_excursion, 0.0);
  ASSERT_FALSE(m.csv.empty());
  ASSERT_TRUE(h.waitFor([&] { return h.states_.back().flight_ended; }));
  std::ifstream csv(m.csv);
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line, kTrajectoryCsvHeader);
  std::vector<std::string> rows;
  while (std::getline(csv, line)) rows.push_back(line);
  ASSERT_EQ(rows.size(), 3u);  // t = 0, 1, 2
  const double wind_east0 = std::stod(rows[0].substr(rows[0].rfind(',') + 1));
  EXPECT_NEAR(wind_east0, truth.wind().at(0.0).east_mps, 1e-6);  // the simulated wind, not the plan's
}

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_airship_sim");
  return RUN_ALL_TESTS();
}
