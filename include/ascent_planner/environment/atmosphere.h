/// @file atmosphere.h
/// @brief The atmosphere interface and the International Standard Atmosphere, three layers
///        (Sec. III.D, MODEL-NOTES "Atmosphere").
#pragma once

#include <memory>
#include <string>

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

/// The ISA altitude that has a given density ("density altitude") and its slope along the real
/// altitude. The trimmed-thrust table (built in the ISA, Sec. III.B) is read there: trimmed flight
/// depends on the air only through its density.
struct DensityAltitude {
  double altitude_m = 0.0;
  double daltitude_dh = 1.0;
};

/// Air over altitude above sea level, m.
class AtmosphereModel {
 public:
  virtual ~AtmosphereModel() = default;
  virtual AtmosphereSample at(double altitude_m) const = 0;
  virtual DensityAltitude densityAltitude(double altitude_m) const = 0;
  /// "isa" or "sounding:<source>".
  virtual std::string name() const = 0;
};

using AtmosphereModelPtr = std::shared_ptr<const AtmosphereModel>;

/// Piecewise ISA: T linear (or constant) per layer, p from the hydrostatic equation, rho = p/(R T).
class StandardAtmosphere final : public AtmosphereModel {
 public:
  explicit StandardAtmosphere(const AtmosphereParameters& p = AtmosphereParameters());
  /// Temperature, pressure, density and d(rho)/dh at geometric altitude h (m). Valid for
  /// h below 32 km; negative altitudes extrapolate the first layer.
  AtmosphereSample at(double altitude_m) const override;
  /// In the ISA itself the density altitude is the altitude.
  DensityAltitude densityAltitude(double altitude_m) const override { return {altitude_m, 1.0}; }
  std::string name() const override { return "isa"; }
  /// The altitude at which the ISA has density rho (the inverse of at(h).density_kgpm3), m.
  /// @throws std::invalid_argument for a density that is not positive and finite.
  double altitudeOfDensity(double density_kgpm3) const;
  const AtmosphereParameters& parameters() const { return p_; }

 private:
  AtmosphereParameters p_;
  double t11_, p11_, p20_, t20_;  // layer-boundary temperature and pressure
};

}  // namespace ascent_planner
