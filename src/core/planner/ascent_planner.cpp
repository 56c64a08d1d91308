#include "ascent_planner/planner/ascent_planner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <functional>
#include <iomanip>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "ascent_planner/common/thread_cpu_clock.h"
#include "ascent_planner/dynamics/simulation.h"
#include "ascent_planner/environment/scaled_wind.h"
#include "ascent_planner/math/angles.h"
#include "ascent_planner/nlp/feasibility_polish.h"
#include "ascent_planner/nlp/optimality_check.h"
#include "ascent_planner/planner/initial_guess.h"
#include "ascent_planner/problem/cost.h"
#include "ascent_planner/problem/path_constraints.h"
#include "ascent_planner/transcription/multiple_shooting.h"

namespace ascent_planner {

namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

/// Scaled feasibility the refinement polishes to: 1e-9 is a micrometre of terminal position and
/// 1e-10 rad of gamma in a defect, far inside the verifier's 0.1 m / 0.1 deg / 1e-6.
constexpr double kPolishTolerance = 1e-9;
/// Iterations of one Ipopt stage at most: feasible requests of the sweep converge in well under
/// (docs/BENCHMARKS.md); an infeasible one (an airspace the jet stream must leave) ends here, in a
/// few seconds, with the constraints that could not be met named.
constexpr int kMaxStageIterations = 400;
/// Iterations of a warm-started solve (a mid-flight replan from the previous plan) at most: one
/// that converges does so in a few dozen (docs/BENCHMARKS.md); one that does not (a wind that
/// changed) is cut short, as by StageTimeLimits::warm_s, and the plan made again from the guess.
constexpr int kMaxWarmIterations = 150;
/// MUMPS' pivot tolerance of a replan's solves and of the wind continuation's steps, started from
/// an earlier solve's point and multipliers: at Ipopt's 1e-6 a replan's factorizations delayed
/// pivots and grew their workspace, each taking 2-3x as long as one of a cold start's finer grid
/// (docs/BENCHMARKS.md "Replanning"). Not on a cold plan's requested grid after its coarse solve:
/// there it saves little, and two plans of one request in one process then differ in t_f by
/// 1e-8 relative (MUMPS' pivoting order), where Ipopt's default keeps them identical.
constexpr double kWarmPivotTolerance = 1e-10;
/// Scaled constraint violation (the transcription scales positions by 10 km, V by 10 m/s, gamma by
/// 0.1 rad: 1 is kilometres off) above which a
/// failed coarse solve counts as infeasible rather than numerically stuck near a solution.
constexpr double kInfeasibleViolation = 1.0;
/// Scaled violation (0.1: a kilometre, 1 m/s, 0.01 rad) below which an unconverged coarse point
/// is a better start for the requested grid than the guess.
constexpr double kNearFeasibleViolation = 0.1;
/// Scaled defect (TranscriptionOptions::convexify_above_defect: 0.1 m/s, 1 mrad of gamma, 10 mrad
/// of heading, 100 m) above which the retry of a cold coarse solve in a wind has its Hessian
/// convexified (StageLimits::convexified_retry).
constexpr double kConvexifyAboveDefect = 1e-2;
/// A returned plan's controls integrated kReplayFactor times finer end within kReplayMissM of the
/// station (the re-check of every plan the product returns).
constexpr int kReplayFactor = 4;
constexpr double kReplayMissM = 50.0;
/// A converged step of a wind continuation whose controls, replayed from the request's initial
/// state on the step's own grid and in its own wind, end more than this (m) from the station is on
/// a branch whose plan the verifier does not reproduce: the jet's wind-shear instability amplifies
/// the step's defects (Ipopt's tolerance, ~1e-5 scaled) into kilometres to hundreds of kilometres.
/// The continuation stops there (Continuation::irreproducible_miss_m). Measured on 31 jet-stream
/// stations: on the 12 continuations whose plans verified every step ended within 4 m of the
/// station, on the 19 whose plans the verifier refused the farthest step 10 km or more away, most
/// of them tens to hundreds; in the ten seeds' sweeps it also stopped 2 of 148 continuations whose
/// plans had verified (docs/BENCHMARKS.md "Branches the replay does not reproduce"). That bound is
/// for the step in the whole wind (lambda = 1), whose point starts the requested grid, whose solve
/// and polish can still bring it onto a plan the verifier passes (a step 10 m off, one 2.2 km off).
constexpr double kIrreproducibleStepMissM = 1000.0;
/// The same bound for a step in part of the wind (lambda < 1), whose point only starts the next
/// step on the same branch: the miss the verifier accepts of a plan. Measured on 133 jet-stream
/// stations: every such step that ended farther (8, 81-983 m) was followed by an irreproducible
/// one, and such steps of the routes that went on to plan ended within 2.4 m (docs/BENCHMARKS.md
/// "An irreproducible branch in part of the wind").
constexpr double kIrreproduciblePartialStepMissM = kReplayMissM;
/// The stage status of such a step (its solve converged).
constexpr const char* kIrreproducibleStatus = "IRREPRODUCIBLE";
/// A first-order residual (optimality_check.h) below this counts as a KKT point.
constexpr double kKktTolerance = 1e-3;
/// Steps per control interval of the coarse first solve: a fifth of the requested ones, but at
/// least five, and at most kCoarseMaxStepS long on the start's t_f.
constexpr int kCoarseDivisor = 5, kCoarseMinSteps = 5;
constexpr double kCoarseMaxStepS = 90.0;
/// Successive restoration iterations of the coarse solve from the guess at most: a guess that
/// needs more is one the wind continuation starts better from (a restoration iteration on the
/// coarse grid's path rows costs ten normal ones).
constexpr int kCoarseRestoration = 25;

/// A start of controls and the states flown under them, without multipliers, on the options' grid.
WarmStart startFrom(ControlSchedule controls, Trajectory states) {
  WarmStart w;
  w.controls = std::move(controls);
  w.states = std::move(states);
  return w;
}

/// How far (m: the larger of the horizontal and the vertical distance) the controls `u` end from
/// `scenario`'s station when integrated from its initial state in `steps` RK4 steps through
/// `model`; infinite when the integration diverges to a non-finite state.
double replayMiss(const AirshipDynamics& model, const Scenario& scenario, const ControlSchedule& u, int steps) {
  const Trajectory t = simulate(model, scenario.boundary.initial, u, steps);
  const State& xf = t.states.back();
  if (!xf.allFinite()) return std::numeric_limits<double>::infinity();
  const BoundaryConditions& bc = scenario.boundary;
  return std::max(std::hypot(xf(kNorth) - bc.target_north_m, xf(kEast) - bc.target_east_m),
                  std::abs(xf(kAltitude) - bc.target_altitude_m));
}

/// A warm start's states put on the branch of the heading nearest `heading` (rad) at its start: a
/// request's initial heading is wrapped into [0, 2 pi) (validateScenario) while a plan's heading
/// winds on continuously, and shiftedWarmStart follows the branch of the state it was given (a
/// caller's, e.g. the plan's own), so a replan from a plan that has turned past north would
/// otherwise start its first shooting segment a full turn away from the plan's nodes.
void alignHeading(WarmStart& w, double heading) {
  if (w.states.states.empty()) return;
  const double shift = branchShift(heading, w.states.states.front()(kHeading));
  if (shift == 0.0) return;
  for (State& x : w.states.states) x(kHeading) += shift;
}

/// What one phase returns: its outcome, the point it reached and the transcription it solved.
struct PhaseResult {
  SolverResult solver;
  std::unique_ptr<MultipleShooting> nlp;
};

/// The time limits of the stages (PlanOptions::stage_time_limits) were
/// measured on grids of up to 1000 RK4 steps (config/planner.yaml's) and 201 control nodes; an
/// iteration costs at least in proportion to the steps and to the nodes, and so do the limits of
/// a finer grid (PlanContext::limitScale).
constexpr double kLimitGridSteps = 1000.0, kLimitGridNodes = 201.0;

/// The phases share the request, the deadline and the progress callback.
struct PlanContext {
  const AirshipDynamics& model;      ///< the model plans are verified on
  const AirshipDynamics& optimizer;  ///< its smooth extension, which the NLP differentiates
  const Scenario& scenario;
  const PlanOptions& options;
  Clock::time_point start;
  PlanResult& result;
  /// A cold start after a replan's warm start failed (planAscent): mid-flight it takes the short
  /// way, with no wind continuation (continuationApplies).
  bool after_warm_start = false;
  /// The plan only starts another one (fromIntoWindArrival's plan arriving into the wind, whose
  /// arrival heading the heading continuation then turns): its wind continuation does not stop on a
  /// branch the replay does not reproduce (kIrreproducibleStepMissM), since the turn may lead off
  /// that branch (measured, docs/BENCHMARKS.md "Branches the replay does not reproduce").
  bool only_a_start = false;
  double remaining() const { return options.max_time_s - secondsSince(start); }
  /// Whether a solve that ended with `status` was stopped by the plan's deadline (its time limit
  /// with less than 0.1 s of the plan left) rather than by its stage's own limit.
  bool stoppedByDeadline(SolverStatus status) const { return status == SolverStatus::kTimeLimit && remaining() <= 0.1; }
  /// The factor of the stages' time limits: 1 up to kLimitGridSteps and kLimitGridNodes, then the
  /// larger of the steps' and the nodes' ratios.
  double limitScale() const {
    return std::max({1.0, options.min_total_steps / kLimitGridSteps, options.nodes / kLimitGridNodes});
  }
};

/// Intermediate path rows of an optimization grid per control interval and path constraint, at
/// most: the default grid's (1000 RK4 steps on 41 nodes). Ipopt converges on that grid; with a row
/// at every step of a finer one (case 2 on 2000 steps, 50 per interval) it converged to a slower
/// ascent (5.209 h against 5.173 h), on 3000 and 4000 steps to none (a 7-11 h flight), even from
/// the 1000-step solution and with a shooting node at every step; with rows at every 4th step of
/// 4000 it converged to the 1000-step grid's ascent (docs/BENCHMARKS.md "Finer optimization
/// grids"). The plan is returned on a grid with every row (polishOnGrid) and verified at every
/// step either way, as the default grid's plan is on its 8x finer one.
constexpr int kMaxRowStepsPerInterval = 25;

/// RK4 steps between two intermediate path rows of an optimization grid of `spi` steps per
/// control interval: the fewest that keep kMaxRowStepsPerInterval, or, when that one does not
/// divide `spi` (a coarse grid; the requested one is made to fit, stepsPerInterval), the largest
/// divisor below it.
int pathRowStride(int spi) {
  int k = (spi + kMaxRowStepsPerInterval - 1) / kMaxRowStepsPerInterval;
  while (spi % k != 0) --k;
  return k;
}

/// RK4 steps per control interval of the requested grid: at least min_total_steps in all, and a
/// multiple of the path rows' stride (pathRowStride) that this many steps need.
int stepsPerInterval(const PlanOptions& o) {
  const int spi = (o.min_total_steps + o.nodes - 2) / (o.nodes - 1);
  const int k = (spi + kMaxRowStepsPerInterval - 1) / kMaxRowStepsPerInterval;
  return k * ((spi + k - 1) / k);
}

/// RK4 steps between two intermediate path rows of a coarse grid (one of fewer steps per control
/// interval than the requested grid's: the coarse solve, a continuation's steps) of `spi` steps
/// per interval: kCoarseRowStride where it divides `spi`, else 1 (the stride divides a segment's
/// steps). A coarse grid's plan only starts the requested grid, which has a row at every step
/// (kMaxRowStepsPerInterval), and most of a coarse iteration is MUMPS factorizing, on one core,
/// a KKT system of a row per step and path constraint (docs/BENCHMARKS.md "Sparser rows on the
/// coarse grids": 2 against 1 and 3, measured).
constexpr int kCoarseRowStride = 2;
int coarseRowStride(int spi) { return spi % kCoarseRowStride == 0 ? kCoarseRowStride : 1; }

/// An optimization grid of `steps_per_interval` RK4 steps per control interval.
TranscriptionOptions transcriptionOptions(const PlanOptions& o, int steps_per_interval) {
  TranscriptionOptions to;
  to.nodes = o.nodes;
  to.steps_per_interval = steps_per_interval;
  to.path_rows = o.backend == SolverBackend::kIpopt ? PathRows::kEveryStep : PathRows::kIntervalEnvelope;
  if (to.path_rows == PathRows::kEveryStep)
    to.path_row_stride = steps_per_interval < stepsPerInterval(o)
                             ? std::max(pathRowStride(steps_per_interval), coarseRowStride(steps_per_interval))
                             : pathRowStride(steps_per_interval);
  return to;
}

void report(PlanContext& c, const std::string& name, const MultipleShooting& nlp, const SolverResult& sr) {
  c.result.stages.push_back({name, toString(sr.status), sr.detail, nlp.nodes(), nlp.totalSteps(), nlp.numConstraints(),
                             sr.iterations, nlp.finalTime(sr.z), sr.max_violation, sr.solve_time_s});
  c.result.iterations += sr.iterations;
  c.result.evaluations += sr.evaluations;
}

/// RK4 steps per control interval of the coarse first solve on a start of final time `t_f`, for
/// the requested `spi`: a fifth of them, at least kCoarseMinSteps, and steps no longer than
/// kCoarseMaxStepS (longer ones integrate the jet's wind-shear instability, growth time
/// 250-400 s, docs/MODEL.md, too poorly to solve). Not coarser than `spi` itself: no coarse solve.
int coarseStepsPerInterval(const PlanOptions& o, double t_f, int spi) {
  const double interval_s = t_f / (o.nodes - 1);
  return std::max({kCoarseMinSteps, spi / kCoarseDivisor, static_cast<int>(std::ceil(interval_s / kCoarseMaxStepS))});
}

/// Control nodes of the coarse first solve: the requested ones, unless the requested grid has no
/// fewer steps per interval to give (kCoarseMinSteps already, e.g. 201 nodes on 1000 steps): then
/// a kCoarseDivisor-th of its intervals, so that the coarse grid has about a kCoarseDivisor-th of
/// the steps either way, but not fewer than kCoarseMinNodes (docs/RESULTS.md "Discretization":
/// on fewer nodes case 2 converges to a slower ascent or not at all, no start for a finer grid).
/// The requested grid then starts from the coarse plan's controls and its multipliers read by
/// time (TimedMultipliers).
constexpr int kCoarseMinNodes = 41;
int coarseNodes(const PlanOptions& o, double t_f, int spi) {
  if (coarseStepsPerInterval(o, t_f, spi) < spi) return o.nodes;
  const int fewer = (o.nodes - 2) / kCoarseDivisor + 2;  // 1 + ceil((nodes - 1) / kCoarseDivisor)
  return fewer >= kCoarseMinNodes ? fewer : o.nodes;
}

/// Scaled constraint tolerance (Ipopt's `constr_viol_tol`) of every Ipopt stage: 1e-5 is 0.1 m of
/// position and 1e-6 rad of gamma. No Ipopt point is returned as it is: a stage's point starts
/// another one, or it is the requested grid's, which is polished onto the constraints to
/// kPolishTolerance and verified on the plan's own grid (polishOnGrid).
constexpr double kIpoptConstraintTolerance = 1e-5;
/// Scaled optimality tolerance (Ipopt's `tol`) of a stage whose point only starts another one (the
/// coarse solve, a wind continuation step): Ipopt's last iterations move such a point less than
/// the next grid does (its defects start at ~1e-2): measured, cases 1-4 take 5-14 fewer
/// iterations in all with the same t_f (docs/BENCHMARKS.md "Tolerances of a start").
constexpr double kStartOptimalityTolerance = 1e-4;
/// Scaled optimality tolerance of the requested grid's solve, whose point is the plan: the cost
/// within ~1e-4 relative of Ipopt's default 1e-8 in a third to a half fewer iterations (cases 1-4
/// and the replans; 1e-4 lost 3e-4 of the cost of a calm-air station with the energy weighed,
/// docs/BENCHMARKS.md "Tolerances of a plan"). Its first-order residual is checked either way
/// (kKktTolerance).
constexpr double kPlanOptimalityTolerance = 1e-5;

/// What one stage may spend at most (besides the plan's own deadline).
struct StageLimits {
  int iterations = kMaxStageIterations;
  int restoration_iterations = -1;  ///< successive; -1: the backend's own
  /// CPU seconds of the planning thread (SolverOptions::max_cpu_time_s), StageTimeLimits'.
  double seconds = std::numeric_limits<double>::infinity();
  bool warm_pivot_tolerance = false;  ///< kWarmPivotTolerance when the stage is warm-started
  /// The stage's point only starts another stage: kStartOptimalityTolerance, not
  /// kPlanOptimalityTolerance.
  bool start_only = false;
  /// A solve from a start with the exact Hessian that ends as no good start (goodStart) is tried
  /// once more, from the same start, with the limited-memory Hessian, whose positive-definite
  /// approximation steps more safely far from feasible (stage `<name>_limited_memory`); if that
  /// ends no good start either and the first solve was cold, once more with the exact Hessian and
  /// the barrier lowered monotonically from Ipopt's 0.1 (SolverOptions::monotone_barrier, stage
  /// `<name>_monotone`). Each with limits of its own; a retry's result is the stage's when it is a
  /// good start (or was stopped).
  bool limited_memory_retry = false;
  /// Instead of those retries (with it, limited_memory_retry is not read): such a solve is tried
  /// once more from the same start with its Hessian convexified while the iterate is far from
  /// feasible (TranscriptionOptions::convexify_above_defect = kConvexifyAboveDefect) and exact
  /// near feasible (stage `<name>_convexified`), in at most kMaxConvexifiedRetryIterations, its
  /// result the stage's when it is a good start (or was stopped). Far from feasible the exact
  /// Hessian's negative curvature mostly ends a cold coarse solve in a numerical failure within a
  /// few dozen iterations; convexified there, the same solve mostly converges, and with the exact
  /// curvature near feasible in fewer iterations than convexified throughout (measured:
  /// docs/BENCHMARKS.md "The coarse solve convexified far from feasible").
  bool convexified_retry = false;
  /// The start is the solution of a neighbouring problem (a continuation step from the last
  /// lambda's): SolverOptions::warm_from_neighbour.
  bool neighbouring_start = false;
  /// A shooting node at every RK4 step (TranscriptionOptions::steps_per_segment = 1), not one per
  /// control interval: every state of the grid is a variable and the dynamics are rows between
  /// neighbouring steps, the direct-transcription limit of multiple shooting. From a guess that
  /// drifts with the jet it mostly converges where a segment per interval does not (our reading:
  /// the jet's wind-shear instability, growth time 250-400 s, grows over a 5-10 minute segment,
  /// not over one step); its iterations cost more (docs/BENCHMARKS.md "A shooting node at every
  /// step"). The requested grid keeps a segment per interval and reads such a stage's multipliers
  /// by time.
  bool node_every_step = false;
  /// TranscriptionOptions::segment_rows of the stage's grid (empty: every path row).
  std::vector<char> segment_rows{};
  /// Iterations and CPU seconds an earlier attempt of the same stage spent: taken off its limits.
  int spent_iterations = 0;
  double spent_s = 0.0;
};

/// The iterations and seconds a stage may spend in all, before what an earlier attempt spent and
/// the plan's own deadline: its limits, a finer grid's scale (PlanContext::limitScale) and, for
/// every stage of a warm-started plan (a replan), kMaxWarmIterations and StageTimeLimits::warm_s.
/// A replan's stage that needs more is not near the new solution (e.g. the wind changed much):
/// better to fail over to the guess early (planAscent).
struct StageBudget {
  int iterations;
  double seconds;
};
StageBudget stageBudget(const PlanContext& c, const StageLimits& limits) {
  const bool warm = c.options.warm_start.has_value();
  return {warm ? std::min(kMaxWarmIterations, limits.iterations) : limits.iterations,
          (warm ? std::min(limits.seconds, c.options.stage_time_limits.warm_s) : limits.seconds) * c.limitScale()};
}

/// Whether a coarse phase ended where the requested grid can start from: converged, or stopped
/// (an iteration limit, a stalled line search) near a feasible point.
bool goodStart(const PhaseResult& p) {
  return p.solver.converged() || p.solver.max_violation <= kNearFeasibleViolation;
}

/// Solves the NLP on a grid of `steps_per_interval` RK4 steps from a warm start (controls and
/// states), optionally with the multipliers of an earlier phase on another grid, within `limits`.

PhaseResult solvePhase(PlanContext& c, NlpSolver& solver, const std::string& name, int steps_per_interval,
                       const WarmStart& start, const PhaseResult* earlier, const StageLimits& limits = {}) {
  PhaseResult out;
  TranscriptionOptions to = transcriptionOptions(c.options, steps_per_interval);
  to.segment_rows = limits.segment_rows;
  if (limits.node_every_step) {
    to.steps_per_segment = 1;
    to.path_row_stride = 1;  // no intermediate rows: the path constraints are all node rows and bounds
  }
  out.nlp = std::make_unique<MultipleShooting>(c.optimizer, c.scenario, to);
  Eigen::VectorXd z0 = out.nlp->encode(start.controls, start.controls.endTime(), &start.states);
  if (earlier) {  // start the finer grid on its own defects
    try {
      const PolishResult pr = polishFeasibility(*out.nlp, z0, kPolishTolerance, PolishRows::kEqualities, nullptr, 3);
      if (pr.final_violation < pr.initial_violation) z0 = pr.z;
    } catch (const std::exception&) {
      // A rollout that diverges during the polish: the start stays as encoded, Ipopt starts there.
    }
  }
  SolverOptions so;
  const bool warm = c.options.warm_start.has_value();
  const StageBudget budget = stageBudget(c, limits);
  so.max_time_s = std::max(0.05, c.remaining());
  so.max_cpu_time_s = std::max(0.05, budget.seconds - limits.spent_s);
  so.max_iterations = std::max(1, budget.iterations - limits.spent_iterations);
  so.max_restoration_iterations = limits.restoration_iterations;
  so.exact_hessian = c.options.exact_hessian;
  so.on_iteration = c.options.on_iteration;
  so.stage = name;
  if (c.options.backend == SolverBackend::kIpopt) {
    so.optimality_tolerance = limits.start_only ? kStartOptimalityTolerance : kPlanOptimalityTolerance;
    so.constraint_tolerance = kIpoptConstraintTolerance;
  }
  const bool earlier_multipliers =
      earlier && earlier->solver.constraint_multipliers.size() == earlier->nlp->numConstraints();
  if (earlier_multipliers && earlier->nlp->nodes() == out.nlp->nodes() &&
      earlier->nlp->segments() == out.nlp->segments()) {
    so.warm_start = true;
    so.warm_multipliers = out.nlp->mapMultipliers(*earlier->nlp, earlier->solver.constraint_multipliers);
    so.warm_lower_multipliers = earlier->solver.lower_bound_multipliers;
    so.warm_upper_multipliers = earlier->solver.upper_bound_multipliers;
  } else if (earlier_multipliers) {
    // A coarse phase on fewer nodes (coarseNodes) or other segments (StageLimits::node_every_step):
    // its multipliers as functions of time.
    const SolverResult& e = earlier->solver;
    so.warm_start = out.nlp->readMultipliers(
        earlier->nlp->timedMultipliers(e.z, e.constraint_multipliers, e.lower_bound_multipliers,
                                       e.upper_bound_multipliers),
        start.controls.endTime(), so.warm_multipliers, so.warm_lower_multipliers, so.warm_upper_multipliers);
  } else if (!earlier && out.nlp->readMultipliers(start.multipliers, start.controls.endTime(), so.warm_multipliers,
                                                  so.warm_lower_multipliers, so.warm_upper_multipliers)) {
    so.warm_start = true;  // a replan: the previous plan's multipliers, shifted to the new start
  }
  // Every warm-started solve of a replan, and a continuation step (limits), has the warm pivot
  // tolerance; a cold plan's requested grid after its coarse solve keeps Ipopt's.
  if (so.warm_start && (warm || limits.warm_pivot_tolerance)) so.pivot_tolerance = kWarmPivotTolerance;
  so.warm_from_neighbour = so.warm_start && limits.neighbouring_start;
  out.solver = solver.solve(*out.nlp, z0, so);
  report(c, name, *out.nlp, out.solver);
  const auto stopped = [&](const PhaseResult& p) {
    return p.solver.status == SolverStatus::kCancelled || c.stoppedByDeadline(p.solver.status);
  };
  if ((limits.limited_memory_retry || limits.convexified_retry) && so.exact_hessian &&
      c.options.backend == SolverBackend::kIpopt && !goodStart(out) && !stopped(out)) {
    // The same solve from the same start, with other options; its stage `name` + `suffix`.
    const auto retry = [&](bool exact_hessian, bool monotone_barrier, const char* suffix) {
      PhaseResult again;
      again.nlp = std::make_unique<MultipleShooting>(c.optimizer, c.scenario, to);
      so.exact_hessian = exact_hessian;
      so.monotone_barrier = monotone_barrier;
      so.stage = name + suffix;
      so.max_time_s = std::max(0.05, c.remaining());
      again.solver = solver.solve(*again.nlp, z0, so);
      report(c, so.stage, *again.nlp, again.solver);
      return again;
    };
    if (limits.convexified_retry) {
      to.convexify_above_defect = kConvexifyAboveDefect;
      so.max_iterations = std::min(so.max_iterations, kMaxConvexifiedRetryIterations);
      PhaseResult convexified = retry(true, false, "_convexified");
      return goodStart(convexified) || stopped(convexified) ? std::move(convexified) : std::move(out);
    }
    PhaseResult limited_memory = retry(false, false, "_limited_memory");
    if (goodStart(limited_memory) || stopped(limited_memory)) return limited_memory;
    if (!so.warm_start) {
      PhaseResult monotone = retry(true, true, "_monotone");
      if (goodStart(monotone) || stopped(monotone)) return monotone;
    }
  }
  return out;
}

/// Scaled distance (PathConstraint::scale: 1 km of altitude, 10 m/s of speed, 1 m/s of climb
/// rate, 10 km of airspace, 0.1 rad of gamma) from its bounds beyond which a path constraint's
/// rows are left out of a segment of the requested grid when it starts near a solution (a coarse
/// solve's, a previous plan's): there the solver could only hold them inactive, and each row
/// costs its factorizations (the rows of a segment share its 13 variables and MUMPS eliminates
/// them in one dense front). The solution must stay kScreenKeep of it away in those segments.
/// This is the distance on segments of kMaxRowStepsPerInterval row steps (the default grid's);
/// screenDistance widens it on shorter ones.
constexpr double kScreenDistance = 1.0, kScreenKeep = 0.5;

/// The screen's distance on shooting segments of `row_steps` intermediate path-row steps each:
/// kScreenDistance times the square root of how many times fewer row steps they have than the
/// default grid's kMaxRowStepsPerInterval, at most twice it (2 km, 20 m/s, 2 m/s, 20 km, 0.2 rad
/// on 201 nodes' 5 row steps per segment). A short segment's rows are cheap (a small dense front
/// each), and its solution, with a control node every few RK4 steps, moves further from its start
/// than one that averages over 25. Measured: docs/BENCHMARKS.md "The screen's distance".
double screenDistance(int row_steps) {
  const double fewer = static_cast<double>(kMaxRowStepsPerInterval) / std::max(row_steps, 1);
  return kScreenDistance * std::clamp(std::sqrt(fewer), 1.0, 2.0);
}

/// Re-screenings of the requested grid (below) before a solution that still comes near a bound
/// it left out is solved again with every row.
constexpr int kMaxRescreens = 2;

/// Whether a nearPathRows mask keeps every path constraint's rows in every segment (nothing left
/// out, so screening would only re-solve the full problem).
bool keepsEveryRow(const std::vector<char>& segment_rows) {
  return std::all_of(segment_rows.begin(), segment_rows.end(), [](char k) { return k != 0; });
}

/// The requested grid's solve. From a start near a solution (`near`: a coarse solve or wind
/// continuation that is a good start, or a replan's previous plan) it leaves out of each segment
/// the path constraints the start keeps screenDistance from their bounds (nearPathRows). When
/// the solution comes closer than kScreenKeep to a bound it left out, it is solved again from
/// there with the rows that solution keeps within screenDistance added (up to kMaxRescreens
/// times), then with every row; when a screened solve does not converge, again from the start
/// with every row. Each screened stage is then reported as "solve_screened". All attempts share
/// the stage's iterations and seconds (StageTimeLimits::solve_s, warm_s): a screened solve that
/// used them up, or was stopped by a time limit, is not solved again. Measured:
/// docs/BENCHMARKS.md "Rows left out".
PhaseResult solveRequestedGrid(PlanContext& c, NlpSolver& solver, int spi, const WarmStart& start,
                               const PhaseResult* coarse) {
  // The stage's seconds stop Ipopt crawling far from feasible (StageTimeLimits::solve_s). SLSQP has
  // no coarse stage: this one is its whole plan (28-63 s, docs/BENCHMARKS.md "SLSQP, the paper's
  // SQP family"), bounded by the plan's own deadline alone.
  const bool ipopt = c.options.backend == SolverBackend::kIpopt;
  StageLimits all{kMaxStageIterations, -1,
                  ipopt ? c.options.stage_time_limits.solve_s : std::numeric_limits<double>::infinity()};
  const bool near = (coarse != nullptr || c.options.warm_start.has_value()) && !start.states.empty() && ipopt;
  if (!near) return solvePhase(c, solver, "solve", spi, start, coarse, all);
  // From a solved point: kMaxRequestedGridIterations, more on a finer grid (limitScale), never
  // more than any other stage.
  all.iterations =
      std::min(kMaxStageIterations, static_cast<int>(std::lround(kMaxRequestedGridIterations * c.limitScale())));
  const PathConstraintSet set(c.scenario, c.optimizer);
  const int segments = c.options.nodes - 1;  // transcriptionOptions: a shooting segment per control interval
  StageLimits screened = all;
  const double distance = screenDistance(spi / pathRowStride(spi));
  screened.segment_rows = nearPathRows(set, start.states, segments, start.controls.endTime(), distance);
  if (keepsEveryRow(screened.segment_rows)) return solvePhase(c, solver, "solve", spi, start, coarse, all);
  PhaseResult last = solvePhase(c, solver, "solve", spi, start, coarse, screened);
  const StageBudget budget = stageBudget(c, all);
  StageLimits rest = all;
  for (int rescreens = 0;; ++rescreens) {
    const SolverResult& sr = last.solver;
    if (sr.status == SolverStatus::kCancelled || sr.status == SolverStatus::kTimeLimit) return last;
    bool again = !sr.converged();
    if (!again) {
      const std::vector<char> needed =
          nearPathRows(set, last.nlp->trajectory(sr.z), segments, last.nlp->finalTime(sr.z), kScreenKeep);
      for (std::size_t k = 0; k < needed.size() && !again; ++k) again = needed[k] && !screened.segment_rows[k];
    }
    if (!again) return last;
    rest.spent_iterations += sr.iterations;
    rest.spent_s += sr.solve_cpu_s;
    if (rest.spent_iterations >= budget.iterations || rest.spent_s >= budget.seconds) return last;
    c.result.stages.back().name = "solve_screened";
    if (!sr.converged()) {
      rest.segment_rows.clear();
      return solvePhase(c, solver, "solve", spi, start, coarse, rest);
    }
    const MultipleShooting& nf = *last.nlp;
    const Trajectory solved = nf.trajectory(sr.z);
    const WarmStart from = startFrom(nf.schedule(sr.z), solved);
    rest.segment_rows.clear();
    if (rescreens < kMaxRescreens) {
      const std::vector<char> near_solution = nearPathRows(set, solved, segments, nf.finalTime(sr.z), distance);
      for (std::size_t k = 0; k < near_solution.size(); ++k) screened.segment_rows[k] |= near_solution[k];
      if (!keepsEveryRow(screened.segment_rows)) rest.segment_rows = screened.segment_rows;
    }
    PhaseResult next = solvePhase(c, solver, "solve", spi, from, &last, rest);
    if (rest.segment_rows.empty()) return next;
    last = std::move(next);
  }
}

/// Whether a coarse phase ended kilometres from feasible with Ipopt unable to do better (local
/// infeasibility, or its restoration phase failing): from that start the request is locally
/// infeasible, and a finer grid only costs more of the same.
bool farFromFeasible(const PhaseResult& p) {
  const SolverStatus s = p.solver.status;
  return s == SolverStatus::kInfeasible ||
         (s == SolverStatus::kNumericalFailure && p.solver.max_violation > kInfeasibleViolation);
}

/// Whether the wind continuation applies: a cold request in a wind (not calm air), from the
/// ground (within kGroundM of the lowest altitude) or from a state mid-flight. Where the guess is
/// no start (its flight drifts with the jet), calm air and then the wind scaled up plan (measured
/// on cold requests from flown states: 50 of 50 plan, 43 without it mid-flight; docs/BENCHMARKS.md
/// "Mid-flight requests from the guess"). A replan whose warm start failed
/// (PlanContext::after_warm_start) fails fast from the guess instead: its caller (a tracking
/// controller) keeps its plan and asks again.
constexpr double kGroundM = 100.0;
bool fromGroundRequest(const Scenario& s) {
  return s.boundary.initial(kAltitude) <= s.bounds.altitude_min_m + kGroundM;
}
bool fromGround(const PlanContext& c) { return fromGroundRequest(c.scenario); }
bool continuationApplies(const PlanContext& c) {
  const WindModelPtr& w = c.model.environment().wind;
  return (fromGround(c) || !c.after_warm_start) && w && w->name() != "none" && c.optimizer.environment().wind;
}

/// Whether the requested grid from the guess is not worth trying after a coarse solve from it that
/// is no good start: one that ended far from feasible with Ipopt unable to do better
/// (farFromFeasible), or any mid-flight where no continuation follows (a replan's after its warm
/// start failed; measured in the closed loop's replans, docs/BENCHMARKS.md "Diverging solves": the
/// requested grid from the guess after such a coarse solve converged in none of 139 requests,
/// 5-10 s lost each time).
bool hopelessFromGuess(const PlanContext& c, const PhaseResult& coarse) {
  return farFromFeasible(coarse) || !fromGround(c);
}

/// A homotopy from a problem Ipopt can solve (lambda = 0) to the request's (lambda = 1): `at(lambda)`
/// is the problem at lambda (the optimizer and the scenario; `c`'s own at 1). The coarse problem
/// at 0 is solved first from `first` (with `retry_first`, once more with the limited-memory Hessian
/// if that is no good start), then towards lambda = 1 from `first_step` on, each solve from the
/// last one's point and multipliers; a step that fails is halved down to `min_step`, one that
/// succeeds doubled. A step close enough to the last solution converges in a few dozen Newton
/// iterations without Ipopt's restoration phase; one that needs more than
/// kContinuationRestoration restoration iterations in a row, kContinuationIterations in all or
/// StageTimeLimits::continuation_step_s is too long (a restoration iteration on the path rows
/// costs ten normal ones). At most kContinuationSolves solves, StageTimeLimits::continuation_s
/// after the first. The grid is the coarse one on the start's t_f; the stages are named `prefix`
/// and lambda. `jump`, when given, is tried once lambda = 0 is solved: a solve of the request's
/// problem (lambda = 1) by another way, which ends the continuation when it is a good start.
/// With `check_replay`, a step that converges with some wind (lambda > 0) on a branch the replay
/// does not reproduce (its controls, replayed from the start on its grid in its wind, end more
/// than kIrreproduciblePartialStepMissM from the station, kIrreproducibleStepMissM in the whole
/// wind) ends the continuation: every later step and the requested grid would only carry that
/// branch on to a plan the verifier refuses.
/// Returns the coarse phase solved at lambda = 1, or nothing with `reached` the largest lambda
/// solved (-1: not even 0).
constexpr int kContinuationSolves = 16;
constexpr double kContinuationMinStep = 1.0 / 32.0;
constexpr double kContinuationFirstStep = 0.5, kReplanFirstStep = 1.0;
constexpr int kContinuationIterations = 150, kContinuationRestoration = 10;
struct Continuation {
  std::optional<PhaseResult> solved;  ///< the coarse phase of the request (lambda = 1)
  double reached = -1.0;              ///< the largest lambda solved (-1: not even 0)
  /// A solve ended by the plan's deadline or a cancellation (kConverged: none was).
  SolverStatus stopped = SolverStatus::kConverged;
  std::optional<PhaseResult> last;  ///< the last solve, whatever its outcome (for the report)
  /// How far (m) the replay of `last`, a converged step on a branch the replay does not reproduce
  /// (`check_replay`), ended from the station; `reached` is the lambda before it.
  std::optional<double> irreproducible_miss_m;
  double irreproducible_lambda = 0.0;  ///< that step's lambda
  /// What the phases' transcriptions reference (the blended models): alive as long as they are.
  std::shared_ptr<const void> keep_alive;
};
/// The problem at one lambda of a homotopy: the optimizer and the scenario.
struct HomotopyPoint {
  const AirshipDynamics& optimizer;
  const Scenario& scenario;
};
Continuation continuation(PlanContext& c, NlpSolver& solver, int spi, const WarmStart& first,
                          const std::function<HomotopyPoint(double)>& at, const std::string& prefix, bool retry_first,
                          double first_step, double min_step, const std::function<PhaseResult()>& jump = {},
                          bool check_replay = false) {
  Continuation out;
  const int steps_per_interval = std::min(spi, coarseStepsPerInterval(c.options, first.controls.endTime(), spi));
  const auto solveAt = [&](double lambda, const WarmStart& start, const PhaseResult* earlier) {
    const HomotopyPoint p = at(lambda);
    PlanContext ctx{c.model, p.optimizer, p.scenario, c.options, c.start, c.result};
    std::ostringstream name;
    name << prefix << lambda;
    // The first solve has the coarse solve's limits; the steps are the continuation's.
    StageLimits limits = earlier ? StageLimits{kContinuationIterations, kContinuationRestoration,
                                               c.options.stage_time_limits.continuation_step_s, true, true}
                                 : StageLimits{kMaxStageIterations, kCoarseRestoration,
                                               c.options.stage_time_limits.coarse_s, false, true};
    limits.limited_memory_retry = !earlier && retry_first;
    limits.neighbouring_start = earlier != nullptr;
    return solvePhase(ctx, solver, name.str(), steps_per_interval, start, earlier, limits);
  };
  const auto interrupted = [&](const PhaseResult& p) {
    const SolverStatus s = p.solver.status;
    // A step cut short by its own time limit is a failed step; the plan's deadline is not.
    if (s != SolverStatus::kCancelled && !c.stoppedByDeadline(s)) return false;
    out.stopped = s;
    return true;
  };
  PhaseResult last = solveAt(0.0, first, nullptr);
  if (interrupted(last)) return out.last = std::move(last), std::move(out);
  if (!goodStart(last)) return out.last = std::move(last), std::move(out);
  out.reached = 0.0;
  if (jump) {
    PhaseResult j = jump();
    if (interrupted(j)) return out.last = std::move(j), std::move(out);
    if (goodStart(j)) return out.solved = std::move(j), std::move(out);
  }
  double step = first_step;
  const double cpu0 = threadCpuSeconds();
  for (int solves = 1; solves < kContinuationSolves && step >= min_step &&
                       threadCpuSeconds() - cpu0 < c.options.stage_time_limits.continuation_s * c.limitScale();
       ++solves) {
    const double lambda = std::min(1.0, out.reached + step);
    const MultipleShooting& n = *last.nlp;
    PhaseResult next = solveAt(lambda, startFrom(n.schedule(last.solver.z), n.trajectory(last.solver.z)), &last);
    if (interrupted(next)) return out.last = std::move(next), std::move(out);
    if (!goodStart(next)) {
      step = 0.5 * (lambda - out.reached);
      continue;
    }
    if (check_replay && next.solver.converged()) {
      const MultipleShooting& m = *next.nlp;
      const double miss = replayMiss(m.model(), m.scenario(), m.schedule(next.solver.z), m.totalSteps());
      if (miss > (lambda < 1.0 ? kIrreproduciblePartialStepMissM : kIrreproducibleStepMissM)) {
        std::ostringstream why;
        why << "; replayed from the start, its controls end " << std::setprecision(3) << miss / 1000.0
            << " km from the station: a branch the replay does not reproduce";
        StageReport& reported = c.result.stages.back();
        reported.status = kIrreproducibleStatus;
        reported.detail += why.str();
        out.irreproducible_miss_m = miss;
        out.irreproducible_lambda = lambda;
        return out.last = std::move(next), std::move(out);
      }
    }
    if (lambda >= 1.0) return out.solved = std::move(next), std::move(out);
    out.reached = lambda;
    last = std::move(next);
    step *= 2.0;
  }
  out.last = std::move(last);
  return out;
}

/// Wind continuation (a homotopy in the wind: the blend (1 - lambda) from + lambda wind), for two
/// requests whose start Ipopt cannot make feasible in the requested wind:
/// - from the ground, when the guidance law's guess fails the coarse solve: the guess of a climb
///   through a jet stream stronger than the airship drifts far downwind, out of the airspace. The
///   continuation starts in calm air (`from` = calm, `warm` empty: the guess flown in calm air,
///   where it is good), its first solve retried with the limited-memory Hessian as the coarse
///   solve in calm air is (planOnce: it is the same solve as a calm-air request's; measured:
///   `sweep --seed 3`'s station_jet_0, whose calm-air twin plans only so), its first step half of
///   the wind. From the ground (`guess`: the guess flown in the request's wind, whose coarse solve
///   on `guess_steps` RK4 steps per interval failed), once calm air is solved, that coarse solve is
///   tried once more on the same grid with a shooting node
///   at every step (StageLimits::node_every_step, stage `coarse_every_step`) before the wind is
///   scaled up: from the same guess it mostly converges, and to a faster plan than the
///   continuation's (docs/BENCHMARKS.md "A shooting node at every step"). Only after calm air
///   planned: a request even calm air fails is let fail fast, as before (the eastern bound of 5 km
///   in the jet converges on that grid where the requested grid cannot follow it);
/// - a replan warm-started from a plan made in another wind (a new wind estimate: `from` is the
///   plan's wind, `warm` the plan's remainder): the old plan is a near-solution in its own wind.
///   Its one step is the whole wind (the direct replan in the new wind), never halved: in the
///   closed loop's replans a halved step never led to a plan (0 of 119) and cost 1-5 s each time;
///   the replan is then made from the guess.
Continuation windContinuation(PlanContext& c, NlpSolver& solver, int spi, const WindModelPtr& from,
                              const std::optional<WarmStart>& warm, const WarmStart* guess = nullptr,
                              int guess_steps = 0) {
  const WindModelPtr to = c.optimizer.environment().wind;
  // The blended models outlive the transcriptions that reference them (the result's phases).
  const auto models = std::make_shared<std::deque<AirshipDynamics>>();
  const auto blended = [&](double lambda) -> const AirshipDynamics& {
    if (lambda >= 1.0) return c.optimizer;
    models->push_back(c.optimizer.withWind(std::make_shared<BlendedWind>(from, to, lambda)));
    return models->back();
  };
  WarmStart first;
  if (warm) {
    first = *warm;
  } else {
    const InitialGuess calm_guess = guidanceGuess(blended(0.0), c.scenario);
    first = startFrom(calm_guess.controls, calm_guess.flown);
  }
  std::function<PhaseResult()> jump;
  if (guess && !warm)
    jump = [&c, &solver, guess, guess_steps] {
      StageLimits every_step{kMaxStageIterations, kCoarseRestoration, c.options.stage_time_limits.coarse_s, false,
                             true};
      every_step.node_every_step = true;
      return solvePhase(c, solver, "coarse_every_step", guess_steps, *guess, nullptr, every_step);
    };
  Continuation out = continuation(
      c, solver, spi, first,
      [&](double lambda) {
        return HomotopyPoint{blended(lambda), c.scenario};
      },
      "wind_", !warm, warm ? kReplanFirstStep : kContinuationFirstStep, warm ? kReplanFirstStep : kContinuationMinStep,
      jump, !warm && !c.only_a_start);
  out.keep_alive = models;
  return out;
}

/// Heading continuation (a homotopy in the arrival heading: from `from_rad` at lambda = 0 to the
/// request's at 1, the shorter way round), from `first`, a plan of the request arriving at
/// `from_rad` (planAscent: into the wind at the station).
Continuation headingContinuation(PlanContext& c, NlpSolver& solver, int spi, const WarmStart& first, double from_rad) {
  const double turn = wrapToPi(c.scenario.boundary.target_heading_rad - from_rad);
  std::deque<Scenario> scenarios;  // the scenarios of the steps (the transcriptions copy theirs)
  const auto at = [&](double lambda) {
    if (lambda >= 1.0) return HomotopyPoint{c.optimizer, c.scenario};
    scenarios.push_back(c.scenario);
    scenarios.back().boundary.target_heading_rad = wrapToTwoPi(from_rad + lambda * turn);
    return HomotopyPoint{c.optimizer, scenarios.back()};
  };
  return continuation(c, solver, spi, first, at, "heading_", false, kContinuationFirstStep, kContinuationMinStep);
}

/// The wind (of the optimization model) a warm start was planned in, when it differs from the
/// request's by more than kWindChangeMps on the airspace's altitudes; else null.
constexpr double kWindChangeMps = 0.05;
WindModelPtr changedWarmWind(const PlanContext& c) {
  const std::optional<WarmStart>& w = c.options.warm_start;
  if (!w || !w->wind || !c.model.environment().wind) return nullptr;
  const ConstraintBounds& b = c.scenario.bounds;
  if (maxWindDifference(*w->wind, *c.model.environment().wind, b.altitude_min_m, b.altitude_max_m) <= kWindChangeMps)
    return nullptr;
  return c.model.withWind(w->wind).forOptimization().environment().wind;
}

/// A plan polished onto a grid of the model itself (not its extension), with the real bounds.
struct Polished {
  std::unique_ptr<MultipleShooting> nlp;
  Eigen::VectorXd z;
  PolishResult polish;      ///< of the last polish run
  bool equalities = false;  ///< the defects and terminal rows met the polish tolerance
  std::string detail;
};

/// The solved plan's controls and t_f polished onto the constraints on a grid of
/// `steps_per_interval` RK4 steps: first the defects and terminal rows (least-norm Gauss-Newton:
/// the margins kept by the optimization absorb the move), then, if some path row is still
/// violated, the violated rows too.
Polished polishOnGrid(PlanContext& c, const PhaseResult& solved, int steps_per_interval) {
  Polished out;
  TranscriptionOptions to = transcriptionOptions(c.options, steps_per_interval);
  to.margins = false;
  to.path_row_stride = 1;  // the grid a plan is returned on: a row at every step
  // The polish of a converged solution moves it by its defects on this grid (~1e-3 scaled and
  // less): a path constraint the solution keeps screenDistance from its bounds in a segment
  // needs no rows there (the verifier checks every one at every step either way). A solution
  // accepted near feasible (up to kNearFeasibleViolation, ~1 km) may move as far: every row.
  const Trajectory seed = solved.nlp->trajectory(solved.solver.z);
  if (to.path_rows == PathRows::kEveryStep && solved.solver.converged())
    to.segment_rows = nearPathRows(PathConstraintSet(c.scenario, c.model), seed, solved.nlp->segments(),
                                   solved.nlp->finalTime(solved.solver.z), screenDistance(steps_per_interval));
  out.nlp = std::make_unique<MultipleShooting>(c.model, c.scenario, to);
  out.z = out.nlp->encode(solved.nlp->schedule(solved.solver.z), solved.nlp->finalTime(solved.solver.z), &seed);
  try {
    out.polish = polishFeasibility(*out.nlp, out.z, kPolishTolerance, PolishRows::kEqualities);
    out.z = out.polish.z;
    out.equalities = out.polish.converged;
    NlpData d = out.nlp->createData(false);
    out.nlp->evaluate(out.z, false, d);
    if (out.polish.converged && maxViolation(*out.nlp, d) > kPolishTolerance) {
      const std::vector<int> groups = out.nlp->rowGroups();
      const PolishResult all = polishFeasibility(*out.nlp, out.z, kPolishTolerance, PolishRows::kAll, &groups);
      out.polish.iterations += all.iterations;
      out.polish.final_violation = all.final_violation;
      out.polish.converged = all.converged;
      NlpData e = out.nlp->createData(false);
      out.nlp->evaluate(all.z, false, e);
      // Keep the all-rows polish only where its defects stay met (it trades them against the rows).
      double eq = 0.0;
      const Eigen::VectorXd lo = out.nlp->constraintLower(), hi = out.nlp->constraintUpper();
      for (int i = 0; i < lo.size(); ++i)
        if (lo(i) == hi(i)) eq = std::max(eq, std::abs(e.constraints(i) - lo(i)));
      if (eq <= kPolishTolerance) out.z = all.z;
    }
  } catch (const std::exception& e) {
    out.detail = e.what();
    out.polish.converged = false;
  }
  return out;
}

/// How far (m, replayMiss) the controls end from the station when integrated kReplayFactor times
/// finer than the `steps` they were verified on, through the model itself: a plan whose end
/// depends on the integration step (the jet's wind-shear instability amplifies RK4's error) is no
/// plan.
double finerReplayMiss(const PlanContext& c, const ControlSchedule& u, int steps) {
  return replayMiss(c.model, c.scenario, u, kReplayFactor * steps);
}

/// The verifier's reason for refusing a plan whose finer replay ends `miss` m from the station.
std::string finerReplayRefusal(double miss) {
  std::ostringstream s;
  s << "integrated " << kReplayFactor << "x finer the controls end " << miss << " m from the station";
  return s.str();
}

/// The refinement phase: polishOnGrid on `factor` times the solve's steps, accepted when its
/// defects and terminal rows are met and the verifier passes it on that grid; reported as a stage.
std::optional<std::pair<Polished, VerificationReport>> refinePhase(PlanContext& c, const PhaseResult& solved,
                                                                   int factor) {
  const auto t0 = Clock::now();
  Polished p = polishOnGrid(c, solved, solved.nlp->stepsPerInterval() * factor);
  std::optional<VerificationReport> v;
  if (p.equalities)
    v = verifyPlan(c.model, c.scenario, p.nlp->schedule(p.z), p.nlp->totalSteps(), c.options.tolerances);
  // The finer replay only of a plan the verifier passes on its grid; its miss is the reason when
  // that pass is refused.
  const double miss = v && v->ok() ? finerReplayMiss(c, p.nlp->schedule(p.z), p.nlp->totalSteps()) : 0.0;
  const bool ok = v && v->ok() && miss <= kReplayMissM;
  std::ostringstream st;
  st << "violation " << p.polish.initial_violation << " -> " << p.polish.final_violation << " in "
     << p.polish.iterations << " Gauss-Newton steps; " << (v ? v->summary() : "defects not met");
  if (v && v->ok() && !ok) st << "; " << finerReplayRefusal(miss);
  st << (p.detail.empty() ? "" : "; " + p.detail);
  c.result.stages.push_back({"refine", ok ? "REFINED" : "REFINE_FAILED", st.str(), p.nlp->nodes(), p.nlp->totalSteps(),
                             p.nlp->numConstraints(), p.polish.iterations, p.nlp->finalTime(p.z),
                             p.polish.final_violation, secondsSince(t0)});
  if (!ok) return std::nullopt;
  return std::make_pair(std::move(p), std::move(*v));
}

/// The path constraints the optimizer held at a bound (within twice its margin, or 1e-6 of the
/// constraint's unit) at some state of `flown`, each with how many states: what an infeasible
/// request ran into, e.g. "east_max (at 23 of 41 states)".
std::string boundConstraints(const PlanContext& c, const Trajectory& flown) {
  const PathConstraintSet set(c.scenario, c.model);
  std::vector<std::pair<std::string, int>> held;  // in the constraint set's order
  const auto count = [&held](const std::string& name) {
    for (auto& h : held)
      if (h.first == name) return ++h.second, void();
    held.emplace_back(name, 1);
  };
  for (const PathConstraint& pc : set.constraints()) {
    const double tol = 2.0 * pc.margin + 1e-6 * pc.unit;
    for (std::size_t k = 0; k < flown.size(); ++k) {
      const double g = set.evaluate(pc, flown.states[k], flown.controls[k], false).value;
      if (std::isfinite(pc.lower) && g <= pc.lower + tol) count(pc.lower_name);
      if (std::isfinite(pc.upper) && g >= pc.upper - tol) count(pc.upper_name);
    }
  }
  std::ostringstream out;
  for (const auto& [name, n] : held) out << (out.tellp() > 0 ? ", " : "") << name << " (" << n << " states)";
  return held.empty() ? "none" : out.str() + " of " + std::to_string(flown.size());
}

/// The path constraints `flown` breaks beyond the verifier's tolerance, each by its largest
/// violation in the constraint's unit (as the verifier reports them), worst first: e.g.
/// "east_max by 1.8e+05"; empty if none.
std::string brokenConstraints(const PlanContext& c, const Trajectory& flown) {
  const PathConstraintSet set(c.scenario, c.model);
  std::vector<std::pair<std::string, double>> worst;
  for (const PathConstraint& pc : set.constraints())
    for (std::size_t k = 0; k < flown.size(); ++k) {
      const char* name = nullptr;
      const double v = violation(pc, set.evaluate(pc, flown.states[k], flown.controls[k], false).value, &name);
      if (!(v > c.options.tolerances.path)) continue;
      const auto it = std::find_if(worst.begin(), worst.end(), [name](const auto& w) { return w.first == name; });
      if (it == worst.end())
        worst.emplace_back(name, v);
      else
        it->second = std::max(it->second, v);
    }
  std::stable_sort(worst.begin(), worst.end(), [](const auto& a, const auto& b) { return a.second > b.second; });
  std::ostringstream out;
  out << std::setprecision(3);
  for (const auto& [name, v] : worst) out << (out.tellp() > 0 ? ", " : "") << name << " by " << v;
  return out.str();
}

PlanStatus statusOf(SolverStatus s) {
  switch (s) {
    case SolverStatus::kConverged:
      return PlanStatus::kSuccess;
    case SolverStatus::kTimeLimit:
      return PlanStatus::kTimeout;
    case SolverStatus::kCancelled:
      return PlanStatus::kCancelled;
    case SolverStatus::kInvalidProblem:
      return PlanStatus::kInvalidRequest;
    default:
      return PlanStatus::kNotConverged;
  }
}

/// Records the plan of transcription `nlp` at z, then verifies it on the model.
void recordPlan(PlanContext& c, const MultipleShooting& nlp, const Eigen::VectorXd& z, double kkt_residual,
                std::optional<VerificationReport> verified = std::nullopt) {
  PlanResult& r = c.result;
  r.schedule = nlp.schedule(z);
  r.final_time_s = nlp.finalTime(z);
  r.energy = controlEnergy(r.schedule);
  r.cost = cost(c.scenario, r.final_time_s, r.energy);
  r.nodes = nlp.nodes();
  r.steps = nlp.totalSteps();
  r.kkt_residual = kkt_residual;
  r.first_order_optimal = kkt_residual <= kKktTolerance;
  r.verification =
      verified ? std::move(*verified) : verifyPlan(c.model, c.scenario, r.schedule, r.steps, c.options.tolerances);
  r.trajectory = r.verification.trajectory;
}

}  // namespace

