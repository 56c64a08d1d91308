#include "ascent_planner/nlp/feasibility_polish.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <vector>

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

PolishResult polishFeasibility(NlpProblem& p, const Eigen::VectorXd& z0, double tol, PolishRows which,
                               const std::vector<int>* groups, int max_it) {
  PolishResult r;
  const Eigen::VectorXd zl = p.variableLower(), zu = p.variableUpper();
  const Eigen::VectorXd cl = p.constraintLower(), cu = p.constraintUpper();
  const int n = p.numVariables(), m = p.numConstraints();
  const bool all = which == PolishRows::kAll;
  // The largest violation of the rows being restored.
  const auto violation = [&](const NlpData& d) {
    double v = 0.0;
    for (int i = 0; i < m; ++i)
      if (all || cl(i) == cu(i)) v = std::max({v, cl(i) - d.constraints(i), d.constraints(i) - cu(i)});
    return v;
  };
  r.z = z0.cwiseMax(zl).cwiseMin(zu);
  // Points are tried on their values alone (a values-only data object: no Jacobian storage); the
  // Jacobian, the costly part on a refinement's grid, only at a point another step starts from
  // (not at the last, nor at rejected trials), into storage allocated at the first such step.
  NlpData d = p.createData(false), trial = p.createData(false);
  p.evaluate(r.z, false, d);
  r.initial_violation = r.final_violation = violation(d);
  std::set<int> pinned_groups;  // groups whose worst row an earlier iteration pinned
  for (r.iterations = 0; r.iterations < max_it && r.final_violation > tol; ++r.iterations) {
    if (d.jacobian.size() == 0) d = p.createData(true);
    p.evaluate(r.z, true, d);
    const SparseMatrixRM& J = p.jacobianAssembler().fill(d);
    std::vector<int> rows;
    Eigen::VectorXd target(m);
    std::map<int, int> worst_of_group;  // group -> its most violated row
    for (int i = 0; i < m; ++i) {
      if (cl(i) == cu(i)) {
        target(i) = cl(i), rows.push_back(i);
        continue;
      }
      const double v = std::max(cl(i) - d.constraints(i), d.constraints(i) - cu(i));
      if (!all || v <= 0.0) continue;
      const int g = groups && (*groups)[i] >= 0 ? (*groups)[i] : -1 - i;
      // A group violated again after its worst row was pinned (its rows nearly dependent, the
      // violation moving to a neighbour) is pushed inside by its violation, so that its other rows
      // follow: one or two steps instead of a zig-zag of a dozen.
      const double inside = pinned_groups.count(g) ? v : 0.0;
      target(i) = d.constraints(i) < cl(i) ? cl(i) + inside : cu(i) - inside;
      const auto it = worst_of_group.find(g);
      if (it == worst_of_group.end()) {
        worst_of_group[g] = i;
      } else {
        const int j = it->second;
        if (v > std::max(cl(j) - d.constraints(j), d.constraints(j) - cu(j))) it->second = i;
      }
    }
    for (const auto& kv : worst_of_group) {
      rows.push_back(kv.second);
      pinned_groups.insert(kv.first);
    }
    if (rows.empty()) break;
    std::vector<char> fixed(n, 0);
    Eigen::VectorXd dz = Eigen::VectorXd::Zero(n), fixed_step = Eigen::VectorXd::Zero(n);
    bool solved = false;
    for (int inner = 0; inner < 20; ++inner) {
      const Eigen::VectorXd moved = J * fixed_step;  // what the fixed variables already do
      Eigen::VectorXd rhs(rows.size());
      for (std::size_t k = 0; k < rows.size(); ++k) rhs(k) = target(rows[k]) - d.constraints(rows[k]) - moved(rows[k]);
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
      if (!changed) break;
    }
    if (!solved) break;
    bool improved = false;
    for (double step = 1.0; step > 1e-3; step *= 0.5) {
      const Eigen::VectorXd zt = (r.z + step * dz).cwiseMax(zl).cwiseMin(zu);
      try {
        p.evaluate(zt, false, trial);
      } catch (const std::exception&) {
        continue;
      }
      const double v = violation(trial);
      if (v < r.final_violation) {
        r.z = zt;
        d.constraints.swap(trial.constraints);  // d's Jacobian is refilled at the next step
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
