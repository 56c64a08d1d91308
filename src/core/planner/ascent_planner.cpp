#include "ascent_planner/planner/ascent_planner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>

#include "ascent_planner/nlp/feasibility_polish.h"
#include "ascent_planner/nlp/optimality_check.h"
#include "ascent_planner/nlp/slsqp_solver.h"

namespace ascent_planner {

namespace {

double clampAbs(double v, double lim) { return std::max(-lim, std::min(lim, v)); }

/// Angle of attack giving the normal force F_n = (T sin a + L) cos(phi), by Newton on alpha.
double alphaForNormalForce(const AirshipDynamics& m, const State& x, double throttle, double phi, double normal_n,
                           double alpha_max) {
  const FlightQuantities q = m.quantities(x, Control(throttle, 0.0, phi));
  const double qS = 0.5 * q.atmosphere.density_kgpm3 * x(kSpeed) * x(kSpeed) * m.aerodynamics().referenceArea();
  const double T = q.thrust_n, target = normal_n / std::max(std::cos(phi), 0.5);
  double a = 0.05;
  for (int it = 0; it < 20; ++it) {
    const CoefficientSample cl = m.aerodynamics().lift(a);
    const double f = T * std::sin(a) + qS * cl.value - target, df = T * std::cos(a) + qS * cl.dalpha;
    if (std::abs(df) < 1e-9) break;
    a = clampAbs(a - f / df, alpha_max);
  }
  return a;
}

}  // namespace

InitialGuess initialGuess(const AirshipDynamics& m, const Scenario& s, int nodes) {
  // Guidance law, the same for every scenario:
  //  - full throttle;
  //  - climb angle: 70 % of the gamma limit (or of the climb-rate limit), tapered to 0 over the
  //    last kilometre below the target altitude; alpha by inverting the normal-force equation
  //    for a first-order response of gamma (time constant 300 s);
  //  - bank: proportional steering toward the target point once more than 2 km from it,
  //    toward the target heading before that.
  const ConstraintBounds& b = s.bounds;
  const BoundaryConditions& bc = s.boundary;
  const double dt = 10.0, t_max = 1.5e5, tau_gamma = 300.0, k_psi = 2.0;
  State x = bc.initial;
  std::vector<double> times;
  std::vector<Control> controls;
  Trajectory flown;
  const double climb_sign = bc.target_altitude_m >= x(kAltitude) ? 1.0 : -1.0;
  double t = 0.0;
  for (; t < t_max; t += dt) {
    const double dist = std::hypot(bc.target_north_m - x(kNorth), bc.target_east_m - x(kEast));
    const double psi_des =
        dist > 2000.0 ? std::atan2(bc.target_east_m - x(kEast), bc.target_north_m - x(kNorth)) : bc.target_heading_rad;
    const double phi = clampAbs(k_psi * wrapToPi(psi_des - x(kHeading)), b.bank_max_rad);
    double gamma_cap = s.gamma_limit ? b.gamma_max_rad : std::asin(std::min(1.0, b.climb_rate_max_mps / x(kSpeed)));
    gamma_cap = std::min(gamma_cap, std::asin(std::min(1.0, b.climb_rate_max_mps / std::max(x(kSpeed), 1.0))));
    const double remaining = climb_sign * (bc.target_altitude_m - x(kAltitude));
    const double gamma_ref = climb_sign * 0.7 * gamma_cap * std::min(1.0, std::max(0.0, remaining / 1000.0));
    const double mT = m.mass().at(m.atmosphere().at(x(kAltitude)).density_kgpm3).total_mass_kg;
    const double normal =
        mT * x(kSpeed) * (gamma_ref - x(kGamma)) / tau_gamma + m.mass().netWeight() * std::cos(x(kGamma));
    const Control u(b.throttle_max, alphaForNormalForce(m, x, b.throttle_max, phi, normal, b.alpha_max_rad), phi);
    times.push_back(t);
    controls.push_back(u);
    flown.time_s.push_back(t);
    flown.states.push_back(x);
    flown.controls.push_back(u);
    if (remaining <= 1.0) break;
    x = rk4Step(m, x, u, u, u, dt);
    if (!x.allFinite()) break;
  }
  // Resample at `nodes` equally spaced times over [0, t_end].
  const ControlSchedule law(times, controls);
  const double tf = std::max(times.back(), 1000.0);
  std::vector<double> tn(nodes);
  std::vector<Control> un(nodes);
  for (int i = 0; i < nodes; ++i) {
    tn[i] = tf * i / (nodes - 1);
    un[i] = law.at(tn[i]);
  }
  return {ControlSchedule(tn, un), flown};
}

namespace {

double secondsSince(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

/// A solve on the transcription: the plan so far, the solver's last word and the states the NLP
/// saw (they seed the segment starts of a refinement).
struct Solved {
  PlanResult res;
  SolverResult sr;
  Trajectory states;
};

/// Records a transcription's solution z as the plan's schedule, times, cost and optimality. A
/// polish (feasibility only, on a finer grid or in single shooting) keeps the first-order residual
/// of the NLP that SLSQP solved.
void record(PlanResult& res, const Scenario& scenario, const PlanOptions& opt, ShootingTranscription& nlp,
            const Eigen::VectorXd& z, bool polish_only = false) {
  res.nodes = nlp.nodes();
  res.steps = nlp.totalSteps();
  res.schedule = nlp.schedule(z);
  res.final_time_s = nlp.finalTime(z);
  res.energy = nlp.energy(z);
  res.cost = scenario.xi * res.final_time_s + scenario.eta * res.energy;
  if (polish_only) return;
  res.kkt_residual = checkOptimality(nlp, z).stationarity;
  res.first_order_optimal = res.kkt_residual <= opt.kkt_tolerance;
}

TranscriptionOptions transcriptionOptions(int nodes, int steps, int segments, double sharpness) {
  TranscriptionOptions to;
  to.nodes = nodes;
  to.min_total_steps = steps;
  to.segments = segments;
  to.aggregation_sharpness = sharpness;
  return to;
}

/// SLSQP on the multiple-shooting NLP over the grids (coarse to fine), each warm-starting the
/// next, with restarts from the polished point while the final grid's replay fails verification
/// or, with chase_optimality, while the verified point's first-order residual is above tolerance.
Solved solveOnGrids(const AirshipDynamics& model, const Scenario& scenario, const PlanOptions& opt, NlpSolver* solver,
                    bool chase_optimality) {
  const auto t0 = std::chrono::steady_clock::now();
  Solved out;
  PlanResult& res = out.res;
  res.scenario = scenario;
  std::vector<int> grid;
  for (int n : opt.continuation_nodes)
    if (n >= 2 && n < opt.nodes) grid.push_back(n);
  grid.push_back(opt.nodes);
  if (opt.warm_start) grid = {opt.nodes};  // a warm start is already close: solve on the final grid

  InitialGuess first;
  if (!opt.warm_start) first = initialGuess(model, scenario, grid.front());
  ControlSchedule guess = opt.warm_start ? *opt.warm_start : first.controls;
  Trajectory guess_states = first.flown;  // empty for a warm start: the controls are replayed
  SolverResult& sr = out.sr;
  for (std::size_t g = 0; g < grid.size(); ++g) {
    ShootingTranscription nlp(
        model, scenario, transcriptionOptions(grid[g], opt.min_total_steps, opt.segments, opt.aggregation_sharpness));
    // Warm start: the previous controls at the new node times (normalized time tau = t / t_f).
    const double tf = guess.endTime();
    std::vector<Control> u(nlp.nodes());
    for (int i = 0; i < nlp.nodes(); ++i) u[i] = guess.at(tf * i / (nlp.nodes() - 1));
    const Eigen::VectorXd z0 = nlp.encode(u, tf, guess_states.empty() ? nullptr : &guess_states);
    // Solve; while the result is still infeasible after the polish and time remains, restart
    // SLSQP from the polished point (a fresh quasi-Newton model; NLopt 2.7.1 stops on a stalled
    // cost even when infeasible).
    bool polished = false;
    int iterations = 0, evaluations = 0;
    Eigen::VectorXd z = z0;
    const bool final_stage = g + 1 == grid.size();
    std::optional<std::pair<Eigen::VectorXd, SolverResult>> best_verified;
    double best_objective = 0.0;
    for (int attempt = 0; attempt <= opt.max_restarts; ++attempt) {
      SolverOptions so = opt.solver;
      so.max_time_s = std::max(0.1, std::min(so.max_time_s, opt.max_time_s - secondsSince(t0)));
      so.on_iteration = opt.on_iteration;
      if (opt.screen_constraints) nlp.screen(z, opt.screen_margin, opt.screen_max_count);
      sr = solver->solve(nlp, z, so);
      iterations += sr.iterations;
      evaluations += sr.evaluations;
      if (sr.status == "FORCED_STOP" || sr.status == "FAILURE" || !sr.z.allFinite()) break;
      PolishResult pr;
      try {
        pr = polishFeasibility(nlp, sr.z, opt.polish_tolerance);
      } catch (const std::exception&) {
        pr.z = sr.z;
        pr.initial_violation = pr.final_violation = std::numeric_limits<double>::infinity();
      }
      if (pr.final_violation < pr.initial_violation) {
        sr.z = pr.z;
        polished = polished || pr.iterations > 0;
      }
      z = sr.z;
      if (sr.status == "MAXTIME_REACHED") break;
      if (!final_stage) {
        if (pr.final_violation <= 10.0 * opt.polish_tolerance) break;
        continue;
      }
      // On the final grid the verifier decides: a restart only when the replay fails.
      const VerificationReport v = verifyPlan(model, scenario, nlp.schedule(z), nlp.totalSteps(), opt.tolerances);
      if (v.ok()) {
        // Keep the best verified point; restart from it while it is not first-order optimal
        // (SLSQP can stop on a stalled line search that NLopt reports as FTOL_REACHED).
        NlpEvaluation ev;
        nlp.evaluate(z, false, ev);
        if (!best_verified || ev.objective < best_objective) {
          best_verified.emplace(z, sr);
          best_objective = ev.objective;
        }
        if (sr.solver_converged && (!chase_optimality || checkOptimality(nlp, z).stationarity <= opt.kkt_tolerance))
          break;
      }
    }
    if (best_verified) {  // the best verified point of all attempts
      sr = best_verified->second;
      sr.z = best_verified->first;
    }
    sr.iterations = iterations;
    sr.evaluations = evaluations;
    res.iterations += sr.iterations;
    res.evaluations += sr.evaluations;
    res.gradient_evaluations += sr.iterations;
    res.stages.push_back({nlp.nodes(), sr.status + (polished ? "+POLISHED" : ""), sr.iterations, sr.evaluations,
                          nlp.finalTime(sr.z), secondsSince(t0)});
    guess = nlp.schedule(sr.z);
    guess_states = nlp.trajectory(sr.z);
    const bool stopped = sr.status == "FORCED_STOP" || sr.status == "MAXTIME_REACHED" || sr.status == "FAILURE";
    if (g + 1 == grid.size() || stopped) {  // the final stage, or the one that stopped
      record(res, scenario, opt, nlp, sr.z);
      out.states = guess_states;
    }
    if (stopped) break;
  }
  res.status = sr.status;
  return out;
}

/// Verifies the solved plan and decides success. With refine > 1 the controls and t_f are first
/// polished onto the constraints on refine x more RK4 steps and the plan is returned on that grid.
/// Through the jet stream the 1000-step RK4 solution and the exact flow of the same controls drift
/// apart by kilometres (open-loop instability amplifies the discretization error); the finer
/// trajectory is what an accurate re-simulation of the returned controls reproduces.
void finishPlan(const AirshipDynamics& model, const Scenario& scenario, const PlanOptions& opt, int refine, Solved& s) {
  PlanResult& res = s.res;
  const SolverResult& sr = s.sr;
  const bool usable = res.nodes == opt.nodes && sr.z.allFinite() && !res.schedule.times().empty();
  if (refine > 1 && usable && sr.solver_converged) {
    const auto t_refine = std::chrono::steady_clock::now();
    // Feasibility on the exact per-step maxima of the fine grid.
    ShootingTranscription fine(model, scenario,
                               transcriptionOptions(res.nodes, refine * opt.min_total_steps, opt.segments, 0.0));
    try {
      // Segment starts from the verified replay of these controls when there is one (the states the
      // NLP saw predate a single-shooting polish), else from the NLP's own states.
      const Trajectory& seed = res.verification.ok() && !res.trajectory.empty() ? res.trajectory : s.states;
      const Eigen::VectorXd zf = fine.encode(res.schedule.controls(), res.final_time_s, &seed);
      const PolishResult pr = polishFeasibility(fine, zf, opt.polish_tolerance);
      const bool ok = pr.final_violation <= 10.0 * opt.polish_tolerance;
      if (ok) {
        record(res, scenario, opt, fine, pr.z, true);
        s.states = fine.trajectory(pr.z);
      }
      std::ostringstream st;
      st << (ok ? "REFINED" : "REFINE_FAILED") << "(violation " << pr.final_violation << ")";
      res.stages.push_back(
          {res.nodes, st.str(), pr.iterations, pr.iterations, fine.finalTime(pr.z), secondsSince(t_refine)});
    } catch (const std::exception&) {
      res.stages.push_back({res.nodes, "REFINE_FAILED", 0, 0, res.final_time_s, secondsSince(t_refine)});
    }
  }
  res.verification = verifyPlan(model, scenario, res.schedule, res.steps, opt.tolerances);
  // The returned trajectory is the single RK4 integration of the returned controls from x0. In
  // the jet stream that replay is sensitive (climbing into a growing headwind is open-loop
  // unstable), so segments that join within tolerance can still drift apart when replayed in one
  // piece. Then polish the single-shooting problem itself, starting from this solution.
  if (!res.verification.ok() && usable) {
    ShootingTranscription single(model, scenario, transcriptionOptions(res.nodes, res.steps, 1, 0.0));
    const Eigen::VectorXd zs = single.encode(res.schedule.controls(), res.final_time_s);
    try {
      const PolishResult pr = polishFeasibility(single, zs, opt.polish_tolerance);
      const ControlSchedule polished = single.schedule(pr.z);
      VerificationReport v = verifyPlan(model, scenario, polished, single.totalSteps(), opt.tolerances);
      if (v.ok()) {
        record(res, scenario, opt, single, pr.z, true);
        res.verification = std::move(v);
        res.stages.push_back(
            {res.nodes, "SINGLE_SHOOTING_POLISH", pr.iterations, pr.iterations, res.final_time_s, 0.0});
      }
    } catch (const std::exception&) {
      // The single-shooting replay diverged: keep the multiple-shooting result and its report.
    }
  }
  res.trajectory = res.verification.trajectory;
  res.success = sr.solver_converged && res.verification.ok() && res.nodes == opt.nodes;
  std::ostringstream msg;
  if (res.success)
    msg << "converged (" << sr.status << ") and " << res.verification.summary() << "; first-order residual "
        << res.kkt_residual << (res.first_order_optimal ? " (a KKT point)" : " (feasible, not proven optimal)");
  else if (!sr.solver_converged)
    msg << "not converged: " << sr.message << "; " << res.verification.summary();
  else
    msg << "solver reported " << sr.status << " but " << res.verification.summary();
  res.message = msg.str();
}

/// Adds a phase's effort and stages (labelled) to the running totals.
void tally(PlanResult& total, const PlanResult& phase, const std::string& label) {
  total.iterations += phase.iterations;
  total.evaluations += phase.evaluations;
  total.gradient_evaluations += phase.gradient_evaluations;
  for (StageReport st : phase.stages) {
    st.status = label + ":" + st.status;
    total.stages.push_back(st);
  }
}

}  // namespace

PlanResult planAscent(const AirshipDynamics& model, const Scenario& scenario, const PlanOptions& opt,
                      NlpSolver* solver) {
  const auto t0 = std::chrono::steady_clock::now();
  PlanResult total;
  SlsqpSolver default_solver;
  if (!solver) solver = &default_solver;
  try {
    if (opt.backend != SolverBackend::kSlsqp)
      throw std::invalid_argument(std::string("solver: ") + toString(opt.backend) + " is not available yet");
    if (opt.nodes < 2) throw std::invalid_argument("nodes must be at least 2 (got " + std::to_string(opt.nodes) + ")");
    // The phases, each warm-started from the best verified plan of the one before:
    //  1. exact per-interval maxima, from the generic guess (or the caller's warm start);
    //  2. their smooth KS envelope (aggregation_sharpness > 0), unless phase 1 already ended at a
    //     first-order optimal point. Measured on case 2: 5.24 h at a KKT point, where the maxima's
    //     kinks stall SLSQP at 5.58 h (docs/RESULTS.md);
    //  3. with eta > 0 (cost_continuation), phases 1-2 solve the minimum-time problem (eta = 0) and
    //     this one the requested cost: from a cold start the energy term pulls the throttle down
    //     before the trajectory can cross the jet, and SLSQP ends infeasible.
    const bool min_time_first = !opt.warm_start && scenario.eta > 0.0 && scenario.xi > 0.0 && opt.cost_continuation;
    const bool smooth = opt.aggregation_sharpness > 0.0;
    Scenario early = scenario;  // the problem of phases 1-2
    if (min_time_first) early.eta = 0.0;
    std::optional<Solved> best, last, early_best, latest;
    bool cancelled = false;  // on_iteration asked to stop: no further phase
    const auto phase = [&](const Scenario& sc, double sharpness, bool chase, const std::string& label) {
      PlanOptions o = opt;
      o.aggregation_sharpness = sharpness;
      o.max_time_s = opt.max_time_s - secondsSince(t0);
      if (early_best) o.warm_start = early_best->res.schedule;
      Solved s = solveOnGrids(model, sc, o, solver, chase);
      finishPlan(model, sc, opt, 1, s);
      tally(total, s.res, label);
      cancelled = s.sr.status == "FORCED_STOP";
      latest = s;
      if (s.res.verification.ok() && (!early_best || s.res.cost < early_best->res.cost) && &sc == &early)
        early_best = s;
      if (&sc == &scenario || !min_time_first) {
        if (s.res.success && (!best || s.res.cost < best->res.cost)) best = s;
        last = s;
      }
    };
    const std::string prefix = min_time_first ? "min_time_" : "";
    // Phase 1 need not restart SLSQP to chase first-order optimality when a smooth phase follows.
    phase(early, 0.0, !smooth, prefix + "exact");
    const bool stationary = early_best && early_best->res.first_order_optimal;
    if (smooth && early_best && !stationary && !cancelled && opt.max_time_s - secondsSince(t0) > 0.5)
      phase(early, opt.aggregation_sharpness, true, prefix + "smooth");
    if (min_time_first && early_best && !cancelled && opt.max_time_s - secondsSince(t0) > 0.5)
      phase(scenario, opt.aggregation_sharpness, true, smooth ? "smooth" : "exact");
    // The plan: the best successful one for the requested cost, refined; else the last attempt.
    Solved chosen = best ? *best : last ? *last : *latest;  // phase 1 always runs
    if (best && !cancelled && opt.refine_steps_factor > 1) {
      Solved refined = chosen;
      refined.res.stages.clear();  // its solve is already tallied: count only the refinement
      refined.res.iterations = refined.res.evaluations = refined.res.gradient_evaluations = 0;
      finishPlan(model, scenario, opt, opt.refine_steps_factor, refined);
      tally(total, refined.res, "refine");
      if (refined.res.success) chosen = std::move(refined);
    }
    PlanResult res = std::move(chosen.res);
    res.scenario = scenario;
    res.iterations = total.iterations;
    res.evaluations = total.evaluations;
    res.gradient_evaluations = total.gradient_evaluations;
    res.stages = std::move(total.stages);
    res.solve_time_s = secondsSince(t0);
    return res;
  } catch (const std::exception& e) {
    total.scenario = scenario;
    total.success = false;
    total.status = "INVALID_REQUEST";
    total.message = e.what();
  }
  total.solve_time_s = secondsSince(t0);
  return total;
}

}  // namespace ascent_planner