std::string stagesSummary(const std::vector<StageReport>& stages) {
  std::ostringstream out;
  for (const StageReport& s : stages)
    out << (out.tellp() > 0 ? "; " : "") << s.name << " " << s.status << " " << s.iterations << " it " << s.solve_time_s
        << " s, violation " << s.max_violation;
  return out.str();
}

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

namespace {
constexpr int kMinNodes = 3, kMaxNodes = 401;
constexpr int kMaxSteps = 100000;
constexpr int kMinRefine = 1, kMaxRefine = 64;
constexpr double kMaxSolveTimeS = 3600.0;

std::string outside(const std::string& range, const std::string& got) {
  return "must be in " + range + " (got " + got + ")";
}
}  // namespace

std::string checkNodes(int nodes) {
  if (nodes >= kMinNodes && nodes <= kMaxNodes) return "";
  return outside("[" + std::to_string(kMinNodes) + ", " + std::to_string(kMaxNodes) + "]", std::to_string(nodes));
}

std::string checkSteps(int steps, int nodes) {
  if (steps >= nodes - 1 && steps <= kMaxSteps) return "";
  return outside("[nodes - 1, " + std::to_string(kMaxSteps) + "] with nodes = " + std::to_string(nodes),
                 std::to_string(steps));
}

std::string checkRefine(int refine) {
  if (refine >= kMinRefine && refine <= kMaxRefine) return "";
  return outside("[" + std::to_string(kMinRefine) + ", " + std::to_string(kMaxRefine) + "]", std::to_string(refine));
}

