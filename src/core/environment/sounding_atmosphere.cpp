#include "ascent_planner/environment/sounding_atmosphere.h"

#include <cmath>
#include <stdexcept>
#include <tuple>
#include <utility>

namespace ascent_planner {

namespace {

[[noreturn]] void bad(const std::string& field, std::size_t i, const std::string& what) {
  throw std::invalid_argument("sounding levels: " + field + "[" + std::to_string(i) + "] " + what);
}

/// ISA log-slopes d ln(rho)/dh, d ln(p)/dh (hydrostatic: -g / (R T)) and d ln(T)/dh.
struct LogSlopes {
  double rho, p, T;
};
LogSlopes isaLogSlopes(const AtmosphereSample& s, const AtmosphereParameters& a) {
  const double rho = s.ddensity_dh / s.density_kgpm3,
               p = -a.gravity_mps2 / (a.gas_constant_j_per_kg_k * s.temperature_k);
  return {rho, p, p - rho};
}

/// A log-ratio to the ISA above the top level: the cubic Hermite from (value, slope) at the top
/// to (0, 0) one blend length L higher; returns the ratio and its slope at distance d above the top.
std::pair<double, double> fadeOut(double value, double slope, double d, double L) {
  if (d >= L) return {0.0, 0.0};
  const double t = d / L, t2 = t * t, t3 = t2 * t;
  const double h00 = 2 * t3 - 3 * t2 + 1, h10 = t3 - 2 * t2 + t, dh00 = 6 * t2 - 6 * t, dh10 = 3 * t2 - 4 * t + 1;
  return {value * h00 + L * slope * h10, (value * dh00 + L * slope * dh10) / L};
}

}  // namespace

double virtualTemperature(double T, double p, double Td) {
  if (!std::isfinite(Td)) return T;
  constexpr double eps = 0.622;
  const double tc = Td - 273.15;
  const double e = 611.2 * std::exp(17.67 * tc / (tc + 243.5));
  const double r = eps * e / (p - e);
  return T * (1.0 + r / eps) / (1.0 + r);
}

SoundingAtmosphere::SoundingAtmosphere(std::string source, const SoundingLevels& l, const AtmosphereParameters& isa,
                                       double blend_length_m)
    : source_(std::move(source)), isa_(isa), blend_length_m_(blend_length_m) {
  const std::size_t n = l.altitude_m.size();
  if (n < 2) throw std::invalid_argument("sounding levels: need at least two levels with pressure and temperature");
  if (l.pressure_pa.size() != n || l.temperature_k.size() != n || l.dew_point_k.size() != n)
    throw std::invalid_argument(
        "sounding levels: altitude_m, pressure_pa, temperature_k and dew_point_k differ in size");
  if (!std::isfinite(blend_length_m) || !(blend_length_m > 0.0))
    throw std::invalid_argument("sounding levels: blend length must be positive");
  std::vector<double> log_rho(n), log_p(n);
  level_density_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double h = l.altitude_m[i], p = l.pressure_pa[i], T = l.temperature_k[i], Td = l.dew_point_k[i];
    if (!std::isfinite(h)) bad("altitude_m", i, "is not finite");
    if (i > 0 && !(h > l.altitude_m[i - 1])) bad("altitude_m", i, "must exceed the level below");
    if (!std::isfinite(p) || !(p > 0.0)) bad("pressure_pa", i, "must be positive and finite");
    if (i > 0 && !(p < l.pressure_pa[i - 1])) bad("pressure_pa", i, "must decrease with height");
    if (!std::isfinite(T) || T < 150.0 || T > 350.0) bad("temperature_k", i, "must lie in [150, 350] K");
    if (!std::isnan(Td) && (!std::isfinite(Td) || Td > T)) bad("dew_point_k", i, "must be finite and <= temperature_k");
    const double Tv = virtualTemperature(T, p, Td);
    if (!std::isfinite(Tv) || Tv < T) bad("dew_point_k", i, "gives a vapour pressure at or above the pressure");
    level_density_[i] = p / (isa.gas_constant_j_per_kg_k * Tv);
    log_rho[i] = std::log(level_density_[i]);
    log_p[i] = std::log(p);
  }
  log_rho_ = MonotoneCubic(l.altitude_m, log_rho);
  log_p_ = MonotoneCubic(l.altitude_m, log_p);
  temperature_ = MonotoneCubic(l.altitude_m, l.temperature_k);
  // Log-ratios to the ISA at the first and last level, and their slopes at the last.
  const AtmosphereParameters& a = isa_.parameters();
  const AtmosphereSample i0 = isa_.at(l.altitude_m.front()), iN = isa_.at(l.altitude_m.back());
  const LogSlopes dN = isaLogSlopes(iN, a);
  bottom_ratio_ = {log_rho.front() - std::log(i0.density_kgpm3), log_p.front() - std::log(i0.pressure_pa),
                   std::log(l.temperature_k.front() / i0.temperature_k)};
  top_ratio_ = {log_rho.back() - std::log(iN.density_kgpm3), log_p.back() - std::log(iN.pressure_pa),
                std::log(l.temperature_k.back() / iN.temperature_k)};
  top_slope_ = {log_rho_.slopes().back() - dN.rho, log_p_.slopes().back() - dN.p,
                temperature_.slopes().back() / l.temperature_k.back() - dN.T};
}

