/// @file ipopt_solver.h
/// @brief Ipopt (interior point, sparse MUMPS factorization) behind the NlpSolver interface.
#pragma once

#include "ascent_planner/nlp/nlp_solver.h"

namespace ascent_planner {

/// The environment variable naming an Ipopt options file that every Ipopt solve reads after the
/// planner's own options, overriding them: for measurements (its log with `print_level 5` and
/// `output_file`, another `mumps_pivot_order`), never needed to plan. Unset or empty: no file is
/// read, not even an `ipopt.opt` in the working directory.
inline constexpr const char* kIpoptOptionsFileVariable = "ASCENT_PLANNER_IPOPT_OPTIONS";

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
