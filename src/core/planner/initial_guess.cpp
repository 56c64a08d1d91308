#include "ascent_planner/planner/initial_guess.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "ascent_planner/dynamics/rk4_integrator.h"

namespace ascent_planner {

namespace {

double clampAbs(double v, double lim) { return std::max(-lim, std::min(lim, v)); }

/// Angle of attack giving the normal force F_n = (T sin a + L) cos(phi), by Newton on alpha.
double alphaForNormalForce(const AirshipDynamics& m, const State& x, double throttle, double phi, double normal_n,
                           double alpha_max) {
  const double rho = m.atmosphere().at(x(kAltitude)).density_kgpm3;
  const double qS = 0.5 * rho * x(kSpeed) * x(kSpeed) * m.aerodynamics().referenceArea();
  const double T = throttle * m.thrust().maxThrust(x(kAltitude), x(kGamma)).thrust_n;
  const double target = normal_n / std::max(std::cos(phi), 0.5);
  double a = 0.05;
  for (int it = 0; it < 20; ++it) {
    const CoefficientSample cl = m.aerodynamics().lift(a);
    const double f = T * std::sin(a) + qS * cl.value - target, df = T * std::cos(a) + qS * cl.dalpha;
    if (std::abs(df) < 1e-9) break;
    const double next = clampAbs(a - f / df, alpha_max);
    if (std::abs(next - a) < 1e-10) break;
    a = next;
  }
  return a;
}

/// One flight of the guidance law with a given arrival circle.
struct Flight {
  InitialGuess guess;
  double score = std::numeric_limits<double>::infinity();  ///< s: final time plus terminal misses
};

/// The guidance law (the same for every request):
///  - vertical: full throttle, a climb (or descent) at 95 % of the steepest allowed path angle
///    (the gamma limit, and |hdot| <= hdot_max), tapered to level flight over the last kilometre;
///    alpha inverts the normal-force equation for a first-order response of gamma (300 s);
///  - horizontal: the ground course of a vector field that converges onto the arrival circle, the
///    circle of radius R through the station tangent to the arrival heading (turning clockwise
///    for direction +1), corrected for the wind's cross component (head into the wind when it is
///    stronger than the airship); bank proportional to the heading error, saturated;
///  - the flight ends at the station, on the circle at the target altitude: the first closest
///    approach to the station, within the circle's radius, after the altitude is reached with
///    the heading within 45 deg.
Flight flyGuidance(const AirshipDynamics& m, const Scenario& s, double radius_m, int direction, double dt) {
  const ConstraintBounds& b = s.bounds;
  const BoundaryConditions& bc = s.boundary;
  constexpr double kTauGamma = 300.0, kBankGain = 2.0, kFieldGain = 1.5, kMaxTime = 2.0e5, kTaper = 1000.0;
  const double psi_f = bc.target_heading_rad;
  // Circle centre: to the right of the arrival direction for a clockwise orbit, left otherwise.
  const double cn = bc.target_north_m - direction * radius_m * std::sin(psi_f);
  const double ce = bc.target_east_m + direction * radius_m * std::cos(psi_f);
  State x = bc.initial;
  Flight out;
  std::vector<double> times;
  std::vector<Control> controls;
  Trajectory& flown = out.guess.flown;
  bool at_altitude = false;
  double best_d = std::numeric_limits<double>::infinity();
  std::size_t best_k = 0;
  for (double t = 0.0; t <= kMaxTime; t += dt) {
    const double V = std::max(x(kSpeed), 0.5), dh = bc.target_altitude_m - x(kAltitude);
    // Vertical channel.
    double gamma_cap = std::asin(std::min(1.0, 0.95 * b.climb_rate_max_mps / V));
    if (s.gamma_limit) gamma_cap = std::min(gamma_cap, 0.95 * b.gamma_max_rad);
    const double gamma_ref = gamma_cap * std::clamp(dh / kTaper, -1.0, 1.0);
    // Horizontal channel: vector field onto the circle, then the wind triangle.
    const double rn = x(kNorth) - cn, re = x(kEast) - ce, d = std::hypot(rn, re);
    const double bearing = std::atan2(re, rn);
    const double course = bearing + direction * (0.5 * kPi + std::atan(kFieldGain * (d - radius_m) / radius_m));
    const WindSample w = m.wind().at(x(kAltitude));
    const double vh = V * std::cos(x(kGamma));
    const double cross = -w.north_mps * std::sin(course) + w.east_mps * std::cos(course);
    const double heading = course - std::asin(std::clamp(cross / std::max(vh, 0.1), -1.0, 1.0));
    const double phi = clampAbs(kBankGain * wrapToPi(heading - x(kHeading)), b.bank_max_rad);
    const double mT = m.mass().at(m.atmosphere().at(x(kAltitude)).density_kgpm3).total_mass_kg;
    const double normal = mT * V * (gamma_ref - x(kGamma)) / kTauGamma + m.mass().netWeight() * std::cos(x(kGamma));
    const Control u(b.throttle_max, alphaForNormalForce(m, x, b.throttle_max, phi, normal, b.alpha_max_rad), phi);
    times.push_back(t);
    controls.push_back(u);
    flown.time_s.push_back(t);
    flown.states.push_back(x);
    flown.controls.push_back(u);
    if (std::abs(dh) < 20.0) at_altitude = true;
    if (at_altitude) {
      const double dist = std::hypot(x(kNorth) - bc.target_north_m, x(kEast) - bc.target_east_m);
      const bool aligned = std::abs(wrapToPi(x(kHeading) - psi_f)) < deg2rad(45.0);
      // Only a pass along the arrival circle near the station counts (an aligned heading far
      // from it, while still converging onto the circle, is no arrival).
      if (aligned && dist < std::max(radius_m, 2000.0) && dist < best_d) {
        best_d = dist;
        best_k = times.size() - 1;
      } else if (std::isfinite(best_d) && dist > best_d + 50.0) {
        break;  // past the closest approach
      }
    }
    const State next = rk4Step(m, x, u, u, u, dt);
    if (!next.allFinite()) break;
    x = next;
  }
  const std::size_t end = std::isfinite(best_d) ? best_k : times.size() - 1;
  times.resize(end + 1);
  controls.resize(end + 1);
  flown.time_s.resize(end + 1);
  flown.states.resize(end + 1);
  flown.controls.resize(end + 1);
  if (times.size() < 2) {  // too short to be a schedule: hold the first control for a minute
    times.push_back(times.back() + 60.0);
    controls.push_back(controls.back());
  }
  const State& xf = flown.states.back();
  const double miss = std::hypot(xf(kNorth) - bc.target_north_m, xf(kEast) - bc.target_east_m) +
                      std::abs(xf(kAltitude) - bc.target_altitude_m);
  const double heading_miss = std::abs(wrapToPi(xf(kHeading) - psi_f));
  out.guess.controls = ControlSchedule(times, controls);
  out.guess.final_time_s = times.back();
  out.guess.arrived = std::isfinite(best_d);
  // A miss costs as much time as flying it at 10 m/s; a heading miss as much as a turn.
  out.score = times.back() + miss / 10.0 + heading_miss * 5000.0 + (out.guess.arrived ? 0.0 : kMaxTime);
  return out;
}

}  // namespace

InitialGuess guidanceGuess(const AirshipDynamics& m, const Scenario& s) {
  // The arrival circle's radius is searched around the level-turn radius at the station,
  // m_T V^2 / ((mg - B) tan(phi_max)) at the full-power trim speed there, in both directions.
  const BoundaryConditions& bc = s.boundary;
  const double h = bc.target_altitude_m;
  const double rho = m.atmosphere().at(h).density_kgpm3, mT = m.mass().at(rho).total_mass_kg;
  const double power = m.parameters().airship.propulsivePower(), T = m.thrust().maxThrust(h, 0.0).thrust_n;
  const double V = power / std::max(T, 1.0);
  const double r_ref =
      std::clamp(mT * V * V / (m.mass().netWeight() * std::tan(s.bounds.bank_max_rad)), 2000.0, 200000.0);
  Flight best;
  for (double factor : {0.35, 0.5, 0.7, 1.0})
    for (int direction : {1, -1}) {
      Flight f = flyGuidance(m, s, factor * r_ref, direction, 20.0);
      if (f.score < best.score) best = std::move(f);
    }
  return best.guess;
}

}  // namespace ascent_planner
