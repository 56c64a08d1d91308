#include "ascent_planner/nlp/nlp_problem.h"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

namespace ascent_planner {

const SparsityPattern& NlpProblem::hessianPattern() const {
  static const SparsityPattern empty;
  return empty;
}

void NlpProblem::hessian(const Eigen::VectorXd&, double, const Eigen::VectorXd&, Eigen::VectorXd&) {
  throw std::logic_error("this problem has no exact Hessian");
}

NlpProblem::NlpProblem() = default;
NlpProblem::~NlpProblem() = default;

NlpData NlpProblem::createData(bool derivatives) const {
  NlpData d;
  d.gradient.setZero(numVariables());
  d.constraints.setZero(numConstraints());
  if (derivatives) d.jacobian.setZero(jacobianPattern().nnz());
  return d;
}

JacobianAssembler& NlpProblem::jacobianAssembler() {
  if (!assembler_) assembler_ = std::make_unique<JacobianAssembler>(*this);
  return *assembler_;
}

double maxViolation(const NlpProblem& p, const NlpData& d) {
  const Eigen::VectorXd lo = p.constraintLower(), hi = p.constraintUpper();
  double v = 0.0;
  for (Eigen::Index i = 0; i < d.constraints.size(); ++i)
    v = std::max({v, lo(i) - d.constraints(i), d.constraints(i) - hi(i)});
  return v;
}

JacobianAssembler::JacobianAssembler(const NlpProblem& p) {
  // Compressed row storage straight from the pattern, in O(nnz): a stable counting sort of the
  // entries by column, then one by row, leaves each row's entries in column order (Eigen's
  // setFromTriplets goes through a column-major copy, and sorting row by row with a comparison
  // cost more than the Gauss-Newton step it served on a refinement's ~10^6 entries).
  const SparsityPattern& pat = p.jacobianPattern();
  const int m = p.numConstraints(), n = p.numVariables(), nnz = pat.nnz();
  const auto countingSort = [nnz](const std::vector<int>& key, int keys, const std::vector<int>& in,
                                  std::vector<int>& out, std::vector<int>& start) {
    start.assign(keys + 1, 0);
    for (int k = 0; k < nnz; ++k) ++start[key[k] + 1];
    for (int i = 0; i < keys; ++i) start[i + 1] += start[i];
    std::vector<int> next(start.begin(), start.end() - 1);
    for (int k : in) out[next[key[k]]++] = k;
  };
  std::vector<int> identity(nnz), by_col(nnz), order(nnz), col_start, row_start;
  for (int k = 0; k < nnz; ++k) {
    if (pat.rows[k] < 0 || pat.rows[k] >= m || pat.cols[k] < 0 || pat.cols[k] >= n)
      throw std::invalid_argument("JacobianAssembler: pattern entry " + std::to_string(k) + " outside the matrix");
    identity[k] = k;
  }
  countingSort(pat.cols, n, identity, by_col, col_start);
  countingSort(pat.rows, m, by_col, order, row_start);
  J_.resize(m, n);
  J_.resizeNonZeros(nnz);
  slot_.assign(nnz, 0);
  int* outer = J_.outerIndexPtr();
  int* inner = J_.innerIndexPtr();
  int out = 0;
  for (int i = 0; i < m; ++i) {
    outer[i] = out;
    for (int q = row_start[i]; q < row_start[i + 1]; ++q) {
      const int col = pat.cols[order[q]];
      if (!(out > outer[i] && inner[out - 1] == col)) inner[out++] = col;  // a duplicate shares its slot
      slot_[order[q]] = out - 1;
    }
  }
  outer[m] = out;
  J_.data().resize(out);
}

const SparseMatrixRM& JacobianAssembler::fill(const NlpData& d) {
  if (d.jacobian.size() != static_cast<Eigen::Index>(slot_.size()))
    throw std::invalid_argument("JacobianAssembler: the data holds no Jacobian of this problem's pattern");
  double* value = J_.valuePtr();
  std::fill(value, value + J_.nonZeros(), 0.0);
  for (std::size_t k = 0; k < slot_.size(); ++k) value[slot_[k]] += d.jacobian(static_cast<Eigen::Index>(k));
  return J_;
}

SparseMatrixRM jacobianMatrix(const NlpProblem& p, const NlpData& d) { return JacobianAssembler(p).fill(d); }

}  // namespace ascent_planner
