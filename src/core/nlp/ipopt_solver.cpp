// The only file that includes Ipopt.
#include "ascent_planner/nlp/ipopt_solver.h"

#include <IpIpoptApplication.hpp>
#include <IpIpoptCalculatedQuantities.hpp>
#include <IpIpoptData.hpp>
#include <IpTNLP.hpp>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>
#include <string>

#include "ascent_planner/common/thread_cpu_clock.h"

// SCOTCH, the nested-dissection ordering inside MUMPS, draws from one random state per process:
// unreset, the ordering of a solve (and with it the fill and the pivots of every factorization)
// depends on the solves the process ran before, so that a replan in the node's third hour did not
// repeat the same request planned alone. Declared weak: SCOTCH comes in as MUMPS' dependency, and
// a MUMPS built without it has nothing to reset.
extern "C" void SCOTCH_randomReset(void) __attribute__((weak));

namespace {
// SCOTCH 7 orders with a thread per core unless told otherwise, and how its threads interleave
// changes the ordering: the same request planned twice took other iterations (case 3 on 201 nodes:
// 67-100 in its requested grid's first solve) and could end at another local optimum. One thread
// orders every solve the same (docs/BENCHMARKS.md "MUMPS' ordering"). Set when the library is
// loaded, before the program starts threads of its own; a value the user set is kept.
const bool kScotchOneThread = ::setenv("SCOTCH_PTHREAD_NUMBER", "1", 0) == 0;
}  // namespace

namespace ascent_planner {

namespace {

using Ipopt::Index;
using Ipopt::Number;

double secondsSince(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

/// The TNLP adapter: forwards Ipopt's callbacks to the problem, evaluating each point once (values,
/// or values and derivatives) and serving f, grad f, c and the Jacobian from that evaluation.
class Adapter final : public Ipopt::TNLP {
 public:
  Adapter(NlpProblem& problem, const Eigen::VectorXd& z0, const SolverOptions& options, bool exact_hessian)
      : p_(problem), z0_(z0), opt_(options), exact_(exact_hessian), data_(problem.createData()) {
    start_ = std::chrono::steady_clock::now();
    cpu_start_ = threadCpuSeconds();
    lo_ = p_.constraintLower();
    hi_ = p_.constraintUpper();
  }

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac, Index& nnz_h, IndexStyleEnum& style) override {
    n = p_.numVariables();
    m = p_.numConstraints();
    nnz_jac = p_.jacobianPattern().nnz();
    nnz_h = exact_ ? p_.hessianPattern().nnz() : 0;
    style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* xl, Number* xu, Index m, Number* gl, Number* gu) override {
    Eigen::Map<Eigen::VectorXd>(xl, n) = p_.variableLower();
    Eigen::Map<Eigen::VectorXd>(xu, n) = p_.variableUpper();
    Eigen::Map<Eigen::VectorXd>(gl, m) = lo_;
    Eigen::Map<Eigen::VectorXd>(gu, m) = hi_;
    return true;
  }

  bool get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number* zl, Number* zu, Index m,
                          bool init_lambda, Number* lambda) override {
    if (init_x) {
      const Eigen::VectorXd lb = p_.variableLower(), ub = p_.variableUpper();
      Eigen::Map<Eigen::VectorXd>(x, n) = z0_.cwiseMax(lb).cwiseMin(ub);
    }
    if (init_z) {  // bound multipliers of a warm start (small where none are given)
      if (opt_.warm_lower_multipliers.size() == n && opt_.warm_upper_multipliers.size() == n) {
        Eigen::Map<Eigen::VectorXd>(zl, n) = opt_.warm_lower_multipliers;
        Eigen::Map<Eigen::VectorXd>(zu, n) = opt_.warm_upper_multipliers;
      } else {
        Eigen::Map<Eigen::VectorXd>(zl, n).setConstant(1e-6);
        Eigen::Map<Eigen::VectorXd>(zu, n).setConstant(1e-6);
      }
    }
    if (init_lambda) {
      if (opt_.warm_multipliers.size() == m)
        Eigen::Map<Eigen::VectorXd>(lambda, m) = opt_.warm_multipliers;
      else
        Eigen::Map<Eigen::VectorXd>(lambda, m).setZero();
    }
    return true;
  }

