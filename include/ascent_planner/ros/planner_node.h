/// @file planner_node.h
/// @brief The roscpp node: the PlanAscent service, latched plan topics and the reference stream.
#pragma once

#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include <ros/ros.h>
#include <std_srvs/Trigger.h>

#include "ascent_planner/PlanAscent.h"
#include "ascent_planner/WindProfile.h"
#include "ascent_planner/dynamics/airship_dynamics.h"
#include "ascent_planner/io/config_loader.h"
#include "ascent_planner/io/scenario_loader.h"
#include "ascent_planner/planner/ascent_planner.h"

namespace ascent_planner {

/// Private parameters (relative names):
///   ~config_file      model YAML (default: the package's config/via200.yaml)
///   ~scenarios_file   scenario YAML (default: config/scenarios.yaml)
///   ~default_scenario scenario when a request leaves it empty (default: the file's default)
///   ~frame_id         REP 103 ENU frame at the launch site (default "map")
///   ~reference_rate   Hz of ~reference (default 10)
///   ~nodes, ~steps, ~max_solve_time  discretization and time limit when a request gives 0
class PlannerNode {
 public:
  PlannerNode(ros::NodeHandle nh, ros::NodeHandle pnh);

 private:
  bool plan(PlanAscent::Request& req, PlanAscent::Response& res);
  bool start(std_srvs::Trigger::Request& req, std_srvs::Trigger::Response& res);
  void publishReference(const ros::TimerEvent&);
  /// ~wind_profile: validates and stores the profile (no solving here); a bad message is
  /// rejected with the field named and the previous profile stays in effect.
  void windProfile(const WindProfile::ConstPtr& msg);
  /// Builds the scenario of a request; throws std::invalid_argument naming the field.
  Scenario scenarioFor(const PlanAscent::Request& req) const;

  ros::NodeHandle nh_, pnh_;
  PlannerConfig config_;
  ScenarioSet scenarios_;
  std::string default_scenario_, frame_id_;
  double reference_rate_hz_ = 10.0, default_max_time_s_ = 180.0;
  int default_nodes_ = 41, default_steps_ = 1000;
  int refine_steps_factor_ = 8;  ///< PlanOptions::refine_steps_factor (param ~refine)
  std::shared_ptr<const AirshipDynamics> base_model_;

  ros::ServiceServer plan_srv_, start_srv_;
  ros::Subscriber wind_sub_;
  mutable std::mutex wind_mutex_;  ///< guards config_.wind.profiles["current"]
  ros::Publisher path_pub_, traj_pub_, marker_pub_, ref_pub_, ref_marker_pub_;
  ros::Timer ref_timer_;

  std::mutex solve_mutex_;  ///< held during a solve: a concurrent request is answered BUSY
  std::mutex plan_mutex_;   ///< guards the current plan below
  std::shared_ptr<const PlanResult> current_plan_;
  std::shared_ptr<const AirshipDynamics> current_model_;
  ros::Time reference_start_;
  bool reference_active_ = false;
};

}  // namespace ascent_planner
