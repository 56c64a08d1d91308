/// @file nlp_problem.h
/// @brief A sparse nonlinear program, independent of any solver library:
///        min f(z) s.t. c_l <= c(z) <= c_u, z_l <= z <= z_u (Eqs. 21-22; an equality has c_l = c_u).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

namespace ascent_planner {

/// A named, contiguous block of variables or constraint rows (e.g. "controls", "defects").
struct NlpBlock {
  std::string name;
  int offset = 0;
  int size = 0;
};

/// Coordinates of the structurally non-zero entries of a sparse matrix. Declared once per
/// problem; the values of every evaluation come in the same order.
struct SparsityPattern {
  std::vector<int> rows, cols;
  int nnz() const { return static_cast<int>(rows.size()); }
  void add(int row, int col) {
    rows.push_back(row);
    cols.push_back(col);
  }
};

/// What one evaluation fills, preallocated by NlpProblem::createData() and overwritten in place.
struct NlpData {
  double objective = 0.0;
  Eigen::VectorXd gradient;     ///< df/dz (filled with derivatives)
  Eigen::VectorXd constraints;  ///< c(z)
  /// dc/dz values in jacobianPattern() order (with derivatives; empty in a values-only object)
  Eigen::VectorXd jacobian;
  bool has_derivatives = false;
};

using SparseMatrixRM = Eigen::SparseMatrix<double, Eigen::RowMajor>;

class JacobianAssembler;

class NlpProblem {
 public:
  NlpProblem();
  NlpProblem(const NlpProblem&) = delete;
  NlpProblem& operator=(const NlpProblem&) = delete;
  virtual ~NlpProblem();
  virtual int numVariables() const = 0;
  virtual int numConstraints() const = 0;
  /// The named variable and constraint blocks, in order, covering every variable and row.
  virtual const std::vector<NlpBlock>& variableBlocks() const = 0;
  virtual const std::vector<NlpBlock>& constraintBlocks() const = 0;
  virtual Eigen::VectorXd variableLower() const = 0;
  virtual Eigen::VectorXd variableUpper() const = 0;
  virtual Eigen::VectorXd constraintLower() const = 0;
  virtual Eigen::VectorXd constraintUpper() const = 0;
  /// The Jacobian's pattern, fixed for the problem's lifetime.
  virtual const SparsityPattern& jacobianPattern() const = 0;
  /// calc (values) and, with derivatives, calcDiff (gradient and Jacobian values) at z; with
  /// derivatives `data` must come from createData(true).
  /// @throws std::runtime_error when the model cannot be evaluated there (e.g. a diverged rollout).
  virtual void evaluate(const Eigen::VectorXd& z, bool derivatives, NlpData& data) = 0;

  /// Exact Hessian of the Lagrangian sigma f(z) + lambda^T c(z), lower triangle, when available.
  virtual bool hasHessian() const { return false; }
  virtual const SparsityPattern& hessianPattern() const;
  virtual void hessian(const Eigen::VectorXd& z, double sigma, const Eigen::VectorXd& lambda, Eigen::VectorXd& values);

  /// A data object sized for this problem. Values only (`derivatives` false): no Jacobian storage,
  /// for evaluate(z, false, data) alone (on a refinement's grid the Jacobian is ~10^6 values).
  NlpData createData(bool derivatives = true) const;
  /// The Jacobian's compressed structure, built at the first call from the pattern (which never
  /// changes) and kept for the problem's lifetime: every caller that needs the matrix at many
  /// points (the feasibility polish) shares it.
  JacobianAssembler& jacobianAssembler();

 private:
  std::unique_ptr<JacobianAssembler> assembler_;
};

/// Largest violation of the constraint bounds, max_i max(c_l,i - c_i, c_i - c_u,i, 0).
double maxViolation(const NlpProblem& problem, const NlpData& data);
/// The Jacobian as a row-major sparse matrix, its compressed structure built once from the
/// problem's pattern (which never changes): fill() only scatters an evaluation's values into it,
/// duplicate coordinates summed. For a caller that needs the matrix at many points of one problem
/// (the feasibility polish on a refinement's ~10^6 entries).
class JacobianAssembler {
 public:
  explicit JacobianAssembler(const NlpProblem& problem);
  /// The Jacobian values of `data` (an evaluation of the problem with derivatives).
  const SparseMatrixRM& fill(const NlpData& data);

 private:
  SparseMatrixRM J_;
  std::vector<int> slot_;  ///< pattern entry k -> its index in J_'s values
};
/// The Jacobian values of `data` as a sparse matrix, once (JacobianAssembler(problem).fill(data)).
SparseMatrixRM jacobianMatrix(const NlpProblem& problem, const NlpData& data);

}  // namespace ascent_planner