  bool eval_f(Index n, const Number* x, bool, Number& f) override {
    if (!at(n, x, false)) return false;
    f = data_.objective;
    return std::isfinite(f);
  }
  bool eval_grad_f(Index n, const Number* x, bool, Number* g) override {
    if (!at(n, x, true)) return false;
    Eigen::Map<Eigen::VectorXd>(g, n) = data_.gradient;
    return true;
  }
  bool eval_g(Index n, const Number* x, bool, Index m, Number* g) override {
    if (!at(n, x, false)) return false;
    Eigen::Map<Eigen::VectorXd>(g, m) = data_.constraints;
    return data_.constraints.allFinite();
  }
  bool eval_jac_g(Index n, const Number* x, bool, Index, Index nele, Index* rows, Index* cols,
                  Number* values) override {
    if (!values) {
      const SparsityPattern& pat = p_.jacobianPattern();
      for (Index k = 0; k < nele; ++k) rows[k] = pat.rows[k], cols[k] = pat.cols[k];
      return true;
    }
    if (!at(n, x, true)) return false;
    Eigen::Map<Eigen::VectorXd>(values, nele) = data_.jacobian;
    return data_.jacobian.allFinite();
  }
  bool eval_h(Index n, const Number* x, bool, Number sigma, Index m, const Number* lambda, bool, Index nele,
              Index* rows, Index* cols, Number* values) override {
    if (!values) {
      const SparsityPattern& pat = p_.hessianPattern();
      for (Index k = 0; k < nele; ++k) rows[k] = pat.rows[k], cols[k] = pat.cols[k];
      return true;
    }
    try {
      Eigen::Map<const Eigen::VectorXd> z(x, n), l(lambda, m);
      p_.hessian(z, sigma, l, hess_);
    } catch (const std::exception& e) {
      error_ = e.what();
      return false;
    }
    Eigen::Map<Eigen::VectorXd>(values, nele) = hess_;
    return hess_.allFinite();
  }

  bool intermediate_callback(Ipopt::AlgorithmMode mode, Index iter, Number obj, Number inf_pr, Number inf_du, Number,
                             Number, Number, Number, Number, Index, const Ipopt::IpoptData*,
                             Ipopt::IpoptCalculatedQuantities*) override {
    iterations_ = iter;
    const double elapsed = secondsSince(start_);
    if (mode == Ipopt::RegularMode && inf_du > opt_.max_dual_infeasibility) {
      diverged_ = inf_du;
      return false;
    }
    if (opt_.on_iteration) {
      IterationInfo info;
      info.stage = opt_.stage;
      info.iteration = iter;
      info.evaluations = evaluations_;
      info.objective = obj;
      info.max_violation = inf_pr;
      info.elapsed_s = elapsed;
      if (!opt_.on_iteration(info)) {
        cancelled_ = true;
        return false;
      }
    }
    if (elapsed > opt_.max_time_s || threadCpuSeconds() - cpu_start_ > opt_.max_cpu_time_s) {
      timed_out_ = true;
      return false;
    }
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn status, Index n, const Number* x, const Number* zl, const Number* zu,
                         Index m, const Number*, const Number* lambda, Number obj, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    status_ = status;
    z_ = Eigen::Map<const Eigen::VectorXd>(x, n);
    zl_ = Eigen::Map<const Eigen::VectorXd>(zl, n);
    zu_ = Eigen::Map<const Eigen::VectorXd>(zu, n);
    lambda_ = Eigen::Map<const Eigen::VectorXd>(lambda, m);
    obj_ = obj;
    finalized_ = true;
  }

  SolverResult result() const {
    SolverResult r;
    r.iterations = iterations_;
    r.evaluations = evaluations_;
    r.solve_time_s = secondsSince(start_);
    r.solve_cpu_s = threadCpuSeconds() - cpu_start_;
    if (!finalized_) {
      r.z = z0_;
      r.status = SolverStatus::kInvalidProblem;
      r.detail = "Ipopt did not start" + (error_.empty() ? std::string() : ": " + error_);
      return r;
    }
    r.z = z_;
    r.objective = obj_;
    r.constraint_multipliers = lambda_;
    r.lower_bound_multipliers = zl_;
    r.upper_bound_multipliers = zu_;
    r.detail = name(status_);
    switch (status_) {
      case Ipopt::SUCCESS:
        r.status = SolverStatus::kConverged;
        break;
      case Ipopt::MAXITER_EXCEEDED:
        r.status = SolverStatus::kIterationLimit;
        break;
      case Ipopt::CPUTIME_EXCEEDED:
        r.status = SolverStatus::kTimeLimit;
        break;
      case Ipopt::USER_REQUESTED_STOP:
        r.status = cancelled_   ? SolverStatus::kCancelled
                   : timed_out_ ? SolverStatus::kTimeLimit
                                : SolverStatus::kNumericalFailure;
        if (diverged_ > 0.0) {
          std::ostringstream d;
          d << " (diverging: dual infeasibility " << std::setprecision(3) << diverged_ << ")";
          r.detail += d.str();
        }
        break;
      case Ipopt::LOCAL_INFEASIBILITY:
        r.status = SolverStatus::kInfeasible;
        break;
      case Ipopt::INVALID_NUMBER_DETECTED:
        r.status = SolverStatus::kEvaluationError;
        break;
      case Ipopt::TOO_FEW_DEGREES_OF_FREEDOM:
      case Ipopt::INVALID_OPTION:
        r.status = SolverStatus::kInvalidProblem;
        break;
      default:  // tiny step, acceptable point, restoration failure, diverging iterates, ...
        r.status = SolverStatus::kNumericalFailure;
        break;
    }
    if (!error_.empty()) r.detail += " (last evaluation error: " + error_ + ")";
    return r;
  }

