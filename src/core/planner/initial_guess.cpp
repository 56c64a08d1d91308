#include "ascent_planner/planner/initial_guess.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <utility>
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
  /// s: final time plus terminal misses (scoreInAirspace adds leaving the airspace)
  double score = std::numeric_limits<double>::infinity();
  /// Where the flight first reached the station's altitude (north, east, m), if it did.
  std::optional<std::pair<double, double>> at_altitude;
  /// Where the approach began (north, east, m): the start, or the end of the last positioning leg
  /// (the climb's start on the low route, the descent's on the cruise).
  std::pair<double, double> approach_start{0.0, 0.0};
  /// The largest distances (m) beyond the airspace's north, south, east and west bounds, and
  /// below its floor or above its ceiling (0 inside).
  double beyond_north_m = 0.0, beyond_south_m = 0.0, beyond_east_m = 0.0, beyond_west_m = 0.0, beyond_altitude_m = 0.0;
  /// The largest distance (m) horizontally outside the airspace box of Eq. 26.
  double horizontalExcursion() const {
    return std::max({beyond_north_m, beyond_south_m, beyond_east_m, beyond_west_m});
  }
  /// The largest distance (m) outside the airspace box of Eq. 26.
  double excursion() const { return std::max(horizontalExcursion(), beyond_altitude_m); }
};

/// A positioning leg before the approach: a flight at `altitude_m` (climbing or descending to it)
/// towards a point (north, east, m) upwind of the station (upwindGuesses). The next leg, or the
/// approach, begins within kArrivedM of it, or when the leg stops closing in.
struct Positioning {
  double north_m = 0.0, east_m = 0.0, altitude_m = 0.0;
};

