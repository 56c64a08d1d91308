#include "ascent_planner/problem/path_constraints.h"

#include <cmath>
#include <limits>

namespace ascent_planner {

PathConstraintSet::PathConstraintSet(const Scenario& s, const AirshipDynamics& model) : model_(&model) {
  const ConstraintBounds& b = s.bounds;
  constexpr double inf = std::numeric_limits<double>::infinity();
  // The ceiling is a pressure altitude above sea level; planner altitudes are above the site.
  constraints_ = {
      {PathQuantity::kAltitude, b.altitude_min_m, b.altitude_max_m - model.siteElevation(), 1000.0, 1.0, "altitude_min",
       "altitude_max", kAltitude, false, 0.5},
      {PathQuantity::kSpeed, b.speed_min_mps, b.speed_max_mps, 10.0, 1.0, "speed_min", "speed_max", kSpeed, false,
       1e-3},
      {PathQuantity::kClimbRate, -b.climb_rate_max_mps, b.climb_rate_max_mps, 1.0, 1.0, "climb_rate", "climb_rate", -1,
       false, 1e-3},
      {PathQuantity::kNorth, b.north_min_m, b.north_max_m, 1.0e4, 1.0, "north_min", "north_max", kNorth, false, 1.0},
      {PathQuantity::kEast, b.east_min_m, b.east_max_m, 1.0e4, 1.0, "east_min", "east_max", kEast, false, 1.0},
  };
  if (s.gamma_limit)
    constraints_.push_back({PathQuantity::kGamma, -b.gamma_max_rad, b.gamma_max_rad, 0.1, 1.0, "gamma_limit",
                            "gamma_limit", kGamma, false, 5e-5});
  if (s.power_limit)
    constraints_.push_back({PathQuantity::kPower, -inf, b.propulsive_power_max_w, b.propulsive_power_max_w,
                            b.propulsive_power_max_w, "power_limit", "power_limit", -1, true,
                            1e-4 * b.propulsive_power_max_w});
  controls_ = {{kThrottle, b.throttle_min, b.throttle_max, "throttle_min", "throttle_max"},
               {kAlpha, -b.alpha_max_rad, b.alpha_max_rad, "alpha_limit", "alpha_limit"},
               {kBank, -b.bank_max_rad, b.bank_max_rad, "bank_limit", "bank_limit"}};
}

ConstraintValue PathConstraintSet::evaluate(const PathConstraint& c, const State& x, const Control& u,
                                            bool gradient) const {
  ConstraintValue r;
  const double V = x(kSpeed), g = x(kGamma);
  switch (c.quantity) {
    case PathQuantity::kAltitude:
      r.value = x(kAltitude);
      r.dx(kAltitude) = 1.0;
      break;
    case PathQuantity::kSpeed:
      r.value = V;
      r.dx(kSpeed) = 1.0;
      break;
    case PathQuantity::kClimbRate:  // hdot = V sin(gamma), Eq. 4
      r.value = V * std::sin(g);
      r.dx(kSpeed) = std::sin(g);
      r.dx(kGamma) = V * std::cos(g);
      break;
    case PathQuantity::kNorth:
      r.value = x(kNorth);
      r.dx(kNorth) = 1.0;
      break;
    case PathQuantity::kEast:
      r.value = x(kEast);
      r.dx(kEast) = 1.0;
      break;
    case PathQuantity::kGamma:
      r.value = g;
      r.dx(kGamma) = 1.0;
      break;
    case PathQuantity::kPower: {
      const ThrustSample t = model_->thrust().maxThrust(x(kAltitude), g);
      r.value = u(kThrottle) * t.thrust_n * V;
      if (gradient) {
        r.dx(kSpeed) = u(kThrottle) * t.thrust_n;
        r.dx(kGamma) = u(kThrottle) * t.dthrust_dgamma * V;
        r.dx(kAltitude) = u(kThrottle) * t.dthrust_dh * V;
        r.du(kThrottle) = t.thrust_n * V;
      }
      break;
    }
  }
  return r;
}

double violation(const PathConstraint& c, double g, const char** name) {
  const double below = (c.lower - g) / c.unit, above = (g - c.upper) / c.unit;
  if (below >= above) {
    *name = c.lower_name;
    return below;
  }
  *name = c.upper_name;
  return above;
}

}  // namespace ascent_planner
