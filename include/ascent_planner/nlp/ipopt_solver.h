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

/// Barrier parameter (scaled) at which a warm start from a neighbouring problem's solution
/// (SolverOptions::warm_from_neighbour, a continuation step) restarts, lowered monotonically from
/// there. Measured (docs/BENCHMARKS.md "The barrier of a continuation step"): on eight sweeps the
/// jet-stream stations took 22 % less time than with the adaptive rule, as many planned; on eight
/// of them, 1e-2, 1e-4 and 1e-5 took as long as the adaptive rule or longer.
inline constexpr double kNeighbourBarrier = 1e-3;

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
