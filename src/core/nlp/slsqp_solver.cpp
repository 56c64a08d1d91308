// The only file that includes NLopt.
#include "ascent_planner/nlp/slsqp_solver.h"

#include <nlopt.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <string>
#include <vector>

#include "ascent_planner/common/thread_cpu_clock.h"

namespace ascent_planner {

namespace {

/// Largest scaled violation at which a point NLopt calls converged counts as converged: the
/// planner's feasibility polish closes such a gap (SLSQP's own feasibility test is per row).
constexpr double kAcceptableViolation = 1e-4;

/// The sparse problem as NLopt sees it: the equality rows and the one-sided inequality rows
/// (sign * (c - bound) <= 0), evaluated once per point and served to every callback.
struct Context {
  NlpProblem* problem = nullptr;
  const SolverOptions* options = nullptr;
  NlpData data;
  Eigen::MatrixXd jac;  ///< dense Jacobian of the last evaluation with derivatives
  Eigen::VectorXd lo, hi, z_cached;
  std::vector<int> eq_rows, in_rows;
  std::vector<double> in_sign;  ///< +1: c - hi <= 0; -1: lo - c <= 0
  bool valid = false;
  int iterations = 0, evaluations = 0;
  std::chrono::steady_clock::time_point start;
  double cpu_start = 0.0;  ///< threadCpuSeconds() at the start
  std::string error;
  bool cancelled = false;
  bool timed_out = false;  ///< stopped here by options->max_time_s or max_cpu_time_s
  nlopt_opt opt = nullptr;
  /// The last major iterate (an evaluation with gradients), its objective and violation.
  Eigen::VectorXd z_last;
  double f_last = HUGE_VAL, v_last = HUGE_VAL;