std::string checkMaxSolveTime(double seconds) {
  if (std::isfinite(seconds) && seconds > 0.0 && seconds <= kMaxSolveTimeS) return "";
  std::ostringstream got;
  got << seconds;
  return outside("(0, " + std::to_string(static_cast<int>(kMaxSolveTimeS)) + "] s", got.str());
}

std::string checkStageTimeLimits(const StageTimeLimits& l) {
  const std::pair<const char*, double> limits[] = {{"coarse_s", l.coarse_s},
                                                   {"mid_flight_coarse_s", l.mid_flight_coarse_s},
                                                   {"continuation_step_s", l.continuation_step_s},
                                                   {"continuation_s", l.continuation_s},
                                                   {"solve_s", l.solve_s},
                                                   {"warm_s", l.warm_s}};
  for (const auto& [name, seconds] : limits) {
    const std::string why = checkMaxSolveTime(seconds);
    if (!why.empty()) return std::string(name) + " " + why;
  }
  return "";
}

void validate(const PlanOptions& o) {
  const auto require = [](const std::string& why, const char* field) {
    if (!why.empty()) throw std::invalid_argument(std::string(field) + " " + why);
  };
  require(checkNodes(o.nodes), "nodes");
  require(checkSteps(o.min_total_steps, o.nodes), "steps");
  require(checkRefine(o.refine_steps_factor), "refine");
  require(checkMaxSolveTime(o.max_time_s), "max_solve_time");
  require(checkStageTimeLimits(o.stage_time_limits), "stage_time_limits:");
}

