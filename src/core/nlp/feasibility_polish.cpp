#include "ascent_planner/nlp/feasibility_polish.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>
#include <cstdio>
#include <cstdlib>

#include <Eigen/SparseCholesky>

namespace ascent_planner {

namespace {

/// Minimum-norm dz over the free columns with J_rows dz = rhs, from the quasi-definite augmented
/// system [I A^T; A -d I] [dz; -y] = [0; rhs] (A = J_rows without the fixed columns, d a tiny
/// ridge for nearly dependent rows). Unlike the normal equations A A^T, it stays sparse when a
/// column (t_f) touches every row. Returns false when the factorization fails.
bool leastNormStep(const SparseMatrixRM& J, const std::vector<int>& rows, const Eigen::VectorXd& rhs,
                   const std::vector<char>& fixed, Eigen::VectorXd& dz) {
  const int n = static_cast<int>(J.cols()), m = static_cast<int>(rows.size());
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(n + m);
  for (int j = 0; j < n; ++j) t.emplace_back(j, j, 1.0);
  for (int k = 0; k < m; ++k) {
    for (SparseMatrixRM::InnerIterator it(J, rows[k]); it; ++it)
      if (!fixed[it.col()]) t.emplace_back(n + k, static_cast<int>(it.col()), it.value());  // lower triangle
    t.emplace_back(n + k, n + k, -1e-12);
  }
  Eigen::SparseMatrix<double> K(n + m, n + m);
  K.setFromTriplets(t.begin(), t.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower> ldlt(K);
  if (ldlt.info() != Eigen::Success) return false;
  Eigen::VectorXd b = Eigen::VectorXd::Zero(n + m);
  b.tail(m) = rhs;
  const Eigen::VectorXd sol = ldlt.solve(b);
  if (ldlt.info() != Eigen::Success || !sol.allFinite()) return false;
  dz = sol.head(n);
  return true;
}

}  // namespace

PolishResult polishFeasibility(NlpProblem& p, const Eigen::VectorXd& z0, double tol, int max_it) {
  PolishResult r;
  const Eigen::VectorXd zl = p.variableLower(), zu = p.variableUpper();
  const Eigen::VectorXd cl = p.constraintLower(), cu = p.constraintUpper();
  const int n = p.numVariables(), m = p.numConstraints();
  r.z = z0.cwiseMax(zl).cwiseMin(zu);
  NlpData d = p.createData(), trial = p.createData();
  p.evaluate(r.z, true, d);
  r.initial_violation = r.final_violation = maxViolation(p, d);
  for (r.iterations = 0; r.iterations < max_it && r.final_violation > tol; ++r.iterations) {
    const SparseMatrixRM J = jacobianMatrix(p, d);
    // Target of each row in the set: its bound (equalities, violated rows, rows the step crosses).
    Eigen::VectorXd target = Eigen::VectorXd::Constant(m, std::numeric_limits<double>::quiet_NaN());
    for (int i = 0; i < m; ++i) {
      if (cl(i) == cu(i) || d.constraints(i) < cl(i))
        target(i) = cl(i);
      else if (d.constraints(i) > cu(i))
        target(i) = cu(i);
    }
    std::vector<char> fixed(n, 0);
    Eigen::VectorXd dz = Eigen::VectorXd::Zero(n), fixed_step = Eigen::VectorXd::Zero(n);
    bool solved = false;
    for (int inner = 0; inner < 20; ++inner) {
      std::vector<int> rows;
      for (int i = 0; i < m; ++i)
        if (!std::isnan(target(i))) rows.push_back(i);
      if (rows.empty()) break;
      Eigen::VectorXd rhs(rows.size());
      const Eigen::VectorXd moved = J * fixed_step;  // what the fixed variables already do
      for (std::size_t k = 0; k < rows.size(); ++k)
        rhs(k) = target(rows[k]) - d.constraints(rows[k]) - moved(rows[k]);
      Eigen::VectorXd free_step;
      if (!leastNormStep(J, rows, rhs, fixed, free_step)) break;
      dz = fixed_step + free_step;
      solved = true;
      bool changed = false;
      for (int j = 0; j < n; ++j)
        if (!fixed[j] && (r.z(j) + dz(j) < zl(j) || r.z(j) + dz(j) > zu(j))) {
          fixed[j] = 1;
          fixed_step(j) = (r.z(j) + dz(j) < zl(j) ? zl(j) : zu(j)) - r.z(j);
          changed = true;
        }
      const Eigen::VectorXd predicted = d.constraints + J * dz;
      for (int i = 0; i < m; ++i)
        if (std::isnan(target(i)) && (predicted(i) > cu(i) || predicted(i) < cl(i))) {
          target(i) = predicted(i) > cu(i) ? cu(i) : cl(i);
          changed = true;
        }
      if (!changed) break;
    }
    if (std::getenv("ASCENT_DEBUG_POLISH")) {
      int worst = 0;
      for (int i = 0; i < m; ++i) if (std::max(cl(i) - d.constraints(i), d.constraints(i) - cu(i)) > std::max(cl(worst) - d.constraints(worst), d.constraints(worst) - cu(worst))) worst = i;
      int in_set = 0; for (int i = 0; i < m; ++i) in_set += !std::isnan(target(i));
      std::fprintf(stderr, "polish it %d viol %.3e worst row %d solved %d set %d fixed %d |dz| %.3e\n", r.iterations, r.final_violation, worst, solved, in_set, (int)std::count(fixed.begin(), fixed.end(), 1), dz.norm());
    }
    if (!solved) break;
    bool improved = false;
    for (double step = 1.0; step > 1e-3; step *= 0.5) {
      const Eigen::VectorXd zt = (r.z + step * dz).cwiseMax(zl).cwiseMin(zu);
      try {
        p.evaluate(zt, true, trial);
      } catch (const std::exception&) {
        continue;
      }
      const double v = maxViolation(p, trial);
      if (v < r.final_violation) {
        r.z = zt;
        std::swap(d, trial);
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
