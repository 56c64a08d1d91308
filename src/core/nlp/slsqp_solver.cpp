// The only file that includes NLopt.
#include "ascent_planner/nlp/slsqp_solver.h"

#include <nlopt.h>

#include <chrono>
#include <cmath>
#include <exception>
#include <stdexcept>
#include <string>
#include <vector>

namespace ascent_planner {

namespace {

struct Context {
  NlpProblem* problem = nullptr;
  const SolverOptions* options = nullptr;
  NlpEvaluation eval;
  Eigen::VectorXd z_cached;
  bool valid = false;
  int iterations = 0, evaluations = 0;
  std::chrono::steady_clock::time_point start;
  std::string error;
  nlopt_opt opt = nullptr;
  /// The last major iterate (an evaluation with gradients) and its scaled violation.
  Eigen::VectorXd z_last;
  double f_last = HUGE_VAL, v_last = HUGE_VAL;

  /// Evaluates at z unless the cache already holds it (with gradients when needed). NLopt asks
  /// for the objective first, then each constraint block at the same point.
  const NlpEvaluation& at(const double* z, bool need_grad, bool is_objective) {
    const int n = problem->numVariables();
    Eigen::Map<const Eigen::VectorXd> zm(z, n);
    const bool same = valid && z_cached.size() == n && z_cached == zm;
    if (!same || (need_grad && !eval.has_gradients)) {
      z_cached = zm;
      problem->evaluate(z_cached, need_grad, eval);
      valid = true;
      if (is_objective) {
        ++evaluations;
        if (need_grad) ++iterations;
      }
      if (need_grad) {
        z_last = z_cached;
        f_last = eval.objective;
        v_last = maxViolation(eval);
      }
      if (need_grad && is_objective && options->on_iteration) {
        IterationInfo info;
        info.iteration = iterations;
        info.evaluations = evaluations;
        info.objective = eval.objective;
        info.max_violation = maxViolation(eval);
        info.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        if (!options->on_iteration(info)) nlopt_force_stop(opt);
      }
    } else if (is_objective) {
      ++evaluations;
    }
    return eval;
  }
};

double objectiveTrampoline(unsigned n, const double* z, double* grad, void* data) {
  auto* c = static_cast<Context*>(data);
  try {
    const NlpEvaluation& e = c->at(z, grad != nullptr, true);
    if (grad) Eigen::Map<Eigen::VectorXd>(grad, n) = e.gradient;
    return std::isfinite(e.objective) ? e.objective : HUGE_VAL;
  } catch (const std::exception& ex) {
    c->error = ex.what();
  } catch (...) {
    c->error = "unknown exception in objective";
  }
  nlopt_force_stop(c->opt);
  return HUGE_VAL;
}

template <bool Equality>
void constraintTrampoline(unsigned m, double* result, unsigned n, const double* z, double* grad, void* data) {
  auto* c = static_cast<Context*>(data);
  try {
    const NlpEvaluation& e = c->at(z, grad != nullptr, false);
    const Eigen::VectorXd& v = Equality ? e.equalities : e.inequalities;
    const Eigen::MatrixXd& J = Equality ? e.equality_jacobian : e.inequality_jacobian;
    Eigen::Map<Eigen::VectorXd>(result, m) = v;
    // NLopt wants grad[i * n + j] = d c_i / d z_j: row-major m x n.
    if (grad) Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(grad, m, n) = J;
    return;
  } catch (const std::exception& ex) {
    c->error = ex.what();
  } catch (...) {
    c->error = "unknown exception in constraints";
  }
  for (unsigned i = 0; i < m; ++i) result[i] = HUGE_VAL;
  nlopt_force_stop(c->opt);
}

std::string statusName(nlopt_result r) {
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
      return "UNKNOWN(" + std::to_string(static_cast<int>(r)) + ")";
  }
}

std::string statusMessage(nlopt_result r) {
  switch (r) {
    case NLOPT_FTOL_REACHED:
      return "feasible and the cost changed by less than ftol";
    case NLOPT_XTOL_REACHED:
      return "feasible and the step was smaller than xtol";
    case NLOPT_SUCCESS:
      return "converged";
    case NLOPT_MAXEVAL_REACHED:
      return "evaluation limit reached before convergence";
    case NLOPT_MAXTIME_REACHED:
      return "solve-time limit reached before convergence";
    case NLOPT_ROUNDOFF_LIMITED:
      return "line search failed (round-off or an inconsistent linearization)";
    case NLOPT_FAILURE:
      return "SLSQP failed (e.g. incompatible linearized constraints)";
    case NLOPT_FORCED_STOP:
      return "stopped by request";
    case NLOPT_INVALID_ARGS:
      return "invalid arguments";
    case NLOPT_OUT_OF_MEMORY:
      return "out of memory";
    default:
      return "";
  }
}

}  // namespace