AtmosphereSample SoundingAtmosphere::at(double h) const {
  const AtmosphereParameters& a = isa_.parameters();
  const double lo = minAltitude(), hi = maxAltitude();
  AtmosphereSample s;
  if (h >= lo && h <= hi) {
    const CurveSample r = log_rho_.evaluate(h), p = log_p_.evaluate(h), T = temperature_.evaluate(h);
    s.density_kgpm3 = std::exp(r.value);
    s.ddensity_dh = s.density_kgpm3 * r.d1;
    s.pressure_pa = std::exp(p.value);
    s.temperature_k = T.value;
    return s;
  }
  // Outside the levels: the ISA times exp(log-ratio), the ratio held below, faded out above.
  const AtmosphereSample i = isa_.at(h);
  const LogSlopes di = isaLogSlopes(i, a);
  double r_rho, r_p, r_T, dr_rho = 0.0;
  if (h < lo) {
    r_rho = bottom_ratio_[0];
    r_p = bottom_ratio_[1];
    r_T = bottom_ratio_[2];
  } else {
    const double d = h - hi, L = blend_length_m_;
    std::tie(r_rho, dr_rho) = fadeOut(top_ratio_[0], top_slope_[0], d, L);
    r_p = fadeOut(top_ratio_[1], top_slope_[1], d, L).first;
    r_T = fadeOut(top_ratio_[2], top_slope_[2], d, L).first;
  }
  s.density_kgpm3 = i.density_kgpm3 * std::exp(r_rho);
  s.ddensity_dh = s.density_kgpm3 * (di.rho + dr_rho);
  s.pressure_pa = i.pressure_pa * std::exp(r_p);
  s.temperature_k = i.temperature_k * std::exp(r_T);
  return s;
}

DensityAltitude SoundingAtmosphere::densityAltitude(double h) const {
  // One blend length above the top the air is the ISA's (and an optimizer's trial state far outside
  // the atmosphere must not make the inverse fail).
  if (!(h < maxAltitude() + blend_length_m_)) return {h, 1.0};
  const AtmosphereSample s = at(h);
  if (!std::isfinite(s.density_kgpm3) || !(s.density_kgpm3 > 0.0)) return {h, 1.0};
  DensityAltitude d;
  d.altitude_m = isa_.altitudeOfDensity(s.density_kgpm3);
  d.daltitude_dh = s.ddensity_dh / isa_.at(d.altitude_m).ddensity_dh;
  return d;
}

}  // namespace ascent_planner
