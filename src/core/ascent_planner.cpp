#include "ascent_planner/solver/ascent_planner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "ascent_planner/solver/feasibility_polish.h"
#include "ascent_planner/solver/optimality_check.h"
#include "ascent_planner/solver/slsqp_solver.h"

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

PlanResult planAscent(const AirshipDynamics& model, const Scenario& scenario, const PlanOptions& opt,
                      NlpSolver* solver) {
  const auto t0 = std::chrono::steady_clock::now();
  PlanResult res;
  res.scenario = scenario;
  SlsqpSolver default_solver;
  if (!solver) solver = &default_solver;
  // Records a transcription's solution z as the plan's schedule, times, cost and optimality. A
  // polish (feasibility only, on a finer grid or in single shooting) keeps the first-order
  // residual of the NLP that SLSQP solved.
  auto record = [&](ShootingTranscription& nlp, const Eigen::VectorXd& z, bool polish_only = false) {
    res.nodes = nlp.nodes();
    res.steps = nlp.totalSteps();
    res.schedule = nlp.schedule(z);
    res.final_time_s = nlp.finalTime(z);
    res.energy = nlp.energy(z);
    res.cost = scenario.xi * res.final_time_s + scenario.eta * res.energy;
    if (polish_only) return;
    res.kkt_residual = checkOptimality(nlp, z).stationarity;
    res.first_order_optimal = res.kkt_residual <= opt.kkt_tolerance;
  };
  try {
    if (opt.nodes < 2) throw std::invalid_argument("nodes must be at least 2 (got " + std::to_string(opt.nodes) + ")");
    std::vector<int> grid;
    for (int n : opt.continuation_nodes)
      if (n >= 2 && n < opt.nodes) grid.push_back(n);
    grid.push_back(opt.nodes);
    if (opt.warm_start) grid = {opt.nodes};  // a warm start is already close: solve on the final grid

    InitialGuess first;
    std::optional<ControlSchedule> warm = opt.warm_start;
    if (!warm && scenario.eta > 0.0 && scenario.xi > 0.0 && opt.cost_continuation) {
      // Continuation in the cost weight: the minimum-time plan (eta = 0), then eta raised by
      // factors of at most 3 toward the requested value, each solve warm-started by the last
      // verified one; a rung that fails is retried at the geometric midpoint. Through the jet
      // stream the dynamics are open-loop unstable, and a large change of the cost sends SLSQP's
      // first quasi-Newton steps far outside their linear range.
      PlanOptions o = opt;
      o.cost_continuation = false;
      double done = 0.0, next = std::min(scenario.eta, 0.05);
      bool have_done = false;
      for (int rung = 0; rung < opt.max_continuation_rungs; ++rung) {
        const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        if (elapsed > opt.max_time_s) break;
        const double eta_k = have_done ? next : 0.0;
        Scenario step = scenario;
        step.eta = eta_k;
        o.warm_start = warm;
        o.max_time_s = opt.max_time_s - elapsed;
        // Only the plan that is returned is refined (the rungs hand on their controls only).
        o.refine_steps_factor = have_done && eta_k >= scenario.eta ? opt.refine_steps_factor : 1;
        PlanResult pre = planAscent(model, step, o, solver);
        res.iterations += pre.iterations;
        res.evaluations += pre.evaluations;
        res.gradient_evaluations += pre.gradient_evaluations;
        for (StageReport st : pre.stages) {
          st.status = "eta=" + std::to_string(eta_k) + ":" + st.status;
          res.stages.push_back(st);
        }
        if (pre.success) {
          warm = pre.schedule;
          grid = {opt.nodes};
          if (!have_done) {
            have_done = true;
            continue;
          }
          done = eta_k;
          if (eta_k >= scenario.eta) {  // reached the requested cost: this is the plan
            pre.scenario = scenario;
            pre.iterations = res.iterations;
            pre.evaluations = res.evaluations;
            pre.gradient_evaluations = res.gradient_evaluations;
            pre.stages = res.stages;
            pre.solve_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            return pre;
          }
          next = std::min(scenario.eta, 3.0 * std::max(eta_k, 1e-9));
        } else {
          if (!have_done) break;  // no minimum-time plan: start the full cost from the generic guess
          next = done > 0.0 ? std::sqrt(done * eta_k) : eta_k / 3.0;
        }
      }
    }
    if (!warm) first = initialGuess(model, scenario, grid.front());
    ControlSchedule guess = warm ? *warm : first.controls;
    Trajectory guess_states = first.flown;  // empty for a warm start: the controls are replayed
    SolverResult sr;
    for (std::size_t g = 0; g < grid.size(); ++g) {
      TranscriptionOptions to;
      to.nodes = grid[g];
      to.min_total_steps = opt.min_total_steps;
      to.segments = opt.segments;
      ShootingTranscription nlp(model, scenario, to);
      // Warm start: the previous controls at the new node times (normalized time tau = t / t_f).
      const double tf = guess.endTime();
      std::vector<Control> u(to.nodes);
      for (int i = 0; i < to.nodes; ++i) u[i] = guess.at(tf * i / (to.nodes - 1));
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
        const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        so.max_time_s = std::max(0.1, std::min(so.max_time_s, opt.max_time_s - elapsed));
        so.on_iteration = opt.on_iteration;
        if (opt.screen_constraints) nlp.screen(z, opt.screen_margin, opt.screen_max_count);
        sr = solver->solve(nlp, z, so);
        iterations += sr.iterations;
        evaluations += sr.evaluations;
        if (sr.status == "FORCED_STOP" || sr.status == "FAILURE" || !sr.z.allFinite()) break;
        const PolishResult pr = polishFeasibility(nlp, sr.z, opt.polish_tolerance);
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
          const double kkt = checkOptimality(nlp, z).stationarity;
          if (sr.solver_converged && kkt <= opt.kkt_tolerance) break;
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
      res.stages.push_back({to.nodes, sr.status + (polished ? "+POLISHED" : ""), sr.iterations, sr.evaluations,
                            nlp.finalTime(sr.z), sr.solve_time_s});
      guess = nlp.schedule(sr.z);
      guess_states = nlp.trajectory(sr.z);
      const bool stopped = sr.status == "FORCED_STOP" || sr.status == "MAXTIME_REACHED" || sr.status == "FAILURE";
      if (g + 1 == grid.size() || stopped) record(nlp, sr.z);  // the final stage, or the one that stopped
      if (stopped) break;
    }
    res.status = sr.status;
    // Refinement: the same controls and t_f on a grid of refine_steps_factor times more RK4 steps,
    // polished back onto the constraints there. Through the jet stream the 1000-step RK4 solution
    // and the exact flow of the same controls drift apart by hundreds of metres (open-loop
    // instability amplifies the discretization error); the finer trajectory is what any accurate
    // re-simulation of the returned controls reproduces.
    if (opt.refine_steps_factor > 1 && res.nodes == opt.nodes && sr.z.allFinite() && sr.solver_converged) {
      TranscriptionOptions to;
      to.nodes = res.nodes;
      to.min_total_steps = opt.refine_steps_factor * opt.min_total_steps;
      to.segments = opt.segments;
      ShootingTranscription fine(model, scenario, to);
      const auto t_refine = std::chrono::steady_clock::now();
      const auto since = [](std::chrono::steady_clock::time_point t) {
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
      };
      try {
        const Eigen::VectorXd zf = fine.encode(res.schedule.controls(), res.final_time_s, &guess_states);
        const PolishResult pr = polishFeasibility(fine, zf, opt.polish_tolerance);
        const bool ok = pr.final_violation <= 10.0 * opt.polish_tolerance;
        if (ok) record(fine, pr.z, true);
        res.stages.push_back({res.nodes, ok ? "REFINED" : "REFINE_FAILED", pr.iterations, pr.iterations,
                              fine.finalTime(pr.z), since(t_refine)});
      } catch (const std::exception&) {
        res.stages.push_back({res.nodes, "REFINE_FAILED", 0, 0, res.final_time_s, since(t_refine)});
      }
    }
    res.verification = verifyPlan(model, scenario, res.schedule, res.steps, opt.tolerances);
    // The returned trajectory is the single RK4 integration of the returned controls from x0. In
    // the jet stream that replay is sensitive (climbing into a growing headwind is open-loop
    // unstable), so segments that join within tolerance can still drift apart when replayed in one
    // piece. Then polish the single-shooting problem itself, starting from this solution.
    if (!res.verification.ok() && res.nodes == opt.nodes && sr.z.allFinite()) {
      TranscriptionOptions to;
      to.nodes = res.nodes;
      to.min_total_steps = res.steps;
      to.segments = 1;
      ShootingTranscription single(model, scenario, to);
      const Eigen::VectorXd zs = single.encode(res.schedule.controls(), res.final_time_s);
      try {
        const PolishResult pr = polishFeasibility(single, zs, opt.polish_tolerance);
        const ControlSchedule polished = single.schedule(pr.z);
        VerificationReport v = verifyPlan(model, scenario, polished, single.totalSteps(), opt.tolerances);
        if (v.ok()) {
          record(single, pr.z, true);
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
  } catch (const std::exception& e) {
    res.success = false;
    res.status = "INVALID_REQUEST";
    res.message = e.what();
  }
  res.solve_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

}  // namespace ascent_planner
