#include "ascent_planner/planner/ascent_planner.h"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "ascent_planner/nlp/feasibility_polish.h"
#include "ascent_planner/nlp/optimality_check.h"
#include "ascent_planner/planner/initial_guess.h"
#include "ascent_planner/problem/cost.h"
#include "ascent_planner/transcription/multiple_shooting.h"

namespace ascent_planner {

namespace {

double secondsSince(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

/// Scaled feasibility the polish aims for: 1e-9 is 1 micrometre of terminal position, 1e-10 rad of
/// gamma in a defect, far inside the verifier's 0.1 m / 0.1 deg / 1e-6.
constexpr double kPolishTolerance = 1e-9;
/// A first-order residual below this counts as a KKT point.
constexpr double kKktTolerance = 1e-3;

}  // namespace

const char* toString(PlanStatus s) {
  switch (s) {
    case PlanStatus::kSuccess:
      return "SUCCESS";
    case PlanStatus::kInvalidRequest:
      return "INVALID_REQUEST";
    case PlanStatus::kNotConverged:
      return "NOT_CONVERGED";
    case PlanStatus::kVerificationFailed:
      return "VERIFICATION_FAILED";
    case PlanStatus::kTimeout:
      return "TIMEOUT";
    case PlanStatus::kCancelled:
      return "CANCELLED";
  }
  return "UNKNOWN";
}

void validate(const PlanOptions& o) {
  auto fail = [](const std::string& what) { throw std::invalid_argument(what); };
  if (o.nodes < 3 || o.nodes > 401) fail("nodes must be in [3, 401] (got " + std::to_string(o.nodes) + ")");
  if (o.min_total_steps < o.nodes - 1 || o.min_total_steps > 100000)
    fail("steps must be in [nodes - 1, 100000] (got " + std::to_string(o.min_total_steps) + ")");
  if (o.refine_steps_factor < 1 || o.refine_steps_factor > 64)
    fail("refine must be in [1, 64] (got " + std::to_string(o.refine_steps_factor) + ")");
  if (!std::isfinite(o.max_time_s) || !(o.max_time_s > 0.0) || o.max_time_s > 3600.0)
    fail("max_solve_time must be in (0, 3600] s");
}

PlanResult planAscent(const AirshipDynamics& model, const Scenario& scenario, const PlanOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  PlanResult res;
  res.scenario = scenario;
  res.backend = opt.backend;
  try {
    validate(opt);
  } catch (const std::exception& e) {
    res.status = PlanStatus::kInvalidRequest;
    res.solver_status = SolverStatus::kInvalidProblem;
    res.message = e.what();
    return res;
  }
  WarmStart start;
  if (opt.warm_start) {
    start = *opt.warm_start;
  } else {
    const InitialGuess g = guidanceGuess(model, scenario);
    start = {g.controls, g.flown};
  }
  const int spi = (opt.min_total_steps + opt.nodes - 2) / (opt.nodes - 1);
  TranscriptionOptions to;
  to.nodes = opt.nodes;
  to.steps_per_interval = spi;
  to.path_rows = opt.backend == SolverBackend::kIpopt ? PathRows::kEveryStep : PathRows::kIntervalEnvelope;
  if (const char* e = std::getenv("ASCENT_SEGMENT_STEPS")) to.steps_per_segment = std::atoi(e);
  MultipleShooting nlp(model, scenario, to);
  const Eigen::VectorXd z0 = nlp.encode(start.controls, start.controls.endTime(), &start.states);
  std::unique_ptr<NlpSolver> solver = makeSolver(opt.backend);
  SolverOptions so;
  so.max_time_s = opt.max_time_s;
  so.exact_hessian = opt.exact_hessian;
  so.on_iteration = opt.on_iteration;
  so.stage = "solve";
  so.warm_start = opt.warm_start.has_value() && std::getenv("ASCENT_WARM") != nullptr;
  const SolverResult sr = solver->solve(nlp, z0, so);
  res.stages.push_back({"solve", toString(sr.status), sr.detail, nlp.nodes(), nlp.totalSteps(), sr.iterations,
                        nlp.finalTime(sr.z), sr.max_violation, sr.solve_time_s});
  res.iterations = sr.iterations;
  res.evaluations = sr.evaluations;
  res.solver_status = sr.status;
  Eigen::VectorXd z = sr.z;
  const PolishResult pr = polishFeasibility(nlp, z, kPolishTolerance);
  if (pr.final_violation < pr.initial_violation) z = pr.z;
  res.schedule = nlp.schedule(z);
  res.final_time_s = nlp.finalTime(z);
  res.energy = controlEnergy(res.schedule);
  res.cost = cost(scenario, res.final_time_s, res.energy);
  res.nodes = nlp.nodes();
  res.steps = nlp.totalSteps();
  res.kkt_residual = checkOptimality(nlp, z, &sr).stationarity;
  res.first_order_optimal = res.kkt_residual <= kKktTolerance;
  res.verification = verifyPlan(model, scenario, res.schedule, res.steps, opt.tolerances);
  res.trajectory = res.verification.trajectory;
  res.success = sr.converged() && res.verification.ok();
  res.status = res.success ? PlanStatus::kSuccess
                           : sr.converged() ? PlanStatus::kVerificationFailed : PlanStatus::kNotConverged;
  std::ostringstream msg;
  msg << toString(sr.status) << " (" << sr.detail << "); " << res.verification.summary();
  res.message = msg.str();
  res.solve_time_s = secondsSince(t0);
  return res;
}

std::optional<WarmStart> shiftedWarmStart(const PlanResult& previous, const State& from) {
  const Trajectory& tr = previous.trajectory;
  if (tr.size() < 2 || previous.schedule.times().size() < 2) return std::nullopt;
  // The step nearest to `from` in position and altitude.
  std::size_t best = 0;
  double best_d = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < tr.size(); ++k) {
    const State& x = tr.states[k];
    const double d = std::hypot(x(kNorth) - from(kNorth), x(kEast) - from(kEast)) + 10.0 * std::abs(x(kAltitude) - from(kAltitude));
    if (d < best_d) best_d = d, best = k;
  }
  if (best + 1 >= tr.size()) best = tr.size() - 2;
  const double ts = tr.time_s[best];
  WarmStart w;
  std::vector<double> t;
  std::vector<Control> u;
  t.push_back(0.0);
  u.push_back(previous.schedule.at(ts));
  for (std::size_t k = 0; k < previous.schedule.times().size(); ++k)
    if (previous.schedule.times()[k] > ts + 1e-9) {
      t.push_back(previous.schedule.times()[k] - ts);
      u.push_back(previous.schedule.controls()[k]);
    }
  if (t.size() < 2) return std::nullopt;
  w.controls = ControlSchedule(t, u);
  for (std::size_t k = best; k < tr.size(); ++k) {
    w.states.time_s.push_back(tr.time_s[k] - ts);
    w.states.states.push_back(k == best ? from : tr.states[k]);
    w.states.controls.push_back(tr.controls[k]);
  }
  return w;
}

}  // namespace ascent_planner
