#include "ascent_planner/nlp/feasibility_polish.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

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
    // The least-norm step dz with c_E + A_E dz = 0, g_i + A_i dz <= 0 and lb <= z + dz <= ub, by
    // an active-set iteration: start with the violated inequalities as equalities (g_i + A_i dz =
    // 0) and every variable free; while the linearized step would push another inequality over its
    // bound it joins the set, and a variable the step would push out of its box is fixed at that
    // bound. Inequalities that are merely near their bound stay free to move inward.
    const int n = p.numVariables(), me = static_cast<int>(e.equalities.size());
    std::vector<char> in_set(e.inequalities.size(), 0);
    for (int i = 0; i < e.inequalities.size(); ++i) in_set[i] = e.inequalities(i) > 0.0;
    Eigen::VectorXd fixed = Eigen::VectorXd::Constant(n, std::numeric_limits<double>::quiet_NaN());
    Eigen::VectorXd dz = Eigen::VectorXd::Zero(n);
    for (int inner = 0; inner < 20; ++inner) {
      std::vector<int> rows, cols;
      for (int i = 0; i < e.inequalities.size(); ++i)
        if (in_set[i]) rows.push_back(i);
      for (int j = 0; j < n; ++j)
        if (std::isnan(fixed(j))) cols.push_back(j);
      const int mi = static_cast<int>(rows.size());
      Eigen::MatrixXd A(me + mi, n);
      Eigen::VectorXd c(me + mi);
      A.topRows(me) = e.equality_jacobian;
      c.head(me) = e.equalities;
      for (int k = 0; k < mi; ++k) {
        A.row(me + k) = e.inequality_jacobian.row(rows[k]);
        c(me + k) = e.inequalities(rows[k]);
      }
      Eigen::MatrixXd Af(me + mi, static_cast<int>(cols.size()));
      for (int j = 0; j < n; ++j)
        if (!std::isnan(fixed(j))) c += A.col(j) * fixed(j);
      for (std::size_t k = 0; k < cols.size(); ++k) Af.col(static_cast<int>(k)) = A.col(cols[k]);
      if (Af.cols() == 0 || Af.rows() == 0 || !Af.allFinite() || !c.allFinite()) break;  // nothing to move
      const Eigen::VectorXd df = -Af.completeOrthogonalDecomposition().solve(c);
      for (int j = 0; j < n; ++j) dz(j) = std::isnan(fixed(j)) ? 0.0 : fixed(j);
      for (std::size_t k = 0; k < cols.size(); ++k) dz(cols[k]) = df(static_cast<int>(k));
      bool changed = false;
      for (int j = 0; j < n; ++j)
        if (std::isnan(fixed(j)) && (r.z(j) + dz(j) < lb(j) || r.z(j) + dz(j) > ub(j))) {
          fixed(j) = (r.z(j) + dz(j) < lb(j) ? lb(j) : ub(j)) - r.z(j);
          changed = true;
        }
      const Eigen::VectorXd predicted = e.inequalities + e.inequality_jacobian * dz;
      for (int i = 0; i < predicted.size(); ++i)
        if (!in_set[i] && predicted(i) > 0.0) in_set[i] = 1, changed = true;
      if (!changed) break;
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
