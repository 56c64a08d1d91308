/// @file planner_client.h
/// @brief The tracking controller's only contact with the planner node: plans requested
///        asynchronously from a state (today the /plan_ascent service, ascent_planner/PlanAscent)
///        and plans others requested (the latched ~trajectory topic). When the planner's interface
///        moves (e.g. to an action), only this class changes.
#pragma once

#include <deque>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include <ros/ros.h>

#include "ascent_planner/PlanTrajectory.h"
#include "ascent_planner/WindProfile.h"
#include "ascent_planner/control/tracking_controller.h"
#include "ascent_planner/dynamics/trajectory.h"

namespace ascent_planner {

class PlannerClient {
 public:
  struct Settings {
    std::string service = "/plan_ascent";                     ///< PlanAscent service
    std::string plan_topic = "plan";                          ///< latched PlanTrajectory topic (remapped)
    std::string wind_topic = "/ascent_planner/wind_profile";  ///< the planner's WindProfile input
    std::string scenario;                                     ///< scenario of every request
    double wait_for_service_s = 30.0;                         ///< wall time for the service to appear
    /// Every request's max_solve_time, s (0: the planner's default): the controller's replan lead
    /// time, since a plan that arrives after its start is of no use.
    double max_solve_time_s = 0.0;
  };
  /// The answer to one request.
  struct Answer {
    int id = 0;
    bool success = false;
    std::string message;  ///< the planner's status and message, or the transport error
    Trajectory plan;      ///< the plan's samples (valid when success)
  };
  /// A plan published on the topic that this client did not request.
  struct TopicPlan {
    Trajectory plan;
    double start_time_s = 0.0;  ///< the message's header stamp: the plan's t = 0
    std::string scenario;
  };

  PlannerClient(ros::NodeHandle& nh, const Settings& settings);
  ~PlannerClient();
  PlannerClient(const PlannerClient&) = delete;
  PlannerClient& operator=(const PlannerClient&) = delete;

  /// Starts solving `r` in a worker thread, in the wind of `wind_file` (a CSV profile, read by the
  /// planner) if given, else in the profile last given to publishWindProfile, else in the
  /// scenario's; `airspace_margin_m` is PlanAscent's airspace_margin. False if a request is still
  /// running.
  bool request(const ReplanRequest& r, const std::string& wind_file, bool hold_wind, double airspace_margin_m = 0.0);
  /// Gives the planner a wind profile (its ~wind_profile); later requests without a file use it.
  void publishWindProfile(const WindProfile& m);
  bool busy() const;
  /// The answer, once, when the worker is done; never blocks.
  std::optional<Answer> takeAnswer();
  /// The oldest plan from the topic that is not the echo of one of our own requests.
  std::optional<TopicPlan> takeTopicPlan();

 private:
  void onPlan(const PlanTrajectory::ConstPtr& m);
  static std::string key(const PlanTrajectory& m);

  Settings settings_;
  ros::ServiceClient client_;
  ros::Subscriber plan_sub_;
  ros::Publisher wind_pub_;
  bool profile_published_ = false;
  mutable std::mutex mutex_;
  std::thread worker_;
  bool running_ = false;
  std::optional<Answer> answer_;
  std::deque<PlanTrajectory::ConstPtr> topic_plans_;
  std::deque<std::string> own_keys_;  ///< keys of the plans our requests returned (their topic echoes are dropped)
};

}  // namespace ascent_planner
