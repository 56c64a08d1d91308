#include "ascent_planner/control/tracking_controller.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "ascent_planner/dynamics/rk4_integrator.h"

namespace ascent_planner {

namespace {
constexpr double kTimeEps = 1e-9;  // s: "at or after" on the controller's clock
}

namespace {
/// Every controller and its name (the node's `~controller`, scripts/closed_loop's --controller).
constexpr std::pair<TrackingMode, const char*> kModeNames[] = {
    {TrackingMode::kOpenLoop, "open_loop"}, {TrackingMode::kLqr, "lqr"}, {TrackingMode::kLqrReplan, "lqr_replan"}};
}  // namespace

TrackingMode parseTrackingMode(const std::string& n) {
  std::string known;
  for (const auto& [mode, mode_name] : kModeNames) {
    if (n == mode_name) return mode;
    known += (known.empty() ? "" : ", ") + std::string(mode_name);
  }
  throw std::invalid_argument("unknown controller '" + n + "' (known: " + known + ")");
}

const char* name(TrackingMode m) {
  for (const auto& [mode, mode_name] : kModeNames)
    if (mode == m) return mode_name;
  return "?";
}

const std::vector<TrackingScalarOption>& trackingScalarOptions() {
  using O = TrackingControllerOptions;
  static const std::vector<TrackingScalarOption> options = {
      {"replan_position_error", &O::replan_position_error_m, true},
      {"replan_altitude_error", &O::replan_altitude_error_m, true},
      {"replan_lead_time", &O::replan_lead_time_s, false},
      {"min_replan_interval", &O::min_replan_interval_s, false},
      {"min_replan_horizon", &O::min_replan_horizon_s, false},
      {"blend_time", &O::blend_time_s, false},
      {"final_approach", &O::final_approach_s, false},
      {"final_position_error", &O::final_position_error_m, true},
      {"final_altitude_error", &O::final_altitude_error_m, true},
      {"final_replan_interval", &O::final_replan_interval_s, false},
      {"feedback_position_limit", &O::feedback_position_limit_m, false},
      {"feedback_altitude_limit", &O::feedback_altitude_limit_m, false},
      {"prediction_step", &O::prediction_step_s, true},
  };
  return options;
}

void validate(const TrackingControllerOptions& o) {
  validate(o.weights);
  for (const TrackingScalarOption& s : trackingScalarOptions()) {
    const double v = o.*s.field;
    if (!std::isfinite(v) || v < 0.0 || (s.positive && v == 0.0))
      throw std::invalid_argument(std::string(s.param) + (s.positive ? " must be positive" : " must be >= 0"));
  }
}

TrackingController::TrackingController(std::shared_ptr<const AirshipDynamics> model, const Scenario& scenario,
                                       const TrackingControllerOptions& options)
    : model_(std::move(model)), scenario_(scenario), options_(options) {
  if (!model_) throw std::invalid_argument("TrackingController: no model");
  validate(options_);
}

void TrackingController::setModel(std::shared_ptr<const AirshipDynamics> model) {
  if (!model) throw std::invalid_argument("TrackingController: no model");
  model_ = std::move(model);
}

void TrackingController::adoptPlan(const Trajectory& plan, double start_time_s) {
  if (!std::isfinite(start_time_s)) throw std::invalid_argument("plan start time is not finite");
  auto lqr = std::make_shared<const TrackingLqr>(*model_, plan, options_.weights);  // throws for a bad plan
  ++plans_adopted_;
  if (!current_) {
    current_ = lqr;
    current_start_ = switch_time_ = start_time_s;
    return;
  }
  pending_ = lqr;  // a newer answer replaces one that has not started yet
  pending_start_ = start_time_s;
}

State TrackingController::feedbackError(const TrackingLqr& lqr, double tp, const State& x) const {
  State e = trackingError(x, lqr.reference(tp));
  const double horizontal = std::hypot(e(kNorth), e(kEast)), r = options_.feedback_position_limit_m;
  if (r > 0.0 && horizontal > r) e.segment<2>(kNorth) *= r / horizontal;
  const double h = options_.feedback_altitude_limit_m;
  if (h > 0.0) e(kAltitude) = std::clamp(e(kAltitude), -h, h);
  return e;
}

Control TrackingController::rawLaw(const TrackingLqr& lqr, double tp, const State& x) const {
  return options_.mode == TrackingMode::kOpenLoop ? lqr.feedForward(tp) : lqr.feedback(tp, feedbackError(lqr, tp, x));
}

Control TrackingController::law(const Flying& f, double t, const State& x) const {
  return saturate(rawLaw(*f.lqr, t - f.start, x), scenario_.bounds);
}

Control TrackingController::blendedLaw(double t, const State& x, bool* blending) const {
  const Control u = law({current_, current_start_}, t, x);
  const double s = options_.blend_time_s > 0.0 ? (t - switch_time_) / options_.blend_time_s : 1.0;
  const bool blend = previous_ && s < 1.0;
  if (blending) *blending = blend;
  if (!blend) return u;
  // Both laws are saturated first: the blend of two admissible commands is admissible, and the
  // applied command moves continuously from the old one to the new one.
  return (1.0 - std::max(s, 0.0)) * law({previous_, previous_start_}, t, x) + std::max(s, 0.0) * u;
}

TrackingOutput TrackingController::update(double t, const State& x) {
  if (pending_ && t >= pending_start_ - kTimeEps) {
    previous_ = current_;
    previous_start_ = current_start_;
    current_ = pending_;
    current_start_ = pending_start_;
    switch_time_ = t;
    pending_.reset();
  }
  if (!current_) throw std::logic_error("TrackingController::update without a plan");
  TrackingOutput out;
  const Control raw = blendedLaw(t, x, &out.blending);
  if (!out.blending) previous_.reset();
  // Report the saturation of the current plan's own law (the blend of saturated laws is inside).
  const double tp = t - current_start_;
  saturate(rawLaw(*current_, tp, x), scenario_.bounds, &out.saturation);
  out.command = raw;
  out.plan_time_s = tp;
  out.reference = current_->reference(tp);
  out.error = trackingError(x, out.reference);
  out.finished = tp >= current_->duration() - kTimeEps && !pending_ && !outstanding_;
  return out;
}

State TrackingController::plannable(State x) const {
  const ConstraintBounds& b = scenario_.bounds;
  x(kSpeed) = std::clamp(x(kSpeed), b.speed_min_mps + 0.1, b.speed_max_mps);
  x(kAltitude) = std::clamp(x(kAltitude), b.altitude_min_m, b.altitude_max_m);
  x(kNorth) = std::clamp(x(kNorth), b.north_min_m, b.north_max_m);
  x(kEast) = std::clamp(x(kEast), b.east_min_m, b.east_max_m);
  double gamma_max = std::asin(std::min(1.0, b.climb_rate_max_mps / x(kSpeed)));
  if (scenario_.gamma_limit) gamma_max = std::min(gamma_max, b.gamma_max_rad);
  x(kGamma) = std::clamp(x(kGamma), -gamma_max, gamma_max);
  return x;
}

ReplanThresholds TrackingController::replanThresholds(double remaining_s) const {
  const TrackingControllerOptions& o = options_;
  const double f = o.final_approach_s > 0.0 ? std::clamp(remaining_s / o.final_approach_s, 0.0, 1.0) : 1.0;
  ReplanThresholds r;
  r.position_error_m = o.final_position_error_m + f * (o.replan_position_error_m - o.final_position_error_m);
  r.altitude_error_m = o.final_altitude_error_m + f * (o.replan_altitude_error_m - o.final_altitude_error_m);
  r.interval_s = o.final_replan_interval_s + f * (o.min_replan_interval_s - o.final_replan_interval_s);
  return r;
}

std::optional<ReplanRequest> TrackingController::replanRequest(double t, const State& x,
                                                               const std::string& forced_reason) {
  if (outstanding_ || pending_) return std::nullopt;
  ReplanRequest r;
  if (!current_) {
    // The first plan; after a failure not again within the cruise interval (a lockstep clock that
    // waits for it does not move, so a failed first plan is not retried there).
    if (last_request_time_ && t - *last_request_time_ < options_.min_replan_interval_s) return std::nullopt;
    r.start_time_s = t;
    r.initial_state = plannable(x);
    r.reason = "first plan";
  } else {
    if (options_.mode != TrackingMode::kLqrReplan) return std::nullopt;
    const double start = t + options_.replan_lead_time_s;
    const double remaining = current_->duration() - (start - current_start_);
    if (remaining < options_.min_replan_horizon_s) return std::nullopt;
    const ReplanThresholds th = replanThresholds(remaining);
    const bool recent = last_request_time_ && t - *last_request_time_ < th.interval_s;
    const State e = trackingError(x, current_->reference(t - current_start_));
    const double horizontal = std::hypot(e(kNorth), e(kEast));
    if (!forced_reason.empty())
      r.reason = forced_reason;  // a forced replan ignores the interval
    else if (recent)
      return std::nullopt;
    else if (horizontal > th.position_error_m)
      r.reason = "position error " + std::to_string(static_cast<int>(horizontal)) + " m";
    else if (std::abs(e(kAltitude)) > th.altitude_error_m)
      r.reason = "altitude error " + std::to_string(static_cast<int>(e(kAltitude))) + " m";
    else
      return std::nullopt;
    r.start_time_s = start;
    r.initial_state = plannable(predict(t, x, options_.replan_lead_time_s));
  }
  r.id = next_id_++;
  last_request_time_ = t;
  outstanding_ = r;
  return r;
}

bool TrackingController::completeReplan(int id, const Trajectory* plan, std::string* why) {
  if (!outstanding_ || outstanding_->id != id) {
    if (why) *why = "no outstanding request " + std::to_string(id);
    return false;
  }
  const double start = outstanding_->start_time_s;
  outstanding_.reset();
  if (!plan) {
    ++replan_failures_;
    if (why) *why = "the planner returned no plan";
    return false;
  }
  try {
    adoptPlan(*plan, start);
  } catch (const std::invalid_argument& e) {
    ++replan_failures_;
    if (why) *why = e.what();
    return false;
  }
  return true;
}

bool TrackingController::waitingForReplan(double t) const {
  return outstanding_ && t >= outstanding_->start_time_s - kTimeEps;
}

State TrackingController::predict(double t, const State& x0, double horizon_s) const {
  if (!current_ || !(horizon_s > 0.0)) return x0;
  const int n = static_cast<int>(std::ceil(horizon_s / options_.prediction_step_s - 1e-9));
  const double dt = horizon_s / n;
  State x = x0;
  for (int i = 0; i < n; ++i) {
    const Control u = blendedLaw(t + i * dt, x, nullptr);
    x = rk4Step(*model_, x, u, u, u, dt);
  }
  return x;
}

}  // namespace ascent_planner