 private:
  /// Evaluates at x unless the cache holds that point (with derivatives when asked).
  bool at(Index n, const Number* x, bool derivatives) {
    Eigen::Map<const Eigen::VectorXd> z(x, n);
    if (valid_ && z_cached_.size() == n && z_cached_ == z && (!derivatives || data_.has_derivatives)) return true;
    try {
      z_cached_ = z;
      p_.evaluate(z_cached_, derivatives, data_);
      valid_ = true;
      ++evaluations_;
      return true;
    } catch (const std::exception& e) {
      valid_ = false;
      error_ = e.what();
      return false;
    }
  }

  static std::string name(Ipopt::SolverReturn s) {
    switch (s) {
      case Ipopt::SUCCESS:
        return "Ipopt SUCCESS";
      case Ipopt::MAXITER_EXCEEDED:
        return "Ipopt MAXITER_EXCEEDED";
      case Ipopt::CPUTIME_EXCEEDED:
        return "Ipopt CPUTIME_EXCEEDED";
      case Ipopt::STOP_AT_TINY_STEP:
        return "Ipopt STOP_AT_TINY_STEP";
      case Ipopt::STOP_AT_ACCEPTABLE_POINT:
        return "Ipopt STOP_AT_ACCEPTABLE_POINT";
      case Ipopt::LOCAL_INFEASIBILITY:
        return "Ipopt LOCAL_INFEASIBILITY";
      case Ipopt::USER_REQUESTED_STOP:
        return "Ipopt USER_REQUESTED_STOP";
      case Ipopt::DIVERGING_ITERATES:
        return "Ipopt DIVERGING_ITERATES";
      case Ipopt::RESTORATION_FAILURE:
        return "Ipopt RESTORATION_FAILURE";
      case Ipopt::ERROR_IN_STEP_COMPUTATION:
        return "Ipopt ERROR_IN_STEP_COMPUTATION";
      case Ipopt::INVALID_NUMBER_DETECTED:
        return "Ipopt INVALID_NUMBER_DETECTED";
      case Ipopt::TOO_FEW_DEGREES_OF_FREEDOM:
        return "Ipopt TOO_FEW_DEGREES_OF_FREEDOM";
      case Ipopt::INVALID_OPTION:
        return "Ipopt INVALID_OPTION";
      case Ipopt::OUT_OF_MEMORY:
        return "Ipopt OUT_OF_MEMORY";
      default:
        return "Ipopt INTERNAL_ERROR";
    }
  }

  NlpProblem& p_;
  Eigen::VectorXd z0_;
  const SolverOptions& opt_;
  bool exact_;
  NlpData data_;
  Eigen::VectorXd z_cached_, lo_, hi_, hess_;
  bool valid_ = false;
  int evaluations_ = 0, iterations_ = 0;
  std::chrono::steady_clock::time_point start_;
  double cpu_start_ = 0.0;  ///< threadCpuSeconds() at the start
  double diverged_ = 0.0;   ///< the dual infeasibility that stopped a diverging solve (0: none did)
  bool cancelled_ = false, timed_out_ = false, finalized_ = false;
  std::string error_;
  Ipopt::SolverReturn status_ = Ipopt::UNASSIGNED;
  Eigen::VectorXd z_, zl_, zu_, lambda_;
  double obj_ = 0.0;
};

}  // namespace

