/// @file planner_node.h
/// @brief The roscpp node: the PlanAscent service and action, latched plan topics, the reference
///        stream with its tf frame, and diagnostics.
#pragma once

#include <atomic>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include <actionlib/server/action_server.h>
#include <diagnostic_updater/diagnostic_updater.h>
#include <ros/ros.h>
#include <std_srvs/Trigger.h>
#include <tf2_ros/transform_broadcaster.h>

#include "ascent_planner/PlanAscent.h"
#include "ascent_planner/PlanAscentAction.h"
#include "ascent_planner/WindProfile.h"
#include "ascent_planner/dynamics/airship_dynamics.h"
#include "ascent_planner/io/config_loader.h"
#include "ascent_planner/io/scenario_loader.h"
#include "ascent_planner/planner/ascent_planner.h"

namespace ascent_planner {

/// Private parameters (README "ROS interface" has the table); every one is checked at startup and
/// an unknown one is an error:
///   ~config_file, ~scenarios_file, ~planner_file  the YAML files (default: the package's config/)
///   ~default_scenario  scenario when a request leaves it empty (default: the scenario file's default)
///   ~frame_id          REP 103 ENU frame at the launch site (default "map")
///   ~reference_rate    Hz of ~reference (default 10)
///   ~solver, ~nodes, ~steps, ~refine, ~max_solve_time  override ~planner_file's values when set
///   ~diagnostic_period s between /diagnostics messages (diagnostic_updater's, default 1)
///
/// Busy rule, the same for the service and the action: one solve at a time; a valid request or
/// goal that arrives while a solve runs (including a cancelled one that has not yet returned) is
/// answered at once with STATUS_BUSY (a goal is REJECTED). A bad request is INVALID_REQUEST (a
/// goal REJECTED) whether or not a solve runs.
class PlannerNode {
 public:
  PlannerNode(ros::NodeHandle nh, ros::NodeHandle pnh);
  /// Stops a running action solve at its next iteration and waits for it.
  ~PlannerNode();

 private:
  using ActionServer = actionlib::ActionServer<PlanAscentAction>;
  using GoalHandle = ActionServer::GoalHandle;
  using Progress = std::function<bool(const IterationInfo&)>;

  /// A validated request: everything a solve needs.
  struct Job {
    Scenario scenario;
    PlanOptions options;
    std::shared_ptr<const AirshipDynamics> model;
    bool plan_only = false;
    /// use_initial_state: warm-started from the current plan when it is one to the same station,
    /// on its mesh unless the request sets `nodes`.
    bool replan = false;
    bool keep_mesh = true;
  };
  /// A finished solve, not yet published.
  struct Outcome {
    std::shared_ptr<const PlanResult> result;
    std::shared_ptr<const AirshipDynamics> model;
  };

  /// Reads and checks every private parameter; throws std::invalid_argument naming it.
  void readParameters();
  /// Builds the job of a request; throws std::invalid_argument naming the field.
  Job prepare(const PlanAscent::Request& req) const;
  Scenario scenarioFor(const PlanAscent::Request& req) const;
  /// The busy rule: true if this caller may solve now (then it must call release()).
  bool claim(const Job& job);
  void release(const Outcome& outcome);
  /// The one solve path of the service and the action: plans, logs, publishes nothing.
  Outcome solve(const Job& job, const Progress& progress);
  /// Makes a verified plan the published one and (re)starts the stream at `start`; returns the
  /// response with the plan stamped from `start`.
  PlanAscent::Response adopt(const Outcome& outcome, const ros::Time& start);
  /// Publishes ~path, ~trajectory, ~multi_dof_trajectory and ~markers stamped from `start`.
  void publishPlan(const PlanResult& plan, const AirshipDynamics& model, const ros::Time& start);

  bool plan(PlanAscent::Request& req, PlanAscent::Response& res);
  void goalReceived(GoalHandle gh);
  void cancelReceived(GoalHandle gh);
  /// The worker thread of an accepted goal.
  void runGoal(GoalHandle gh, Job job);
  /// Ends the active goal as PREEMPTED unless it has ended already. Caller holds goal_mutex_.
  void endCancelledGoal(const std::string& why);
  void publishFeedback(const ros::WallTimerEvent&);

  bool start(std_srvs::Trigger::Request& req, std_srvs::Trigger::Response& res);
  bool stop(std_srvs::Trigger::Request& req, std_srvs::Trigger::Response& res);
  void publishReference(const ros::TimerEvent&);
  /// ~wind_profile: validates and stores the profile (no solving here); a bad message is
  /// rejected with the field named and the previous profile stays in effect.
  void windProfile(const WindProfile::ConstPtr& msg);
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& status);

  ros::NodeHandle nh_, pnh_;
  PlannerConfig config_;
  ScenarioSet scenarios_;
  PlanOptions defaults_;  ///< ~planner_file with the parameters that override it
  std::string default_scenario_, frame_id_;
  double reference_rate_hz_ = 10.0;
  std::shared_ptr<const AirshipDynamics> base_model_;

  ros::ServiceServer plan_srv_, start_srv_, stop_srv_;
  ros::Subscriber wind_sub_;
  mutable std::mutex wind_mutex_;  ///< guards config_.wind.profiles["current"]
  ros::Publisher path_pub_, traj_pub_, multi_dof_pub_, marker_pub_, ref_pub_, ref_setpoint_pub_, ref_marker_pub_;
  tf2_ros::TransformBroadcaster tf_broadcaster_;
  ros::Timer ref_timer_;

  /// The solve in progress and the last result (busy rule, diagnostics).
  mutable std::mutex state_mutex_;
  bool busy_ = false;
  std::string solving_scenario_;
  ros::WallTime solve_started_;
  IterationInfo progress_;
  bool have_last_result_ = false;
  std::uint8_t last_status_ = 0;
  std::string last_status_text_, last_message_;
  ros::WallTime last_result_time_;

  /// The action: at most one active goal, run on worker_.
  ActionServer action_server_;
  std::mutex goal_mutex_;  ///< guards the goal fields below; taken before state_mutex_
  std::optional<GoalHandle> active_goal_;
  bool goal_ended_ = true;
  std::atomic<bool> cancel_requested_{false};
  std::atomic<bool> shutting_down_{false};
  std::thread worker_;
  ros::WallTimer feedback_timer_;

  std::mutex plan_mutex_;  ///< guards the published plan and the stream below
  std::shared_ptr<const PlanResult> current_plan_;
  std::shared_ptr<const AirshipDynamics> current_model_;
  ros::Time reference_start_;
  bool reference_active_ = false;
  std::deque<ros::WallTime> reference_ticks_;  ///< of the last 2 s, for the measured rate

  diagnostic_updater::Updater diagnostics_;
  ros::WallTimer diagnostics_timer_;
};

}  // namespace ascent_planner