constexpr double kAirspaceMarginM = 5000.0;  ///< m, how far inside its bounds a leg's point stays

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
///    the heading within 45 deg;
///  - with positioning legs (`legs`), the flight first flies each leg in turn: to its altitude and
///    its point (the same vertical channel and wind triangle), then the approach above.
Flight flyGuidance(const AirshipDynamics& m, const Scenario& s, double radius_m, int direction, double dt,
                   const std::vector<Positioning>& legs = {}) {
  const ConstraintBounds& b = s.bounds;
  const BoundaryConditions& bc = s.boundary;
  constexpr double kTauGamma = 300.0, kBankGain = 2.0, kFieldGain = 1.5, kMaxTime = 2.0e5, kTaper = 1000.0;
  const double psi_f = bc.target_heading_rad;
  // Circle centre: to the right of the arrival direction for a clockwise orbit, left otherwise.
  const double cn = bc.target_north_m - direction * radius_m * std::sin(psi_f);
  const double ce = bc.target_east_m + direction * radius_m * std::cos(psi_f);
  State x = bc.initial;
  Flight out;
  out.approach_start = std::make_pair(x(kNorth), x(kEast));
  std::vector<double> times;
  std::vector<Control> controls;
  Trajectory& flown = out.guess.flown;
  bool at_altitude = false;
  double best_d = std::numeric_limits<double>::infinity();
  std::size_t best_k = 0;
  // A positioning leg is flown until within kArrivedM of its point, or until an hour passes in
  // which it closed in by less than kProgressM (a wind stronger than the airship at its altitude).
  constexpr double kArrivedM = 2000.0, kProgressM = 1000.0, kProgressWindowS = 3600.0, kLegAltitudeM = 100.0;
  std::size_t leg_index = 0;
  bool positioning = !legs.empty();
  double window_start_t = 0.0;
  double window_start_d = positioning ? std::hypot(legs[0].north_m - x(kNorth), legs[0].east_m - x(kEast)) : 0.0;
  for (double t = 0.0; t <= kMaxTime; t += dt) {
    const double V = std::max(x(kSpeed), 0.5);
    // The wind triangle: the heading that flies a ground course, crabbing into the cross wind.
    const WindSample w = m.wind().at(x(kAltitude));
    const double vh = V * std::cos(x(kGamma));
    const auto headingFor = [&](double c) {
      const double cross = -w.north_mps * std::sin(c) + w.east_mps * std::cos(c);
      return c - std::asin(std::clamp(cross / std::max(vh, 0.1), -1.0, 1.0));
    };
    double course = 0.0;
    if (positioning) {
      const Positioning& leg = legs[leg_index];
      const double dn = leg.north_m - x(kNorth), de = leg.east_m - x(kEast), d = std::hypot(dn, de);
      course = std::atan2(de, dn);
      // The progress is judged once the airship flies the leg: at its altitude (a climb to a
      // cruise through the jet loses ground on the way) and on the heading for the point (a turn
      // at 5 deg of bank takes hours near the ground, where the turn radius is ~80 km).
      if (std::abs(wrapToPi(headingFor(course) - x(kHeading))) > deg2rad(30.0) ||
          std::abs(leg.altitude_m - x(kAltitude)) > kLegAltitudeM) {
        window_start_t = t;
        window_start_d = d;
      } else if (t - window_start_t >= kProgressWindowS) {
        if (window_start_d - d < kProgressM) positioning = false;
        window_start_t = t;
        window_start_d = d;
      }
      if (d < kArrivedM) positioning = false;
      if (!positioning && ++leg_index < legs.size()) {  // on to the next leg
        positioning = true;
        window_start_t = t;
        window_start_d = std::hypot(legs[leg_index].north_m - x(kNorth), legs[leg_index].east_m - x(kEast));
        course = std::atan2(legs[leg_index].east_m - x(kEast), legs[leg_index].north_m - x(kNorth));
      }
      if (!positioning) out.approach_start = std::make_pair(x(kNorth), x(kEast));
    }
    const double dh = (positioning ? legs[leg_index].altitude_m : bc.target_altitude_m) - x(kAltitude);
    // Vertical channel.
    double gamma_cap = std::asin(std::min(1.0, 0.95 * b.climb_rate_max_mps / V));
    if (s.gamma_limit) gamma_cap = std::min(gamma_cap, 0.95 * b.gamma_max_rad);
    const double gamma_ref = gamma_cap * std::clamp(dh / kTaper, -1.0, 1.0);
    // Horizontal channel: vector field onto the circle (or the leg's point), then the wind triangle.
    if (!positioning) {
      const double rn = x(kNorth) - cn, re = x(kEast) - ce, d = std::hypot(rn, re);
      const double bearing = std::atan2(re, rn);
      course = bearing + direction * (0.5 * kPi + std::atan(kFieldGain * (d - radius_m) / radius_m));
    }
    const double heading = headingFor(course);
    const double phi = clampAbs(kBankGain * wrapToPi(heading - x(kHeading)), b.bank_max_rad);
    const double mT = m.mass().at(m.atmosphere().at(x(kAltitude)).density_kgpm3).total_mass_kg;
    const double normal = mT * V * (gamma_ref - x(kGamma)) / kTauGamma + m.mass().netWeight() * std::cos(x(kGamma));
    const Control u(b.throttle_max, alphaForNormalForce(m, x, b.throttle_max, phi, normal, b.alpha_max_rad), phi);
    times.push_back(t);
    controls.push_back(u);
    flown.time_s.push_back(t);
    flown.states.push_back(x);
    flown.controls.push_back(u);
    out.beyond_north_m = std::max(out.beyond_north_m, x(kNorth) - b.north_max_m);
    out.beyond_south_m = std::max(out.beyond_south_m, b.north_min_m - x(kNorth));
    out.beyond_east_m = std::max(out.beyond_east_m, x(kEast) - b.east_max_m);
    out.beyond_west_m = std::max(out.beyond_west_m, b.east_min_m - x(kEast));
    // altitude_max_m is above sea level, the states' altitude above the site
    out.beyond_altitude_m = std::max({out.beyond_altitude_m, b.altitude_min_m - x(kAltitude),
                                      x(kAltitude) - (b.altitude_max_m - m.siteElevation())});
    if (!positioning && std::abs(dh) < 20.0 && !at_altitude) {
      at_altitude = true;
      out.at_altitude = std::make_pair(x(kNorth), x(kEast));
    }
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

/// A flight's score with leaving the airspace counted as a miss of that distance.
double scoreInAirspace(const Flight& f) { return f.score + f.excursion() / 10.0; }

constexpr double kDt = 20.0;  ///< s, the guidance law's step

/// The guidance law's best flight onto the arrival circle, and that circle.
struct Direct {
  Flight best;
  double radius_m = 0.0;
  int direction = 1;
  double trim_power_w = 0.0;  ///< propulsive power, W (the level trim speed is this over T_max)
};

Direct directFlights(const AirshipDynamics& m, const Scenario& s) {
  // The arrival circle's radius is searched around the level-turn radius at the station,
  // m_T V^2 / ((mg - B) tan(phi_max)) at the full-power trim speed there, in both directions.
  const BoundaryConditions& bc = s.boundary;
  const double h = bc.target_altitude_m;
  const double rho = m.atmosphere().at(h).density_kgpm3, mT = m.mass().at(rho).total_mass_kg;
  const double power = m.parameters().airship.propulsivePower(), T = m.thrust().maxThrust(h, 0.0).thrust_n;
  const double V = power / std::max(T, 1.0);
  const double r_ref =
      std::clamp(mT * V * V / (m.mass().netWeight() * std::tan(s.bounds.bank_max_rad)), 2000.0, 200000.0);
  Direct d;
  d.trim_power_w = power;
  for (double factor : {0.35, 0.5, 0.7, 1.0})
    for (int direction : {1, -1}) {
      Flight f = flyGuidance(m, s, factor * r_ref, direction, kDt);
      if (f.score < d.best.score) d.best = std::move(f), d.radius_m = factor * r_ref, d.direction = direction;
    }
  return d;
}

}  // namespace

InitialGuess guidanceGuess(const AirshipDynamics& m, const Scenario& s) { return directFlights(m, s).best.guess; }

std::vector<InitialGuess> upwindGuesses(const AirshipDynamics& m, const Scenario& s) {
  const Direct direct = directFlights(m, s);
  if (direct.best.guess.arrived && direct.best.excursion() <= 0.0) return {};
  const BoundaryConditions& bc = s.boundary;
  const double power = direct.trim_power_w;
  // The climb drifts with a wind stronger than the airship (the jet stream) out of the airspace or
  // past the station for good. Two other routes, each a leg flown before the guidance law's
  // approach (Positioning), towards a point corrected by each flight's miss at the station's
  // altitude (a fixed-point iteration of at most kLegFlights flights on the direct flight's circle):
  //  - positioning low: level at the start's altitude (the slowest wind below a jet) to a point
  //    upwind of the station by the climb's own drift, then the climb;
  //  - cruising high: the climb to the altitude above the station where the airship gains most on
  //    the wind (its level full-power trim speed less the wind speed), there to a point upwind of
  //    the station by the drift of the descent, then the descent onto the station. A climb that
  //    drifts out of the airspace on the way up starts after a low leg to a point moved back by
  //    that excursion (and a margin), corrected in the same iteration.
  constexpr int kLegFlights = 6;
  // A start longer than this (s) is no start: the plans it led to in the sweeps were 8-14 h
  // flights that the jet's wind-shear instability keeps any open-loop replay from reproducing, or
  // none, after 10-30 s of solves (docs/BENCHMARKS.md "Upwind guesses").
  constexpr double kMaxUpwindFlightS = 12.0 * 3600.0;
  constexpr double kCloseEnoughM = 1000.0, kCruiseStepM = 250.0, kCeilingMarginM = 500.0;
  const ConstraintBounds& b = s.bounds;
  // A point kAirspaceMarginM inside the airspace's horizontal bounds (its middle on an axis
  // narrower than twice that).
  const auto within = [](double v, double lo, double hi) {
    return lo + kAirspaceMarginM <= hi - kAirspaceMarginM ? std::clamp(v, lo + kAirspaceMarginM, hi - kAirspaceMarginM)
                                                          : 0.5 * (lo + hi);
  };
  const auto inside = [&](double north, double east) {
    return std::make_pair(within(north, b.north_min_m, b.north_max_m), within(east, b.east_min_m, b.east_max_m));
  };
  std::vector<Flight> found;  // each route's best flight that arrives
  struct Route {
    double altitude_m;
    /// The route's leg point is first approach_start + (station - reached).
    std::pair<double, double> approach_start, reached;
    bool low_leg_first;  ///< a low leg moves the climb back into the airspace
  };
  std::vector<Route> routes;
  const std::pair<double, double> station{bc.target_north_m, bc.target_east_m};
  const double h0 = bc.initial(kAltitude);
  if (direct.best.at_altitude) routes.push_back({h0, direct.best.approach_start, *direct.best.at_altitude, false});
  const auto gain = [&](double h) {
    const double T = m.thrust().maxThrust(h, 0.0).thrust_n;
    const WindSample w = m.wind().at(h);
    return power / std::max(T, 1.0) - std::hypot(w.north_mps, w.east_mps);
  };
  double cruise = bc.target_altitude_m;
  const double ceiling = b.altitude_max_m - m.siteElevation();  // above the site, as the states' altitude
  for (double h = bc.target_altitude_m; h <= ceiling - kCeilingMarginM; h += kCruiseStepM)
    if (gain(h) > gain(cruise)) cruise = h;
  if (cruise > bc.target_altitude_m) routes.push_back({cruise, station, station, true});
  for (const Route& route : routes) {
    std::optional<Flight> best;
    std::pair<double, double> reached = route.reached, approach_start = route.approach_start;
    std::optional<std::pair<double, double>> low;  // the low leg's point, once one is needed
    std::vector<Positioning> last;                 // the legs of the last flight
    const auto same = [](const Positioning& a, const Positioning& c) {
      return std::hypot(a.north_m - c.north_m, a.east_m - c.east_m) < 1.0 && a.altitude_m == c.altitude_m;
    };
    for (int k = 0; k < kLegFlights; ++k) {
      const double miss_n = station.first - reached.first, miss_e = station.second - reached.second;
      std::vector<Positioning> legs;
      if (low) legs.push_back({low->first, low->second, h0});
      const std::pair<double, double> p = inside(approach_start.first + miss_n, approach_start.second + miss_e);
      legs.push_back({p.first, p.second, route.altitude_m});
      if (legs.size() == last.size() && std::equal(legs.begin(), legs.end(), last.begin(), same))
        break;  // the same flight again (a point held at the airspace's edge)
      last = legs;
      Flight f = flyGuidance(m, s, direct.radius_m, direct.direction, kDt, legs);
      if (!f.at_altitude) break;
      reached = *f.at_altitude;
      approach_start = f.approach_start;
      // Out of the airspace horizontally, by more than a metre (a low leg at the floor may dip
      // below it by centimetres).
      const bool out_of_airspace = f.horizontalExcursion() > 1.0;
      if (route.low_leg_first && out_of_airspace) {
        std::pair<double, double> q = low.value_or(std::make_pair(bc.initial(kNorth), bc.initial(kEast)));
        if (f.beyond_north_m > 0.0) q.first -= f.beyond_north_m + kAirspaceMarginM;
        if (f.beyond_south_m > 0.0) q.first += f.beyond_south_m + kAirspaceMarginM;
        if (f.beyond_east_m > 0.0) q.second -= f.beyond_east_m + kAirspaceMarginM;
        if (f.beyond_west_m > 0.0) q.second += f.beyond_west_m + kAirspaceMarginM;
        low = inside(q.first, q.second);
      }
      const bool close = std::hypot(station.first - reached.first, station.second - reached.second) < kCloseEnoughM;
      if (f.guess.arrived && f.guess.final_time_s <= kMaxUpwindFlightS &&
          (!best || scoreInAirspace(f) < scoreInAirspace(*best)))
        best = std::move(f);
      if (close && !out_of_airspace) break;
    }
    // Only a route that arrives and beats the direct flight, airspace counted, is another start.
    if (best && scoreInAirspace(*best) < scoreInAirspace(direct.best)) found.push_back(std::move(*best));
  }
  std::stable_sort(found.begin(), found.end(),
                   [](const Flight& a, const Flight& c) { return scoreInAirspace(a) < scoreInAirspace(c); });
  std::vector<InitialGuess> out;
  for (Flight& f : found) out.push_back(std::move(f.guess));
  return out;
}

}  // namespace ascent_planner
