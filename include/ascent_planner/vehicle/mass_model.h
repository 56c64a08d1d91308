/// @file mass_model.h
/// @brief Total mass with added mass (Eqs. 5, 13) and the net weight from buoyancy (Eq. 14).
#pragma once

#include "ascent_planner/vehicle/airship_parameters.h"

namespace ascent_planner {

struct MassSample {
  double total_mass_kg = 0.0;  ///< m_T = m + rho (m_ax + m_ay + m_az) per unit density
  double dmass_drho = 0.0;     ///< d(m_T)/d(rho), m^3
};

class MassModel {
 public:
  explicit MassModel(const AirshipParameters& p) : p_(p) {}
  /// Eq. 5 with Eq. 13's diagonal scaled by the local density (MODEL-NOTES).
  MassSample at(double density_kgpm3) const {
    return {p_.mass_kg + density_kgpm3 * p_.addedMassSum(), p_.addedMassSum()};
  }
  /// mg - B, constant because B/W is (Sec. III.C).
  double netWeight() const { return p_.netWeight(); }

 private:
  AirshipParameters p_;
};

}  // namespace ascent_planner
