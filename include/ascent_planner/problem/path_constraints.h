/// @file path_constraints.h
/// @brief The path constraints of Eq. 26 (plus the optional flight-path-angle and power limits of
///        MODEL-NOTES) and the control bounds: the one definition the transcription and the
///        verifier both evaluate.
#pragma once

#include <vector>

#include "ascent_planner/common/types.h"
#include "ascent_planner/dynamics/airship_dynamics.h"
#include "ascent_planner/problem/scenario.h"

namespace ascent_planner {

/// The quantity a path constraint bounds.
enum class PathQuantity {
  kAltitude,   ///< C_I,1-2: h above the site, from the ground to the ceiling minus the site elevation
  kSpeed,      ///< C_I,3-4: V
  kClimbRate,  ///< C_I,5-6: hdot = V sin(gamma) (Eq. 4)
  kNorth,      ///< C_I,13-14: x
  kEast,       ///< C_I,15-16: y
  kGamma,      ///< |gamma| <= gamma_max, the thrust model's domain (scenario option)
  kPower,      ///< T V = Tr T_max(h, gamma) V <= P eta_p eta_m (scenario option)
};

/// lower <= g(x, u) <= upper along the whole path (+-infinity for an open side).
struct PathConstraint {
  PathQuantity quantity;
  double lower, upper;     ///< SI units
  double scale;            ///< the NLP row is g / scale, O(1) for every quantity
  double unit;             ///< violations are reported in this unit (1 m, m/s, rad; P_max for power)
  const char* lower_name;  ///< the name a violation of the lower side reports, e.g. "altitude_min"
  const char* upper_name;
  /// The state component g is (g = x(state_index)), or -1 when g is a nonlinear function of x and u.
  int state_index = -1;
  bool control_dependent = false;  ///< g depends on u (the power bound, through Tr)
  /// How far inside [lower, upper] the optimizer keeps g (SI units): a plan solved on the
  /// optimization's RK4 grid and returned on a finer one moves by the difference of the two
  /// integrations, and the margin keeps the finer trajectory inside the bound (docs/RESULTS.md).
  double margin = 0.0;
};

/// lower <= u(index) <= upper; controls are linear between nodes, so bounds at the nodes hold
/// at every step (C_I,7-12).
struct ControlBound {
  int index;
  double lower, upper;
  const char* lower_name;
  const char* upper_name;
};

/// Value of g (SI units) and its gradient in x and u.
struct ConstraintValue {
  double value = 0.0;
  Eigen::Matrix<double, 1, kStateDim> dx = Eigen::Matrix<double, 1, kStateDim>::Zero();
  Eigen::Matrix<double, 1, kControlDim> du = Eigen::Matrix<double, 1, kControlDim>::Zero();
};

class PathConstraintSet {
 public:
  PathConstraintSet(const Scenario& scenario, const AirshipDynamics& model);
  const std::vector<PathConstraint>& constraints() const { return constraints_; }
  const std::vector<ControlBound>& controlBounds() const { return controls_; }
  /// g(x, u), and its gradient when asked.
  ConstraintValue evaluate(const PathConstraint& c, const State& x, const Control& u, bool gradient) const;

 private:
  const AirshipDynamics* model_;
  std::vector<PathConstraint> constraints_;
  std::vector<ControlBound> controls_;
};

/// How far g lies outside [lower, upper], in the constraint's unit (<= 0: satisfied), and which
/// side: `name` is set to lower_name or upper_name.
double violation(const PathConstraint& c, double g, const char** name);

}  // namespace ascent_planner
