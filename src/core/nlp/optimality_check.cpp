#include "ascent_planner/nlp/optimality_check.h"

#include <algorithm>
#include <vector>

#include <Eigen/Dense>

namespace ascent_planner {

OptimalityReport checkOptimality(NlpProblem& p, const Eigen::VectorXd& z, double active_tol) {
  OptimalityReport r;
  NlpEvaluation e;
  p.evaluate(z, true, e);
  const Eigen::VectorXd lb = p.lowerBounds(), ub = p.upperBounds();
  const int n = p.numVariables();
  // Variables at a bound: their gradient component is balanced by the bound's multiplier; keep
  // only the free ones (and those at a bound whose gradient pushes inward would be a violation,
  // which the least-squares residual of the free part does not see; SLSQP handles bounds exactly).
  std::vector<int> free;
  for (int j = 0; j < n; ++j) {
    const bool at_lb = z(j) <= lb(j) + 1e-9, at_ub = z(j) >= ub(j) - 1e-9;
    if (!at_lb && !at_ub) free.push_back(j);
  }
  std::vector<int> act;
  for (int i = 0; i < e.inequalities.size(); ++i)
    if (e.inequalities(i) > -active_tol) act.push_back(i);
  r.active_inequalities = static_cast<int>(act.size());
  r.free_variables = static_cast<int>(free.size());
  const int me = static_cast<int>(e.equalities.size()), m = me + static_cast<int>(act.size());
  Eigen::MatrixXd At(free.size(), m);
  Eigen::VectorXd g(free.size());
  for (std::size_t k = 0; k < free.size(); ++k) {
    g(k) = e.gradient(free[k]);
    for (int i = 0; i < me; ++i) At(k, i) = e.equality_jacobian(i, free[k]);
    for (std::size_t i = 0; i < act.size(); ++i) At(k, me + i) = e.inequality_jacobian(act[i], free[k]);
  }
  const double gn = std::max(g.norm(), 1e-300);
  if (m == 0) {
    r.stationarity = g.norm() / gn;
    return r;
  }
  const Eigen::VectorXd lambda = At.completeOrthogonalDecomposition().solve(-g);
  r.stationarity = (g + At * lambda).norm() / gn;
  // The same multipliers on the variables held at a bound: the Lagrangian gradient must point
  // into the bound (<= 0 at an upper bound, >= 0 at a lower one).
  Eigen::MatrixXd Afull(m, n);
  Afull.topRows(me) = e.equality_jacobian;
  for (std::size_t i = 0; i < act.size(); ++i) Afull.row(me + i) = e.inequality_jacobian.row(act[i]);
  const Eigen::VectorXd lg = e.gradient + Afull.transpose() * lambda;
  for (int j = 0; j < n; ++j) {
    if (z(j) >= ub(j) - 1e-9)
      r.bound_sign = std::max(r.bound_sign, lg(j) / gn);
    else if (z(j) <= lb(j) + 1e-9)
      r.bound_sign = std::max(r.bound_sign, -lg(j) / gn);
  }
  const double lmax = std::max(lambda.cwiseAbs().maxCoeff(), 1e-300);
  for (std::size_t i = 0; i < act.size(); ++i) r.wrong_sign = std::max(r.wrong_sign, -lambda(me + i) / lmax);
  return r;
}

}  // namespace ascent_planner
