#include "ascent_planner/nlp/optimality_check.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/SparseCholesky>

namespace ascent_planner {

OptimalityReport checkOptimality(NlpProblem& p, const Eigen::VectorXd& z, const SolverResult* res, double active_tol) {
  OptimalityReport r;
  NlpData d = p.createData();
  p.evaluate(z, true, d);
  const SparseMatrixRM& J = p.jacobianAssembler().fill(d);
  const Eigen::VectorXd zl = p.variableLower(), zu = p.variableUpper();
  const Eigen::VectorXd cl = p.constraintLower(), cu = p.constraintUpper();
  const int n = p.numVariables(), m = p.numConstraints();
  const double gn = std::max(d.gradient.norm(), 1e-300);
  // Sign of each row's activity: +1 at its upper bound, -1 at its lower bound, 0 inactive; 2 for
  // an equality (either sign).
  std::vector<int> side(m, 0);
  for (int i = 0; i < m; ++i) {
    if (cl(i) == cu(i))
      side[i] = 2;
    else if (d.constraints(i) > cu(i) - active_tol)
      side[i] = 1;
    else if (d.constraints(i) < cl(i) + active_tol)
      side[i] = -1;
    if (side[i] != 0) ++r.active_rows;
  }
  Eigen::VectorXd lambda;
  const bool have = res && res->constraint_multipliers.size() == m && res->lower_bound_multipliers.size() == n &&
                    res->upper_bound_multipliers.size() == n;
  if (have) {
    r.backend_multipliers = true;
    lambda = res->constraint_multipliers;
    const Eigen::VectorXd lg =
        d.gradient + J.transpose() * lambda - res->lower_bound_multipliers + res->upper_bound_multipliers;
    r.stationarity = lg.norm() / gn;
  } else {
    // Least-squares multipliers of the active rows over the variables not held at a bound (those
    // components are taken up by the bounds' own multipliers).
    std::vector<int> rows;
    for (int i = 0; i < m; ++i)
      if (side[i] != 0) rows.push_back(i);
    std::vector<char> free(n, 1);
    for (int j = 0; j < n; ++j) free[j] = !(z(j) <= zl(j) + 1e-9 || z(j) >= zu(j) - 1e-9);
    Eigen::VectorXd g = d.gradient;
    for (int j = 0; j < n; ++j)
      if (!free[j]) g(j) = 0.0;
    lambda.setZero(m);
    if (!rows.empty()) {
      std::vector<Eigen::Triplet<double>> t;
      for (std::size_t k = 0; k < rows.size(); ++k)
        for (SparseMatrixRM::InnerIterator it(J, rows[k]); it; ++it)
          if (free[it.col()]) t.emplace_back(static_cast<int>(k), static_cast<int>(it.col()), it.value());
      Eigen::SparseMatrix<double> A(static_cast<int>(rows.size()), n);
      A.setFromTriplets(t.begin(), t.end());
      Eigen::SparseMatrix<double> N = A * A.transpose();
      double diag = 0.0;
      for (int k = 0; k < N.rows(); ++k) diag = std::max(diag, N.coeff(k, k));
      for (int k = 0; k < N.rows(); ++k) N.coeffRef(k, k) += 1e-10 * std::max(diag, 1e-300);
      Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(N);
      const Eigen::VectorXd y = ldlt.solve(-(A * g));
      if (ldlt.info() == Eigen::Success && y.allFinite())
        for (std::size_t k = 0; k < rows.size(); ++k) lambda(rows[k]) = y(k);
    }
    Eigen::VectorXd lg = d.gradient + J.transpose() * lambda;
    for (int j = 0; j < n; ++j)
      if (!free[j]) lg(j) = 0.0;
    r.stationarity = lg.norm() / gn;
  }
  const double lmax = std::max(lambda.cwiseAbs().maxCoeff(), 1e-300);
  for (int i = 0; i < m; ++i)
    if (side[i] == 1 || side[i] == -1) r.wrong_sign = std::max(r.wrong_sign, -side[i] * lambda(i) / lmax);
  return r;
}

}  // namespace ascent_planner
