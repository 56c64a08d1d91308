#include "ascent_planner/ros/planner_node.h"

#include <cmath>
#include <stdexcept>

#include <nav_msgs/Path.h>
#include <visualization_msgs/MarkerArray.h>

#include "ascent_planner/io/trajectory_csv.h"
#include "ascent_planner/ros/ros_conversions.h"

namespace ascent_planner {

namespace {
std::string packageConfigDir() { return ASCENT_DEFAULT_CONFIG_DIR; }
}  // namespace

PlannerNode::PlannerNode(ros::NodeHandle nh, ros::NodeHandle pnh) : nh_(nh), pnh_(pnh) {
  const std::string config_file = pnh_.param<std::string>("config_file", packageConfigDir() + "/via200.yaml");
  const std::string scenarios_file = pnh_.param<std::string>("scenarios_file", packageConfigDir() + "/scenarios.yaml");
  config_ = loadConfig(config_file);  // throws InputError: main() reports it and exits
  scenarios_ = loadScenarios(scenarios_file, config_);
  default_scenario_ = pnh_.param<std::string>("default_scenario", scenarios_.default_name);
  scenarios_.get(default_scenario_);  // throws for an unknown default
  frame_id_ = pnh_.param<std::string>("frame_id", "map");
  reference_rate_hz_ = pnh_.param("reference_rate", 10.0);
  default_nodes_ = pnh_.param("nodes", 41);
  default_steps_ = pnh_.param("steps", 1000);
  refine_steps_factor_ = pnh_.param("refine", 8);
  default_max_time_s_ = pnh_.param("max_solve_time", 180.0);
  if (!(reference_rate_hz_ > 0.0)) throw std::invalid_argument("~reference_rate must be positive");
  // The same range as the command line's --refine.
  if (refine_steps_factor_ < 1 || refine_steps_factor_ > 64)
    throw std::invalid_argument("~refine must be in [1, 64] (got " + std::to_string(refine_steps_factor_) + ")");
  base_model_ = std::make_shared<AirshipDynamics>(config_.model, makeWind(config_.wind, config_.wind.default_model));

  path_pub_ = pnh_.advertise<nav_msgs::Path>("path", 1, true);
  traj_pub_ = pnh_.advertise<PlanTrajectory>("trajectory", 1, true);
  marker_pub_ = pnh_.advertise<visualization_msgs::MarkerArray>("markers", 1, true);
  ref_pub_ = pnh_.advertise<ReferenceState>("reference", 10);
  ref_marker_pub_ = pnh_.advertise<visualization_msgs::Marker>("reference_marker", 10);
  plan_srv_ = nh_.advertiseService("plan_ascent", &PlannerNode::plan, this);
  wind_sub_ = pnh_.subscribe("wind_profile", 1, &PlannerNode::windProfile, this);
  start_srv_ = pnh_.advertiseService("start", &PlannerNode::start, this);
  ref_timer_ = nh_.createTimer(ros::Duration(1.0 / reference_rate_hz_), &PlannerNode::publishReference, this);
  ROS_INFO_STREAM("ascent_planner: " << scenarios_.scenarios.size() << " scenarios from " << scenarios_file
                                     << ", default '" << default_scenario_ << "', frame '" << frame_id_ << "'");
}

void PlannerNode::windProfile(const WindProfile::ConstPtr& m) {
  auto reject = [&](const std::string& why) {
    ROS_ERROR_STREAM("wind_profile from '" << m->source << "' rejected: " << why << "; the previous profile stays");
  };
  if (m->altitude.size() < 2) return reject("altitude needs at least two levels");
  if (m->wind_east.size() != m->altitude.size()) return reject("wind_east must have as many entries as altitude");
  if (m->wind_north.size() != m->altitude.size()) return reject("wind_north must have as many entries as altitude");
  for (std::size_t i = 0; i < m->altitude.size(); ++i) {
    if (!std::isfinite(m->altitude[i]) || !std::isfinite(m->wind_east[i]) || !std::isfinite(m->wind_north[i]))
      return reject("entry " + std::to_string(i) + " is not finite");
    if (i > 0 && !(m->altitude[i] > m->altitude[i - 1]))
      return reject("altitude must strictly increase (entry " + std::to_string(i) + ")");
  }
  WindProfileData p{"current", m->altitude, m->wind_east, m->wind_north};
  std::lock_guard<std::mutex> lock(wind_mutex_);
  config_.wind.profiles["current"] = p;
  ROS_INFO_STREAM("wind_profile: " << m->altitude.size() << " levels from '" << m->source << "' up to "
                                   << m->altitude.back() << " m; requests use it with wind: 'current'");
}

Scenario PlannerNode::scenarioFor(const PlanAscent::Request& req) const {
  const std::string name = req.scenario.empty() ? default_scenario_ : req.scenario;
  Scenario s;
  try {
    s = scenarios_.get(name);
  } catch (const InputError& e) {
    throw std::invalid_argument(std::string("scenario: ") + e.what());
  }
  if (req.override_weights) {
    if (!std::isfinite(req.xi) || req.xi < 0.0) throw std::invalid_argument("xi must be finite and >= 0");
    if (!std::isfinite(req.eta) || req.eta < 0.0) throw std::invalid_argument("eta must be finite and >= 0");
    s.xi = req.xi;
    s.eta = req.eta;
  }
  if (!req.wind.empty()) s.wind = req.wind == "current" ? "profile:current" : req.wind;
  s.hold_wind_above_profile = req.hold_wind;
  if (req.use_initial_state) {
    s.boundary.initial << req.initial_speed, req.initial_gamma, req.initial_heading, req.initial_north,
        req.initial_east, req.initial_altitude;
  }
  if (req.use_target) {
    s.boundary.target_altitude_m = req.target_altitude;
    s.boundary.target_north_m = req.target_north;
    s.boundary.target_east_m = req.target_east;
    s.boundary.target_heading_rad = req.target_heading;
    s.boundary.target_gamma_rad = req.target_gamma;
  }
  std::lock_guard<std::mutex> lock(wind_mutex_);
  if (s.wind == "profile:current" && !config_.wind.profiles.count("current"))
    throw std::invalid_argument("wind: 'current' needs a profile on ~wind_profile first");
  try {
    validateScenario(s, config_);
  } catch (const InputError& e) {  // an unknown wind or a bad profile file
    throw std::invalid_argument(std::string("wind: ") + e.what());
  }
  return s;
}

bool PlannerNode::plan(PlanAscent::Request& req, PlanAscent::Response& res) {
  const ros::Time now = ros::Time::now();
  res.path.header.frame_id = frame_id_;
  res.path.header.stamp = now;
  std::unique_lock<std::mutex> solving(solve_mutex_, std::try_to_lock);
  if (!solving.owns_lock()) {
    res.success = false;
    res.status = PlanAscent::Response::STATUS_BUSY;
    res.status_text = "BUSY";
    res.message = "busy: another plan is being solved; call again when it returns";
    return true;
  }
  Scenario scenario;
  PlanOptions po;
  try {
    scenario = scenarioFor(req);
    po.nodes = req.nodes == -1 ? default_nodes_ : req.nodes;
    po.min_total_steps = req.steps != 0 ? req.steps : default_steps_;
    po.refine_steps_factor = refine_steps_factor_;
    po.max_time_s = req.max_solve_time != 0.0 ? req.max_solve_time : default_max_time_s_;
    if (po.nodes < 3 || po.nodes > 401)
      throw std::invalid_argument("nodes must be in [3, 401] or -1 for the node's default (got " +
                                  std::to_string(po.nodes) + ")");
    if (po.min_total_steps < po.nodes - 1 || po.min_total_steps > 100000)
      throw std::invalid_argument("steps must be in [nodes - 1, 100000] (got " + std::to_string(po.min_total_steps) +
                                  ")");
    if (!std::isfinite(po.max_time_s) || po.max_time_s <= 0.0 || po.max_time_s > 3600.0)
      throw std::invalid_argument("max_solve_time must be in (0, 3600] s");
  } catch (const std::exception& e) {
    res.success = false;
    res.status = PlanAscent::Response::STATUS_INVALID_REQUEST;
    res.status_text = "INVALID_REQUEST";
    res.message = e.what();
    ROS_WARN_STREAM("plan_ascent: invalid request: " << res.message);
    return true;
  }
  WindModelPtr wind;
  {
    std::lock_guard<std::mutex> lock(wind_mutex_);
    wind = makeWind(config_.wind, scenario.wind);
  }
  auto model = std::make_shared<AirshipDynamics>(base_model_->withWind(wind));
  po.on_iteration = [](const IterationInfo& i) {
    ROS_DEBUG_STREAM_THROTTLE(0.5, "plan_ascent: iteration " << i.iteration << " cost " << i.objective << " violation "
                                                             << i.max_violation << " elapsed " << i.elapsed_s << " s");
    return ros::ok();
  };
  ROS_INFO_STREAM("plan_ascent: solving '" << scenario.name << "' (wind " << scenario.wind << ", " << po.nodes
                                           << " nodes)");
  auto result = std::make_shared<PlanResult>(planAscent(*model, scenario, po));

  res.success = result->success;
  res.status_text = result->status;
  res.message = result->message;
  if (result->success)
    res.status = PlanAscent::Response::STATUS_SUCCESS;
  else if (result->status == "INVALID_REQUEST")
    res.status = PlanAscent::Response::STATUS_INVALID_REQUEST;
  else if (result->status == "MAXTIME_REACHED")
    res.status = PlanAscent::Response::STATUS_TIMEOUT;
  else if (result->status == "FTOL_REACHED" || result->status == "XTOL_REACHED" || result->status == "SUCCESS")
    res.status = PlanAscent::Response::STATUS_VERIFICATION_FAILED;
  else
    res.status = PlanAscent::Response::STATUS_NOT_CONVERGED;
  res.path = ros_conversions::toPath(result->trajectory, frame_id_, now);
  res.controls = ros_conversions::toPlanControls(*model, *result);
  res.trajectory = ros_conversions::toTrajectory(*model, *result, frame_id_, now);
  res.final_time = result->final_time_s;
  res.energy = result->energy;
  res.cost = result->cost;
  res.max_violation = result->verification.max_violation;
  res.iterations = result->iterations;
  res.solve_time = result->solve_time_s;
  ROS_INFO_STREAM("plan_ascent: " << (res.success ? "success" : "failure") << " (" << res.status_text << ") t_f = "
                                  << res.final_time / 3600.0 << " h in " << res.solve_time << " s: " << res.message);
  if (result->success) {  // only a verified plan replaces the published one
    path_pub_.publish(res.path);
    traj_pub_.publish(res.trajectory);
    marker_pub_.publish(ros_conversions::toMarkers(*result, frame_id_, now));
    std::lock_guard<std::mutex> lock(plan_mutex_);
    current_plan_ = result;
    current_model_ = model;
    reference_start_ = ros::Time::now();
    reference_active_ = true;
  }
  return true;
}

bool PlannerNode::start(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
  std::lock_guard<std::mutex> lock(plan_mutex_);
  if (!current_plan_) {
    res.success = false;
    res.message = "no plan yet: call plan_ascent first";
    return true;
  }
  reference_start_ = ros::Time::now();
  reference_active_ = true;
  res.success = true;
  res.message = "reference restarted for a plan of " + std::to_string(current_plan_->final_time_s) + " s";
  return true;
}

void PlannerNode::publishReference(const ros::TimerEvent&) {
  std::shared_ptr<const PlanResult> plan;
  std::shared_ptr<const AirshipDynamics> model;
  ros::Time start;
  {
    std::lock_guard<std::mutex> lock(plan_mutex_);
    if (!reference_active_ || !current_plan_) return;
    plan = current_plan_;
    model = current_model_;
    start = reference_start_;
  }
  const ros::Time now = ros::Time::now();
  const double t = (now - start).toSec();
  ReferenceState ref = ros_conversions::toReference(*model, *plan, t, frame_id_, now);
  ref_pub_.publish(ref);
  if (ref_marker_pub_.getNumSubscribers() > 0) ref_marker_pub_.publish(ros_conversions::toReferenceMarker(ref));
  if (ref.final) {
    std::lock_guard<std::mutex> lock(plan_mutex_);
    if (current_plan_ == plan && reference_start_ == start) reference_active_ = false;  // stops at the end of the plan
  }
}

}  // namespace ascent_planner
