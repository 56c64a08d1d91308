/// @file tracking_controller.h
/// @brief The tracking controller without ROS: flies a plan with feed-forward plus time-varying
///        LQR feedback (tracking_lqr.h), decides when to replan, predicts the state a replan starts
///        from, and switches plans with no jump in the commands.
///
/// Replanning, in time t (s, the simulator's clock):
///  1. At a control update whose tracking error exceeds a threshold (or when forced, e.g. by a new
///     wind profile), replanRequest() returns a request: the new plan is to start at
///     t_s = t + replan_lead_time_s from the state predicted for t_s (the current plan flown in
///     closed loop in the controller's model), clamped into the planner's bounds.
///  2. The caller solves it asynchronously; the controller keeps flying the current plan.
///  3. completeReplan() adopts the result to start at t_s. From the first update at or after t_s the
///     new plan flies and the command blends linearly from the old law to the new one over
///     blend_time_s, so the command is continuous across the switch. A plan that arrives after t_s
///     is flown from its time t - t_s (the LQR absorbs the offset); a lockstep simulator can
///     instead hold its clock while waitingForReplan() (results then do not depend on how fast the
///     planner is). A switch while a blend is still running blends from the plan flown last only;
///     replans are at least final_replan_interval_s (120 s) apart, longer than the blend (60 s).
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ascent_planner/control/control_limits.h"
#include "ascent_planner/control/tracking_lqr.h"
#include "ascent_planner/dynamics/airship_dynamics.h"
#include "ascent_planner/problem/scenario.h"

namespace ascent_planner {

/// open_loop: the plan's feed-forward only; lqr: plus feedback; lqr_replan: plus replanning.
enum class TrackingMode { kOpenLoop, kLqr, kLqrReplan };
/// "open_loop" | "lqr" | "lqr_replan". @throws std::invalid_argument listing the names.
TrackingMode parseTrackingMode(const std::string& name);
const char* name(TrackingMode mode);

struct TrackingControllerOptions {
  TrackingMode mode = TrackingMode::kLqrReplan;
  LqrWeights weights;
  /// The feedback sees at most this horizontal position error, m (its direction kept; 0: no limit):
  /// a plan the airship cannot catch up with (a stronger wind) must not turn it around.
  double feedback_position_limit_m = 1000.0;
  /// The feedback sees at most this altitude error, m (0: no limit).
  double feedback_altitude_limit_m = 100.0;
  /// Replan when the horizontal distance to the reference exceeds this, m ...
  double replan_position_error_m = 1000.0;
  /// ... or |h - h_ref| exceeds this, m ...
  double replan_altitude_error_m = 100.0;
  /// ... and the last request is at least this old, s.
  double min_replan_interval_s = 600.0;
  /// Over the plan's last final_approach_s (counted from the new plan's start) the three figures
  /// above fall linearly to the final_* ones at the end: a plan made at full throttle has no margin
  /// to catch up with in a stronger wind (measured: on plan 600 s before the end of case 2 in the
  /// jet x1.2, the LQR alone still ends 800 m off), so the last plans must be short and fresh.
  double final_approach_s = 3600.0;
  double final_position_error_m = 200.0;
  double final_altitude_error_m = 20.0;
  double final_replan_interval_s = 120.0;
  /// No replan when less than this would remain of the plan at the new plan's start, s.
  double min_replan_horizon_s = 300.0;
  /// The new plan starts this long after the request (the planner's time budget), s.
  double replan_lead_time_s = 60.0;
  /// The command blends from the old plan's law to the new one over this time, s (0: no blend).
  double blend_time_s = 60.0;
  /// RK4 step of the prediction (the command held over each step, as the simulator does), s.
  double prediction_step_s = 1.0;
};

/// A scalar of TrackingControllerOptions as a node reads it and validate() checks it: the name of
/// its (private) node parameter, the field, and whether it must be > 0 (else >= 0).
struct TrackingScalarOption {
  const char* param;
  double TrackingControllerOptions::*field;
  bool positive;
};
/// Every scalar of TrackingControllerOptions, once: tracking_controller_node reads each as `~param`.
const std::vector<TrackingScalarOption>& trackingScalarOptions();

/// @throws std::invalid_argument naming the option's parameter.
void validate(const TrackingControllerOptions& o);

/// What triggers a replan at a given point of the plan (TrackingControllerOptions).
struct ReplanThresholds {
  double position_error_m = 0.0;
  double altitude_error_m = 0.0;
  double interval_s = 0.0;
};

/// A plan the controller asks for.
struct ReplanRequest {
  int id = 0;
  double start_time_s = 0.0;  ///< the new plan's t = 0 on the controller's clock
  State initial_state;        ///< predicted for start_time_s, inside the planner's bounds
  std::string reason;
};

struct TrackingOutput {
  Control command = Control::Zero();  ///< saturated to the scenario's control bounds
  SaturationFlags saturation;         ///< what the saturation clipped
  State reference = State::Zero();
  State error = State::Zero();  ///< trackingError(x, reference), heading wrapped
  double plan_time_s = 0.0;     ///< time since the current plan's start
  bool blending = false;
  bool finished = false;  ///< the current plan has ended and nothing is pending
};

class TrackingController {
 public:
  /// @param model the controller's model (the wind the plans are made in); @param scenario its
  ///        bounds saturate commands and clamp replan states. @throws std::invalid_argument.
  TrackingController(std::shared_ptr<const AirshipDynamics> model, const Scenario& scenario,
                     const TrackingControllerOptions& options);