SolverBackend parseSolverBackend(const std::string& name) {
  if (name == "ipopt") return SolverBackend::kIpopt;
  if (name == "slsqp") return SolverBackend::kSlsqp;
  throw std::invalid_argument("solver must be 'ipopt' or 'slsqp' (got '" + name + "')");
}

const char* toString(SolverBackend b) { return b == SolverBackend::kIpopt ? "ipopt" : "slsqp"; }

SolverResult SlsqpSolver::solve(NlpProblem& problem, const Eigen::VectorXd& z0, const SolverOptions& options) {
  SolverResult out;
  const int n = problem.numVariables(), me = problem.numEqualities(), mi = problem.numInequalities();
  Context ctx;
  ctx.problem = &problem;
  ctx.options = &options;
  ctx.start = std::chrono::steady_clock::now();
  nlopt_opt opt = nlopt_create(NLOPT_LD_SLSQP, static_cast<unsigned>(n));
  ctx.opt = opt;
  const Eigen::VectorXd lb = problem.lowerBounds(), ub = problem.upperBounds();
  nlopt_set_lower_bounds(opt, lb.data());
  nlopt_set_upper_bounds(opt, ub.data());
  nlopt_set_min_objective(opt, objectiveTrampoline, &ctx);
  const std::vector<double> tol_e(me, options.equality_tolerance), tol_i(mi, options.inequality_tolerance);
  if (me > 0) nlopt_add_equality_mconstraint(opt, me, constraintTrampoline<true>, &ctx, tol_e.data());
  if (mi > 0) nlopt_add_inequality_mconstraint(opt, mi, constraintTrampoline<false>, &ctx, tol_i.data());
  nlopt_set_ftol_rel(opt, options.ftol_rel);
  nlopt_set_ftol_abs(opt, options.ftol_abs);
  nlopt_set_xtol_rel(opt, options.xtol_rel);
  nlopt_set_maxeval(opt, options.max_evaluations);
  nlopt_set_maxtime(opt, options.max_time_s);

  std::vector<double> z(z0.data(), z0.data() + n);
  for (int i = 0; i < n; ++i) z[i] = std::min(std::max(z[i], lb(i)), ub(i));  // start inside the box
  double f = HUGE_VAL;
  const nlopt_result r = nlopt_optimize(opt, z.data(), &f);
  const char* nlopt_msg = nlopt_get_errmsg(opt);
  out.z = Eigen::Map<Eigen::VectorXd>(z.data(), n);
  out.objective = f;
  // NLopt returns the best point it counts feasible. Started from a feasible point (a warm start,
  // a polished restart) that is the start itself whenever no later iterate meets the tight
  // tolerances, however far SQP went. The final SQP iterate is returned instead when it is within
  // acceptable_violation (the planner's polish closes that gap) and no worse than NLopt's pick.
  if (ctx.z_last.size() == n && std::isfinite(ctx.f_last) && ctx.v_last <= options.acceptable_violation &&
      !(ctx.f_last > f)) {
    out.z = ctx.z_last;
    out.objective = ctx.f_last;
  }
  out.code = static_cast<int>(r);
  out.status = statusName(r);
  out.message = statusMessage(r);
  if (nlopt_msg && *nlopt_msg) out.message += std::string(" (NLopt: ") + nlopt_msg + ")";
  if (!ctx.error.empty()) {
    out.status = "FAILURE";
    out.message = "problem evaluation failed: " + ctx.error;
  }
  out.solver_converged =
      ctx.error.empty() && (r == NLOPT_SUCCESS || r == NLOPT_FTOL_REACHED || r == NLOPT_XTOL_REACHED);
  out.iterations = ctx.iterations;
  out.evaluations = ctx.evaluations;
  out.solve_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - ctx.start).count();
  nlopt_destroy(opt);
  return out;
}

}  // namespace ascent_planner
