/// @file slsqp_solver.h
/// @brief NLopt's SLSQP (Kraft's sequential least-squares QP) behind the NlpSolver interface.
#pragma once

#include "ascent_planner/nlp/nlp_solver.h"

namespace ascent_planner {

/// Wraps NLOPT_LD_SLSQP. NLopt's headers and C trampolines stay in slsqp_solver.cpp; exceptions
/// thrown by the problem are caught there and reported as status "FAILURE" with their message.
class SlsqpSolver final : public NlpSolver {
 public:
  SolverResult solve(NlpProblem& problem, const Eigen::VectorXd& z0, const SolverOptions& options) override;
  std::string name() const override { return "nlopt_slsqp"; }
};

}  // namespace ascent_planner