  /// The model for plans adopted from now on and for predictions (e.g. after a new wind profile).
  void setModel(std::shared_ptr<const AirshipDynamics> model);
  const AirshipDynamics& model() const { return *model_; }

  /// Takes a plan (samples from its t = 0) that starts at start_time_s on the controller's clock:
  /// builds its gains now, switches at the first update at or after start_time_s, blending from
  /// the plan being flown. @throws std::invalid_argument for a bad plan; the previous one stays.
  void adoptPlan(const Trajectory& plan, double start_time_s);

  /// The command at (t, x). Switches to a pending plan whose start has come.
  TrackingOutput update(double t, const State& x);

  /// lqr_replan only: a request when the error at (t, x) exceeds a threshold or `forced_reason` is
  /// set, nothing is pending, the last request is old enough and enough of the plan remains
  /// (replanThresholds). Without a plan (and in every mode) it asks for the first plan, from x, at t.
  std::optional<ReplanRequest> replanRequest(double t, const State& x, const std::string& forced_reason = "");
  /// The answer to request `id`: a plan (adopted to start at the request's start time) or nullptr
  /// for a failure. Returns false (and counts a failure) if the plan was rejected or is missing.
  bool completeReplan(int id, const Trajectory* plan, std::string* why = nullptr);
  /// The thresholds with remaining_s of the current plan left at the new plan's start.
  ReplanThresholds replanThresholds(double remaining_s) const;
  /// A request is outstanding and its start time has come (a lockstep loop may wait here).
  bool waitingForReplan(double t) const;
  const std::optional<ReplanRequest>& outstanding() const { return outstanding_; }

  /// x after horizon_s of closed-loop flight of the current law in the controller's model.
  State predict(double t, const State& x, double horizon_s) const;

  bool hasPlan() const { return static_cast<bool>(current_); }
  const TrackingLqr* currentLqr() const { return current_.get(); }
  /// The plan adopted last (pending or flying), e.g. to publish its gains.
  const TrackingLqr* latestLqr() const { return pending_ ? pending_.get() : current_.get(); }
  double currentStart() const { return current_start_; }
  int plansAdopted() const { return plans_adopted_; }
  int replans() const { return plans_adopted_ > 0 ? plans_adopted_ - 1 : 0; }
  int replanFailures() const { return replan_failures_; }
  const TrackingControllerOptions& options() const { return options_; }

 private:
  struct Flying {
    std::shared_ptr<const TrackingLqr> lqr;
    double start = 0.0;
  };
  /// The tracking error the feedback sees: heading wrapped, position and altitude limited.
  State feedbackError(const TrackingLqr& lqr, double plan_time_s, const State& x) const;
  Control rawLaw(const TrackingLqr& lqr, double plan_time_s, const State& x) const;
  /// One plan's law, saturated.
  Control law(const Flying& f, double t, const State& x) const;
  /// The blended, unsaturated command of the current (and, while blending, previous) plan.
  Control blendedLaw(double t, const State& x, bool* blending) const;
  State plannable(State x) const;

  std::shared_ptr<const AirshipDynamics> model_;
  Scenario scenario_;
  TrackingControllerOptions options_;
  std::shared_ptr<const TrackingLqr> current_, previous_, pending_;
  double current_start_ = 0.0, previous_start_ = 0.0, pending_start_ = 0.0, switch_time_ = 0.0;
  std::optional<ReplanRequest> outstanding_;
  std::optional<double> last_request_time_;
  int next_id_ = 1, plans_adopted_ = 0, replan_failures_ = 0;
};

}  // namespace ascent_planner
