/// @file tracking_lqr.h
/// @brief Time-varying discrete LQR along a plan: the plan's exact RK4 step Jacobians, one
///        backward Riccati sweep on the plan's grid, gains u = u_ff(t) - K(t) (x - x_ref(t)).
#pragma once

#include <cstddef>
#include <vector>

#include "ascent_planner/common/types.h"
#include "ascent_planner/dynamics/airship_dynamics.h"
#include "ascent_planner/dynamics/trajectory.h"

namespace ascent_planner {

/// Feedback gain: du = -K e, rows (throttle, alpha, bank), columns the state error
/// (V, gamma, psi wrapped, north, east, h), SI units and radians.
using FeedbackGain = Eigen::Matrix<double, kControlDim, kStateDim>;

/// Weights of the tracking cost  sum_k dt_k (e_k' Q e_k + du_k' R du_k) + e_N' Q_N e_N  by
/// Bryson's rule, Q = diag(1 / state_scale^2), R = diag(1 / control_scale^2) (per second of
/// flight), Q_N = terminal_weight_s Q: a state error of state_scale costs as much as a control
/// deviation of control_scale held for the same time.
struct LqrWeights {
  /// V (m/s), gamma (rad), psi (rad), north (m), east (m), h (m).
  State state_scale = (State() << 1.0, deg2rad(2.0), deg2rad(10.0), 500.0, 500.0, 20.0).finished();
  /// throttle, alpha (rad), bank (rad).
  Control control_scale = (Control() << 0.2, deg2rad(2.0), deg2rad(2.0)).finished();
  double terminal_weight_s = 600.0;
};

/// @throws std::invalid_argument naming the field for a non-positive or non-finite weight.
void validate(const LqrWeights& w);

/// x - x_ref with the heading difference wrapped to [-pi, pi): a plan's psi is continuous and
/// may run past 2 pi (MODEL-NOTES, Eq. 25), the airship's is any representative.
State trackingError(const State& x, const State& reference);

/// Discrete linearization of one plan step: e_{k+1} = A_k e_k + B_k du_k for a control deviation
/// held over the step (B_k = dPhi/du_a + dPhi/du_m + dPhi/du_b of rk4Step).
struct StepLinearization {
  StateMatrix A;
  ControlMatrix B;
};

/// The plan (samples t_k, x_k, u_k, k = 0..N, one per RK4 step as the planner returns it) and its
/// gains K_0..K_{N-1}, computed once at construction (rk4Step's exact Jacobians, Riccati sweep in
/// Bryson-scaled coordinates). Times are taken relative to the first sample.
class TrackingLqr {
 public:
  /// @throws std::invalid_argument for fewer than two samples, sizes that differ, times that do
  ///         not strictly increase or a value that is not finite (the plan is rejected).
  TrackingLqr(const AirshipDynamics& model, const Trajectory& plan, const LqrWeights& weights = LqrWeights());

  /// Duration of the plan, s.
  double duration() const { return times_.back(); }
  std::size_t steps() const { return gains_.size(); }
  const std::vector<double>& times() const { return times_; }
  const Trajectory& plan() const { return plan_; }
  const std::vector<FeedbackGain>& gains() const { return gains_; }
  const StepLinearization& linearization(std::size_t k) const { return lin_[k]; }

  /// Step k with t_k <= t < t_{k+1} (clamped to 0..N-1); t in seconds since the plan's start.
  std::size_t interval(double t) const;
  /// Planned state and feed-forward at t, linear between samples, held outside the plan.
  State reference(double t) const;
  Control feedForward(double t) const;
  /// K_k of the step containing t (held on the step, like the command).
  const FeedbackGain& gain(double t) const { return gains_[interval(t)]; }
  /// u_ff(t) - K(t) trackingError(x, x_ref(t)), not saturated.
  Control command(double t, const State& x) const { return feedback(t, trackingError(x, reference(t))); }
  /// u_ff(t) - K(t) error, not saturated.
  Control feedback(double t, const State& error) const { return feedForward(t) - gain(t) * error; }

 private:
  Trajectory plan_;
  std::vector<double> times_;
  std::vector<StepLinearization> lin_;
  std::vector<FeedbackGain> gains_;
};

}  // namespace ascent_planner
