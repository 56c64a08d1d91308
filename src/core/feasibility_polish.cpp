#include "ascent_planner/solver/feasibility_polish.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

namespace ascent_planner {

PolishResult polishFeasibility(NlpProblem& p, const Eigen::VectorXd& z0, double tol, int max_it) {
  PolishResult r;
  r.z = z0;
  const Eigen::VectorXd lb = p.lowerBounds(), ub = p.upperBounds();
  NlpEvaluation e;
  p.evaluate(r.z, true, e);
  r.initial_violation = r.final_violation = maxViolation(e);
  for (r.iterations = 0; r.iterations < max_it && r.final_violation > tol; ++r.iterations) {
    // Working set: every equality and every inequality violated or within 10 * tol of its bound;
    // then, as long as the linearized step would push another inequality over its bound, that
    // one joins the set too (an active-set view of min ||dz|| s.t. the linearized constraints).
    std::vector<char> in_set(e.inequalities.size(), 0);
    for (int i = 0; i < e.inequalities.size(); ++i) in_set[i] = e.inequalities(i) > -10.0 * tol;
    std::vector<char> frozen(p.numVariables(), 0);  // variables at a bound stay there
    for (int j = 0; j < p.numVariables(); ++j) frozen[j] = r.z(j) <= lb(j) + 1e-12 || r.z(j) >= ub(j) - 1e-12;
    Eigen::VectorXd dz;
    for (int inner = 0; inner < 8; ++inner) {
      std::vector<int> ineq_rows;
      for (int i = 0; i < e.inequalities.size(); ++i)
        if (in_set[i]) ineq_rows.push_back(i);
      const int me = static_cast<int>(e.equalities.size()), mi = static_cast<int>(ineq_rows.size());
      Eigen::MatrixXd A(me + mi, p.numVariables());
      Eigen::VectorXd c(me + mi);
      A.topRows(me) = e.equality_jacobian;
      c.head(me) = e.equalities;
      for (int k = 0; k < mi; ++k) {
        A.row(me + k) = e.inequality_jacobian.row(ineq_rows[k]);
        c(me + k) = std::max(e.inequalities(ineq_rows[k]), 0.0);
      }
      for (int j = 0; j < p.numVariables(); ++j)
        if (frozen[j]) A.col(j).setZero();
      dz = -A.completeOrthogonalDecomposition().solve(c);
      const Eigen::VectorXd predicted = e.inequalities + e.inequality_jacobian * dz;
      bool added = false;
      for (int i = 0; i < predicted.size(); ++i)
        if (!in_set[i] && predicted(i) > 0.0) in_set[i] = 1, added = true;
      if (!added) break;
    }
    double step = 1.0;
    bool improved = false;
    for (int ls = 0; ls < 12; ++ls, step *= 0.5) {
      const Eigen::VectorXd zt = (r.z + step * dz).cwiseMax(lb).cwiseMin(ub);
      NlpEvaluation et;
      try {
        p.evaluate(zt, true, et);
      } catch (const std::exception&) {
        continue;
      }
      const double v = maxViolation(et);
      if (v < r.final_violation) {
        r.z = zt;
        e = et;
        r.final_violation = v;
        improved = true;
        break;
      }
    }
    if (!improved) break;
  }
  r.converged = r.final_violation <= tol;
  return r;
}

}  // namespace ascent_planner