namespace {
/// What planOnce found on the way that its result does not say.
struct PlanTrace {
  bool calm_air_failed = false;  ///< a wind continuation ran and could not plan even in calm air
};

/// One plan. From `guess` when given (a cold start other than the guidance law's: upwindGuesses), with
/// no wind continuation (its calm-air start would be the same as the guidance law's plan had). From
/// `arriving` when given, a converged plan (verified or not) of the same request but for its arrival
/// heading (planAscent): Ipopt's heading continuation carries it to the request's; SLSQP, which has
/// no coarse stage, starts its one solve from it. `after_warm_start`, `only_a_start`: PlanContext's.
PlanResult planOnce(const AirshipDynamics& model, const Scenario& scenario, const PlanOptions& opt,
                    const InitialGuess* guess = nullptr, PlanTrace* trace = nullptr,
                    const PlanResult* arriving = nullptr, bool after_warm_start = false, bool only_a_start = false) {
  const auto t0 = Clock::now();
  PlanResult res;
  res.scenario = scenario;
  res.backend = opt.backend;
  auto finish = [&](PlanStatus status, const std::string& message) {
    res.status = status;
    res.success = status == PlanStatus::kSuccess;
    res.message = message;
    res.solve_time_s = secondsSince(t0);
    return res;
  };
  try {
    validate(opt);
  } catch (const std::exception& e) {
    res.solver_status = SolverStatus::kInvalidProblem;
    return finish(PlanStatus::kInvalidRequest, e.what());
  }
  // A warm start on its own mesh: its nodes, at the options' steps per control interval.
  PlanOptions on_mesh;
  const bool keep_mesh = opt.warm_start && opt.warm_start->nodes >= 3;
  if (keep_mesh) {
    on_mesh = opt;
    on_mesh.nodes = opt.warm_start->nodes;
    on_mesh.min_total_steps = stepsPerInterval(opt) * (on_mesh.nodes - 1);
  }
  const PlanOptions& o = keep_mesh ? on_mesh : opt;
  try {
    const AirshipDynamics optimizer = model.forOptimization();
    PlanContext c{model, optimizer, scenario, o, t0, res, after_warm_start, only_a_start};
    std::unique_ptr<NlpSolver> solver = makeSolver(o.backend);
    WarmStart start;
    bool guess_arrived = true;
    if (o.warm_start) {
      start = *o.warm_start;
      alignHeading(start, scenario.boundary.initial(kHeading));
    } else if (arriving) {
      start = startFrom(arriving->schedule, arriving->trajectory);
      start.multipliers = arriving->multipliers;
    } else {
      const InitialGuess g = guess ? *guess : guidanceGuess(optimizer, scenario);
      start = startFrom(g.controls, g.flown);
      guess_arrived = g.arrived;
    }
    const bool continuation = !guess && !arriving && continuationApplies(c);
    const int spi = stepsPerInterval(o);
    // The end of a plan whose continuation from a start (a plan for another heading, a previous
    // plan in another wind) did not reach the request's problem: the continuation's stop (a
    // cancellation, the plan's deadline) `in` its stage, or NOT_CONVERGED with why: `failed`, then
    // `not_even` when not even lambda = 0 solved, else the percentage reached between `reached`
    // and `of_the_way`; its last solve is recorded for the report.
    const auto continuationFailed = [&](const Continuation& cont, const std::string& in, const std::string& failed,
                                        const char* not_even, const char* reached, const char* of_the_way) {
      if (cont.stopped != SolverStatus::kConverged) {
        res.solver_status = cont.stopped;
        return finish(statusOf(cont.stopped), std::string(toString(cont.stopped)) + " in the " + in);
      }
      res.solver_status = cont.last ? cont.last->solver.status : SolverStatus::kNumericalFailure;
      std::ostringstream msg;
      msg << failed;
      if (cont.reached < 0.0)
        msg << not_even;
      else
        msg << reached << static_cast<int>(100.0 * cont.reached) << of_the_way;
      if (cont.last) {
        msg << " (last step " << toString(cont.last->solver.status) << ", " << cont.last->solver.detail << ")";
        recordPlan(c, *cont.last->nlp, cont.last->solver.z, std::numeric_limits<double>::infinity());
      }
      return finish(PlanStatus::kNotConverged, msg.str());
    };
    // Ipopt first converges on a coarser grid (coarseStepsPerInterval) from the guess (each
    // iteration a fraction of the cost, and multipliers to start the requested grid with), then
    // the requested grid. A warm start (a replan) goes to the requested grid directly, or, when its
    // plan was made in another wind, through a wind continuation on the coarse grid.
    std::optional<PhaseResult> coarse;
    if (o.backend == SolverBackend::kIpopt && arriving && !o.warm_start) {
      // The other heading's plan solved again on the coarse grid, then its arrival heading turned
      // to the request's (headingContinuation); the requested grid starts from where it ends.
      PlanOptions coarse_options = o;
      coarse_options.nodes = coarseNodes(o, start.controls.endTime(), spi);
      PlanContext cc{model, optimizer, scenario, coarse_options, t0, res};
      const double from_heading = arriving->scenario.boundary.target_heading_rad;
      Continuation cont = headingContinuation(cc, *solver, spi, start, from_heading);
      if (cont.stopped != SolverStatus::kConverged || !cont.solved) {
        std::ostringstream failed;
        failed << "the plan arriving at " << std::round(10.0 * rad2deg(from_heading)) / 10.0
               << " deg did not carry over to the requested heading: ";
        return continuationFailed(cont, "heading continuation", failed.str(),
                                  "it could not be solved again on the coarse grid", "turned ", " % of the way");
      }
      coarse = std::move(cont.solved);
      const MultipleShooting& nc = *coarse->nlp;
      start = startFrom(nc.schedule(coarse->solver.z), nc.trajectory(coarse->solver.z));
    } else if (o.backend == SolverBackend::kIpopt && !o.warm_start) {
      // A coarse solve ended by the plan's deadline or a cancellation ends the plan.
      const auto stoppedPlan = [&](const PhaseResult& p) {
        const SolverStatus st = p.solver.status;
        return st == SolverStatus::kCancelled || c.stoppedByDeadline(st);
      };
      const auto stop = [&](const PhaseResult& p) {
        res.solver_status = p.solver.status;
        return finish(statusOf(p.solver.status),
                      std::string(toString(p.solver.status)) + " in the coarse solve (" + p.solver.detail + ")");
      };
      // The coarse solve and the wind continuation on the coarse grid's nodes (coarseNodes).
      PlanOptions coarse_options = o;
      coarse_options.nodes = coarseNodes(o, start.controls.endTime(), spi);
      PlanContext cc{model, optimizer, scenario, coarse_options, t0, res, false, only_a_start};
      const int spi_coarse = coarseStepsPerInterval(coarse_options, start.controls.endTime(), spi);
      // Else the guess is so long (it did not arrive) that no grid is coarser.
      if (spi_coarse * (coarse_options.nodes - 1) < spi * (o.nodes - 1)) {
        // From the ground where no wind continuation follows (calm air), a coarse solve from the
        // guess that is no good start is tried once more with the limited-memory Hessian
        // (StageLimits::limited_memory_retry; measured: `sweep --seed 2`'s station_calm_17, a
        // restoration failure with the exact Hessian, converges; the requested grid then has the
        // exact one again). Where a continuation follows, its own calm-air start is retried so, and
        // this solve first once more with the Hessian convexified far from feasible
        // (StageLimits::convexified_retry), which mostly saves the continuation.
        StageLimits limits{kMaxStageIterations, kCoarseRestoration,
                           fromGround(c) ? o.stage_time_limits.coarse_s : o.stage_time_limits.mid_flight_coarse_s,
                           false, true};
        limits.limited_memory_retry = fromGround(c) && !continuationApplies(c);
        limits.convexified_retry = fromGround(c) && continuationApplies(c);
        coarse = solvePhase(cc, *solver, "coarse", spi_coarse, start, nullptr, limits);
        if (stoppedPlan(*coarse)) return stop(*coarse);
      }
      // No coarse solve, or Ipopt could not make it feasible (local infeasibility, its
      // restoration phase failing far from feasible, a limit far from feasible): from this guess
      // the request is locally infeasible. It may be globally (an airspace the jet stream must
      // leave), or only the guess is (a climb drifting downwind): the wind continuation decides.
      if (!coarse || !goodStart(*coarse)) {
        Continuation cont;
        if (continuation)
          cont = windContinuation(cc, *solver, spi, std::make_shared<CalmWind>(), std::nullopt,
                                  fromGround(c) && coarse ? &start : nullptr, spi_coarse);
        const double reached = cont.reached;
        if (trace && continuation && reached < 0.0) trace->calm_air_failed = true;
        if (cont.stopped != SolverStatus::kConverged) {
          res.solver_status = cont.stopped;
          return finish(statusOf(cont.stopped), std::string(toString(cont.stopped)) + " in the wind continuation");
        }
        if (cont.irreproducible_miss_m) {
          // A converged plan on a branch the replay does not reproduce: what the requested grid
          // would return from it is a plan the verifier refuses, so the plan ends here as one.
          const PhaseResult& p = *cont.last;
          res.solver_status = p.solver.status;
          std::ostringstream msg;
          msg << "the wind continuation converged at " << static_cast<int>(100.0 * cont.irreproducible_lambda)
              << " % of the wind to a plan whose controls, replayed from the start on its grid, end "
              << std::setprecision(3) << *cont.irreproducible_miss_m / 1000.0
              << " km from the station (the jet's wind-shear instability amplifies its defects): a plan on "
                 "that branch would not verify";
          recordPlan(c, *p.nlp, p.solver.z, std::numeric_limits<double>::infinity());
          return finish(PlanStatus::kVerificationFailed, msg.str());
        }
        std::optional<PhaseResult>& continued = cont.solved;
        if (continued) {
          coarse = std::move(continued);
        } else if (continuation || (coarse ? hopelessFromGuess(c, *coarse) : !fromGround(c))) {
          // Neither start made the coarse problem feasible (or, without a continuation, the
          // coarse solve ended kilometres from feasible, or mid-flight was no good start, or
          // mid-flight the guess was too long for a coarse grid): the request may be infeasible
          // (an airspace the jet must leave), and the requested grid from the guess would only
          // cost more of the same (measured: tens of seconds to an iteration limit; mid-flight
          // with no coarse solve, docs/BENCHMARKS.md "Diverging solves": it converged in none of
          // 39 of the closed loop's replans, up to 23 s each, and in one of `sweep --seed 2`'s,
          // whose warm start had failed only by a heading a turn off, alignHeading).
          res.solver_status = coarse ? coarse->solver.status : SolverStatus::kNumericalFailure;
          std::ostringstream msg;
          msg << "no feasible point found: ";
          if (coarse)
            msg << "from the guess, Ipopt could not meet the constraints (coarse solve "
                << toString(coarse->solver.status) << ", " << coarse->solver.detail << ", scaled violation "
                << coarse->solver.max_violation << ")";
          else if (!guess_arrived)
            msg << "the guidance law's guess never reached the station";
          else
            msg << "the guidance law's guess takes " << start.controls.endTime() / 3600.0
                << " h, too long a start for the coarse grid";
          if (continuation)
            msg << ", nor by continuation from calm air ("
                << (reached < 0.0
                        ? std::string("not even in calm air")
                        : "solved up to " + std::to_string(static_cast<int>(100.0 * reached)) + " % of the wind")
                << ")";
          msg << "; the request may be infeasible";
          // What the guess's flight breaks names the airspace a request asks too much of even when
          // the solves diverged far from it (their last iterates hold other bounds).
          const std::string broken = brokenConstraints(c, start.states);
          if (!broken.empty()) msg << " (the guidance law's flight breaks " << broken << ")";
          if (coarse) {
            const MultipleShooting& nc = *coarse->nlp;
            msg << " (constraints held at their bounds: " << boundConstraints(c, nc.trajectory(coarse->solver.z))
                << ")";
            recordPlan(c, nc, coarse->solver.z, std::numeric_limits<double>::infinity());
          }
          return finish(PlanStatus::kNotConverged, msg.str());
        }
      }
      // Converged, or stopped near feasible: the requested grid starts from that point and its
      // multipliers, far closer than the guess.
      if (coarse && goodStart(*coarse)) {
        const MultipleShooting& nc = *coarse->nlp;
        start = startFrom(nc.schedule(coarse->solver.z), nc.trajectory(coarse->solver.z));
      } else {
        coarse.reset();  // start the requested grid from the guess itself
      }
    } else if (o.backend == SolverBackend::kIpopt) {
      // A replan from a plan made in another wind (a new wind estimate): its remainder is a
      // near-solution in that wind, and the continuation carries it to the request's.
      if (const WindModelPtr old_wind = changedWarmWind(c)) {
        Continuation cont = windContinuation(c, *solver, spi, old_wind, start);
        if (cont.stopped != SolverStatus::kConverged || !cont.solved)
          return continuationFailed(cont, "wind continuation from the previous plan's wind",
                                    "the previous plan did not carry over to the new wind: ",
                                    "its remainder could not be solved again from the new state in its own wind",
                                    "continued ", " % of the way from its wind");
        coarse = std::move(cont.solved);
        const MultipleShooting& nc = *coarse->nlp;
        start = startFrom(nc.schedule(coarse->solver.z), nc.trajectory(coarse->solver.z));
      }
    }
    PhaseResult solved = solveRequestedGrid(c, *solver, spi, start, coarse ? &*coarse : nullptr);
    const SolverResult& sr = solved.solver;
    // Stopped by the stage's own limit, not by the plan's deadline: a solve that did not converge.
    const bool stage_limit = sr.status == SolverStatus::kTimeLimit && !c.stoppedByDeadline(sr.status);
    res.solver_status = sr.status;
    if (sr.status == SolverStatus::kCancelled) return finish(PlanStatus::kCancelled, "cancelled (" + sr.detail + ")");
    const double kkt = checkOptimality(*solved.nlp, sr.z, &sr).stationarity;
    // The plan: refined onto the finer grid when asked and when the polish reaches the
    // tolerance, else the solved grid (first polished there, on the model itself).
    // An iteration limit, or a stalled line search, near a feasible point still gives a plan when
    // the polish makes it feasible and the verifier passes it: returned with its solver status and
    // first-order residual (not proven optimal: `first_order_optimal` says whether it is).
    const bool usable =
        sr.converged() ||
        ((sr.status == SolverStatus::kIterationLimit || sr.status == SolverStatus::kNumericalFailure || stage_limit) &&
         sr.max_violation <= kNearFeasibleViolation);
    if (usable)  // for a replan from this plan (shiftedWarmStart)
      res.multipliers = solved.nlp->timedMultipliers(sr.z, sr.constraint_multipliers, sr.lower_bound_multipliers,
                                                     sr.upper_bound_multipliers);
    bool recorded = false;
    if (usable && o.refine_steps_factor > 1) {
      // A plan whose 4x-finer replay misses is refined once more on twice the steps.
      for (int factor : {o.refine_steps_factor, 2 * o.refine_steps_factor}) {
        if (auto fine = refinePhase(c, solved, factor)) {
          recordPlan(c, *fine->first.nlp, fine->first.z, kkt, std::move(fine->second));
          recorded = true;
          break;
        }
      }
    }
    if (!recorded && usable) {  // the solve's own grid, on the model itself
      Polished same = polishOnGrid(c, solved, spi);
      recordPlan(c, *same.nlp, same.z, kkt);
    } else if (!recorded) {
      // No plan: the solve's last point as it is, for the report (a polish far from feasible
      // would outlast the time limit).
      recordPlan(c, *solved.nlp, sr.z, kkt);
    }
    std::ostringstream msg;
    msg << toString(sr.status) << " (" << sr.detail << (stage_limit ? ", the requested grid's solve limit" : "")
        << "); " << res.verification.summary() << "; first-order residual " << kkt;
    PlanStatus status = stage_limit ? PlanStatus::kNotConverged : statusOf(sr.status);
    if (sr.converged() && !res.verification.ok()) status = PlanStatus::kVerificationFailed;
    if (usable && res.verification.ok()) status = PlanStatus::kSuccess;
    if (status == PlanStatus::kSuccess && !recorded) {  // an accepted refinement passed it already
      const double miss = finerReplayMiss(c, res.schedule, res.steps);
      if (miss > kReplayMissM) {
        status = PlanStatus::kVerificationFailed;
        msg << "; " << finerReplayRefusal(miss);
      }
    }
    return finish(status, msg.str());
  } catch (const std::exception& e) {
    res.solver_status = SolverStatus::kEvaluationError;
    return finish(PlanStatus::kNotConverged, std::string("planning failed: ") + e.what());
  }
}

}  // namespace

