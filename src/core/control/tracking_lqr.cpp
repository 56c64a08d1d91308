#include "ascent_planner/control/tracking_lqr.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Dense>

#include "ascent_planner/dynamics/rk4_integrator.h"

namespace ascent_planner {

void validate(const LqrWeights& w) {
  const char* state_names[kStateDim] = {"speed", "gamma", "heading", "north", "east", "altitude"};
  const char* control_names[kControlDim] = {"throttle", "alpha", "bank"};
  for (int i = 0; i < kStateDim; ++i)
    if (!(std::isfinite(w.state_scale(i)) && w.state_scale(i) > 0.0))
      throw std::invalid_argument(std::string("state_scale.") + state_names[i] + " must be positive and finite");
  for (int i = 0; i < kControlDim; ++i)
    if (!(std::isfinite(w.control_scale(i)) && w.control_scale(i) > 0.0))
      throw std::invalid_argument(std::string("control_scale.") + control_names[i] + " must be positive and finite");
  if (!(std::isfinite(w.terminal_weight_s) && w.terminal_weight_s >= 0.0))
    throw std::invalid_argument("terminal_weight_s must be finite and >= 0");
}

State trackingError(const State& x, const State& reference) {
  State e = x - reference;
  e(kHeading) = wrapToPi(e(kHeading));
  return e;
}

namespace {

void validatePlan(const Trajectory& p) {
  if (p.time_s.size() < 2) throw std::invalid_argument("plan has fewer than two samples");
  if (p.states.size() != p.time_s.size() || p.controls.size() != p.time_s.size())
    throw std::invalid_argument("plan has " + std::to_string(p.time_s.size()) + " times but " +
                                std::to_string(p.states.size()) + " states and " + std::to_string(p.controls.size()) +
                                " controls");
  for (std::size_t k = 0; k < p.time_s.size(); ++k) {
    if (!std::isfinite(p.time_s[k]) || !p.states[k].allFinite() || !p.controls[k].allFinite())
      throw std::invalid_argument("plan sample " + std::to_string(k) + " has a value that is not finite");
    if (k > 0 && !(p.time_s[k] > p.time_s[k - 1]))
      throw std::invalid_argument("plan times must strictly increase (sample " + std::to_string(k) + ")");
  }
}

}  // namespace

TrackingLqr::TrackingLqr(const AirshipDynamics& model, const Trajectory& plan, const LqrWeights& w) : plan_(plan) {
  validatePlan(plan_);
  validate(w);
  const std::size_t n = plan_.size() - 1;
  times_.resize(n + 1);
  for (std::size_t k = 0; k <= n; ++k) times_[k] = plan_.time_s[k] - plan_.time_s[0];

  // Exact step Jacobians along the plan: controls linear between samples, as the planner flies them.
  lin_.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const Control& ua = plan_.controls[k];
    const Control& ub = plan_.controls[k + 1];
    Rk4StepJacobian J;
    rk4Step(model, plan_.states[k], ua, 0.5 * (ua + ub), ub, times_[k + 1] - times_[k], &J);
    lin_[k].A = J.dx;
    lin_[k].B = J.du_start + J.du_mid + J.du_end;
  }

  // Backward Riccati sweep in Bryson-scaled coordinates e = S e~, du = T du~ (Q~ = R~ = dt I):
  //   K~_k = (R~ + B~' P B~)^-1 B~' P A~,  P <- Q~ + A~' P (A~ - B~ K~_k),  P_N = terminal_weight_s I.
  const Eigen::DiagonalMatrix<double, kStateDim> S(w.state_scale), Sinv(w.state_scale.cwiseInverse());
  const Eigen::DiagonalMatrix<double, kControlDim> T(w.control_scale);
  StateMatrix P = w.terminal_weight_s * StateMatrix::Identity();
  gains_.resize(n);
  for (std::size_t kk = n; kk-- > 0;) {
    const double dt = times_[kk + 1] - times_[kk];
    const StateMatrix A = Sinv * lin_[kk].A * S;
    const ControlMatrix B = Sinv * lin_[kk].B * T;
    const Eigen::Matrix<double, kControlDim, kControlDim> H =
        dt * Eigen::Matrix<double, kControlDim, kControlDim>::Identity() + B.transpose() * P * B;
    const Eigen::Matrix<double, kControlDim, kStateDim> K = H.ldlt().solve(B.transpose() * P * A);
    P = dt * StateMatrix::Identity() + A.transpose() * P * (A - B * K);
    P = 0.5 * (P + P.transpose()).eval();
    gains_[kk] = T * K * Sinv;
  }
}

std::size_t TrackingLqr::interval(double t) const {
  if (!(t > 0.0)) return 0;
  const auto it = std::upper_bound(times_.begin(), times_.end(), t);
  const std::size_t k = static_cast<std::size_t>(it - times_.begin());
  return std::min(k == 0 ? 0 : k - 1, gains_.size() - 1);
}

State TrackingLqr::reference(double t) const {
  if (t >= times_.back()) return plan_.states.back();
  const std::size_t k = interval(t);
  const double s = std::clamp((t - times_[k]) / (times_[k + 1] - times_[k]), 0.0, 1.0);
  return (1.0 - s) * plan_.states[k] + s * plan_.states[k + 1];
}

Control TrackingLqr::feedForward(double t) const {
  if (t >= times_.back()) return plan_.controls.back();
  const std::size_t k = interval(t);
  const double s = std::clamp((t - times_[k]) / (times_[k + 1] - times_[k]), 0.0, 1.0);
  return (1.0 - s) * plan_.controls[k] + s * plan_.controls[k + 1];
}

}  // namespace ascent_planner
