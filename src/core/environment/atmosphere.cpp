#include "ascent_planner/environment/atmosphere.h"

#include <cmath>
#include <stdexcept>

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

double StandardAtmosphere::altitudeOfDensity(double rho) const {
  if (!std::isfinite(rho) || !(rho > 0.0)) throw std::invalid_argument("density must be positive and finite");
  const double g = p_.gravity_mps2, R = p_.gas_constant_j_per_kg_k;
  // In a layer with lapse L from (h_b, T_b, rho_b): rho / rho_b = (T / T_b)^(-g / (R L) - 1), so
  // T = T_b (rho / rho_b)^(1 / (-g / (R L) - 1)) and h = h_b + (T - T_b) / L; isothermal:
  // rho / rho_b = exp(-g (h - h_b) / (R T_b)).
  auto gradient = [&](double hb, double Tb, double rhob, double L) {
    const double T = Tb * std::pow(rho / rhob, 1.0 / (-g / (R * L) - 1.0));
    return hb + (T - Tb) / L;
  };
  const double rho0 = p_.sea_level_pressure_pa / (R * p_.sea_level_temperature_k);
  const double rho11 = p11_ / (R * t11_), rho20 = p20_ / (R * t20_);
  if (rho > rho11) return gradient(0.0, p_.sea_level_temperature_k, rho0, p_.troposphere_lapse_k_per_m);
  if (rho > rho20) return p_.tropopause_altitude_m - R * t11_ / g * std::log(rho / rho11);
  return gradient(p_.stratosphere_altitude_m, t20_, rho20, p_.stratosphere_lapse_k_per_m);
}

}  // namespace ascent_planner
