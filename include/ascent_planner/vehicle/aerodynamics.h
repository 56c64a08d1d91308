/// @file aerodynamics.h
/// @brief Polynomial lift and drag of the VIA-200 (Eqs. 10, 11).
#pragma once

#include <array>

namespace ascent_planner {

/// Coefficients of C_L(alpha) and C_D(alpha) in ascending powers of alpha (radians, MODEL-NOTES).
struct AerodynamicParameters {
  std::array<double, 5> lift = {0.0118, 0.9211, -0.3248, 1.2231, 0.5903};  ///< Eq. 10
  std::array<double, 5> drag = {0.040, 0.0334, 1.2248, 0.0662, 0.340};     ///< Eq. 10
};

/// A coefficient and its slope with respect to alpha.
struct CoefficientSample {
  double value = 0.0;
  double dalpha = 0.0;
};

class Aerodynamics {
 public:
  Aerodynamics(const AerodynamicParameters& p, double volume_m3);
  /// C_L(alpha) of Eq. 10 and dC_L/dalpha.
  CoefficientSample lift(double alpha_rad) const;
  /// C_D(alpha) of Eq. 10 and dC_D/dalpha.
  CoefficientSample drag(double alpha_rad) const;
  /// Reference area Vol^(2/3) of Eq. 11, m^2.
  double referenceArea() const { return area_m2_; }
  const AerodynamicParameters& parameters() const { return p_; }

 private:
  AerodynamicParameters p_;
  double area_m2_;
};

}  // namespace ascent_planner
