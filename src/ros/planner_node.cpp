#include "ascent_planner/ros/planner_node.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>
#include <stdexcept>
#include <type_traits>

#include <nav_msgs/Path.h>
#include <trajectory_msgs/MultiDOFJointTrajectory.h>
#include <visualization_msgs/MarkerArray.h>

#include "ascent_planner/environment/tabulated_wind.h"
#include "ascent_planner/io/planner_defaults.h"
#include "ascent_planner/ros/package_config.h"
#include "ascent_planner/ros/ros_conversions.h"

namespace ascent_planner {

namespace {

using Response = PlanAscent::Response;

void require(const std::string& why, const std::string& name) {
  if (!why.empty()) throw std::invalid_argument(name + ": " + why);
}

double secondsSince(const ros::WallTime& t) { return (ros::WallTime::now() - t).toSec(); }

}  // namespace

PlannerNode::PlannerNode(ros::NodeHandle nh, ros::NodeHandle pnh)
    : nh_(nh),
      pnh_(pnh),
      action_server_(
          pnh_, "plan_ascent", [this](GoalHandle gh) { goalReceived(gh); },
          [this](GoalHandle gh) { cancelReceived(gh); }, false),
      diagnostics_(nh_, pnh_) {
  readParameters();
  base_model_ = std::make_shared<AirshipDynamics>(config_.model, makeWind(config_.wind, config_.wind.default_model));

  path_pub_ = pnh_.advertise<nav_msgs::Path>("path", 1, true);
  traj_pub_ = pnh_.advertise<PlanTrajectory>("trajectory", 1, true);
  multi_dof_pub_ = pnh_.advertise<trajectory_msgs::MultiDOFJointTrajectory>("multi_dof_trajectory", 1, true);
  marker_pub_ = pnh_.advertise<visualization_msgs::MarkerArray>("markers", 1, true);
  ref_pub_ = pnh_.advertise<ReferenceState>("reference", 10);
  ref_setpoint_pub_ = pnh_.advertise<trajectory_msgs::MultiDOFJointTrajectory>("reference_setpoint", 10);
  ref_marker_pub_ = pnh_.advertise<visualization_msgs::Marker>("reference_marker", 10);
  plan_srv_ = nh_.advertiseService("plan_ascent", &PlannerNode::plan, this);
  wind_sub_ = pnh_.subscribe("wind_profile", 1, &PlannerNode::windProfile, this);
  start_srv_ = pnh_.advertiseService("start", &PlannerNode::start, this);
  stop_srv_ = pnh_.advertiseService("stop", &PlannerNode::stop, this);
  ref_timer_ = nh_.createTimer(ros::Duration(1.0 / reference_rate_hz_), &PlannerNode::publishReference, this);
  // Feedback twice a second whatever the iteration rate (the planner's slowest phases report none).
  feedback_timer_ = nh_.createWallTimer(ros::WallDuration(0.5), &PlannerNode::publishFeedback, this);

  diagnostics_.setHardwareID("none");
  diagnostics_.add("planner", this, &PlannerNode::diagnose);
  diagnostics_timer_ =
      nh_.createWallTimer(ros::WallDuration(0.25), [this](const ros::WallTimerEvent&) { diagnostics_.update(); });
  action_server_.start();
  ROS_INFO_STREAM_NAMED(
      "params", "ascent_planner: " << scenarios_.scenarios.size() << " scenarios, default '" << default_scenario_
                                   << "', frame '" << frame_id_ << "', solver " << toString(defaults_.backend) << ", "
                                   << defaults_.nodes << " nodes, " << defaults_.min_total_steps << " steps, refine "
                                   << defaults_.refine_steps_factor << ", max " << defaults_.max_time_s << " s");
}

PlannerNode::~PlannerNode() {
  shutting_down_ = true;  // the running solve's progress callback returns false
  if (worker_.joinable()) worker_.join();
}

void PlannerNode::readParameters() {
  // "plan_ascent" holds actionlib's own parameters of the action server (status_frequency, ...).
  static const std::set<std::string> known = {"config_file", "scenarios_file", "planner_file",   "default_scenario",
                                              "frame_id",    "reference_rate", "solver",         "nodes",
                                              "steps",       "refine",         "max_solve_time", "diagnostic_period",
                                              "plan_ascent"};
  std::vector<std::string> all;
  ros::param::getParamNames(all);
  const std::string prefix = pnh_.getNamespace() + "/";
  for (const std::string& name : all) {
    if (name.rfind(prefix, 0) != 0) continue;
    const std::string key = name.substr(prefix.size());
    if (!known.count(key.substr(0, key.find('/')))) {
      std::string list;
      for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
      throw std::invalid_argument("~" + key + ": unknown parameter (known: " + list + ")");
    }
  }
  // A parameter that is set must have the right type (roscpp itself would round 41.5 to 42);
  // one that is not set keeps its default.
  const auto get = [&](const std::string& name, auto& value, const char* type) {
    using T = std::decay_t<decltype(value)>;
    XmlRpc::XmlRpcValue v;
    if (!pnh_.getParam(name, v)) return false;
    const auto t = v.getType();
    if constexpr (std::is_same_v<T, int>) {
      if (t != XmlRpc::XmlRpcValue::TypeInt) throw std::invalid_argument("~" + name + ": must be " + type);
      value = static_cast<int>(v);
    } else if constexpr (std::is_same_v<T, double>) {
      if (t == XmlRpc::XmlRpcValue::TypeInt)
        value = static_cast<int>(v);
      else if (t == XmlRpc::XmlRpcValue::TypeDouble)
        value = static_cast<double>(v);
      else
        throw std::invalid_argument("~" + name + ": must be " + type);
    } else {
      if (t != XmlRpc::XmlRpcValue::TypeString) throw std::invalid_argument("~" + name + ": must be " + type);
      value = static_cast<std::string>(v);
    }
    return true;
  };
  const auto file = [&](const std::string& name, const std::string& default_name) {
    std::string path;
    return get(name, path, "a string (a file path)") ? path : packageConfigFile(default_name);
  };
  const auto named = [](const std::string& name, const auto& load) {
    try {
      return load();
    } catch (const InputError& e) {
      throw std::invalid_argument("~" + name + ": " + e.what());
    }
  };
  const std::string config_file = file("config_file", kModelConfigFile);
  const std::string scenarios_file = file("scenarios_file", kScenariosFile);
  const std::string planner_file = file("planner_file", kPlannerDefaultsFile);
  config_ = named("config_file", [&] { return loadConfig(config_file); });
  scenarios_ = named("scenarios_file", [&] { return loadScenarios(scenarios_file, config_); });
  defaults_ = named("planner_file", [&] { return loadPlannerDefaults(planner_file); });

  default_scenario_ = scenarios_.default_name;
  get("default_scenario", default_scenario_, "a string");
  named("default_scenario", [&] { return scenarios_.get(default_scenario_); });
  frame_id_ = kDefaultFrameId;
  get("frame_id", frame_id_, "a string");
  if (frame_id_.empty() || frame_id_[0] == '/' || frame_id_ == ros_conversions::kReferenceFrame)
    throw std::invalid_argument("~frame_id: must be a tf2 frame name (not empty, no leading '/', not '" +
                                std::string(ros_conversions::kReferenceFrame) + "'; got '" + frame_id_ + "')");
  get("reference_rate", reference_rate_hz_, "a number (Hz)");
  if (!std::isfinite(reference_rate_hz_) || reference_rate_hz_ <= 0.0 || reference_rate_hz_ > 1000.0)
    throw std::invalid_argument("~reference_rate: must be in (0, 1000] Hz");
  double diagnostic_period = 1.0;
  get("diagnostic_period", diagnostic_period, "a number (s)");
  if (!std::isfinite(diagnostic_period) || diagnostic_period <= 0.0 || diagnostic_period > 60.0)
    throw std::invalid_argument("~diagnostic_period: must be in (0, 60] s");

  std::string solver;
  if (get("solver", solver, "a string")) {
    try {
      defaults_.backend = parseSolverBackend(solver);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string("~solver: ") + e.what());
    }
  }
  get("nodes", defaults_.nodes, "an integer");
  get("steps", defaults_.min_total_steps, "an integer");
  get("refine", defaults_.refine_steps_factor, "an integer");
  get("max_solve_time", defaults_.max_time_s, "a number (s)");
  require(checkNodes(defaults_.nodes), "~nodes");
  require(checkSteps(defaults_.min_total_steps, defaults_.nodes), "~steps");
  require(checkRefine(defaults_.refine_steps_factor), "~refine");
  require(checkMaxSolveTime(defaults_.max_time_s), "~max_solve_time");
  ROS_INFO_STREAM_NAMED(
      "params", "config " << config_file << ", scenarios " << scenarios_file << ", planner defaults " << planner_file);
}

