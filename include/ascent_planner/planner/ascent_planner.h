/// @file ascent_planner.h
/// @brief The optimal ascent (Sec. V) behind one call: initial guess, the sparse NLP solve, the
///        refinement onto a finer integration grid and the independent verification.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "ascent_planner/dynamics/airship_dynamics.h"
#include "ascent_planner/dynamics/control_schedule.h"
#include "ascent_planner/dynamics/trajectory.h"
#include "ascent_planner/nlp/nlp_solver.h"
#include "ascent_planner/planner/trajectory_verifier.h"
#include "ascent_planner/problem/scenario.h"
#include "ascent_planner/transcription/timed_multipliers.h"

namespace ascent_planner {

/// A start for the solve: controls at times from 0 to its final time, and the states flown under
/// them (the shooting nodes are seeded from these).
struct WarmStart {
  ControlSchedule controls;
  Trajectory states;
  /// The multipliers on the same clock (a replan: the previous plan's, shiftedWarmStart); empty:
  /// Ipopt starts its duals from its own defaults.
  TimedMultipliers multipliers;
  /// >= 3: plan on the warm start's own node times (`controls`, uniform) instead of
  /// PlanOptions::nodes, at the options' RK4 steps per control interval: a replan on the previous
  /// plan's mesh, where its remainder (and its multipliers) is a near-solution; 0: the options' grid.
  int nodes = 0;
  /// The wind the warm start was planned in (the previous plan's model's). When it differs from
  /// the request's (a new wind estimate), the replan continues from this wind to the request's
  /// (a blend of the two, planAscent); null: the request's wind.
  WindModelPtr wind;
};

/// Iterations of Ipopt's solve of the requested grid from a solved point (a coarse solve's, a
/// continuation's last step's) at most, its re-screenings included, on grids of up to 1000 RK4
/// steps and 201 nodes (a finer grid's grow as its stages' time limits do, up to the 400 of any
/// other stage); a replan's solves have 150 as well. One that converges does so in a few dozen;
/// one that runs past this is stuck near feasible at the same t_f, and its point is polished and
/// verified as it is (docs/BENCHMARKS.md "The requested grid's iterations").
inline constexpr int kMaxRequestedGridIterations = 150;

/// Iterations at most of the retry of a cold coarse solve with its Hessian convexified far from
/// feasible (stage `<prefix>coarse_convexified`), from the same guess. One that converges does so
/// in a few dozen; one that runs past this is stuck near feasible, as the requested grid's solve
/// can be, and its point is a good start for the requested grid as it is (docs/BENCHMARKS.md "The
/// convexified retry's iterations").
inline constexpr int kMaxConvexifiedRetryIterations = 150;

/// Time of each stage of a plan at most, s, on grids of up to 1000 RK4 steps and 201 nodes (a finer
/// grid's limits grow with its steps and nodes), measured on the 2-core reference machine of
/// docs/BENCHMARKS.md.
/// Counted in the planning thread's CPU time (threadCpuSeconds), which on an idle machine is its
/// wall time; a loaded machine makes a stage take longer by the wall clock, and ends it sooner
/// only as far as the load slows the thread's own work (docs/BENCHMARKS.md "Stage limits in CPU
/// time"). A stage stopped by its own limit is a solve that did not converge: the plan goes on to
/// its next start or ends NOT_CONVERGED, unlike the plan's own max_time_s, a wall-clock limit
/// (TIMEOUT).
/// Set from code (PlanOptions::stage_time_limits, e.g. larger ones on a slower computer); not a key
/// of config/planner.yaml, a node parameter or a command-line flag.
struct StageTimeLimits {
  /// The coarse solve from the guess: one that converges does so in 1-5 s; one that takes longer
  /// is crawling (inertia corrections far from feasible), and the wind continuation is the
  /// better start.
  double coarse_s = 8.0;
  /// The same mid-flight, where no wind continuation follows: there one that converged took at
  /// most 2 s (9 of 9 in the closed loop's replans, docs/BENCHMARKS.md "Diverging solves"), and
  /// the failures that ran to 8 s kept a replanning controller (and a lockstep clock) waiting.
  double mid_flight_coarse_s = 4.0;
  /// One step of the wind continuation after its first solve (which has coarse_s).
  double continuation_step_s = 5.0;
  /// All the wind continuation's steps after its first solve.
  double continuation_s = 20.0;
  /// Ipopt's solve of the requested grid, its re-screenings included (SLSQP's, its whole plan, has
  /// only max_time_s): in five sweeps every one that led to a plan took at most 6 s (400
  /// iterations), a 201-node one 2.6 s; the ones that ran longer diverged (inertia corrections
  /// far from feasible, 0.1-0.6 s an iteration) and failed after 20 s and more
  /// (docs/BENCHMARKS.md "The requested grid's limit"). Stopped here near feasible, its point is
  /// polished and verified as an iteration limit's is; else NOT_CONVERGED, "the requested grid's
  /// solve limit", and the plan goes on to its next start.
  double solve_s = 10.0;
  /// Every stage of a warm-started plan (a replan from the previous plan): one that converges does
  /// so in a few seconds; one that does not (a wind that changed, Ipopt's restoration phase on
  /// 40,000 path rows) is cut short and the plan made again from the guess.
  double warm_s = 10.0;
};

/// The settings of a plan. The first six come from config/planner.yaml (loadPlannerDefaults in
/// io/planner_defaults.h, every key required), their one source for the command line, the node
/// and the launch file. Here the numbers are zeros that validate() rejects, so options that never
/// read the file fail loudly; backend and exact_hessian have no invalid value to start from.
struct PlanOptions {
  SolverBackend backend = SolverBackend::kIpopt;  ///< `solver`
  int nodes = 0;                                  ///< `nodes`: control nodes (nodes - 1 shooting intervals)
  int min_total_steps = 0;                        ///< `steps`: RK4 steps of the optimization, at least
  /// `refine`: the solved plan is polished and returned on refine_steps_factor x the
  /// optimization's RK4 steps (1: off); docs/RESULTS.md measures why the finer grid is needed.
  int refine_steps_factor = 0;
  double max_time_s = 0.0;  ///< `max_solve_time`: wall-clock limit of the whole plan, s
  /// `hessian`: Ipopt uses the Newton Hessian of the Lagrangian (true) or limited-memory BFGS.
  bool exact_hessian = true;
  /// The stages' own limits, in CPU time; larger ones on a slower computer.
  StageTimeLimits stage_time_limits;
  VerificationTolerances tolerances;
  /// A warm start (e.g. the previous plan shifted to the new start when replanning); otherwise
  /// the guidance-law guess of initial_guess.h. A warm-started plan that fails is planned again
  /// from the guess in the time left (its stages reported with a `warm_` prefix).
  std::optional<WarmStart> warm_start;
  /// Progress of every major iteration; return false to cancel the plan.
  std::function<bool(const IterationInfo&)> on_iteration;
};

/// The accepted range of each setting, shared by the defaults file, the node's parameters and
/// requests. Each returns "" for an accepted value, else why not, e.g. "must be in [3, 401] (got
/// 0)"; the caller prefixes the name it knows the setting by.
std::string checkNodes(int nodes);              ///< [3, 401]
std::string checkSteps(int steps, int nodes);   ///< [nodes - 1, 100000]: at least one step per interval
std::string checkRefine(int refine);            ///< [1, 64]
std::string checkMaxSolveTime(double seconds);  ///< (0, 3600] s
/// Every limit of StageTimeLimits in (0, 3600] s; "" or the first that is not, e.g. "solve_s must
/// be in (0, 3600] s (got 0)".
std::string checkStageTimeLimits(const StageTimeLimits& limits);
/// All of them. @throws std::invalid_argument "<field> <why>".
void validate(const PlanOptions& options);

/// How a plan ended.
enum class PlanStatus {
  kSuccess,             ///< converged and independently verified
  kInvalidRequest,      ///< the request or options were rejected before solving
  kNotConverged,        ///< the solver ended without a solution (infeasible, limits, failure)
  kVerificationFailed,  ///< the solver converged but the re-integrated trajectory fails Eqs. 25-26
  kTimeout,             ///< the wall-clock limit ended the plan
  kCancelled,           ///< the progress callback cancelled the plan
};
/// "SUCCESS", "INVALID_REQUEST", "NOT_CONVERGED", "VERIFICATION_FAILED", "TIMEOUT", "CANCELLED".
const char* toString(PlanStatus status);

/// One phase of a plan (solve, refine, ...), as reported to the user.
struct StageReport {
  /// "coarse", "coarse_limited_memory" and "coarse_monotone" (its calm-air retries),
  /// "coarse_convexified" (its retry from the ground in a wind: the Hessian convexified far from
  /// feasible),
  /// "wind_<lambda>" (the wind continuation; "wind_0_limited_memory" and "wind_0_monotone" its
  /// calm-air retries), "coarse_every_step" (from the ground, after the continuation's calm air:
  /// the coarse solve again with a shooting node at every RK4 step), "solve_screened" (a
  /// requested grid's solve with rows left out, solved again), "solve", "refine"; "warm_" first on
  /// a failed warm start, "direct_" on a failed plan that an upwind guess, the heading
  /// continuation or the displaced station planned again, "upwind_" on an upwind guess's failed or
  /// cancelled plan, "into_wind_" on the plan arriving into the wind that the heading continuation
  /// starts from, "heading_<lambda>" (the heading continuation: the arrival heading turned from
  /// into the wind, lambda = 0, to the request's, 1), "heading_" first on the stages after it when
  /// it did not plan, "min_time_" on the plan of the request's minimum-time twin (eta = 0),
  /// "displaced_" on the plan of the station moved 10 m toward the start, and "from_min_time_" /
  /// "from_displaced_" on the request's failed solve from such a plan (planAscent)
  std::string name;
  /// toString(SolverStatus) or the phase's own outcome: "REFINED" / "REFINE_FAILED" (refine),
  /// "IRREPRODUCIBLE" (a wind_<lambda> step that converged on a branch whose replay from the start
  /// ends more than 50 m from the station in part of the wind, 1 km in the whole wind: the
  /// continuation stopped there)
  std::string status;
  std::string detail;  ///< the backend's words or the reason
  int nodes = 0;
  int steps = 0;  ///< RK4 steps of the phase's grid
  /// Constraint rows of the phase's NLP: the defects, the terminal conditions and the path rows
  /// (a coarse grid's at every second RK4 step where its steps per interval are even, the
  /// requested grid's at every step)
  int rows = 0;
  int iterations = 0;
  double final_time_s = 0.0;
  double max_violation = 0.0;  ///< scaled, at the end of the phase
  double solve_time_s = 0.0;
};

/// Where a plan's time went, one line: "solve CONVERGED 17 it 0.59 s, violation 1e-09; refine ..."
/// (the node's log and the CLI's progress).
std::string stagesSummary(const std::vector<StageReport>& stages);

struct PlanResult {
  bool success = false;  ///< converged AND verified
  PlanStatus status = PlanStatus::kNotConverged;
  SolverStatus solver_status = SolverStatus::kNumericalFailure;  ///< of the main solve
  std::string message;                                           ///< why, in words
  Scenario scenario;
  SolverBackend backend = SolverBackend::kIpopt;
  ControlSchedule schedule;  ///< node controls (physical units) at node times
  /// The multipliers of the solve that made the plan, over its time (Ipopt plans; empty otherwise):
  /// a replan's warm start reads them (shiftedWarmStart).
  TimedMultipliers multipliers;
  Trajectory trajectory;  ///< every RK4 step, re-integrated by the verifier
  VerificationReport verification;
  double final_time_s = 0.0;
  double energy = 0.0;               ///< int 1/2 |u|^2 dt, s (throttle, radians)
  double cost = 0.0;                 ///< xi t_f + eta energy, s
  double kkt_residual = 0.0;         ///< first-order optimality residual of the solved NLP
  bool first_order_optimal = false;  ///< kkt_residual below the planner's tolerance
  int nodes = 0;
  int steps = 0;       ///< RK4 steps of the returned trajectory
  int iterations = 0;  ///< summed over stages
  int evaluations = 0;
  double solve_time_s = 0.0;
  std::vector<StageReport> stages;
};

/// Plans the ascent. Never throws for a bad request: failures come back with success = false, a
/// status and a message. A request from the ground whose plan fails (not converged, or not
/// reproduced by the verifier) with time left is planned again from each of its upwindGuesses in
/// turn, until one plans (docs/RESULTS.md "How the planner gets there", 6), then arriving into the
/// wind at the station and turned to the request's heading (7), then, from each of those starts,
/// for its minimum-time twin when it weighs the control energy (8), then for the station moved 10 m
/// toward the start (9), either plan the warm start of the request itself. A request without the
/// gamma limit is planned with it (10): that plan meets all of its constraints and is returned,
/// verified against it, with first_order_optimal false.
PlanResult planAscent(const AirshipDynamics& model, const Scenario& scenario, const PlanOptions& options);

/// The warm start of a replan from `from` (e.g. the state a tracking controller reports): the
/// remaining part of `previous` from its step nearest to `from` (position plus ten times the
/// altitude difference), with times shifted to start at 0, and its multipliers. With `keep_mesh`
/// and at least three of its nodes left, the remainder starts at the previous plan's node nearest
/// that step and keeps its node times (WarmStart::nodes): the replan solves the previous problem's
/// remainder from a new state (docs/BENCHMARKS.md, "Replanning"). Empty when the previous plan has
/// no trajectory.
std::optional<WarmStart> shiftedWarmStart(const PlanResult& previous, const State& from, bool keep_mesh = true);

}  // namespace ascent_planner
