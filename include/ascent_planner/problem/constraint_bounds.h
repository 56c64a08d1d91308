/// @file constraint_bounds.h
/// @brief Path-constraint bounds of Eq. 26 and the two optional limits of MODEL-NOTES.
#pragma once

#include "ascent_planner/common/types.h"

namespace ascent_planner {

struct ConstraintBounds {
  double altitude_min_m = 0.0;           ///< C_I,1: ground
  double altitude_max_m = 24000.0;       ///< C_I,2: pressure altitude (Table 1)
  double speed_min_mps = 0.0;            ///< C_I,3
  double speed_max_mps = 30.81;          ///< C_I,4: Fig. 8 maximum (24 km, -10 deg)
  double climb_rate_max_mps = 8.0;       ///< C_I,5-6: |hdot|, pressurisation capacity (Sec. IV.B)
  double throttle_min = 0.0;             ///< C_I,7
  double throttle_max = 1.0;             ///< C_I,8
  double alpha_max_rad = deg2rad(16.0);  ///< C_I,9-10: control-surface stall margin (Fig. 9)
  double bank_max_rad = deg2rad(5.0);    ///< C_I,11-12
  double north_min_m = -224000.0;        ///< C_I,13: flight information region, south
  double north_max_m = 448000.0;         ///< C_I,14: north
  double east_min_m = -278000.0;         ///< C_I,15: west
  double east_max_m = 185000.0;          ///< C_I,16: east
  /// |gamma| limit of the thrust model's domain (Sec. III.B), applied when a scenario asks for it.
  double gamma_max_rad = deg2rad(10.0);
  /// T V limit, W: the 63 kW of thrust power (P eta_p eta_m), applied when a scenario asks for it.
  double propulsive_power_max_w = 63000.0;
};

/// Initial state (Eq. 24) and target (Eq. 25).
struct BoundaryConditions {
  State initial = (State() << 8.184, 0.0, deg2rad(270.0), 0.0, 0.0, 0.0).finished();
  double target_altitude_m = 20000.0;
  double target_north_m = 0.0;
  double target_east_m = 0.0;
  double target_heading_rad = deg2rad(270.0);  ///< met modulo 2 pi
  double target_gamma_rad = 0.0;
};

}  // namespace ascent_planner
