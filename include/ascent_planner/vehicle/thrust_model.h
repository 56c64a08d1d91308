/// @file thrust_model.h
/// @brief T_max(h, gamma) rebuilt from the trim solver (Fig. 5) and T = Tr T_max.
#pragma once

#include "ascent_planner/math/bicubic_hermite.h"
#include "ascent_planner/vehicle/trim_solver.h"

namespace ascent_planner {

/// Grid on which the trimmed thrust is tabulated (MODEL-NOTES: h = 0..26 km, gamma = -10..10 deg).
struct ThrustTableParameters {
  double altitude_min_m = 0.0;
  double altitude_max_m = 26000.0;
  double altitude_step_m = 500.0;  ///< bicubic Hermite error at this step is below 1e-4 relative
  double gamma_min_deg = -10.0;
  double gamma_max_deg = 10.0;
  double gamma_step_deg = 1.0;
};

/// Maximum available thrust and its gradient.
struct ThrustSample {
  double thrust_n = 0.0;
  double dthrust_dh = 0.0;
  double dthrust_dgamma = 0.0;
};

/// Tabulates T_max on the grid with the trim solver's exact slopes and interpolates it with a
/// C1 bicubic Hermite surface; gamma and h are clamped to the grid (MODEL-NOTES).
class ThrustModel {
 public:
  /// @throws std::runtime_error if a trim fails to converge at a grid node.
  ThrustModel(const TrimSolver& trim, const ThrustTableParameters& grid);
  /// T_max(h, gamma) (Sec. III.B, Fig. 5).
  ThrustSample maxThrust(double altitude_m, double gamma_rad) const;
  const ThrustTableParameters& grid() const { return grid_; }

 private:
  ThrustTableParameters grid_;
  BicubicHermite table_;
};

}  // namespace ascent_planner
