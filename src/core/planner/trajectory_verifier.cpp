#include "ascent_planner/planner/trajectory_verifier.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace ascent_planner {

std::string VerificationReport::summary() const {
  std::ostringstream os;
  os.precision(4);
  if (ok()) {
    os << "verified: terminal errors " << terminal_position_error_m << " m horizontal, " << terminal_altitude_error_m
       << " m altitude, " << terminal_gamma_error_deg << " deg gamma, " << terminal_heading_error_deg
       << " deg heading; max path violation " << max_violation;
    return os.str();
  }
  os << "verification failed:";
  if (!terminal_ok)
    os << " terminal errors " << terminal_position_error_m << " m horizontal, " << terminal_altitude_error_m
       << " m altitude, " << terminal_gamma_error_deg << " deg gamma, " << terminal_heading_error_deg
       << " deg heading;";
  if (!path_ok)
    os << " constraint " << worst_constraint << " violated by " << max_violation << " at t = " << worst_time_s << " s";
  return os.str();
}

VerificationReport verifyPlan(const AirshipDynamics& model, const Scenario& s, const ControlSchedule& schedule,
                              int steps, const VerificationTolerances& tol) {
  VerificationReport r;
  r.trajectory = simulate(model, s.boundary.initial, schedule, steps);
  const ConstraintBounds& b = s.bounds;
  auto record = [&](double violation, const char* what, double t) {
    if (violation > r.max_violation) {
      r.max_violation = violation;
      r.worst_constraint = what;
      r.worst_time_s = t;
    }
  };
  const State& x0 = r.trajectory.states.front();
  r.max_north_m = r.min_north_m = x0(kNorth);
  r.max_east_m = r.min_east_m = x0(kEast);
  r.min_speed_mps = x0(kSpeed);
  for (std::size_t k = 0; k < r.trajectory.size(); ++k) {
    const State& x = r.trajectory.states[k];
    const Control& u = r.trajectory.controls[k];
    const double t = r.trajectory.time_s[k];
    if (!x.allFinite()) {
      record(HUGE_VAL, "finite_state", t);
      break;
    }
    const double h = x(kAltitude), V = x(kSpeed), hdot = V * std::sin(x(kGamma));
    r.max_north_m = std::max(r.max_north_m, x(kNorth));
    r.min_north_m = std::min(r.min_north_m, x(kNorth));
    r.max_east_m = std::max(r.max_east_m, x(kEast));
    r.min_east_m = std::min(r.min_east_m, x(kEast));
    r.max_altitude_m = std::max(r.max_altitude_m, h);
    r.max_speed_mps = std::max(r.max_speed_mps, V);
    r.min_speed_mps = std::min(r.min_speed_mps, V);
    r.max_climb_rate_mps = std::max(r.max_climb_rate_mps, hdot);
    r.max_descent_rate_mps = std::max(r.max_descent_rate_mps, -hdot);
    r.max_abs_gamma_deg = std::max(r.max_abs_gamma_deg, std::abs(rad2deg(x(kGamma))));
    const double power = u(kThrottle) * model.thrust().maxThrust(h, x(kGamma)).thrust_n * V;
    r.max_power_w = std::max(r.max_power_w, power);
    record(b.altitude_min_m - h, "altitude_min", t);
    record(h - b.altitude_max_m, "altitude_max", t);
    record(b.speed_min_mps - V, "speed_min", t);
    record(V - b.speed_max_mps, "speed_max", t);
    record(std::abs(hdot) - b.climb_rate_max_mps, "climb_rate", t);
    record(b.north_min_m - x(kNorth), "north_min", t);
    record(x(kNorth) - b.north_max_m, "north_max", t);
    record(b.east_min_m - x(kEast), "east_min", t);
    record(x(kEast) - b.east_max_m, "east_max", t);
    if (s.gamma_limit) record(std::abs(x(kGamma)) - b.gamma_max_rad, "gamma_limit", t);
    if (s.power_limit) record(power / b.propulsive_power_max_w - 1.0, "power_limit", t);
  }
  for (std::size_t k = 0; k < schedule.times().size(); ++k) {
    const Control& u = schedule.controls()[k];
    const double t = schedule.times()[k];
    record(b.throttle_min - u(kThrottle), "throttle_min", t);
    record(u(kThrottle) - b.throttle_max, "throttle_max", t);
    record(std::abs(u(kAlpha)) - b.alpha_max_rad, "alpha_limit", t);
    record(std::abs(u(kBank)) - b.bank_max_rad, "bank_limit", t);
  }
  const State& xf = r.trajectory.states.back();
  const BoundaryConditions& bc = s.boundary;
  r.terminal_position_error_m = std::hypot(xf(kNorth) - bc.target_north_m, xf(kEast) - bc.target_east_m);
  r.terminal_altitude_error_m = std::abs(xf(kAltitude) - bc.target_altitude_m);
  r.terminal_gamma_error_deg = std::abs(rad2deg(xf(kGamma) - bc.target_gamma_rad));
  r.terminal_heading_error_deg = std::abs(rad2deg(wrapToPi(xf(kHeading) - bc.target_heading_rad)));
  // The paper bounds each position component by 0.1 m; the horizontal norm is a little stricter.
  r.terminal_ok = xf.allFinite() && r.terminal_position_error_m <= tol.position_m &&
                  r.terminal_altitude_error_m <= tol.position_m && r.terminal_gamma_error_deg <= tol.angle_deg &&
                  r.terminal_heading_error_deg <= tol.angle_deg;
  r.path_ok = r.max_violation <= tol.path;
  if (r.max_violation <= 0.0) r.worst_constraint.clear();
  return r;
}

}  // namespace ascent_planner
