/// @file ascent_planner.h
/// @brief The optimal ascent (Sec. V): transcription, generic initial guess, coarse-to-fine
///        continuation, SLSQP and the independent verification, behind one call.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ascent_planner/dynamics/airship_dynamics.h"
#include "ascent_planner/dynamics/control_schedule.h"
#include "ascent_planner/dynamics/rk4_integrator.h"
#include "ascent_planner/dynamics/simulation.h"
#include "ascent_planner/nlp/nlp_solver.h"
#include "ascent_planner/planner/trajectory_verifier.h"
#include "ascent_planner/problem/scenario.h"
#include "ascent_planner/transcription/shooting_transcription.h"

namespace ascent_planner {

struct PlanOptions {
  SolverBackend backend = SolverBackend::kSlsqp;  ///< the NLP backend (`--solver`, `~solver`)
  int nodes = 41;              ///< control nodes of the final grid
  int min_total_steps = 1000;  ///< RK4 steps of the optimization, at least (see refine_steps_factor)
  int segments = 10;           ///< multiple-shooting segments (1: single shooting)
  /// TranscriptionOptions::aggregation_sharpness of the second phase (0: no smooth phase). The
  /// plan is first solved on the exact per-interval maxima, then, warm-started from that verified
  /// plan, on their KS envelope; the better verified plan is returned. 200: case 2 goes from 5.58 h
  /// (a stalled, non-stationary point) to 5.24 h at a KKT point, and cases 3-4 move off the
  /// minimum-time plan (docs/RESULTS.md); 50 is so conservative on the ground and at the gamma
  /// limit that case 1 ends in a 10.5 h local minimum.
  double aggregation_sharpness = 200.0;
  /// The converged plan is re-polished on refine_steps_factor x min_total_steps RK4 steps and
  /// returned on that grid (1: off). Measured on case 2: the 1000-step trajectory ends 2.9 km
  /// from a 4x-finer replay of its own controls, refined at 4x it still ends 62 m off (the thrust
  /// model's gamma clamp and the ISA layer joints make the flow only piecewise smooth, so RK4
  /// converges below 4th order); at 8x the replay stays within metres (docs/RESULTS.md). It costs
  /// a few evaluations on the fine grid.
  int refine_steps_factor = 8;
  /// Largest scaled constraint violation the feasibility polish aims for after each SLSQP stage.
  double polish_tolerance = 1e-9;
  /// SLSQP restarts from the polished point while it is still infeasible (each within max_time_s).
  int max_restarts = 4;
  /// With eta > 0 and no warm start, solve the minimum-time problem (eta = 0) first and start the
  /// requested cost from its verified plan.
  bool cost_continuation = true;
  /// First-order optimality residual (optimality_check.h) below which a verified point is taken
  /// as a KKT point; above it the smooth phase runs (without one, SLSQP restarts from the point).
  /// 0.05: case 1, a clean optimum, measures 0.026 on the exact maxima (they are not smooth, so the
  /// floor is not 0).
  double kkt_tolerance = 0.05;
  /// Screening (ShootingTranscription::screen) before every SLSQP start, with this margin in
  /// scaled units (50 m of altitude, 0.005 rad of gamma, 500 m of airspace, 0.05 m/s of climb).
  /// Off by default: on case 2 it took the exact-maxima solve from 5.67 h to 5.31 h but in ~50 s
  /// (first measurement); the smooth phase (aggregation_sharpness) now reaches 5.24 h without it.
  bool screen_constraints = false;
  double screen_margin = 0.05;
  int screen_max_count = 4000;  ///< individual path constraints at most
  /// Coarse-to-fine grids solved first (each warm-starts the next); nodes below `nodes` only.
  /// Empty by default: measured, an 11-node first stage led case 1 into a 4.59 h local minimum
  /// and case 2 off its path (docs/RESULTS.md).
  std::vector<int> continuation_nodes;
  /// Wall-clock limit of the whole plan. 180 s: case 4 (three phases) takes ~60-80 s on a 2-core VM.
  double max_time_s = 180.0;
  SolverOptions solver;  ///< tolerances (documented in nlp_solver.h)
  VerificationTolerances tolerances;
  /// Optional warm start (e.g. the previous plan when replanning): node times from 0 and controls.
  std::optional<ControlSchedule> warm_start;
  /// Progress of every major iteration; return false to cancel.
  std::function<bool(const IterationInfo&)> on_iteration;
};

/// One solve of the continuation.
struct StageReport {
  int nodes = 0;
  std::string status;
  int iterations = 0;
  int evaluations = 0;
  double final_time_s = 0.0;
  double solve_time_s = 0.0;
};

struct PlanResult {
  bool success = false;  ///< converged AND verified
  std::string status;    ///< solver status of the last stage, or a planner error
  std::string message;   ///< why, in words
  Scenario scenario;
  ControlSchedule schedule;  ///< node controls (physical units) at node times
  Trajectory trajectory;     ///< every RK4 step, re-integrated by the verifier
  VerificationReport verification;
  double final_time_s = 0.0;
  double energy = 0.0;               ///< int 1/2 |u|^2 dt, s (throttle, radians)
  double cost = 0.0;                 ///< xi t_f + eta energy, s
  double kkt_residual = 0.0;         ///< first-order optimality residual of the returned plan (0 = KKT point)
  bool first_order_optimal = false;  ///< kkt_residual <= PlanOptions::kkt_tolerance
  int nodes = 0;
  int steps = 0;
  int iterations = 0;  ///< summed over stages
  int evaluations = 0;
  int gradient_evaluations = 0;
  double solve_time_s = 0.0;
  std::vector<StageReport> stages;
};

/// A guess: controls at node times and the trajectory they were flown on (its states seed the
/// multiple-shooting segment starts).
struct InitialGuess {
  ControlSchedule controls;
  Trajectory flown;
};

/// The generic initial guess: a closed-loop climb flown by a simple guidance law on the model
/// itself (full throttle, angle of attack holding a climb angle, bank steering toward the target),
/// sampled at the nodes. The same law for every scenario; no per-case tuning.
InitialGuess initialGuess(const AirshipDynamics& model, const Scenario& scenario, int nodes);

/// Plans the ascent. Never throws for a bad problem: failures come back with success = false.
PlanResult planAscent(const AirshipDynamics& model, const Scenario& scenario, const PlanOptions& options,
                      NlpSolver* solver = nullptr);

}  // namespace ascent_planner
