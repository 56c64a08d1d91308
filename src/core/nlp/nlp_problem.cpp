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
  const SparsityPattern& pat = p.jacobianPattern();
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(pat.nnz());
  for (int k = 0; k < pat.nnz(); ++k) t.emplace_back(pat.rows[k], pat.cols[k], d.jacobian(k));
  SparseMatrixRM J(p.numConstraints(), p.numVariables());
  J.setFromTriplets(t.begin(), t.end());
  return J;
}

}  // namespace ascent_planner
