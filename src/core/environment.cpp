#include <cmath>
#include <stdexcept>

#include "ascent_planner/environment/atmosphere.h"
#include "ascent_planner/environment/jet_stream_wind.h"
#include "ascent_planner/environment/tabulated_wind.h"

namespace ascent_planner {

StandardAtmosphere::StandardAtmosphere(const AtmosphereParameters& p) : p_(p) {
  const double g = p_.gravity_mps2, R = p_.gas_constant_j_per_kg_k;
  t11_ = p_.sea_level_temperature_k + p_.troposphere_lapse_k_per_m * p_.tropopause_altitude_m;
  p11_ =
      p_.sea_level_pressure_pa * std::pow(t11_ / p_.sea_level_temperature_k, -g / (R * p_.troposphere_lapse_k_per_m));
  t20_ = t11_;
  p20_ = p11_ * std::exp(-g * (p_.stratosphere_altitude_m - p_.tropopause_altitude_m) / (R * t11_));
}

AtmosphereSample StandardAtmosphere::at(double h) const {
  const double g = p_.gravity_mps2, R = p_.gas_constant_j_per_kg_k;
  AtmosphereSample s;
  double lapse = 0.0;
  if (h < p_.tropopause_altitude_m) {
    lapse = p_.troposphere_lapse_k_per_m;
    s.temperature_k = p_.sea_level_temperature_k + lapse * h;
    s.pressure_pa = p_.sea_level_pressure_pa * std::pow(s.temperature_k / p_.sea_level_temperature_k, -g / (R * lapse));
  } else if (h < p_.stratosphere_altitude_m) {
    s.temperature_k = t11_;
    s.pressure_pa = p11_ * std::exp(-g * (h - p_.tropopause_altitude_m) / (R * t11_));
  } else {
    lapse = p_.stratosphere_lapse_k_per_m;
    s.temperature_k = t20_ + lapse * (h - p_.stratosphere_altitude_m);
    s.pressure_pa = p20_ * std::pow(s.temperature_k / t20_, -g / (R * lapse));
  }
  s.density_kgpm3 = s.pressure_pa / (R * s.temperature_k);
  // rho = p / (R T) with dp/dh = -rho g (hydrostatic) and dT/dh = lapse.
  s.ddensity_dh = -s.density_kgpm3 * (g / (R * s.temperature_k) + lapse / s.temperature_k);
  return s;
}

JetStreamWind::JetStreamWind(const JetStreamParameters& p) : p_(p) {
  if (!(p_.std_altitude_m > 0.0)) throw std::invalid_argument("jet_stream.std_altitude_m must be positive");
  if (!(p_.valid_max_m > p_.valid_min_m))
    throw std::invalid_argument("jet_stream.valid_max_m must exceed jet_stream.valid_min_m");
}

WindSample JetStreamWind::at(double h) const {
  const bool outside = h < p_.valid_min_m || h > p_.valid_max_m;
  const double hc = std::min(std::max(h, p_.valid_min_m), p_.valid_max_m);
  const double hb = (hc - p_.mean_altitude_m) / p_.std_altitude_m, inv = 1.0 / p_.std_altitude_m;
  // Horner evaluation of the polynomial and its first two derivatives in h_bar.
  auto poly = [hb](const std::array<double, 8>& c, double& v, double& d1, double& d2) {
    v = d1 = d2 = 0.0;
    for (int k = 7; k >= 0; --k) {
      d2 = d2 * hb + 2.0 * d1;
      d1 = d1 * hb + v;
      v = v * hb + c[k];
    }
  };
  WindSample s;
  double e1, e2, n1, n2;
  poly(p_.east, s.east_mps, e1, e2);
  poly(p_.north, s.north_mps, n1, n2);
  if (!outside) {
    s.deast_dh = e1 * inv;
    s.dnorth_dh = n1 * inv;
    s.d2east_dh2 = e2 * inv * inv;
    s.d2north_dh2 = n2 * inv * inv;
  }
  return s;
}

TabulatedWind::TabulatedWind(std::string name, std::vector<double> altitude_m, std::vector<double> east_mps,
                             std::vector<double> north_mps)
    : name_(std::move(name)),
      east_(altitude_m, std::move(east_mps)),
      north_(std::move(altitude_m), std::move(north_mps)) {}

WindSample TabulatedWind::at(double h) const {
  const CurveSample e = east_.evaluate(h), n = north_.evaluate(h);
  WindSample s;
  s.east_mps = e.value;
  s.deast_dh = e.d1;
  s.d2east_dh2 = e.d2;
  s.north_mps = n.value;
  s.dnorth_dh = n.d1;
  s.d2north_dh2 = n.d2;
  return s;
}

}  // namespace ascent_planner
