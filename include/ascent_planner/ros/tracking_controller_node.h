/// @file tracking_controller_node.h
/// @brief The tracking controller as a roscpp node over the core's TrackingController: commands
///        = the plan's feed-forward + time-varying LQR feedback, replanning through PlannerClient.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include <ros/ros.h>

#include "ascent_planner/AirshipState.h"
#include "ascent_planner/ControlCommand.h"
#include "ascent_planner/WindProfile.h"
#include "ascent_planner/control/tracking_controller.h"
#include "ascent_planner/control/wind_estimator.h"
#include "ascent_planner/io/config_loader.h"
#include "ascent_planner/problem/scenario.h"
#include "ascent_planner/ros/planner_client.h"

namespace ascent_planner {

/// Topics (relative names, remapped by launch/closed_loop.launch):
///   state (sub, AirshipState), plan (sub, PlanTrajectory: plans others requested, flown from
///   their header stamp), ~wind_profile (sub, WindProfile: replan in it), ~command (pub,
///   ControlCommand, one per state), ~feedback_gains (pub latched, FeedbackGains, one per plan),
///   ~status (pub, TrackingStatus).
/// Private parameters:
///   ~config_file, ~scenarios_file, ~scenario (case2): the model, the bounds and the requests
///   ~controller (lqr_replan): open_loop | lqr | lqr_replan
///   ~state_scale [6], ~control_scale [3], ~terminal_weight_s: LqrWeights (SI units, radians)
///   ~replan_position_error, ~replan_altitude_error (m), ~min_replan_interval (s),
///   ~final_approach (s), ~final_position_error, ~final_altitude_error (m), ~final_replan_interval,
///   ~min_replan_horizon, ~replan_lead_time, ~blend_time (s), ~feedback_position_limit,
///   ~feedback_altitude_limit (m): TrackingControllerOptions
///   ~lockstep (true): when a replan is due to start and has not arrived, answer no state until it
///     does (a lockstep simulator then waits, so results do not depend on the planner's speed)
///   ~plan_on_start (true): ask for the first plan from the first state
///   ~state_timeout (2 s wall): after this without a state, hold (re-send) the last command and say so
///   ~estimate_wind (true): replans are made in the wind measured along the flight (the state's
///     wind, binned every ~wind_bin m, 250) blended into the prior (the scenario's wind or the last
///     ~wind_profile), written to ~wind_file (a CSV in the temp directory) and requested as file:
///   ~planner_service (/plan_ascent), ~planner_wind_topic (/ascent_planner/wind_profile), ~hold_wind:
///     PlannerClient's settings
class TrackingControllerNode {
 public:
  TrackingControllerNode(ros::NodeHandle nh, ros::NodeHandle pnh);
  ~TrackingControllerNode();

 private:
  void onState(const AirshipState::ConstPtr& m);
  void onWindProfile(const WindProfile::ConstPtr& m);
  void onTimer(const ros::WallTimerEvent&);
  /// Takes planner answers and topic plans; returns true if a plan was adopted.
  void collectPlans();
  /// With ~wind_uncertainty, the answer to the first plan's request: true when it needs a wind
  /// margin (windMargin) larger than ~first_plan_airspace_margin and the plan was asked for again
  /// with it (the answer to that is flown).
  bool planFirstPlanWithMargin(const ReplanRequest& req, const Trajectory& plan);
  /// Answers the last state if it has not been answered and may be now.
  void serve();
  void adopt(const Trajectory& plan, double start_time_s, const std::string& origin);
  void publishStatus(const ros::Time& stamp, const TrackingOutput* out);
  /// Rebuilds the wind estimate and the controller's model from it (at most once a minute).
  void refreshWindEstimate(double t);
  /// The wind file of the next request (the estimate written to ~wind_file), or "" without one.
  std::string requestWindFile();

  ros::NodeHandle nh_, pnh_;
  PlannerConfig config_;
  Scenario scenario_;
  TrackingControllerOptions options_;
  std::unique_ptr<TrackingController> controller_;
  std::unique_ptr<PlannerClient> planner_;
  std::shared_ptr<const AirshipDynamics> base_model_;
  bool lockstep_ = true, plan_on_start_ = true, hold_wind_ = false;
  /// m: the first plan's airspace_margin (~first_plan_airspace_margin); replans have the scenario's.
  double first_plan_margin_m_ = 0.0;
  /// ~wind_uncertainty: the forecast's strength may be off by this fraction; the first plan is made
  /// again inside the airspace by windMargin's margin when it needs one (0: off).
  double wind_uncertainty_ = 0.0;
  /// The first plan as first planned, while the one with windMargin's margin is being planned (it
  /// is flown if that one fails).
  std::optional<Trajectory> nominal_first_plan_;
  double state_timeout_s_ = 2.0;
  std::string frame_id_;

  ros::Subscriber state_sub_, wind_sub_;
  ros::Publisher command_pub_, gains_pub_, status_pub_;
  ros::WallTimer timer_;

  AirshipState::ConstPtr last_state_;
  bool last_state_answered_ = true;
  ros::WallTime last_state_wall_;
  bool state_lost_reported_ = false;
  std::optional<ControlCommand> last_command_;
  std::optional<TrackingOutput> last_output_;  ///< reported while a state waits for a replan
  std::unique_ptr<WindEstimator> estimator_;
  bool estimate_wind_ = true;
  std::string wind_file_;
  std::optional<WindProfileData> estimated_profile_;
  double estimated_at_ = 0.0;
  std::string forced_replan_reason_;  ///< set by a new wind profile until a request goes out
  std::string last_event_;
  bool first_plan_failed_ = false;
};

}  // namespace ascent_planner