namespace {
/// `second` after `first` failed: its stages after the first's (renamed `prefix` + name), the
/// iterations, evaluations and time of both, and `why` before its message.
PlanResult after(const PlanResult& first, PlanResult second, const std::string& prefix, const std::string& why) {
  std::vector<StageReport> stages;
  for (StageReport s : first.stages) stages.push_back((s.name = prefix + s.name, s));
  stages.insert(stages.end(), second.stages.begin(), second.stages.end());
  second.stages = std::move(stages);
  second.iterations += first.iterations;
  second.evaluations += first.evaluations;
  second.solve_time_s += first.solve_time_s;
  second.message = why + " (" + std::string(toString(first.status)) + "): " + second.message;
  return second;
}

/// A plan that failed with more than a second of the plan's time left: a request the solver could
/// not make feasible from its start, or whose solution the verifier does not reproduce, or, with
/// `timeout_too`, a stage that ran out of its own time.
bool failedInTime(const PlanResult& r, const PlanOptions& opt, bool timeout_too) {
  const bool failed = r.status == PlanStatus::kNotConverged || r.status == PlanStatus::kVerificationFailed ||
                      (timeout_too && r.status == PlanStatus::kTimeout);
  return failed && opt.max_time_s - r.solve_time_s > 1.0;
}
}  // namespace

