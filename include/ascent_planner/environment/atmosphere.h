/// @file atmosphere.h
/// @brief International Standard Atmosphere, three layers (Sec. III.D, MODEL-NOTES "Atmosphere").
#pragma once

namespace ascent_planner {

/// Constants of the standard atmosphere. Defaults are the ISA sea-level values.
struct AtmosphereParameters {
  double sea_level_temperature_k = 288.15;     ///< ISA T0
  double sea_level_pressure_pa = 101325.0;     ///< ISA p0
  double gas_constant_j_per_kg_k = 287.05;     ///< specific gas constant of dry air (MODEL-NOTES)
  double gravity_mps2 = 9.80665;               ///< standard gravity
  double troposphere_lapse_k_per_m = -0.0065;  ///< 0..11 km gradient layer
  double tropopause_altitude_m = 11000.0;      ///< start of the isothermal layer
  double stratosphere_altitude_m = 20000.0;    ///< start of the +1 K/km layer
  double stratosphere_lapse_k_per_m = 0.001;   ///< "1.0 K/m" in the paper is a typo for K/km
};

/// Atmospheric state at one altitude, with the density slope used by the Jacobians.
struct AtmosphereSample {
  double temperature_k = 0.0;
  double pressure_pa = 0.0;
  double density_kgpm3 = 0.0;
  double ddensity_dh = 0.0;  ///< d(rho)/dh in kg/m^4
};

/// Piecewise ISA: T linear (or constant) per layer, p from the hydrostatic equation, rho = p/(R T).
class StandardAtmosphere {
 public:
  explicit StandardAtmosphere(const AtmosphereParameters& p = AtmosphereParameters());
  /// Temperature, pressure, density and d(rho)/dh at geometric altitude h (m). Valid for
  /// h below 32 km; negative altitudes extrapolate the first layer.
  AtmosphereSample at(double altitude_m) const;
  const AtmosphereParameters& parameters() const { return p_; }

 private:
  AtmosphereParameters p_;
  double t11_, p11_, p20_, t20_;  // layer-boundary temperature and pressure
};

}  // namespace ascent_planner
