#include "ascent_planner/planner/trajectory_verifier.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "ascent_planner/problem/path_constraints.h"
#include "ascent_planner/problem/terminal_conditions.h"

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
       << " m altitude, " << terminal_gamma_error_deg << " deg gamma, " << terminal_heading_error_deg << " deg heading";
  if (!path_ok)
    os << (terminal_ok ? "" : ";") << " constraint " << worst_constraint << " violated by " << max_violation
       << " at t = " << worst_time_s << " s";
  return os.str();
}

VerificationReport verifyPlan(const AirshipDynamics& model, const Scenario& s, const ControlSchedule& schedule,
                              int steps, const VerificationTolerances& tol) {
  VerificationReport r;
  r.trajectory = simulate(model, s.boundary.initial, schedule, steps);
  const PathConstraintSet set(s, model);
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
    const double V = x(kSpeed), hdot = V * std::sin(x(kGamma));
    r.max_north_m = std::max(r.max_north_m, x(kNorth));
    r.min_north_m = std::min(r.min_north_m, x(kNorth));
    r.max_east_m = std::max(r.max_east_m, x(kEast));
    r.min_east_m = std::min(r.min_east_m, x(kEast));
    r.max_altitude_m = std::max(r.max_altitude_m, x(kAltitude));
    r.max_speed_mps = std::max(r.max_speed_mps, V);
    r.min_speed_mps = std::min(r.min_speed_mps, V);
    r.max_climb_rate_mps = std::max(r.max_climb_rate_mps, hdot);
    r.max_descent_rate_mps = std::max(r.max_descent_rate_mps, -hdot);
    r.max_abs_gamma_deg = std::max(r.max_abs_gamma_deg, std::abs(rad2deg(x(kGamma))));
    r.max_power_w =
        std::max(r.max_power_w, u(kThrottle) * model.thrust().maxThrust(x(kAltitude), x(kGamma)).thrust_n * V);
    for (const PathConstraint& c : set.constraints()) {
      const char* name = "";
      const double v = violation(c, set.evaluate(c, x, u, false).value, &name);
      record(v, name, t);
    }
  }
  for (std::size_t k = 0; k < schedule.times().size(); ++k)
    for (const ControlBound& cb : set.controlBounds()) {
      const double u = schedule.controls()[k](cb.index), t = schedule.times()[k];
      record(cb.lower - u, cb.lower_name, t);
      record(u - cb.upper, cb.upper_name, t);
    }
  const State& xf = r.trajectory.states.back();
  const Eigen::Matrix<double, 5, 1> e = terminalResiduals(s.boundary, xf);
  r.terminal_gamma_error_deg = std::abs(rad2deg(e(0)));
  r.terminal_heading_error_deg = std::abs(rad2deg(e(1)));
  r.terminal_position_error_m = std::hypot(e(2), e(3));
  r.terminal_altitude_error_m = std::abs(e(4));
  // The paper bounds each position component by 0.1 m; the horizontal norm is a little stricter.
  r.terminal_ok = xf.allFinite() && r.terminal_position_error_m <= tol.position_m &&
                  r.terminal_altitude_error_m <= tol.position_m && r.terminal_gamma_error_deg <= tol.angle_deg &&
                  r.terminal_heading_error_deg <= tol.angle_deg;
  r.path_ok = r.max_violation <= tol.path;
  if (r.max_violation <= 0.0) r.worst_constraint.clear();
  return r;
}

}  // namespace ascent_planner
