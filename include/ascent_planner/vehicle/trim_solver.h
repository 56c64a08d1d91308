/// @file trim_solver.h
/// @brief Trimmed flight at full power (Sec. III.B, MODEL-NOTES "Thrust").
#pragma once

#include "ascent_planner/environment/atmosphere.h"
#include "ascent_planner/vehicle/aerodynamics.h"
#include "ascent_planner/vehicle/airship_parameters.h"

namespace ascent_planner {

/// One trimmed flight condition and its sensitivities to altitude and flight path angle.
struct TrimPoint {
  double speed_mps = 0.0;
  double alpha_rad = 0.0;
  double thrust_n = 0.0;
  double dthrust_dh = 0.0;      ///< N/m, by the implicit function theorem
  double dthrust_dgamma = 0.0;  ///< N/rad
  int iterations = 0;
  bool converged = false;
};

/// Solves, for (h, gamma), the maximum-speed steady flight
///   T cos(alpha) = D + (mg - B) sin(gamma),
///   T sin(alpha) + L = (mg - B) cos(gamma),
///   T V = P eta_p eta_m
/// by Newton's method on (V, alpha) with T = P eta_p eta_m / V.
class TrimSolver {
 public:
  TrimSolver(const AirshipParameters& airship, const AerodynamicParameters& aero,
             const AtmosphereParameters& atmosphere);
  /// @param guess_speed_mps, guess_alpha_rad starting point (a neighbouring trim is best).
  TrimPoint solve(double altitude_m, double gamma_rad, double guess_speed_mps = 10.0,
                  double guess_alpha_rad = 0.03) const;
  /// Steady flight at a given speed: (alpha, T) from the two force equations alone; T V is then
  /// the thrust power that speed needs (compare P eta_p eta_m). Sensitivities are left at 0.
  TrimPoint solveAtSpeed(double altitude_m, double gamma_rad, double speed_mps) const;

 private:
  AirshipParameters airship_;
  Aerodynamics aero_;
  StandardAtmosphere atmosphere_;
};

}  // namespace ascent_planner
