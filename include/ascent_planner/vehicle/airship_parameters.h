/// @file airship_parameters.h
/// @brief Physical parameters of the VIA-200 (Tables 1 and 2), with units and sources.
#pragma once

#include <array>

namespace ascent_planner {

struct AirshipParameters {
  double mass_kg = 21726.0;          ///< Table 2 maximum take-off weight (MODEL-NOTES)
  double volume_m3 = 265746.0;       ///< Table 2 envelope volume; Vol^(2/3) is the reference area
  double buoyancy_to_weight = 0.97;  ///< Table 1; constant with altitude (helium expands freely)
  /// Diagonal of the added-mass tensor M_a (Eq. 13) per unit air density, m^3 (MODEL-NOTES).
  std::array<double, 3> added_mass_per_density_m3 = {2.1391e4, 2.4363e5, 2.4363e5};
  double thrust_power_w = 100000.0;   ///< Table 2 available power of thrust
  double propeller_efficiency = 0.7;  ///< Table 1 / Sec. III.B eta_p
  double motor_efficiency = 0.9;      ///< Table 1 / Sec. III.B eta_m
  double gravity_mps2 = 9.80665;      ///< standard gravity (kept equal to the atmosphere's)

  /// mg - B = (1 - B/W) m g, the net weight, N (Eqs. 8, 14).
  double netWeight() const { return (1.0 - buoyancy_to_weight) * mass_kg * gravity_mps2; }
  /// Thrust power P eta_p eta_m available to the propellers, W (Eq. 12).
  double propulsivePower() const { return thrust_power_w * propeller_efficiency * motor_efficiency; }
  /// Sum of the three added-mass coefficients, m^3 (Eq. 5 applies the sum to every axis).
  double addedMassSum() const {
    return added_mass_per_density_m3[0] + added_mass_per_density_m3[1] + added_mass_per_density_m3[2];
  }
};

}  // namespace ascent_planner