/// The heading into the wind at the station (rad, in [0, 2 pi)), where the wind there is at least
/// kIntoWindMinMps and the request's arrival heading more than kIntoWindMinTurnDeg from it; else
/// nothing.
constexpr double kIntoWindMinMps = 1.0, kIntoWindMinTurnDeg = 1.0;
std::optional<double> intoWindHeading(const AirshipDynamics& model, const Scenario& scenario) {
  if (!model.environment().wind) return std::nullopt;
  const WindSample w = model.environment().wind->at(scenario.boundary.target_altitude_m);
  if (std::hypot(w.east_mps, w.north_mps) < kIntoWindMinMps) return std::nullopt;
  const double heading = wrapToTwoPi(std::atan2(-w.east_mps, -w.north_mps));
  if (std::abs(wrapToPi(scenario.boundary.target_heading_rad - heading)) <= deg2rad(kIntoWindMinTurnDeg))
    return std::nullopt;
  return heading;
}

/// `f`'s stages (with `prefix`), iterations, evaluations and time appended to `r`'s.
void appendStages(PlanResult& r, const PlanResult& f, const std::string& prefix) {
  for (StageReport st : f.stages) r.stages.push_back((st.name = prefix + st.name, st));
  r.iterations += f.iterations;
  r.evaluations += f.evaluations;
  r.solve_time_s += f.solve_time_s;
}

