/// @file sounding_atmosphere.h
/// @brief The day's atmosphere from a radiosonde sounding: density p / (R T_v) at the levels,
///        interpolated in altitude and blended into the standard atmosphere above the top.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "ascent_planner/environment/atmosphere.h"
#include "ascent_planner/math/monotone_cubic.h"

namespace ascent_planner {

/// Thermodynamic levels of a sounding, altitude above sea level.
struct SoundingLevels {
  std::vector<double> altitude_m;     ///< strictly increasing
  std::vector<double> pressure_pa;    ///< strictly decreasing, positive
  std::vector<double> temperature_k;  ///< air temperature
  std::vector<double> dew_point_k;    ///< NaN where the sounding gives none (dry air is assumed there)
  std::size_t size() const { return altitude_m.size(); }
};

/// Virtual temperature T_v = T (1 + r / eps) / (1 + r), the temperature at which dry air would have
/// the moist air's density at the same pressure: mixing ratio r = eps e / (p - e), eps = 0.622, with
/// the vapour pressure e over water at the dew point (Bolton 1980,
/// e = 611.2 Pa exp(17.67 t_d / (t_d + 243.5)), t_d in deg C). A NaN dew point gives T_v = T.
double virtualTemperature(double temperature_k, double pressure_pa, double dew_point_k);

/// Density rho_k = p_k / (R T_v,k) at each level. Between levels ln(rho), ln(p) and T are monotone
/// cubics in altitude (C1, exact at the levels, no overshoot). Above the top level the log-ratio to
/// the ISA, ln(rho / rho_ISA) (and likewise for p and T), goes to zero with zero slope over
/// `blend_length_m` (a cubic Hermite, so rho and d(rho)/dh stay continuous); below the first level
/// the ratio is held. The sample's temperature is the air temperature, not the virtual one.
class SoundingAtmosphere final : public AtmosphereModel {
 public:
  static constexpr double kDefaultBlendLengthM = 3000.0;

  /// @throws std::invalid_argument naming the field and level for fewer than two levels, sizes
  ///         that differ, a value that is not finite, heights that do not increase, pressures that do
  ///         not decrease, a temperature outside [150, 350] K or a dew point above the temperature.
  SoundingAtmosphere(std::string source, const SoundingLevels& levels,
                     const AtmosphereParameters& isa = AtmosphereParameters(),
                     double blend_length_m = kDefaultBlendLengthM);

  AtmosphereSample at(double altitude_m) const override;
  /// The ISA altitude with this density, and its slope (d rho/dh) / (d rho_ISA/dh at that altitude);
  /// the altitude itself from one blend length above the top, where the air is the ISA's.
  DensityAltitude densityAltitude(double altitude_m) const override;
  std::string name() const override { return "sounding:" + source_; }

  double minAltitude() const { return log_rho_.xMin(); }
  double maxAltitude() const { return log_rho_.xMax(); }
  const StandardAtmosphere& isa() const { return isa_; }
  /// p / (R T_v) at each level, kg/m^3.
  const std::vector<double>& levelDensity() const { return level_density_; }

 private:
  std::string source_;
  StandardAtmosphere isa_;
  double blend_length_m_;
  MonotoneCubic log_rho_, log_p_, temperature_;
  std::vector<double> level_density_;
  // ln(q / q_ISA) for q = rho, p, T at the first and the last level, and d/dh of it at the last.
  std::array<double, 3> bottom_ratio_{}, top_ratio_{}, top_slope_{};
};

}  // namespace ascent_planner
