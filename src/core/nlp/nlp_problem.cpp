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

JacobianAssembler::JacobianAssembler(const NlpProblem& p) {
  // Compressed row storage straight from the pattern (a counting sort by row, each row's few
  // entries sorted by column): Eigen's setFromTriplets goes through a column-major copy, which on
  // a refinement's grid cost more than the Gauss-Newton step it served.
  const SparsityPattern& pat = p.jacobianPattern();
  const int m = p.numConstraints(), nnz = pat.nnz();
  std::vector<int> start(m + 1, 0);
  for (int r : pat.rows) ++start[r + 1];
  for (int i = 0; i < m; ++i) start[i + 1] += start[i];
  std::vector<int> order(nnz), next(start.begin(), start.end() - 1);
  for (int k = 0; k < nnz; ++k) order[next[pat.rows[k]]++] = k;
  J_.resize(m, p.numVariables());
  J_.resizeNonZeros(nnz);
  slot_.assign(nnz, 0);
  int* outer = J_.outerIndexPtr();
  int* inner = J_.innerIndexPtr();
  int out = 0;
  for (int i = 0; i < m; ++i) {
    outer[i] = out;
    const auto first = order.begin() + start[i], last = order.begin() + start[i + 1];
    std::sort(first, last, [&pat](int a, int b) { return pat.cols[a] < pat.cols[b]; });
    for (auto it = first; it != last; ++it) {
      const int col = pat.cols[*it];
      if (!(out > outer[i] && inner[out - 1] == col)) inner[out++] = col;  // a duplicate shares its slot
      slot_[*it] = out - 1;
    }
  }
  outer[m] = out;
  J_.data().resize(out);
}

const SparseMatrixRM& JacobianAssembler::fill(const NlpData& d) {
  double* value = J_.valuePtr();
  std::fill(value, value + J_.nonZeros(), 0.0);
  for (std::size_t k = 0; k < slot_.size(); ++k) value[slot_[k]] += d.jacobian(static_cast<Eigen::Index>(k));
  return J_;
}

SparseMatrixRM jacobianMatrix(const NlpProblem& p, const NlpData& d) { return JacobianAssembler(p).fill(d); }

}  // namespace ascent_planner