/// `f`, a plan that failed after `r` failed, appended to `r` (which stays the plan returned): its
/// stages (appendStages), its status and the start of its message after `what`; a cancellation
/// ends the plan, so it makes `r` CANCELLED.
void appendFailed(PlanResult& r, const PlanResult& f, const std::string& prefix, const std::string& what) {
  appendStages(r, f, prefix);
  constexpr std::size_t kReasonChars = 200;  // of the later plan's message, in the first's
  r.message += "; " + what + ": " + std::string(toString(f.status)) + " (" + f.message.substr(0, kReasonChars) +
               (f.message.size() > kReasonChars ? "...)" : ")");
  if (f.status == PlanStatus::kCancelled) {
    r.status = PlanStatus::kCancelled;
    r.solver_status = f.solver_status;
  }
}

/// `r`, a cold plan from the ground that failed where the guidance law's climb drifts with a jet
/// stronger than the airship out of the airspace, planned again from each upwind guess, best first,
/// in the time left. The stages of one that fails too follow the first plan's with an `upwind_`
/// prefix (the first plan is returned); when one plans, the stages before it come first with a
/// `direct_` prefix.
PlanResult withUpwindGuesses(const AirshipDynamics& model, const Scenario& scenario, const PlanOptions& opt,
                             PlanResult r) {
  const std::size_t direct_stages = r.stages.size();
  const auto t_guess = Clock::now();
  const std::vector<InitialGuess> upwind = upwindGuesses(model.forOptimization(), scenario);
  r.solve_time_s += secondsSince(t_guess);  // the plan's time includes its guesses' flights
  for (const InitialGuess& up : upwind) {
    if (!failedInTime(r, opt, false)) break;
    PlanOptions cold = opt;
    cold.warm_start.reset();
    cold.max_time_s = opt.max_time_s - r.solve_time_s;
    PlanResult u = planOnce(model, scenario, cold, &up);
    if (u.success) {
      for (std::size_t k = 0; k < direct_stages; ++k) r.stages[k].name = "direct_" + r.stages[k].name;
      return after(r, std::move(u), "", "from an upwind guess after the guidance law's failed");
    }
    appendFailed(r, u, "upwind_", "from an upwind guess too");
    if (u.status == PlanStatus::kCancelled) return r;
  }
  return r;
}

/// `r`, a cold plan from the ground that failed from the guidance law's and the upwind guesses,
/// with a wind at the station (intoWindHeading), planned again arriving into that wind (from the
/// guidance law's guess, then the upwind guesses), and that plan's arrival heading continued to the
/// request's (headingContinuation), in the time left. The guidance law's spiral ends into the
/// wind best: of the 17 jet-stream requests of three sweeps that failed from both guesses, 12
/// planned arriving due west, and 11 plan so (docs/BENCHMARKS.md "Arriving into the wind"). The
/// arriving plan may be one the verifier did not
/// pass (a converged solve whose replay misses): it is only a start. Its stages follow `r`'s with
/// an `into_wind_` prefix, the continuation's are `heading_<lambda>`; the stages after it keep
/// their names when it plans (the ones before prefixed `direct_` as after an upwind plan), else
/// take a `heading_` prefix and `r` is returned.
PlanResult fromIntoWindArrival(const AirshipDynamics& model, const Scenario& scenario, const PlanOptions& opt,
                               PlanResult r) {
  const std::optional<double> into_wind = intoWindHeading(model, scenario);
  if (!into_wind) return r;
  Scenario arrival = scenario;
  arrival.boundary.target_heading_rad = *into_wind;
  PlanOptions cold = opt;
  cold.warm_start.reset();
  cold.max_time_s = opt.max_time_s - r.solve_time_s;
  PlanTrace trace;
  PlanResult a = planOnce(model, arrival, cold, nullptr, &trace, nullptr, false, true);
  if (failedInTime(a, cold, false) && !trace.calm_air_failed) a = withUpwindGuesses(model, arrival, cold, std::move(a));
  cold.max_time_s -= a.solve_time_s;
  std::optional<PlanResult> h;
  if ((a.success || a.status == PlanStatus::kVerificationFailed) && cold.max_time_s > 1.0)
    h = planOnce(model, scenario, cold, nullptr, nullptr, &a);
  if (h && h->success) {
    for (StageReport& st : r.stages)
      if (st.name.rfind("upwind_", 0) != 0) st.name = "direct_" + st.name;
    appendStages(r, a, "into_wind_");
    std::ostringstream why;
    why << "from a plan arriving into the wind (" << std::fixed << std::setprecision(1) << rad2deg(*into_wind)
        << " deg), its arrival heading continued to the request's, after the guidance law's failed";
    return after(r, std::move(*h), "", why.str());
  }
  appendFailed(r, a, "into_wind_", "arriving into the wind");
  if (h) {
    for (StageReport& st : h->stages)
      if (st.name.rfind("heading_", 0) != 0) st.name = "heading_" + st.name;
    appendFailed(r, *h, "", "its arrival heading continued to the request's");
  }
  return r;
}

