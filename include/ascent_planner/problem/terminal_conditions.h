/// @file terminal_conditions.h
/// @brief The terminal conditions of Eq. 25 as residuals, shared by the transcription and the
///        verifier.
#pragma once

#include <Eigen/Core>

#include "ascent_planner/common/types.h"
#include "ascent_planner/problem/constraint_bounds.h"

namespace ascent_planner {

/// Residuals at the final state: gamma - gamma_f (rad), heading - psi_f wrapped to [-pi, pi) (rad:
/// the heading is met modulo 2 pi), north - north_f, east - east_f, h - h_f (m). Each depends on one
/// state component with slope 1.
inline Eigen::Matrix<double, 5, 1> terminalResiduals(const BoundaryConditions& bc, const State& x) {
  Eigen::Matrix<double, 5, 1> r;
  r << x(kGamma) - bc.target_gamma_rad, wrapToPi(x(kHeading) - bc.target_heading_rad), x(kNorth) - bc.target_north_m,
      x(kEast) - bc.target_east_m, x(kAltitude) - bc.target_altitude_m;
  return r;
}
/// The state component each residual depends on.
constexpr int kTerminalStateIndex[5] = {kGamma, kHeading, kNorth, kEast, kAltitude};

}  // namespace ascent_planner
