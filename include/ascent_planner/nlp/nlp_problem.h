/// @file nlp_problem.h
/// @brief A smooth nonlinear program: min f(z) s.t. c_E(z) = 0, c_I(z) <= 0, lb <= z <= ub
///        (Eqs. 21-22), independent of any solver library.
#pragma once

#include <algorithm>

#include <Eigen/Core>

namespace ascent_planner {

/// Values, and (when asked) first derivatives, at one point z.
struct NlpEvaluation {
  double objective = 0.0;
  Eigen::VectorXd gradient;           ///< df/dz
  Eigen::VectorXd equalities;         ///< c_E(z)
  Eigen::MatrixXd equality_jacobian;  ///< dc_E/dz, rows = constraints
  Eigen::VectorXd inequalities;       ///< c_I(z) (<= 0 is feasible)
  Eigen::MatrixXd inequality_jacobian;
  bool has_gradients = false;
};

/// max(|c_E|, max(c_I, 0)): the largest constraint violation of an evaluation.
inline double maxViolation(const NlpEvaluation& e) {
  double v = 0.0;
  if (e.equalities.size()) v = e.equalities.cwiseAbs().maxCoeff();
  if (e.inequalities.size()) v = std::max(v, e.inequalities.maxCoeff());
  return v;
}

class NlpProblem {
 public:
  virtual ~NlpProblem() = default;
  virtual int numVariables() const = 0;
  virtual int numEqualities() const = 0;
  virtual int numInequalities() const = 0;
  virtual Eigen::VectorXd lowerBounds() const = 0;
  virtual Eigen::VectorXd upperBounds() const = 0;
  /// Evaluates everything at z; derivatives only if with_gradients.
  virtual void evaluate(const Eigen::VectorXd& z, bool with_gradients, NlpEvaluation& out) = 0;
};

}  // namespace ascent_planner
