#include <cmath>

#include "ascent_planner/problem/path_constraints.h"

namespace ascent_planner {

const char* name(PathConstraint c) {
  switch (c) {
    case PathConstraint::kAltitudeMin:
      return "altitude_min";
    case PathConstraint::kAltitudeMax:
      return "altitude_max";
    case PathConstraint::kSpeedMin:
      return "speed_min";
    case PathConstraint::kSpeedMax:
      return "speed_max";
    case PathConstraint::kDescentRate:
      return "descent_rate";
    case PathConstraint::kClimbRate:
      return "climb_rate";
    case PathConstraint::kNorthMin:
      return "north_min";
    case PathConstraint::kNorthMax:
      return "north_max";
    case PathConstraint::kEastMin:
      return "east_min";
    case PathConstraint::kEastMax:
      return "east_max";
    case PathConstraint::kGammaMax:
      return "gamma_max";
    case PathConstraint::kGammaMin:
      return "gamma_min";
    case PathConstraint::kPowerMax:
      return "power_max";
  }
  return "?";
}

PathConstraintSet::PathConstraintSet(const Scenario& s, const AirshipDynamics& model) : b_(s.bounds), model_(&model) {
  active_ = {PathConstraint::kAltitudeMin, PathConstraint::kAltitudeMax, PathConstraint::kSpeedMin,
             PathConstraint::kSpeedMax,    PathConstraint::kDescentRate, PathConstraint::kClimbRate,
             PathConstraint::kNorthMin,    PathConstraint::kNorthMax,    PathConstraint::kEastMin,
             PathConstraint::kEastMax};
  if (s.gamma_limit) {
    active_.push_back(PathConstraint::kGammaMax);
    active_.push_back(PathConstraint::kGammaMin);
  }
  if (s.power_limit) active_.push_back(PathConstraint::kPowerMax);
}

double PathConstraintSet::scale(PathConstraint c) const {
  switch (c) {
    case PathConstraint::kAltitudeMin:
    case PathConstraint::kAltitudeMax:
      return 1000.0;
    case PathConstraint::kSpeedMin:
    case PathConstraint::kSpeedMax:
      return 10.0;
    case PathConstraint::kDescentRate:
    case PathConstraint::kClimbRate:
      return 1.0;
    case PathConstraint::kNorthMin:
    case PathConstraint::kNorthMax:
    case PathConstraint::kEastMin:
    case PathConstraint::kEastMax:
      return 1.0e4;
    case PathConstraint::kGammaMax:
    case PathConstraint::kGammaMin:
      return 0.1;
    case PathConstraint::kPowerMax:
      return b_.propulsive_power_max_w;
  }
  return 1.0;
}

ConstraintValue PathConstraintSet::evaluate(PathConstraint c, const State& x, const Control& u, bool grad) const {
  ConstraintValue r;
  const double V = x(kSpeed), g = x(kGamma);
  switch (c) {
    case PathConstraint::kAltitudeMin:
      r.value = b_.altitude_min_m - x(kAltitude);
      r.dx(kAltitude) = -1;
      break;
    case PathConstraint::kAltitudeMax:
      r.value = x(kAltitude) - b_.altitude_max_m;
      r.dx(kAltitude) = 1;
      break;
    case PathConstraint::kSpeedMin:
      r.value = b_.speed_min_mps - V;
      r.dx(kSpeed) = -1;
      break;
    case PathConstraint::kSpeedMax:
      r.value = V - b_.speed_max_mps;
      r.dx(kSpeed) = 1;
      break;
    case PathConstraint::kDescentRate:
    case PathConstraint::kClimbRate: {
      const double sign = c == PathConstraint::kClimbRate ? 1.0 : -1.0;  // hdot = V sin(gamma), Eq. 4
      r.value = sign * V * std::sin(g) - b_.climb_rate_max_mps;
      r.dx(kSpeed) = sign * std::sin(g);
      r.dx(kGamma) = sign * V * std::cos(g);
      break;
    }
    case PathConstraint::kNorthMin:
      r.value = b_.north_min_m - x(kNorth);
      r.dx(kNorth) = -1;
      break;
    case PathConstraint::kNorthMax:
      r.value = x(kNorth) - b_.north_max_m;
      r.dx(kNorth) = 1;
      break;
    case PathConstraint::kEastMin:
      r.value = b_.east_min_m - x(kEast);
      r.dx(kEast) = -1;
      break;
    case PathConstraint::kEastMax:
      r.value = x(kEast) - b_.east_max_m;
      r.dx(kEast) = 1;
      break;
    case PathConstraint::kGammaMax:
      r.value = g - b_.gamma_max_rad;
      r.dx(kGamma) = 1;
      break;
    case PathConstraint::kGammaMin:
      r.value = -b_.gamma_max_rad - g;
      r.dx(kGamma) = -1;
      break;
    case PathConstraint::kPowerMax: {
      const ThrustSample t = model_->thrust().maxThrust(x(kAltitude), g);
      r.value = u(kThrottle) * t.thrust_n * V - b_.propulsive_power_max_w;
      if (grad) {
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

}  // namespace ascent_planner
