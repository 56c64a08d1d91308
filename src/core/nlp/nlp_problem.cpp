#include "ascent_planner/nlp/nlp_problem.h"

#include <algorithm>
#include <stdexcept>

namespace ascent_planner {

const SparsityPattern& NlpProblem::hessianPattern() const {
  static const SparsityPattern empty;
  return empty;
}

void NlpProblem::hessian(const Eigen::VectorXd&, double, const Eigen::VectorXd&, Eigen::VectorXd&) {
  throw std::logic_error("this problem has no exact Hessian");
}

NlpData NlpProblem::createData() const {
  NlpData d;
  d.gradient.setZero(numVariables());
  d.constraints.setZero(numConstraints());
  d.jacobian.setZero(jacobianPattern().nnz());
  return d;
}

double maxViolation(const NlpProblem& p, const NlpData& d) {
  const Eigen::VectorXd lo = p.constraintLower(), hi = p.constraintUpper();
  double v = 0.0;
  for (Eigen::Index i = 0; i < d.constraints.size(); ++i)
    v = std::max({v, lo(i) - d.constraints(i), d.constraints(i) - hi(i)});
  return v;
}

SparseMatrixRM jacobianMatrix(const NlpProblem& p, const NlpData& d) {
  // Written straight into compressed row storage (a counting sort of the pattern by row, each
  // row's few entries sorted by column): Eigen's setFromTriplets goes through a column-major copy,
  // which on a refinement's grid (~10^6 entries) cost more than the Gauss-Newton step it serves.
  const SparsityPattern& pat = p.jacobianPattern();
  const int m = p.numConstraints(), nnz = pat.nnz();
  std::vector<int> start(m + 1, 0);
  for (int r : pat.rows) ++start[r + 1];
  for (int i = 0; i < m; ++i) start[i + 1] += start[i];
  std::vector<int> order(nnz), next(start.begin(), start.end() - 1);
  for (int k = 0; k < nnz; ++k) order[next[pat.rows[k]]++] = k;
  SparseMatrixRM J(m, p.numVariables());
  J.resizeNonZeros(nnz);
  int* outer = J.outerIndexPtr();
  int* inner = J.innerIndexPtr();
  double* value = J.valuePtr();
  int out = 0;
  for (int i = 0; i < m; ++i) {
    outer[i] = out;
    const auto first = order.begin() + start[i], last = order.begin() + start[i + 1];
    std::sort(first, last, [&pat](int a, int b) { return pat.cols[a] < pat.cols[b]; });
    for (auto it = first; it != last; ++it) {
      const int col = pat.cols[*it];
      if (out > outer[i] && inner[out - 1] == col) {  // a duplicate coordinate: summed
        value[out - 1] += d.jacobian(*it);
      } else {
        inner[out] = col;
        value[out++] = d.jacobian(*it);
      }
    }
  }
  outer[m] = out;
  J.data().resize(out);
  return J;
}

}  // namespace ascent_planner
