/// @file path_constraints.h
/// @brief The path constraints of Eq. 26 (plus the optional gamma and power limits) as a list of
///        one-sided functions g(x, u) <= 0, shared by the transcription and the verifier.
#pragma once

#include <string>
#include <vector>

#include "ascent_planner/common/types.h"
#include "ascent_planner/dynamics/airship_dynamics.h"
#include "ascent_planner/problem/scenario.h"

namespace ascent_planner {

/// State path constraints; control bounds (C_I,7-12) are simple bounds on the node values, and
/// because controls are linear between nodes they hold at every step.
enum class PathConstraint {
  kAltitudeMin,  ///< C_I,1  h_min - h
  kAltitudeMax,  ///< C_I,2  h - h_max
  kSpeedMin,     ///< C_I,3  V_min - V
  kSpeedMax,     ///< C_I,4  V - V_max
  kDescentRate,  ///< C_I,5  -hdot - hdot_max
  kClimbRate,    ///< C_I,6  hdot - hdot_max
  kNorthMin,     ///< C_I,13
  kNorthMax,     ///< C_I,14
  kEastMin,      ///< C_I,15
  kEastMax,      ///< C_I,16
  kGammaMax,     ///< gamma - gamma_max (option)
  kGammaMin,     ///< -gamma_max - gamma (option)
  kPowerMax,     ///< T V - P_max (option)
};

const char* name(PathConstraint c);

/// Value g (SI units: m, m/s, rad, W; <= 0 feasible) and its gradient in x and u.
struct ConstraintValue {
  double value = 0.0;
  Eigen::Matrix<double, 1, kStateDim> dx = Eigen::Matrix<double, 1, kStateDim>::Zero();
  Eigen::Matrix<double, 1, kControlDim> du = Eigen::Matrix<double, 1, kControlDim>::Zero();
};

class PathConstraintSet {
 public:
  PathConstraintSet(const Scenario& scenario, const AirshipDynamics& model);
  const std::vector<PathConstraint>& active() const { return active_; }
  /// Natural scale of each constraint (divides g in the NLP so that all are O(1)).
  double scale(PathConstraint c) const;
  ConstraintValue evaluate(PathConstraint c, const State& x, const Control& u, bool with_gradient) const;

 private:
  ConstraintBounds b_;
  const AirshipDynamics* model_;
  std::vector<PathConstraint> active_;
};

}  // namespace ascent_planner