void PlannerNode::windProfile(const WindProfile::ConstPtr& m) {
  auto reject = [&](const std::string& why) {
    ROS_ERROR_STREAM_NAMED(
        "wind", "wind_profile from '" << m->source << "' rejected: " << why << "; the previous profile stays");
  };
  try {  // the same checks as a file's, with the message's field names
    validateWindProfile(m->altitude, m->wind_east, m->wind_north, {"altitude", "wind_east", "wind_north"});
  } catch (const std::invalid_argument& e) {
    return reject(e.what());
  }
  WindProfileData p{"current", m->altitude, m->wind_east, m->wind_north};
  std::lock_guard<std::mutex> lock(wind_mutex_);
  config_.wind.profiles["current"] = p;
  ROS_INFO_STREAM_NAMED("wind", "wind_profile: " << m->altitude.size() << " levels from '" << m->source << "' up to "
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
  if (req.site_elevation != 0.0) {  // 0: not set
    checkSiteElevation(req.site_elevation, "site_elevation");
    s.site_elevation_m = req.site_elevation;
  }
  if (req.airspace_margin != 0.0) tightenAirspace(s, req.airspace_margin);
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

PlannerNode::Job PlannerNode::prepare(const PlanAscent::Request& req) const {
  Job job;
  job.scenario = scenarioFor(req);
  PlanOptions& po = job.options;
  po = defaults_;
  if (req.nodes != 0 && req.nodes != -1) {  // 0 and -1: the node's default
    require(checkNodes(req.nodes), "nodes");
    po.nodes = req.nodes;
  }
  if (req.steps != 0) po.min_total_steps = req.steps;
  require(checkSteps(po.min_total_steps, po.nodes), "steps");
  if (req.max_solve_time != 0.0) {
    require(checkMaxSolveTime(req.max_solve_time), "max_solve_time");
    po.max_time_s = req.max_solve_time;
  }
  if (!req.solver.empty()) {
    try {
      po.backend = parseSolverBackend(req.solver);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string("solver: ") + e.what());
    }
  }
  job.plan_only = req.plan_only;
  job.replan = req.use_initial_state;
  job.keep_mesh = req.nodes == 0 || req.nodes == -1;
  FlightEnvironment environment;
  {
    std::lock_guard<std::mutex> lock(wind_mutex_);
    environment = makeEnvironment(config_, job.scenario);
  }
  job.model = std::make_shared<AirshipDynamics>(base_model_->withEnvironment(environment));
  return job;
}

bool PlannerNode::claim(const Job& job) {
  std::lock_guard<std::mutex> lock(state_mutex_);
  if (busy_) return false;
  busy_ = true;
  solving_scenario_ = job.scenario.name;
  solve_started_ = ros::WallTime::now();
  progress_ = IterationInfo();
  progress_.stage = "setup";
  return true;
}

void PlannerNode::release(const Outcome& o) {
  std::lock_guard<std::mutex> lock(state_mutex_);
  busy_ = false;
  if (!o.result) return;
  have_last_result_ = true;
  last_status_ = ros_conversions::planStatus(*o.result);
  last_status_text_ = toString(o.result->status);
  last_message_ = o.result->message;
  last_result_time_ = ros::WallTime::now();
}

PlannerNode::Outcome PlannerNode::solve(const Job& job, const Progress& progress) {
  PlanOptions po = job.options;
  po.on_iteration = [this, &progress](const IterationInfo& i) {
    ROS_DEBUG_STREAM_THROTTLE_NAMED(0.5, "plan",
                                    "plan_ascent: " << i.stage << " iteration " << i.iteration << " cost "
                                                    << i.objective << " violation " << i.max_violation << " elapsed "
                                                    << i.elapsed_s << " s");
    {
      std::lock_guard<std::mutex> lock(state_mutex_);
      progress_ = i;
      if (progress_.stage.empty()) progress_.stage = "solve";
    }
    return progress(i) && !shutting_down_ && ros::ok();
  };
  if (job.replan) {  // a mid-flight replan to the current plan's station starts from that plan
    std::lock_guard<std::mutex> lock(plan_mutex_);
    const BoundaryConditions* now = current_plan_ ? &current_plan_->scenario.boundary : nullptr;
    const BoundaryConditions& asked = job.scenario.boundary;
    if (now && current_plan_->scenario.name == job.scenario.name && now->target_altitude_m == asked.target_altitude_m &&
        now->target_north_m == asked.target_north_m && now->target_east_m == asked.target_east_m &&
        now->target_heading_rad == asked.target_heading_rad && now->target_gamma_rad == asked.target_gamma_rad)
      po.warm_start = shiftedWarmStart(*current_plan_, asked.initial, job.keep_mesh);
    // The wind the plan was made in: a request in another (a new estimate) continues from it.
    if (po.warm_start && current_model_) po.warm_start->wind = current_model_->environment().wind;
  }
  ROS_INFO_STREAM_NAMED("plan", "plan_ascent: solving '"
                                    << job.scenario.name << "' (wind " << job.scenario.wind << ", "
                                    << (po.warm_start && po.warm_start->nodes ? po.warm_start->nodes : po.nodes)
                                    << " nodes, " << toString(po.backend) << (job.plan_only ? ", plan only" : "")
                                    << (po.warm_start ? ", warm-started from the current plan" : "") << ")");
  Outcome o;
  o.model = job.model;
  o.result = std::make_shared<PlanResult>(planAscent(*job.model, job.scenario, po));
  const PlanResult& r = *o.result;
  ROS_INFO_STREAM_NAMED("plan", "plan_ascent: " << ros_conversions::statusName(ros_conversions::planStatus(r)) << " ("
                                                << toString(r.solver_status) << ") t_f = " << r.final_time_s / 3600.0
                                                << " h in " << r.solve_time_s << " s: " << r.message);
  ROS_INFO_STREAM_NAMED("plan", "plan_ascent: stages: " << stagesSummary(r.stages));
  return o;
}

PlanAscent::Response PlannerNode::adopt(const Outcome& o, const ros::Time& start) {
  publishPlan(*o.result, *o.model, start);
  std::lock_guard<std::mutex> lock(plan_mutex_);
  current_plan_ = o.result;
  current_model_ = o.model;
  reference_start_ = start;
  reference_active_ = true;
  return ros_conversions::toResponse(*o.model, *o.result, frame_id_, start);
}

void PlannerNode::publishPlan(const PlanResult& plan, const AirshipDynamics& model, const ros::Time& start) {
  path_pub_.publish(ros_conversions::toPath(plan.trajectory, frame_id_, start));
  traj_pub_.publish(ros_conversions::toTrajectory(model, plan, frame_id_, start));
  multi_dof_pub_.publish(ros_conversions::toMultiDofTrajectory(model, plan, frame_id_, start));
  marker_pub_.publish(ros_conversions::toMarkers(plan, frame_id_, start));
}

bool PlannerNode::plan(PlanAscent::Request& req, PlanAscent::Response& res) {
  Job job;
  try {
    job = prepare(req);
  } catch (const std::exception& e) {
    res = ros_conversions::notPlanned(Response::STATUS_INVALID_REQUEST, e.what(), frame_id_, ros::Time::now());
    ROS_WARN_STREAM_NAMED("plan", "plan_ascent: invalid request: " << res.message);
    return true;
  }
  if (!claim(job)) {
    res = ros_conversions::notPlanned(Response::STATUS_BUSY,
                                      "busy: another plan is being solved; call again when it returns", frame_id_,
                                      ros::Time::now());
    return true;
  }
  const Outcome o = solve(job, [](const IterationInfo&) { return true; });
  // The stream of a new plan starts now; the published plan and the response carry that stamp.
  const ros::Time now = ros::Time::now();
  res = o.result->success && !job.plan_only ? adopt(o, now)
                                            : ros_conversions::toResponse(*o.model, *o.result, frame_id_, now);
  release(o);
  return true;
}

void PlannerNode::goalReceived(GoalHandle gh) {
  const auto reject = [&](std::uint8_t status, const std::string& why) {
    ROS_WARN_STREAM_NAMED("action", "plan_ascent goal rejected: " << why);
    gh.setRejected(ros_conversions::toResult(ros_conversions::notPlanned(status, why, frame_id_, ros::Time::now())),
                   why);
  };
  Job job;
  try {
    job = prepare(ros_conversions::toRequest(*gh.getGoal()));
  } catch (const std::exception& e) {
    return reject(Response::STATUS_INVALID_REQUEST, e.what());
  }
  if (!claim(job)) return reject(Response::STATUS_BUSY, "busy: another plan is being solved; send it again later");
  if (worker_.joinable()) worker_.join();  // the previous goal's thread, already past release()
  {
    std::lock_guard<std::mutex> lock(goal_mutex_);
    gh.setAccepted();
    active_goal_ = gh;
    goal_ended_ = false;
    cancel_requested_ = false;
  }
  worker_ = std::thread(&PlannerNode::runGoal, this, gh, std::move(job));
}

void PlannerNode::cancelReceived(GoalHandle gh) {
  std::lock_guard<std::mutex> lock(goal_mutex_);
  // actionlib calls this only for a goal that has not ended; anything but the active goal is
  // harmless to ignore.
  if (active_goal_ && !goal_ended_ && *active_goal_ == gh) cancel_requested_ = true;
}

void PlannerNode::endCancelledGoal(const std::string& why) {
  if (goal_ended_) return;
  PlanAscent::Response res = ros_conversions::notPlanned(Response::STATUS_CANCELLED, why, frame_id_, ros::Time::now());
  active_goal_->setCanceled(ros_conversions::toResult(res), why);
  goal_ended_ = true;
  ROS_INFO_STREAM_NAMED("action", "plan_ascent goal cancelled: " << why);
}

void PlannerNode::runGoal(GoalHandle gh, Job job) {
  const Outcome o = solve(job, [this](const IterationInfo& i) {
    if (!cancel_requested_) return true;
    // Stop here: the result is discarded, so the client hears at once, not after the planner's
    // bookkeeping of the abandoned iterate.
    std::lock_guard<std::mutex> lock(goal_mutex_);
    endCancelledGoal("cancelled by the client at iteration " + std::to_string(i.iteration) + " of " +
                     (i.stage.empty() ? std::string("the solve") : i.stage) + "; the published plan stays");
    return false;
  });
  {
    std::lock_guard<std::mutex> lock(goal_mutex_);
    if (cancel_requested_) {  // also when the cancel came after the last iteration
      endCancelledGoal("cancelled by the client; the published plan stays");
    } else if (!goal_ended_) {
      const ros::Time now = ros::Time::now();
      const PlanAscent::Response res = o.result->success && !job.plan_only
                                           ? adopt(o, now)
                                           : ros_conversions::toResponse(*o.model, *o.result, frame_id_, now);
      if (res.success)
        gh.setSucceeded(ros_conversions::toResult(res), res.message);
      else
        gh.setAborted(ros_conversions::toResult(res), res.message);
      goal_ended_ = true;
    }
  }
  release(o);
}

void PlannerNode::publishFeedback(const ros::WallTimerEvent&) {
  std::lock_guard<std::mutex> lock(goal_mutex_);
  if (!active_goal_ || goal_ended_) return;
  PlanAscentFeedback fb;
  {
    std::lock_guard<std::mutex> state(state_mutex_);
    fb.stage = progress_.stage;
    fb.iteration = progress_.iteration;
    fb.cost = progress_.objective;
    fb.max_violation = progress_.max_violation;
    fb.elapsed = secondsSince(solve_started_);
  }
  active_goal_->publishFeedback(fb);
}

bool PlannerNode::start(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
  std::shared_ptr<const PlanResult> plan;
  std::shared_ptr<const AirshipDynamics> model;
  const ros::Time now = ros::Time::now();
  {
    std::lock_guard<std::mutex> lock(plan_mutex_);
    if (!current_plan_) {
      res.success = false;
      res.message = "no plan yet: call plan_ascent first";
      return true;
    }
    plan = current_plan_;
    model = current_model_;
    reference_start_ = now;
    reference_active_ = true;
  }
  publishPlan(*plan, *model, now);  // ~path and ~trajectory stamped at the new start
  res.success = true;
  res.message = "reference restarted for a plan of " + std::to_string(plan->final_time_s) + " s";
  ROS_INFO_STREAM_NAMED("stream", "start: " << res.message);
  return true;
}

bool PlannerNode::stop(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
  std::lock_guard<std::mutex> lock(plan_mutex_);
  res.success = true;
  if (!reference_active_) {
    res.message = "the reference stream was not running";
    return true;
  }
  reference_active_ = false;
  std::ostringstream m;
  m << "reference stopped at " << (ros::Time::now() - reference_start_).toSec() << " s of the plan";
  res.message = m.str();
  ROS_INFO_STREAM_NAMED("stream", "stop: " << res.message);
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
  const ReferenceState ref = ros_conversions::toReference(*model, *plan, t, frame_id_, now);
  ref_pub_.publish(ref);
  ref_setpoint_pub_.publish(ros_conversions::toReferenceSetpoint(*model, *plan, t, frame_id_, now));
  tf_broadcaster_.sendTransform(ros_conversions::toReferenceTransform(ref));
  if (ref_marker_pub_.getNumSubscribers() > 0) ref_marker_pub_.publish(ros_conversions::toReferenceMarker(ref));
  std::lock_guard<std::mutex> lock(plan_mutex_);
  const ros::WallTime wall = ros::WallTime::now();
  reference_ticks_.push_back(wall);
  while (!reference_ticks_.empty() && (wall - reference_ticks_.front()).toSec() > 2.0) reference_ticks_.pop_front();
  // Stops at the end of the plan (unless a new plan or ~start came in meanwhile).
  if (ref.final && current_plan_ == plan && reference_start_ == start) reference_active_ = false;
}

void PlannerNode::diagnose(diagnostic_updater::DiagnosticStatusWrapper& s) {
  bool streaming;
  double rate = 0.0;  // over the ticks of the last 2 s
  {
    std::lock_guard<std::mutex> lock(plan_mutex_);
    streaming = reference_active_;
    const ros::WallTime now = ros::WallTime::now();
    while (!reference_ticks_.empty() && (now - reference_ticks_.front()).toSec() > 2.0) reference_ticks_.pop_front();
    if (reference_ticks_.size() >= 2)
      rate = (reference_ticks_.size() - 1) / (reference_ticks_.back() - reference_ticks_.front()).toSec();
  }
  std::lock_guard<std::mutex> lock(state_mutex_);
  const std::string state = busy_ ? "solving" : streaming ? "streaming" : "idle";
  // WARN when the stream runs below 80 % of ~reference_rate.
  const bool slow = streaming && rate > 0.0 && rate < 0.8 * reference_rate_hz_;
  s.summary(slow ? diagnostic_msgs::DiagnosticStatus::WARN : diagnostic_msgs::DiagnosticStatus::OK,
            slow ? state + ", reference below its rate" : state);
  s.add("state", state);
  s.add("streaming", streaming);
  if (busy_) {
    s.add("solving scenario", solving_scenario_);
    s.add("solving stage", progress_.stage);
    s.add("solving iteration", progress_.iteration);
    s.add("solving elapsed (s)", secondsSince(solve_started_));
  }
  if (have_last_result_) {
    s.add("last result", ros_conversions::statusName(last_status_));
    s.add("last result status_text", last_status_text_);
    s.add("last result message", last_message_);
    s.add("last result age (s)", secondsSince(last_result_time_));
  } else {
    s.add("last result", "none");
  }
  s.add("reference rate (Hz)", rate);
  s.add("reference rate target (Hz)", reference_rate_hz_);
}

}  // namespace ascent_planner
