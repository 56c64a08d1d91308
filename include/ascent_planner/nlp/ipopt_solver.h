/// @file ipopt_solver.h
/// @brief Ipopt (interior point, sparse MUMPS factorization) behind the NlpSolver interface.
#pragma once

#include "ascent_planner/nlp/nlp_solver.h"

namespace ascent_planner {

/// Ipopt on the sparse problem: every constraint row and the Jacobian pattern passed through as
/// declared, the exact Hessian when the problem has one and SolverOptions::exact_hessian is set
/// (limited-memory BFGS otherwise). Ipopt's headers stay in ipopt_solver.cpp; its return codes
/// map to SolverStatus, its own name of the code is SolverResult::detail.
class IpoptSolver final : public NlpSolver {
 public:
  SolverResult solve(NlpProblem& problem, const Eigen::VectorXd& z0, const SolverOptions& options) override;
  SolverBackend backend() const override { return SolverBackend::kIpopt; }
};

}  // namespace ascent_planner
