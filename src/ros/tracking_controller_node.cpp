#include "ascent_planner/ros/tracking_controller_node.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include <unistd.h>

#include "ascent_planner/FeedbackGains.h"
#include "ascent_planner/TrackingStatus.h"
#include "ascent_planner/control/wind_margin.h"
#include "ascent_planner/environment/tabulated_wind.h"
#include "ascent_planner/io/scenario_loader.h"
#include "ascent_planner/io/wind_profile_loader.h"
#include "ascent_planner/ros/flight_conversions.h"
#include "ascent_planner/ros/package_config.h"
#include "ascent_planner/ros/ros_conversions.h"

namespace ascent_planner {

namespace {

/// Simulated seconds between two rebuilds of the wind estimate (a level flown is known thereafter).
constexpr double kWindRefreshPeriodS = 60.0;

template <int N>
Eigen::Matrix<double, N, 1> vectorParam(ros::NodeHandle& pnh, const std::string& name,
                                        const Eigen::Matrix<double, N, 1>& fallback) {
  std::vector<double> v;
  if (!pnh.getParam(name, v)) return fallback;
  if (static_cast<int>(v.size()) != N)
    throw std::invalid_argument("~" + name + " needs " + std::to_string(N) + " values (got " +
                                std::to_string(v.size()) + ")");
  return Eigen::Map<const Eigen::Matrix<double, N, 1>>(v.data());
}
}  // namespace

TrackingControllerNode::TrackingControllerNode(ros::NodeHandle nh, ros::NodeHandle pnh) : nh_(nh), pnh_(pnh) {
  const std::string config_file = pnh_.param<std::string>("config_file", packageConfigFile(kModelConfigFile));
  const std::string scenarios_file = pnh_.param<std::string>("scenarios_file", packageConfigFile(kScenariosFile));
  config_ = loadConfig(config_file);  // throws InputError: main() reports it and exits
  const ScenarioSet scenarios = loadScenarios(scenarios_file, config_);
  scenario_ = scenarios.get(pnh_.param<std::string>("scenario", scenarios.default_name));
  options_.mode = parseTrackingMode(pnh_.param<std::string>("controller", name(options_.mode)));
  options_.weights.state_scale = vectorParam<kStateDim>(pnh_, "state_scale", options_.weights.state_scale);
  options_.weights.control_scale = vectorParam<kControlDim>(pnh_, "control_scale", options_.weights.control_scale);
  options_.weights.terminal_weight_s = pnh_.param("terminal_weight_s", options_.weights.terminal_weight_s);
  for (const TrackingScalarOption& o : trackingScalarOptions())
    options_.*o.field = pnh_.param(o.param, options_.*o.field);
  validate(options_);  // throws std::invalid_argument naming the option
  lockstep_ = pnh_.param("lockstep", true);
  plan_on_start_ = pnh_.param("plan_on_start", true);
  hold_wind_ = pnh_.param("hold_wind", false);
  first_plan_margin_m_ = pnh_.param("first_plan_airspace_margin", 0.0);
  if (!(std::isfinite(first_plan_margin_m_) && first_plan_margin_m_ >= 0.0))
    throw std::invalid_argument("~first_plan_airspace_margin must be finite and >= 0");
  wind_uncertainty_ = pnh_.param("wind_uncertainty", 0.0);
  if (!(wind_uncertainty_ >= 0.0 && wind_uncertainty_ < 1.0))
    throw std::invalid_argument("~wind_uncertainty must be in [0, 1)");
  state_timeout_s_ = pnh_.param("state_timeout", 2.0);
  if (!(state_timeout_s_ > 0.0)) throw std::invalid_argument("~state_timeout must be positive");
  frame_id_ = pnh_.param<std::string>("frame_id", kDefaultFrameId);

  base_model_ = std::make_shared<AirshipDynamics>(config_.model, makeWind(config_.wind, scenario_.wind));
  estimate_wind_ = pnh_.param("estimate_wind", true);
  estimator_ = std::make_unique<WindEstimator>(base_model_->windPtr(), pnh_.param("wind_bin", 250.0));
  wind_file_ = pnh_.param<std::string>(
      "wind_file", (std::filesystem::temp_directory_path() /
                    ("ascent_tracking_wind_" + std::to_string(static_cast<long>(::getpid())) + ".csv"))
                       .string());
  controller_ = std::make_unique<TrackingController>(base_model_, scenario_, options_);
  PlannerClient::Settings ps;
  ps.service = pnh_.param<std::string>("planner_service", "/plan_ascent");
  ps.scenario = scenario_.name;
  ps.max_solve_time_s = options_.replan_lead_time_s;
  ps.wind_topic = pnh_.param<std::string>("planner_wind_topic", ps.wind_topic);
  planner_ = std::make_unique<PlannerClient>(nh_, ps);

  command_pub_ = pnh_.advertise<ControlCommand>("command", 10);
  gains_pub_ = pnh_.advertise<FeedbackGains>("feedback_gains", 1, true);
  status_pub_ = pnh_.advertise<TrackingStatus>("status", 10);
  state_sub_ = nh_.subscribe("state", 10, &TrackingControllerNode::onState, this);
  wind_sub_ = pnh_.subscribe("wind_profile", 1, &TrackingControllerNode::onWindProfile, this);
  timer_ = nh_.createWallTimer(ros::WallDuration(0.05), &TrackingControllerNode::onTimer, this);
  ROS_INFO_STREAM("tracking_controller: " << name(options_.mode) << " on scenario '" << scenario_.name
                                          << "' (plan wind " << scenario_.wind << "), lockstep "
                                          << (lockstep_ ? "on" : "off"));
}

TrackingControllerNode::~TrackingControllerNode() { std::remove(wind_file_.c_str()); }

void TrackingControllerNode::refreshWindEstimate(double t) {
  if (!estimate_wind_ || estimator_->empty() || options_.mode != TrackingMode::kLqrReplan) return;
  if (estimated_profile_ && t - estimated_at_ < kWindRefreshPeriodS) return;
  // What the airship measured on the way, the prior elsewhere: the next plan is made in it, and its
  // gains and the lead-time prediction use it too.
  estimated_profile_ = estimator_->profile(0.0, scenario_.bounds.altitude_max_m + 2000.0, "estimated");
  estimated_at_ = t;
  const WindProfileData& p = *estimated_profile_;
  controller_->setModel(std::make_shared<AirshipDynamics>(
      base_model_->withWind(std::make_shared<TabulatedWind>(p.name, p.altitude_m, p.east_mps, p.north_mps))));
}

std::string TrackingControllerNode::requestWindFile() {
  if (!estimated_profile_) return "";
  writeWindProfileCsv(wind_file_, *estimated_profile_);  // one request at a time: the last one was read
  return wind_file_;
}

void TrackingControllerNode::onWindProfile(const WindProfile::ConstPtr& m) {
  std::shared_ptr<const AirshipDynamics> model;
  try {
    auto wind = std::make_shared<TabulatedWind>("current", m->altitude, m->wind_east, m->wind_north);
    model = std::make_shared<AirshipDynamics>(base_model_->withWind(wind));
    estimator_->setPrior(wind);
  } catch (const std::exception& e) {
    ROS_ERROR_STREAM("wind_profile from '" << m->source << "' rejected: " << e.what() << "; the previous wind stays");
    return;
  }
  controller_->setModel(model);
  estimated_profile_.reset();        // rebuilt on the new prior at the next update
  planner_->publishWindProfile(*m);  // requests without an estimate use it
  forced_replan_reason_ = "new wind profile from '" + m->source + "'";
  last_event_ = forced_replan_reason_;
  ROS_INFO_STREAM("tracking_controller: " << forced_replan_reason_ << " (" << m->altitude.size()
                                          << " levels): the next plans use it");
}

void TrackingControllerNode::adopt(const Trajectory& plan, double start_time_s, const std::string& origin) {
  try {
    controller_->adoptPlan(plan, start_time_s);
  } catch (const std::invalid_argument& e) {
    last_event_ = "plan from " + origin + " rejected: " + e.what();
    ROS_ERROR_STREAM("tracking_controller: " << last_event_ << "; keeping the previous plan");
    return;
  }
  const TrackingLqr* lqr = controller_->latestLqr();
  gains_pub_.publish(
      flight_conversions::toFeedbackGains(*lqr, options_.weights, ros::Time(start_time_s), frame_id_, scenario_.name));
  last_event_ = "plan from " + origin + " adopted: starts at t = " + std::to_string(start_time_s) + " s, lasts " +
                std::to_string(lqr->duration()) + " s";
  ROS_INFO_STREAM("tracking_controller: " << last_event_);
}

bool TrackingControllerNode::planFirstPlanWithMargin(const ReplanRequest& req, const Trajectory& plan) {
  if (!(wind_uncertainty_ > 0.0) || nominal_first_plan_ || controller_->hasPlan()) return false;
  WindMargin m;
  try {
    // In the wind the plans are made in: the scenario's, or the last ~wind_profile.
    m = windMargin(std::make_shared<AirshipDynamics>(controller_->model()), plan, scenario_, options_,
                   wind_uncertainty_);
  } catch (const std::invalid_argument& e) {
    ROS_WARN_STREAM("tracking_controller: no wind margin for the first plan: " << e.what());
    return false;
  }
  std::ostringstream what;
  what << "the first plan tracked by the LQR alone in the forecast x" << 1.0 + wind_uncertainty_ << " and x"
       << 1.0 - wind_uncertainty_ << " leaves the airspace by " << m.stronger_excursion_m << " m and "
       << m.weaker_excursion_m << " m";
  // m.margin_m is measured from the whole airspace: the first plan's own margin (by hand) is
  // already in the plan's slack, and only a larger one is worth a second plan.
  if (!(m.margin_m > first_plan_margin_m_)) {
    ROS_INFO_STREAM("tracking_controller: " << what.str() << ": it is flown");
    return false;
  }
  const double margin = m.margin_m;
  if (!planner_->request(req, "", hold_wind_, margin)) return false;
  nominal_first_plan_ = plan;
  last_event_ = what.str() + ": planned again " + std::to_string(margin) + " m inside it";
  ROS_INFO_STREAM("tracking_controller: " << last_event_);
  return true;
}

void TrackingControllerNode::collectPlans() {
  if (std::optional<PlannerClient::Answer> a = planner_->takeAnswer()) {
    const std::optional<ReplanRequest> req = controller_->outstanding();
    if (req && req->id == a->id && a->success && planFirstPlanWithMargin(*req, a->plan)) return;
    if (req && req->id == a->id && !a->success && nominal_first_plan_ && !controller_->hasPlan()) {
      ROS_WARN_STREAM("tracking_controller: the first plan with the wind margin failed ("
                      << a->message << "): the first plan is flown");
      a->success = true;
      a->plan = *nominal_first_plan_;
    }
    std::string why;
    if (req && req->id == a->id && controller_->completeReplan(a->id, a->success ? &a->plan : nullptr, &why)) {
      const TrackingLqr* lqr = controller_->latestLqr();
      gains_pub_.publish(flight_conversions::toFeedbackGains(*lqr, options_.weights, ros::Time(req->start_time_s),
                                                             frame_id_, scenario_.name));
      last_event_ = "plan " + std::to_string(a->id) + " (" + req->reason +
                    ") adopted: starts at t = " + std::to_string(req->start_time_s) + " s, lasts " +
                    std::to_string(lqr->duration()) + " s";
      ROS_INFO_STREAM("tracking_controller: " << last_event_);
    } else {
      last_event_ = "plan " + std::to_string(a->id) + " failed: " + a->message + (why.empty() ? "" : " (" + why + ")");
      if (controller_->hasPlan()) {
        ROS_WARN_STREAM("tracking_controller: " << last_event_ << "; keeping the current plan");
      } else {
        first_plan_failed_ = true;
        ROS_ERROR_STREAM("tracking_controller: " << last_event_ << "; no plan to fly");
      }
    }
  }
  try {
    while (std::optional<PlannerClient::TopicPlan> p = planner_->takeTopicPlan())
      adopt(p->plan, p->start_time_s, "the plan topic");
  } catch (const std::invalid_argument& e) {
    last_event_ = std::string("plan from the plan topic rejected: ") + e.what();
    ROS_ERROR_STREAM("tracking_controller: " << last_event_ << "; keeping the previous plan");
  }
}

void TrackingControllerNode::onState(const AirshipState::ConstPtr& m) {
  last_state_wall_ = ros::WallTime::now();
  if (state_lost_reported_) {
    ROS_INFO("tracking_controller: the state arrives again");
    state_lost_reported_ = false;
  }
  if (last_command_ && m->header.stamp == last_command_->header.stamp) {
    command_pub_.publish(*last_command_);  // the simulator re-sent a state we answered: our answer was lost
    return;
  }
  last_state_ = m;
  last_state_answered_ = m->flight_ended;  // the end of the flight needs no answer
  if (!m->flight_ended) estimator_->add(m->altitude, m->wind_east, m->wind_north);
  serve();
}

void TrackingControllerNode::serve() {
  collectPlans();
  if (!last_state_ || last_state_answered_) return;
  const ros::Time stamp = last_state_->header.stamp;
  const double t = stamp.toSec();
  const State x = flight_conversions::toState(*last_state_);
  if (!controller_->hasPlan()) {
    if (plan_on_start_ && !first_plan_failed_ && !planner_->busy()) {
      if (std::optional<ReplanRequest> r = controller_->replanRequest(t, x)) {
        planner_->request(*r, "", hold_wind_, first_plan_margin_m_);
        last_event_ = "first plan requested from t = " + std::to_string(t) + " s";
        ROS_INFO_STREAM("tracking_controller: " << last_event_);
      }
    }
    publishStatus(stamp, nullptr);
    return;
  }
  if (lockstep_ && controller_->waitingForReplan(t)) {
    publishStatus(stamp, nullptr);  // no answer: the lockstep simulator holds its clock until the plan is in
    return;
  }
  const TrackingOutput out = controller_->update(t, x);
  last_output_ = out;
  if (!out.finished && !planner_->busy()) {
    refreshWindEstimate(t);
    if (std::optional<ReplanRequest> r = controller_->replanRequest(t, x, forced_replan_reason_)) {
      planner_->request(*r, requestWindFile(), hold_wind_);
      forced_replan_reason_.clear();
      last_event_ = "replan " + std::to_string(r->id) + " requested at t = " + std::to_string(t) + " s (" + r->reason +
                    "), to start at t = " + std::to_string(r->start_time_s) + " s";
      ROS_INFO_STREAM("tracking_controller: " << last_event_);
    }
  }
  last_command_ = flight_conversions::toCommand(out.command, stamp, out.finished);
  command_pub_.publish(*last_command_);
  last_state_answered_ = true;
  publishStatus(stamp, &out);
  if (out.finished) ROS_INFO_STREAM("tracking_controller: the plan has ended at t = " << t << " s");
}

void TrackingControllerNode::publishStatus(const ros::Time& stamp, const TrackingOutput* out) {
  TrackingStatus s;
  s.header = ros_conversions::header(stamp, frame_id_);
  s.controller = name(options_.mode);
  if (const TrackingLqr* lqr = controller_->currentLqr()) s.plan_duration = lqr->duration();
  if (!out && last_output_) out = &*last_output_;  // held for a replan: the last command's figures
  if (out) {
    s.plan_time = out->plan_time_s;
    s.position_error = std::hypot(out->error(kNorth), out->error(kEast));
    s.altitude_error = out->error(kAltitude);
    s.heading_error = out->error(kHeading);
    s.saturated = out->saturation.any();
    s.blending = out->blending;
    s.finished = out->finished;
  }
  s.replan_pending = controller_->outstanding().has_value();
  s.plans = controller_->plansAdopted();
  s.replans = controller_->replans();
  s.replan_failures = controller_->replanFailures();
  s.message = last_event_;
  status_pub_.publish(s);
}

void TrackingControllerNode::onTimer(const ros::WallTimerEvent&) {
  serve();  // a state held for a replan is answered as soon as the plan is in
  if (!last_state_ || last_state_->flight_ended || !last_command_) return;
  const double silent = (ros::WallTime::now() - last_state_wall_).toSec();
  if (silent > state_timeout_s_) {
    if (!state_lost_reported_) {
      ROS_WARN_STREAM("tracking_controller: no state for " << silent << " s: holding the last command");
      state_lost_reported_ = true;
    }
    command_pub_.publish(*last_command_);
    last_state_wall_ = ros::WallTime::now();  // re-send once per timeout while the state is missing
  }
}

}  // namespace ascent_planner
