/// @file shooting_transcription.h
/// @brief Direct shooting (Sec. IV.A): controls on a grid in normalized time tau = t/t_f, t_f a
///        decision variable (Eq. 27), RK4 propagation with exact forward sensitivities, single
///        shooting (segments = 1, the paper's method) or multiple shooting.
#pragma once

#include <vector>

#include "ascent_planner/dynamics/airship_dynamics.h"
#include "ascent_planner/dynamics/control_schedule.h"
#include "ascent_planner/dynamics/rk4_integrator.h"
#include "ascent_planner/dynamics/simulation.h"
#include "ascent_planner/dynamics/trajectory.h"
#include "ascent_planner/nlp/nlp_problem.h"
#include "ascent_planner/problem/path_constraints.h"
#include "ascent_planner/problem/scenario.h"

namespace ascent_planner {

struct TranscriptionOptions {
  int nodes = 41;              ///< control nodes (nodes - 1 intervals); controls linear between nodes
  int min_total_steps = 1000;  ///< at least this many RK4 steps in all (steps per interval rounded up)
  /// Shooting segments (each spans whole control intervals). 1 is the paper's single shooting;
  /// more segments cut the growth of sensitivities along a lightly damped 5-hour climb (see
  /// docs/RESULTS.md for the measurement behind the default).
  int segments = 10;
  /// Aggregation of each path constraint over the steps of a control interval, in scaled units
  /// (1 km of altitude, 10 m/s, 1 m/s of climb, 10 km of airspace, 0.1 rad of gamma). 0: the
  /// maximum (exact, but its arg-max jumps between steps, a kink SLSQP's line search stalls on).
  /// rho > 0: the Kreisselmeier-Steinhauser envelope KS = max + ln(sum_k exp(rho (g_k - max))) / rho,
  /// smooth and never below the maximum (KS <= 0 implies every step feasible), at most
  /// ln(steps) / rho above it: 200 gives <= 0.017 (0.1 deg of gamma, 17 m of altitude) for 25 steps.
  double aggregation_sharpness = 0.0;
  double time_scale_s = 1e4;  ///< t_f is optimized as t_f / time_scale_s
  double min_final_time_s = 600.0;
  double max_final_time_s = 2.0e5;
};

/// Decision vector z = [Tr_0, a_0/a_max, phi_0/phi_max, ..., Tr_N, a_N/a_max, phi_N/phi_max,
/// t_f/t_ref, x_1/s_x, ..., x_{S-1}/s_x] with x_s the state at the start of segment s and s_x the
/// state scales. Cost (Eq. 23) J = xi t_f + eta int 1/2 |u|^2 dt, exact for linear-in-time
/// controls, over t_ref (xi + eta / 2). Equalities: continuity of each segment's end with the next start, then
/// the terminal gamma, heading (wrapped to +-pi), north, east, altitude (Eq. 25; positions in km,
/// angles in rad). Inequalities: each path constraint's maximum (or its KS envelope) over the
/// integration steps of each control interval (Eq. 26 at every step, aggregated per interval),
/// over its scale.
class ShootingTranscription final : public NlpProblem {
 public:
  ShootingTranscription(const AirshipDynamics& model, const Scenario& scenario, const TranscriptionOptions& options);

  int numVariables() const override { return 3 * nodes_ + 1 + kStateDim * (segments() - 1); }
  int numEqualities() const override { return kStateDim * (segments() - 1) + 5; }
  int numInequalities() const override {
    return intervals() * static_cast<int>(constraints_.active().size()) + individual_count_;
  }
  Eigen::VectorXd lowerBounds() const override;
  Eigen::VectorXd upperBounds() const override;
  void evaluate(const Eigen::VectorXd& z, bool with_gradients, NlpEvaluation& out) override;

  int nodes() const { return nodes_; }
  int intervals() const { return nodes_ - 1; }
  int segments() const { return static_cast<int>(segment_start_.size()); }
  int stepsPerInterval() const { return steps_; }
  int totalSteps() const { return steps_ * intervals(); }

  /// Decision vector from node controls, t_f and a trajectory giving the segment start states
  /// (interpolated at the segment start times; nullptr: replay the controls from x0).
  Eigen::VectorXd encode(const std::vector<Control>& node_controls, double final_time_s,
                         const Trajectory* states = nullptr) const;
  double finalTime(const Eigen::VectorXd& z) const { return z(3 * nodes_) * opt_.time_scale_s; }
  std::vector<Control> nodeControls(const Eigen::VectorXd& z) const;
  /// Node times t_i = t_f i / (nodes - 1) and node controls.
  ControlSchedule schedule(const Eigen::VectorXd& z) const;
  /// State and control at every RK4 step as the NLP sees them (each segment from its own start).
  Trajectory trajectory(const Eigen::VectorXd& z) const;
  /// The energy integral int 1/2 |u|^2 dt (s) for linear-in-time controls.
  double energy(const Eigen::VectorXd& z) const;
  const PathConstraintSet& constraints() const { return constraints_; }

  /// Screening of the path constraints: every (step, constraint) pair whose scaled value at z is
  /// above -margin becomes an inequality of its own (smooth), and the per-interval maxima then
  /// cover only the remaining steps. Riding a bound for hours (case 1 at the gamma limit, the jet
  /// cases at the ground) otherwise makes the interval maximum switch its arg-max from one
  /// iterate to the next, and SLSQP's quasi-Newton model stalls. Call between solves only: it
  /// changes numInequalities(). Returns the number of individual constraints (at most max_count).
  int screen(const Eigen::VectorXd& z, double margin = 0.05, int max_count = 4000);

 private:
  Control controlScale() const;
  int stateColumn(int segment) const { return 3 * nodes_ + 1 + kStateDim * (segment - 1); }
  State segmentStart(const Eigen::VectorXd& z, int segment) const;

  const AirshipDynamics& model_;
  Scenario scenario_;
  TranscriptionOptions opt_;
  PathConstraintSet constraints_;
  int nodes_, steps_;
  std::vector<int> segment_start_;   ///< first interval of each segment
  std::vector<int> individual_row_;  ///< per (step, constraint): its own row, or -1 (aggregated)
  int individual_count_ = 0;
  State state_scale_;
};

}  // namespace ascent_planner