namespace {
/// planAscent's starts, one after the other while they fail in time: the guess (and, for a replan,
/// the warm start), the upwind guesses, the plan arriving into the wind. `trace`: whether the wind
/// continuation could not plan even in calm air (the request's bounds, not the jet, are what fails).
PlanResult planFromEachStart(const AirshipDynamics& model, const Scenario& scenario, const PlanOptions& opt,
                             PlanTrace& trace) {
  PlanResult r = planOnce(model, scenario, opt, nullptr, &trace);
  // A warm start that led nowhere (an old plan in a wind that has changed, from a state far off
  // it) is no reason to fail: the cold start from the guidance law gets the time that is left.
  if (opt.warm_start && failedInTime(r, opt, true)) {
    PlanOptions cold = opt;
    cold.warm_start.reset();
    cold.max_time_s = opt.max_time_s - r.solve_time_s;
    trace = PlanTrace{};
    r = after(r, planOnce(model, scenario, cold, nullptr, &trace, nullptr, true), "warm_",
              "from the guess after the warm start failed");
  }
  // A cold start from the ground that failed: again from each upwind guess (withUpwindGuesses),
  // then from a plan arriving into the wind (fromIntoWindArrival). Not when the wind continuation
  // could not plan even in calm air: there the request's own bounds are what the solver cannot
  // meet, not the jet's drift (an eastern bound of 5 km: it fails in seconds, docs/BENCHMARKS.md
  // "Failing fast").
  if (!failedInTime(r, opt, false) || !fromGroundRequest(scenario) || trace.calm_air_failed) return r;
  r = withUpwindGuesses(model, scenario, opt, std::move(r));
  if (!failedInTime(r, opt, false)) return r;
  return fromIntoWindArrival(model, scenario, opt, std::move(r));
}

/// `r`, a cold plan from the ground that failed from every start of planFromEachStart, planned
/// again in the time left as `related`, a request whose plan is a start for this one, from each of
/// those starts; a plan of it is then the warm start of the request itself (a replan's solve on the
/// requested grid) and verified against the request. Its stages follow `r`'s with `prefix`; the
/// request's solve from it keeps its names when it plans (the stages before it then prefixed
/// `direct_`), else follows them with a `from_` + `prefix` prefix. `what` names `related` in the
/// message.
PlanResult fromRelatedRequest(const AirshipDynamics& model, const Scenario& scenario, const PlanOptions& opt,
                              PlanResult r, const Scenario& related, const std::string& prefix,
                              const std::string& what) {
  PlanOptions cold = opt;
  cold.max_time_s = opt.max_time_s - r.solve_time_s;
  PlanTrace trace;
  PlanResult d = planFromEachStart(model, related, cold, trace);
  cold.max_time_s -= d.solve_time_s;
  std::optional<PlanResult> p;
  if (d.success && cold.max_time_s > 1.0) {
    cold.warm_start = shiftedWarmStart(d, scenario.boundary.initial);
    if (cold.warm_start) p = planOnce(model, scenario, cold);
  }
  if (p && p->success) {
    for (StageReport& st : r.stages) st.name = "direct_" + st.name;
    appendStages(r, d, prefix);
    return after(r, std::move(*p), "", "from a plan of " + what + ", after every start of the request's own failed");
  }
  appendFailed(r, d, prefix, what);
  if (p) appendFailed(r, *p, "from_" + prefix, "the request from its plan");
  return r;
}

/// How far (m) fromDisplacedStation moves the station, toward the start.
constexpr double kStationDisplacementM = 10.0;

/// fromRelatedRequest for the station moved kStationDisplacementM toward the start (inside the
/// airspace when both are), prefix `displaced_`. The solver's path to a plan in the jet stream
/// depends on its start in every digit: a station a few metres away is another path, not another
/// problem (docs/BENCHMARKS.md "A station ten metres away").
PlanResult fromDisplacedStation(const AirshipDynamics& model, const Scenario& scenario, const PlanOptions& opt,
                                PlanResult r) {
  const BoundaryConditions& bc = scenario.boundary;
  const Eigen::Vector3d station(bc.target_north_m, bc.target_east_m, bc.target_altitude_m);
  const Eigen::Vector3d start(bc.initial(kNorth), bc.initial(kEast), bc.initial(kAltitude));
  if ((start - station).norm() <= kStationDisplacementM) return r;
  const Eigen::Vector3d moved = station + kStationDisplacementM * (start - station).normalized();
  Scenario displaced = scenario;
  displaced.boundary.target_north_m = moved(0);
  displaced.boundary.target_east_m = moved(1);
  displaced.boundary.target_altitude_m = moved(2);
  std::ostringstream what;
  what << "the station moved " << kStationDisplacementM << " m toward the start";
  return fromRelatedRequest(model, scenario, opt, std::move(r), displaced, "displaced_", what.str());
}

/// fromRelatedRequest, for a request that weighs the control energy (eta > 0 in Eq. 23), for its
/// minimum-time twin (xi = 1, eta = 0), prefix `min_time_`. The twin has the request's constraints,
/// so its plan is a feasible start of the request, whose cost only moves it along them. In the
/// jet stream most energy-weighted requests that no start plans plan as their twin, and then
/// from its plan (docs/BENCHMARKS.md "The minimum-time twin").
PlanResult fromMinimumTimePlan(const AirshipDynamics& model, const Scenario& scenario, const PlanOptions& opt,
                               PlanResult r) {
  if (scenario.eta <= 0.0) return r;
  Scenario min_time = scenario;
  min_time.xi = 1.0;
  min_time.eta = 0.0;
  return fromRelatedRequest(model, scenario, opt, std::move(r), min_time, "min_time_",
                            "the request with no energy term (eta = 0)");
}

/// planAscent for a request with the gamma limit, or one without it that fromGammaLimitedPlan
/// does not take.
PlanResult planEachWay(const AirshipDynamics& model, const Scenario& scenario, const PlanOptions& opt) {
  PlanTrace trace;
  PlanResult r = planFromEachStart(model, scenario, opt, trace);
  // A request from the ground that failed from every start: from the plan of its minimum-time
  // twin when it weighs the energy, then from that of a station 10 m away. Not a replan (its
  // controller keeps its plan and asks again), nor where even calm air failed.
  if (opt.warm_start || !failedInTime(r, opt, false) || !fromGroundRequest(scenario) || trace.calm_air_failed) return r;
  r = fromMinimumTimePlan(model, scenario, opt, std::move(r));
  if (!failedInTime(r, opt, false)) return r;
  return fromDisplacedStation(model, scenario, opt, std::move(r));
}

/// Whether a request without the gamma limit has a twin with it: its initial and terminal
/// flight-path angles inside the limit (validateScenario's test for a request with the limit).
bool hasGammaLimitedTwin(const Scenario& s) {
  const double limit = s.bounds.gamma_max_rad + 1e-12;
  return !s.gamma_limit && std::abs(s.boundary.initial(kGamma)) <= limit &&
         std::abs(s.boundary.target_gamma_rad) <= limit;
}

/// A request without the gamma limit (Eq. 26 only, `case1_free_gamma`) planned as its twin with
/// the limit (the thrust table's domain, constraints.gamma_max_deg), whose plan meets every
/// constraint of the request: verified against the request, returned with first_order_optimal
/// false (a first-order point of the twin, not of the request; its message says so) and the
/// twin's stages prefixed `gamma_limited_`. Without the limit the optimum climbs as steeply as a
/// bound lets it, toward vertical flight, where Eq. 9's heading rate (divided by V cos gamma) is
/// singular (our reading), and Ipopt converged from neither the guess nor the twin's plan for any
/// request we tried (docs/RESULTS.md "Variants").
PlanResult fromGammaLimitedPlan(const AirshipDynamics& model, const Scenario& scenario, const PlanOptions& opt) {
  Scenario limited = scenario;
  limited.gamma_limit = true;
  PlanResult r = planEachWay(model, limited, opt);
  for (StageReport& st : r.stages) st.name = "gamma_limited_" + st.name;
  r.scenario = scenario;
  std::ostringstream what;
  what << "planned with the gamma limit (+-" << rad2deg(scenario.bounds.gamma_max_rad) << " deg)";
  if (!r.success) {
    r.message = what.str() + ": " + r.message;
    return r;
  }
  r.verification = verifyPlan(model, scenario, r.schedule, r.steps, opt.tolerances);
  r.first_order_optimal = false;
  std::ostringstream msg;
  msg << what.str() << ", whose constraints include every one of this request's: " << r.verification.summary()
      << "; a first-order point of the request with the limit (residual " << r.kkt_residual << "), not of this one";
  r.message = msg.str();
  if (!r.verification.ok()) {
    r.success = false;
    r.status = PlanStatus::kVerificationFailed;
  }
  return r;
}
}  // namespace

PlanResult planAscent(const AirshipDynamics& model, const Scenario& scenario, const PlanOptions& opt) {
  return hasGammaLimitedTwin(scenario) ? fromGammaLimitedPlan(model, scenario, opt) : planEachWay(model, scenario, opt);
}

std::optional<WarmStart> shiftedWarmStart(const PlanResult& previous, const State& from, bool keep_mesh) {
  const Trajectory& tr = previous.trajectory;
  if (tr.size() < 2 || previous.schedule.times().size() < 2) return std::nullopt;
  // The step nearest to `from`, by horizontal distance plus ten times the altitude difference.
  std::size_t best = 0;
  double best_d = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < tr.size(); ++k) {
    const State& x = tr.states[k];
    const double d =
        std::hypot(x(kNorth) - from(kNorth), x(kEast) - from(kEast)) + 10.0 * std::abs(x(kAltitude) - from(kAltitude));
    if (d < best_d) best_d = d, best = k;
  }
  best = std::min(best, tr.size() - 2);
  double ts = tr.time_s[best];
  const std::vector<double>& nodes = previous.schedule.times();
  const auto nearest = std::min_element(nodes.begin(), nodes.end() - 1,
                                        [ts](double a, double b) { return std::abs(a - ts) < std::abs(b - ts); });
  const int left = static_cast<int>(nodes.end() - nearest);  // nodes from the nearest one to the end
  if (keep_mesh && left >= 3) {
    ts = *nearest;
    while (best > 0 && tr.time_s[best] > ts + 1e-9) --best;
    while (best + 2 < tr.size() && tr.time_s[best] < ts - 1e-9) ++best;
  }
  std::vector<double> t{0.0};
  std::vector<Control> u{previous.schedule.at(ts)};
  for (std::size_t k = 0; k < previous.schedule.times().size(); ++k)
    if (previous.schedule.times()[k] > ts + 1e-9) {
      t.push_back(previous.schedule.times()[k] - ts);
      u.push_back(previous.schedule.controls()[k]);
    }
  if (t.size() < 2) return std::nullopt;
  WarmStart w = startFrom(ControlSchedule(t, u), {});
  w.multipliers = previous.multipliers.shifted(ts);
  w.nodes = keep_mesh && left >= 3 ? left : 0;
  // The plan's heading is continuous (a helix turns it past 2 pi); the request's may be on another
  // branch (validateScenario wraps it to [0, 2 pi)): the remainder moves onto the branch of `from`.
  const double branch = branchShift(from(kHeading), tr.states[best](kHeading));
  for (std::size_t k = best; k < tr.size(); ++k) {
    w.states.time_s.push_back(tr.time_s[k] - ts);
    State x = tr.states[k];
    x(kHeading) += branch;
    w.states.states.push_back(k == best ? from : x);
    w.states.controls.push_back(tr.controls[k]);
  }
  return w;
}

}  // namespace ascent_planner
