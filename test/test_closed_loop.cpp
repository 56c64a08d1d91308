// rostest of the closed loop (test/closed_loop.test): case 2 flown with LQR and replanning in the
// jet stream x1.2 reaches the station (issue 12's target: 500 m horizontally, 50 m in altitude).
// With a private parameter ~max_excursion_m (test/closed_loop_margin.test: the first plan with
// the margin for a forecast off by 20 %) it also asserts the flight's largest excursion from the
// airspace.
#include <mutex>
#include <optional>

#include <gtest/gtest.h>
#include <ros/ros.h>

#include "ascent_planner/FlightSummary.h"
#include "ascent_planner/TrackingStatus.h"

using ascent_planner::FlightSummary;
using ascent_planner::TrackingStatus;

TEST(ClosedLoop, LqrWithReplanningReachesTheStationInAStrongerJet) {
  ros::NodeHandle nh;
  std::mutex mutex;
  std::optional<FlightSummary> summary;
  std::optional<TrackingStatus> status;
  ros::Subscriber a =
      nh.subscribe<FlightSummary>("airship_sim/flight_summary", 1, [&](const FlightSummary::ConstPtr& m) {
        std::lock_guard<std::mutex> lock(mutex);
        summary = *m;
      });
  ros::Subscriber b =
      nh.subscribe<TrackingStatus>("tracking_controller/status", 10, [&](const TrackingStatus::ConstPtr& m) {
        std::lock_guard<std::mutex> lock(mutex);
        status = *m;
      });
  ros::AsyncSpinner spinner(1);
  spinner.start();
  for (;;) {  // the rostest time limit bounds this
    {
      std::lock_guard<std::mutex> lock(mutex);
      if (summary) break;
      if (status && status->plans == 0 && status->replan_failures > 0) FAIL() << "no plan: " << status->message;
    }
    ros::WallDuration(0.5).sleep();
  }
  ros::WallDuration(0.5).sleep();
  std::lock_guard<std::mutex> lock(mutex);
  EXPECT_LT(summary->final_position_error, 500.0);
  EXPECT_LT(summary->final_altitude_error, 50.0);
  ASSERT_TRUE(status);
  EXPECT_GE(status->replans, 1u);  // the plan made in the x1.0 jet cannot be tracked without them
  EXPECT_TRUE(status->finished);
  double max_excursion_m = 0.0;
  if (ros::NodeHandle("~").getParam("max_excursion_m", max_excursion_m))
    EXPECT_LE(summary->max_airspace_excursion, max_excursion_m);
  RecordProperty("final_position_error_m", std::to_string(summary->final_position_error));
  RecordProperty("max_airspace_excursion_m", std::to_string(summary->max_airspace_excursion));
  RecordProperty("replans", std::to_string(status->replans));
}

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_closed_loop");
  return RUN_ALL_TESTS();
}