SolverResult IpoptSolver::solve(NlpProblem& problem, const Eigen::VectorXd& z0, const SolverOptions& options) {
  const bool exact = options.exact_hessian && problem.hasHessian();
  Ipopt::SmartPtr<Adapter> nlp = new Adapter(problem, z0, options, exact);
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetStringValue("sb", "yes");  // no banner
  app->Options()->SetIntegerValue("print_level", 0);
  app->Options()->SetNumericValue("tol", options.optimality_tolerance);
  app->Options()->SetNumericValue("constr_viol_tol", options.constraint_tolerance);
  app->Options()->SetNumericValue("acceptable_constr_viol_tol", options.constraint_tolerance);
  app->Options()->SetIntegerValue("max_iter", options.max_iterations);
  app->Options()->SetStringValue("mu_strategy", "adaptive");
  if (options.max_restoration_iterations >= 0)
    app->Options()->SetIntegerValue("max_resto_iter", options.max_restoration_iterations);
  // MUMPS' workspace: Ipopt's default of 1000 % more than MUMPS estimates is zeroed on every
  // factorization (measured: a tenth of the solve); MUMPS' own default suffices, and Ipopt
  // enlarges it when a factorization needs more.
  app->Options()->SetIntegerValue("mumps_mem_percent", 20);
  // MUMPS' fill-reducing ordering of a warm start: SCOTCH (3). MUMPS' automatic choice takes AMF
  // for KKT systems under ~10^4 rows (a replan, a continuation step), whose factorizations took
  // 4-14x the flops of SCOTCH's there. A cold solve keeps the automatic choice: SCOTCH saved 1.3-
  // 1.7x of its flops, but requests that fail then took longer to fail, their iterates far from
  // feasible following other paths (docs/BENCHMARKS.md "MUMPS' ordering").
  if (options.warm_start) app->Options()->SetIntegerValue("mumps_pivot_order", 3);
  if (options.pivot_tolerance > 0.0 && !app->Options()->SetNumericValue("mumps_pivtol", options.pivot_tolerance)) {
    SolverResult r;
    r.z = z0;
    r.status = SolverStatus::kInvalidProblem;
    r.detail = "Ipopt rejected the pivot tolerance " + std::to_string(options.pivot_tolerance);
    return r;
  }
  // Inertia correction: far from feasible the Lagrangian's Hessian can be so indefinite that
  // Ipopt raises delta_w to 1e12 and beyond (default cap 1e20), one MUMPS factorization per try,
  // seconds per iteration. A step that needs more than 1e8 is no Newton step; Ipopt then goes to
  // its restoration phase, or gives up, at once (docs/BENCHMARKS.md: an infeasible request fails
  // in ~3 s instead of 17-180 s; 1e4 also gave up on feasible requests).
  app->Options()->SetNumericValue("max_hessian_perturbation", 1e8);
  app->Options()->SetStringValue("hessian_approximation", exact ? "exact" : "limited-memory");
  if (options.monotone_barrier && !options.warm_start) app->Options()->SetStringValue("mu_strategy", "monotone");
  if (options.warm_start) {
    app->Options()->SetStringValue("warm_start_init_point", "yes");
    app->Options()->SetNumericValue("mu_init", 1e-6);
    app->Options()->SetNumericValue("warm_start_bound_push", 1e-9);
    app->Options()->SetNumericValue("warm_start_mult_bound_push", 1e-9);
    if (options.warm_from_neighbour) {
      app->Options()->SetStringValue("mu_strategy", "monotone");
      app->Options()->SetNumericValue("mu_init", kNeighbourBarrier);
    }
  }
  SolverResult r;
  // No options file from the working directory: Initialize() without a stream reads `ipopt.opt`
  // there, so a stray file (a user's, the ROS node's ~/.ros) would silently change every plan.
  // For measurements, kIpoptOptionsFileVariable names an options file read after the planner's
  // options, whose values it overrides (print_level with output_file, mumps_pivot_order, ...);
  // one that cannot be read, or that Ipopt rejects, ends the solve before any iteration.
  std::ifstream options_file;
  std::istringstream no_options_file;
  std::istream* options_stream = &no_options_file;
  const char* options_path = std::getenv(kIpoptOptionsFileVariable);
  if (options_path && *options_path) {
    options_file.open(options_path);
    if (!options_file) {
      r.z = z0;
      r.status = SolverStatus::kInvalidProblem;
      r.detail = std::string(kIpoptOptionsFileVariable) + ": cannot read " + options_path;
      return r;
    }
    options_stream = &options_file;
  }
  if (app->Initialize(*options_stream) != Ipopt::Solve_Succeeded) {
    r.z = z0;
    r.status = SolverStatus::kInvalidProblem;
    r.detail = options_stream == &options_file
                   ? std::string("Ipopt rejected the options of ") + kIpoptOptionsFileVariable + "=" + options_path
                   : "Ipopt failed to initialize";
    return r;
  }
  if (SCOTCH_randomReset) SCOTCH_randomReset();  // every solve's ordering as if it were the first
  try {
    app->OptimizeTNLP(nlp);
  } catch (const std::exception& e) {
    r = nlp->result();
    r.status = SolverStatus::kNumericalFailure;
    r.detail = std::string("Ipopt threw: ") + e.what();
    return r;
  }
  r = nlp->result();
  NlpData d = problem.createData(false);
  try {
    problem.evaluate(r.z, false, d);
    r.max_violation = maxViolation(problem, d);
  } catch (const std::exception&) {
    r.max_violation = std::numeric_limits<double>::infinity();
  }
  return r;
}

}  // namespace ascent_planner
