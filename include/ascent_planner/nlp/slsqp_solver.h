/// @file slsqp_solver.h
/// @brief NLopt's SLSQP (Kraft's sequential least-squares QP) behind the NlpSolver interface.
#pragma once

#include "ascent_planner/nlp/nlp_solver.h"

namespace ascent_planner {

/// NLOPT_LD_SLSQP on a dense copy of the sparse problem: rows with c_l = c_u become equalities,
/// every finite bound of the other rows a one-sided inequality. SLSQP is dense (O(n^3) per
/// iteration in its least-squares subproblem), so it suits problems of a few hundred rows.
/// NLopt 2.7.1 reports FTOL_REACHED at infeasible points: the result is kConverged only when the
/// returned point is also within SolverOptions::constraint_tolerance (times a small factor).
class SlsqpSolver final : public NlpSolver {
 public:
  SolverResult solve(NlpProblem& problem, const Eigen::VectorXd& z0, const SolverOptions& options) override;
  SolverBackend backend() const override { return SolverBackend::kSlsqp; }
};

}  // namespace ascent_planner
