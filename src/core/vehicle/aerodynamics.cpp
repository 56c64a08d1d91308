#include "ascent_planner/vehicle/aerodynamics.h"

#include <cmath>

#include "ascent_planner/math/polynomial.h"

namespace ascent_planner {

Aerodynamics::Aerodynamics(const AerodynamicParameters& p, double volume_m3)
    : p_(p), area_m2_(std::cbrt(volume_m3 * volume_m3)) {}

CoefficientSample Aerodynamics::lift(double alpha_rad) const {
  const PolynomialSample s = polynomialWithDerivatives(p_.lift, alpha_rad);
  return {s.value, s.d1};
}

CoefficientSample Aerodynamics::drag(double alpha_rad) const {
  const PolynomialSample s = polynomialWithDerivatives(p_.drag, alpha_rad);
  return {s.value, s.d1};
}

}  // namespace ascent_planner
