#include "ascent_planner/nlp/feasibility_polish.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/SparseCholesky>

namespace ascent_planner {

namespace {

/// Minimum-norm dz over the free columns with J_rows dz = rhs (regularized normal equations).
/// Returns false when the factorization fails.
bool leastNormStep(const SparseMatrixRM& J, const std::vector<int>& rows, const Eigen::VectorXd& rhs,
                   const std::vector<char>& fixed, Eigen::VectorXd& dz) {
  const int n = static_cast<int>(J.cols()), m = static_cast<int>(rows.size());
  std::vector<Eigen::Triplet<double>> t;
  for (int k = 0; k < m; ++k)
    for (SparseMatrixRM::InnerIterator it(J, rows[k]); it; ++it)
      if (!fixed[it.col()]) t.emplace_back(k, static_cast<int>(it.col()), it.value());
  Eigen::SparseMatrix<double> A(m, n);  // column-major for A A^T
  A.setFromTriplets(t.begin(), t.end());
  Eigen::SparseMatrix<double> N = A * A.transpose();
  // Rows riding a bound at consecutive steps are nearly dependent: a tiny ridge keeps the
  // factorization definite without changing a well-posed step.
  double diag = 0.0;
  for (int k = 0; k < m; ++k) diag = std::max(diag, N.coeff(k, k));
  for (int k = 0; k < m; ++k) N.coeffRef(k, k) += 1e-12 * std::max(diag, 1.0);
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(N);
  if (ldlt.info() != Eigen::Success) return false;
  const Eigen::VectorXd y = ldlt.solve(rhs);
  if (ldlt.info() != Eigen::Success || !y.allFinite()) return false;
  dz = A.transpose() * y;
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