  const NlpData& at(const double* z, bool need_grad, bool is_objective) {
    const int n = problem->numVariables();
    Eigen::Map<const Eigen::VectorXd> zm(z, n);
    const bool same = valid && z_cached.size() == n && z_cached == zm;
    if (!same || (need_grad && !data.has_derivatives)) {
      z_cached = zm;
      valid = false;
      problem->evaluate(z_cached, need_grad, data);
      valid = true;
      // NLopt 2.7.1's SLSQP tests its maxtime only at some points of its loop and can run seconds
      // past it, so the limit is held here too, at every new point; NLopt has no CPU-time limit.
      const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      if ((elapsed > options->max_time_s || threadCpuSeconds() - cpu_start > options->max_cpu_time_s) && !cancelled) {
        timed_out = true;
        nlopt_force_stop(opt);
      }
      if (is_objective) {
        ++evaluations;
        if (need_grad) ++iterations;
      }
      if (need_grad) {
        jac = Eigen::MatrixXd(problem->jacobianAssembler().fill(data));
        z_last = z_cached;
        f_last = data.objective;
        v_last = maxViolation(*problem, data);
        if (is_objective && options->on_iteration) {
          IterationInfo info;
          info.stage = options->stage;
          info.iteration = iterations;
          info.evaluations = evaluations;
          info.objective = data.objective;
          info.max_violation = v_last;
          info.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
          if (!options->on_iteration(info)) {
            cancelled = true;
            nlopt_force_stop(opt);
          }
        }
      }
    } else if (is_objective) {
      ++evaluations;
    }
    return data;
  }
};

double objectiveTrampoline(unsigned n, const double* z, double* grad, void* p) {
  auto* c = static_cast<Context*>(p);
  try {
    const NlpData& d = c->at(z, grad != nullptr, true);
    if (grad) Eigen::Map<Eigen::VectorXd>(grad, n) = d.gradient;
    return std::isfinite(d.objective) ? d.objective : HUGE_VAL;
  } catch (const std::exception& ex) {
    c->error = ex.what();
  }
  nlopt_force_stop(c->opt);
  return HUGE_VAL;
}

template <bool Equality>
void constraintTrampoline(unsigned m, double* result, unsigned n, const double* z, double* grad, void* p) {
  auto* c = static_cast<Context*>(p);
  try {
    const NlpData& d = c->at(z, grad != nullptr, false);
    const std::vector<int>& rows = Equality ? c->eq_rows : c->in_rows;
    for (unsigned k = 0; k < m; ++k) {
      const int r = rows[k];
      const double sign = Equality ? 1.0 : c->in_sign[k];
      const double bound = Equality || sign > 0 ? c->hi(r) : c->lo(r);
      result[k] = sign * (d.constraints(r) - bound);
      // NLopt wants grad[k * n + j] = d result_k / d z_j.
      if (grad) Eigen::Map<Eigen::RowVectorXd>(grad + k * n, n) = sign * c->jac.row(r);
    }
    return;
  } catch (const std::exception& ex) {
    c->error = ex.what();
  }
  for (unsigned k = 0; k < m; ++k) result[k] = HUGE_VAL;
  nlopt_force_stop(c->opt);
}

const char* nloptName(nlopt_result r) {
  switch (r) {
    case NLOPT_SUCCESS:
      return "SUCCESS";
    case NLOPT_STOPVAL_REACHED:
      return "STOPVAL_REACHED";
    case NLOPT_FTOL_REACHED:
      return "FTOL_REACHED";
    case NLOPT_XTOL_REACHED:
      return "XTOL_REACHED";
    case NLOPT_MAXEVAL_REACHED:
      return "MAXEVAL_REACHED";
    case NLOPT_MAXTIME_REACHED:
      return "MAXTIME_REACHED";
    case NLOPT_FAILURE:
      return "FAILURE";
    case NLOPT_INVALID_ARGS:
      return "INVALID_ARGS";
    case NLOPT_OUT_OF_MEMORY:
      return "OUT_OF_MEMORY";
    case NLOPT_ROUNDOFF_LIMITED:
      return "ROUNDOFF_LIMITED";
    case NLOPT_FORCED_STOP:
      return "FORCED_STOP";
    default:
      return "UNKNOWN";
  }
}

}  // namespace

SolverResult SlsqpSolver::solve(NlpProblem& problem, const Eigen::VectorXd& z0, const SolverOptions& options) {
  SolverResult out;
  const int n = problem.numVariables();
  Context ctx;
  ctx.problem = &problem;
  ctx.options = &options;
  ctx.start = std::chrono::steady_clock::now();
  ctx.cpu_start = threadCpuSeconds();
  ctx.data = problem.createData();
  ctx.lo = problem.constraintLower();
  ctx.hi = problem.constraintUpper();
  for (int r = 0; r < problem.numConstraints(); ++r) {
    if (ctx.lo(r) == ctx.hi(r)) {
      ctx.eq_rows.push_back(r);
      continue;
    }
    if (std::isfinite(ctx.hi(r))) ctx.in_rows.push_back(r), ctx.in_sign.push_back(1.0);
    if (std::isfinite(ctx.lo(r))) ctx.in_rows.push_back(r), ctx.in_sign.push_back(-1.0);
  }
  nlopt_opt opt = nlopt_create(NLOPT_LD_SLSQP, static_cast<unsigned>(n));
  ctx.opt = opt;
  const Eigen::VectorXd lb = problem.variableLower(), ub = problem.variableUpper();
  nlopt_set_lower_bounds(opt, lb.data());
  nlopt_set_upper_bounds(opt, ub.data());
  nlopt_set_min_objective(opt, objectiveTrampoline, &ctx);
  const std::vector<double> tol_e(ctx.eq_rows.size(), options.constraint_tolerance),
      tol_i(ctx.in_rows.size(), options.constraint_tolerance);
  if (!ctx.eq_rows.empty())
    nlopt_add_equality_mconstraint(opt, static_cast<unsigned>(ctx.eq_rows.size()), constraintTrampoline<true>, &ctx,
                                   tol_e.data());
  if (!ctx.in_rows.empty())
    nlopt_add_inequality_mconstraint(opt, static_cast<unsigned>(ctx.in_rows.size()), constraintTrampoline<false>, &ctx,
                                     tol_i.data());
  nlopt_set_ftol_rel(opt, options.optimality_tolerance);
  nlopt_set_xtol_rel(opt, options.optimality_tolerance);
  nlopt_set_maxeval(opt, options.max_iterations);
  nlopt_set_maxtime(opt, options.max_time_s);

  std::vector<double> z(n);
  for (int i = 0; i < n; ++i) z[i] = std::min(std::max(z0(i), lb(i)), ub(i));  // start inside the box
  double f = HUGE_VAL;
  const nlopt_result r = nlopt_optimize(opt, z.data(), &f);
  out.z = Eigen::Map<Eigen::VectorXd>(z.data(), n);
  out.objective = f;
  // NLopt returns the best point it counts feasible within the per-row tolerances; from a feasible
  // start that is the start itself whenever no later iterate meets them, however far SQP went
  // (nlopt 2.7.1, slsqp.c). Return the last major iterate instead when it is nearly feasible and no
  // worse.
  if (ctx.z_last.size() == n && std::isfinite(ctx.f_last) && ctx.v_last <= kAcceptableViolation && !(ctx.f_last > f)) {
    out.z = ctx.z_last;
    out.objective = ctx.f_last;
  }
  NlpData d = problem.createData(false);
  try {
    problem.evaluate(out.z, false, d);
    out.max_violation = maxViolation(problem, d);
  } catch (const std::exception&) {
    out.max_violation = std::numeric_limits<double>::infinity();
  }
  out.detail = std::string("NLopt ") + nloptName(r);
  if (const char* msg = nlopt_get_errmsg(opt); msg && *msg) out.detail += std::string(": ") + msg;
  switch (r) {
    case NLOPT_SUCCESS:
    case NLOPT_FTOL_REACHED:
    case NLOPT_XTOL_REACHED:
    case NLOPT_STOPVAL_REACHED:
      out.status =
          out.max_violation <= kAcceptableViolation ? SolverStatus::kConverged : SolverStatus::kNumericalFailure;
      if (out.status != SolverStatus::kConverged) out.detail += " at an infeasible point";
      break;
    case NLOPT_MAXEVAL_REACHED:
      out.status = SolverStatus::kIterationLimit;
      break;
    case NLOPT_MAXTIME_REACHED:
      out.status = SolverStatus::kTimeLimit;
      break;
    case NLOPT_FORCED_STOP:
      out.status = ctx.cancelled   ? SolverStatus::kCancelled
                   : ctx.timed_out ? SolverStatus::kTimeLimit
                                   : SolverStatus::kEvaluationError;
      if (ctx.timed_out && !ctx.cancelled) out.detail += " (the time limit)";
      break;
    case NLOPT_INVALID_ARGS:
      out.status = SolverStatus::kInvalidProblem;
      break;
    default:
      out.status = SolverStatus::kNumericalFailure;
      break;
  }
  if (!ctx.error.empty()) {
    out.status = SolverStatus::kEvaluationError;
    out.detail += " (evaluation failed: " + ctx.error + ")";
  }
  out.iterations = ctx.iterations;
  out.evaluations = ctx.evaluations;
  out.solve_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - ctx.start).count();
  out.solve_cpu_s = threadCpuSeconds() - ctx.cpu_start;
  nlopt_destroy(opt);
  return out;
}

}  // namespace ascent_planner
