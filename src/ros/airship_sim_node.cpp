#include "ascent_planner/ros/airship_sim_node.h"

#include <cmath>
#include <stdexcept>

#include <nav_msgs/Odometry.h>
#include <ros/callback_queue.h>
#include <rosgraph_msgs/Clock.h>

#include "ascent_planner/AirshipState.h"
#include "ascent_planner/FlightSummary.h"
#include "ascent_planner/io/scenario_loader.h"
#include "ascent_planner/io/trajectory_csv.h"
#include "ascent_planner/ros/flight_conversions.h"
#include "ascent_planner/ros/package_config.h"
#include "ascent_planner/sim/flight_outcome.h"
#include "ascent_planner/sim/sim_wind.h"

namespace ascent_planner {

AirshipSimNode::AirshipSimNode(ros::NodeHandle nh, ros::NodeHandle pnh) : nh_(nh), pnh_(pnh) {
  const std::string config_file = pnh_.param<std::string>("config_file", packageConfigFile(kModelConfigFile));
  const std::string scenarios_file = pnh_.param<std::string>("scenarios_file", packageConfigFile(kScenariosFile));
  const PlannerConfig config = loadConfig(config_file);  // throws InputError: main() reports it and exits
  const ScenarioSet scenarios = loadScenarios(scenarios_file, config);
  scenario_ = scenarios.get(pnh_.param<std::string>("scenario", scenarios.default_name));
  SimWindSpec wind;
  wind.source = pnh_.param<std::string>("sim_wind", wind.source);
  wind.scale = pnh_.param("wind_scale", wind.scale);
  wind.turbulence_rms_mps = pnh_.param("turbulence", wind.turbulence_rms_mps);
  const int seed = pnh_.param("seed", 0);
  if (seed < 0) throw std::invalid_argument("~seed must be >= 0");
  wind.seed = static_cast<std::uint64_t>(seed);
  WindModelPtr sim_wind = makeSimWind(config.wind, wind);  // a bad file: the planner's line-numbered InputError
  const double step = pnh_.param("step", 1.0);
  control_period_s_ = pnh_.param("control_period", 1.0);
  lockstep_ = pnh_.param("lockstep", true);
  time_factor_ = pnh_.param("time_factor", 0.0);
  command_timeout_s_ = pnh_.param("command_timeout", 300.0);
  resend_period_s_ = pnh_.param("resend_period", 0.5);
  max_flight_time_s_ = pnh_.param("max_flight_time", 43200.0);
  csv_ = pnh_.param<std::string>("csv", "");
  frame_id_ = pnh_.param<std::string>("frame_id", kDefaultFrameId);
  child_frame_id_ = pnh_.param<std::string>("child_frame_id", "airship");
  if (!(control_period_s_ > 0.0 && std::isfinite(control_period_s_)))
    throw std::invalid_argument("~control_period must be positive");
  if (!(time_factor_ >= 0.0 && std::isfinite(time_factor_))) throw std::invalid_argument("~time_factor must be >= 0");
  if (!lockstep_ && !(time_factor_ > 0.0))
    throw std::invalid_argument("~time_factor must be positive when ~lockstep is false");
  if (!(command_timeout_s_ > 0.0)) throw std::invalid_argument("~command_timeout must be positive");
  if (!(resend_period_s_ > 0.0)) throw std::invalid_argument("~resend_period must be positive");
  if (!(max_flight_time_s_ > 0.0)) throw std::invalid_argument("~max_flight_time must be positive");

  auto truth = std::make_shared<AirshipDynamics>(config.model, sim_wind);
  sim_ = std::make_unique<AirshipSimulator>(truth, scenario_.bounds, scenario_.boundary.initial, step);

  clock_pub_ = nh_.advertise<rosgraph_msgs::Clock>("/clock", 10);
  state_pub_ = pnh_.advertise<AirshipState>("state", 10);
  odom_pub_ = pnh_.advertise<nav_msgs::Odometry>("odometry", 10);
  summary_pub_ = pnh_.advertise<FlightSummary>("flight_summary", 1, true);
  command_sub_ = nh_.subscribe("command", 10, &AirshipSimNode::onCommand, this);
  ROS_INFO_STREAM("airship_sim: scenario '" << scenario_.name << "', wind " << sim_wind->name() << ", step " << step
                                            << " s, control period " << control_period_s_ << " s, "
                                            << (lockstep_ ? "lockstep" : "free-running") << ", time factor "
                                            << (time_factor_ > 0.0 ? std::to_string(time_factor_) : "unlimited"));
}

void AirshipSimNode::onCommand(const ControlCommand::ConstPtr& m) { latest_ = m; }

Control AirshipSimNode::admissible(const ControlCommand& m) {
  const Control u = flight_conversions::toControl(m);
  if (!u.allFinite()) {
    if (!warned_nonfinite_) ROS_ERROR("airship_sim: a command is not finite: holding the previous one (logged once)");
    warned_nonfinite_ = true;
    return sim_->appliedCommand();
  }
  SaturationFlags f;
  const Control c = saturate(u, scenario_.bounds, &f);
  auto warn = [](bool hit, bool& warned, const char* what, double value) {
    if (hit && !warned) {
      ROS_WARN("airship_sim: %s %g is out of range: saturated (logged once)", what, value);
      warned = true;
    }
  };
  warn(f.throttle, warned_throttle_, "throttle", u(kThrottle));
  warn(f.alpha, warned_alpha_, "alpha (rad)", u(kAlpha));
  warn(f.bank, warned_bank_, "bank (rad)", u(kBank));
  return c;
}

void AirshipSimNode::publishState() {
  const ros::Time stamp(sim_->time());
  rosgraph_msgs::Clock c;
  c.clock = stamp;
  clock_pub_.publish(c);
  state_pub_.publish(flight_conversions::toAirshipState(sim_->model(), sim_->state(), sim_->appliedCommand(), stamp,
                                                        frame_id_, ended_));
  odom_pub_.publish(flight_conversions::toOdometry(sim_->model(), sim_->state(), stamp, frame_id_, child_frame_id_));
}

void AirshipSimNode::endFlight(const std::string& why) {
  ended_ = true;
  const double wall = flight_start_wall_ ? (ros::WallTime::now() - *flight_start_wall_).toSec() : 0.0;
  const Trajectory flown = sim_->flown();
  const FlightOutcome outcome = flightOutcome(flown, scenario_.boundary, scenario_.bounds);
  std::string written;
  if (!csv_.empty()) {
    try {
      writeTrajectoryCsv(csv_, sim_->model(), flown);
      written = csv_;
    } catch (const InputError& e) {
      ROS_ERROR_STREAM("airship_sim: " << e.what());
    }
  }
  summary_pub_.publish(flight_conversions::toFlightSummaryMsg(outcome, wall, written, ros::Time(sim_->time())));
  publishState();
  ROS_INFO_STREAM("airship_sim: flight ended at t = " << sim_->time() << " s (" << why << ") after " << wall
                                                      << " s wall: " << outcome.final_position_error_m
                                                      << " m from the target, altitude off by "
                                                      << outcome.final_altitude_error_m << " m");
}

void AirshipSimNode::run() {
  ros::CallbackQueue* queue = ros::getGlobalCallbackQueue();
  publishState();
  ros::WallTime published = ros::WallTime::now();
  while (ros::ok() && !ended_) {
    queue->callAvailable(ros::WallDuration(0.001));
    const ros::Time now_stamp(sim_->time());
    bool have = latest_ && (!lockstep_ || latest_->header.stamp == now_stamp);
    const double waited = (ros::WallTime::now() - published).toSec();
    if (!have && lockstep_ && flight_start_wall_ &&
        (waited > command_timeout_s_ || (degraded_ && waited > resend_period_s_))) {
      if (!warned_timeout_)
        ROS_WARN_STREAM("airship_sim: no command for " << waited << " s wall at t = " << sim_->time()
                                                       << " s: holding the last command (said once)");
      warned_timeout_ = degraded_ = true;
      have = true;
    }
    if (!have) {
      if (waited > resend_period_s_) {  // the controller may have missed it, or be busy
        publishState();
        published = ros::WallTime::now();
      }
      continue;
    }
    if (latest_ && latest_->header.stamp == now_stamp) degraded_ = false;
    if (!flight_start_wall_) flight_start_wall_ = ros::WallTime::now();
    const bool fresh = latest_ && latest_->header.stamp == now_stamp;
    if (fresh && latest_->final) {
      endFlight("the controller's plan has ended");
      break;
    }
    sim_->advance(latest_ ? admissible(*latest_) : sim_->appliedCommand(), control_period_s_);
    if (sim_->time() >= max_flight_time_s_) {
      endFlight("max_flight_time reached");
      break;
    }
    if (time_factor_ > 0.0) {  // pace: at most time_factor simulated seconds per wall second
      const ros::WallTime due = *flight_start_wall_ + ros::WallDuration(sim_->time() / time_factor_);
      const ros::WallTime now = ros::WallTime::now();
      if (due > now) (due - now).sleep();
    }
    publishState();
    published = ros::WallTime::now();
  }
  ros::spin();  // keep the latched summary and the last state available until shutdown
}

}  // namespace ascent_planner
