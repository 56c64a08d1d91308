/// @file multiple_shooting.h
/// @brief The optimal ascent (Eqs. 23-27) as a sparse NLP: direct multiple shooting with RK4
///        inside each shooting segment (the paper's integrator), controls linear in time between
///        control nodes and a free final time. A shooting node every control interval, or every
///        RK4 step (the fully lifted form, a direct transcription whose defects are RK4 steps).
#pragma once

#include <array>
#include <limits>
#include <vector>

#include "ascent_planner/dynamics/airship_dynamics.h"
#include "ascent_planner/dynamics/control_schedule.h"
#include "ascent_planner/dynamics/trajectory.h"
#include "ascent_planner/nlp/nlp_problem.h"
#include "ascent_planner/problem/path_constraints.h"
#include "ascent_planner/problem/scenario.h"
#include "ascent_planner/transcription/interval_rollout.h"
#include "ascent_planner/transcription/timed_multipliers.h"

namespace ascent_planner {

/// How the path constraints of Eq. 26 enter the NLP.
enum class PathRows {
  /// At every RK4 step: bounds on the node states for the constraints that are a state component,
  /// and one row per constraint per step otherwise (for sparse backends: Ipopt).
  kEveryStep,
  /// One row per constraint side per control interval: the Kreisselmeier-Steinhauser envelope of
  /// the scaled violation over the interval's steps, <= 0 (smooth, never below the maximum: a
  /// few hundred rows for dense backends such as SLSQP). Needs a node per control interval.
  kIntervalEnvelope,
};

struct TranscriptionOptions {
  int nodes = 0;               ///< control nodes (nodes - 1 control intervals)
  int steps_per_interval = 0;  ///< RK4 steps per control interval
  /// RK4 steps per shooting segment; divides steps_per_interval (0: one segment per control
  /// interval; 1: every step is a shooting node).
  int steps_per_segment = 0;
  PathRows path_rows = PathRows::kEveryStep;
  /// kEveryStep only: the intermediate path rows at every `path_row_stride`-th RK4 step of each
  /// segment (divides the segment's steps; 1: at every step). The nodes keep theirs either way.
  int path_row_stride = 1;
  /// kEveryStep only: whether path constraint c has its intermediate rows in shooting segment s,
  /// at [s * constraints + c] (nearPathRows); empty: every constraint in every segment. A
  /// constraint left out of a segment is not seen there by the solver (its node bounds and node
  /// rows stay): for a grid started near a known solution, with the constraint far from its bounds.
  std::vector<char> segment_rows;
  double envelope_sharpness = 200.0;  ///< KS sharpness in scaled units (kIntervalEnvelope only)
  /// Keep each path constraint PathConstraint::margin inside its bounds (the optimization's
  /// grids); false: the bounds themselves (the grid a plan is returned on).
  bool margins = true;
  /// kEveryStep only: MultipleShooting::hessian returns a convexified Hessian at a point whose
  /// largest defect, in the scaled units of the defect rows (s_x: 10 m/s, 0.1 rad, 1 rad, 10 km),
  /// exceeds this, and the exact one elsewhere (infinity, the default: exact everywhere; below 0:
  /// convexified everywhere). Convexified: each segment's block and each node's block of the
  /// Lagrangian's Hessian projected onto the positive semidefinite cone (its negative eigenvalues
  /// set to 0); their sum exceeds the exact Hessian by a positive semidefinite matrix. Far from
  /// feasible, where the exact one's negative curvature can end Ipopt's solve in a numerical
  /// failure, its steps mostly converge (the planner's StageLimits::convexified_retry); near a
  /// solution Newton's method needs the exact one to converge fast. The problem and its solutions
  /// are the same: only the steps change.
  double convexify_above_defect = std::numeric_limits<double>::infinity();
};

/// For TranscriptionOptions::segment_rows: whether trajectory `tr` (on the clock of a grid of
/// `segments` equal shooting segments over [0, final_time_s]) comes within `distance` scaled units
/// (PathConstraint::scale, e.g. 1 km of altitude, 0.1 rad of gamma) of a bound of each path
/// constraint in each segment; outside the trajectory's time span, true.
std::vector<char> nearPathRows(const PathConstraintSet& set, const Trajectory& tr, int segments, double final_time_s,
                               double distance);

/// Decision vector z, three blocks:
///  - "controls": (Tr_i, alpha_i / alpha_max, phi_i / phi_max) at control nodes i = 0..N;
///  - "final_time": t_f / 10^4 s;
///  - "states": x_k ./ s_x at shooting nodes k = 1..K (x_0 is the initial state of Eq. 24),
///    s_x = (10 m/s, 0.1 rad, 1 rad, 10 km, 10 km, 10 km).
/// Constraint blocks: "defects" (Phi_k(x_k, u_i, u_i+1, t_f) - x_k+1) ./ s_x = 0; "terminal"
/// Eq. 25 at x_K (gamma, wrapped heading in rad; north, east, altitude in km) = 0; "path" Eq. 26.
/// Cost: Eq. 23 over 10^4 s (xi + eta / 2), O(1) for every weighting. Each evaluation integrates
/// every segment once (in parallel where OpenMP is available) and every term reads that rollout.
class MultipleShooting final : public NlpProblem {
 public:
  /// @throws std::invalid_argument for fewer than 2 nodes, no steps, a segment length that does
  ///         not divide the interval, or a path row stride that does not divide the segment.
  MultipleShooting(const AirshipDynamics& model, const Scenario& scenario, const TranscriptionOptions& options);

  int numVariables() const override { return n_; }
  int numConstraints() const override { return m_; }
  const std::vector<NlpBlock>& variableBlocks() const override { return var_blocks_; }
  const std::vector<NlpBlock>& constraintBlocks() const override { return con_blocks_; }
  Eigen::VectorXd variableLower() const override { return z_lo_; }
  Eigen::VectorXd variableUpper() const override { return z_hi_; }
  Eigen::VectorXd constraintLower() const override { return c_lo_; }
  Eigen::VectorXd constraintUpper() const override { return c_hi_; }
  const SparsityPattern& jacobianPattern() const override { return jac_; }
  void evaluate(const Eigen::VectorXd& z, bool derivatives, NlpData& data) override;
  /// Every-step rows only: the Hessian of the Lagrangian, segment by segment (13 x 13 blocks over
  /// each segment's local variables, overlapping at shared controls and t_f), exact or convexified
  /// (TranscriptionOptions::convexify_above_defect).
  bool hasHessian() const override { return opt_.path_rows == PathRows::kEveryStep; }
  const SparsityPattern& hessianPattern() const override { return hess_; }
  void hessian(const Eigen::VectorXd& z, double sigma, const Eigen::VectorXd& lambda, Eigen::VectorXd& values) override;

  int nodes() const { return nodes_; }
  int intervals() const { return nodes_ - 1; }
  int stepsPerInterval() const { return steps_; }
  int totalSteps() const { return steps_ * intervals(); }
  int segments() const { return segments_; }
  const AirshipDynamics& model() const { return model_; }  ///< the model it integrates
  const Scenario& scenario() const { return scenario_; }
  const PathConstraintSet& constraints() const { return constraints_; }

  /// z from controls (any node times starting at 0, resampled at this grid's normalized times),
  /// a final time and, for the node states, a trajectory (interpolated at the node times; a
  /// trajectory that ends early holds its last state). Without one the controls are replayed
  /// from x_0 up to any divergence.
  Eigen::VectorXd encode(const ControlSchedule& controls, double final_time_s, const Trajectory* states) const;
  double finalTime(const Eigen::VectorXd& z) const;
  std::vector<Control> nodeControls(const Eigen::VectorXd& z) const;
  /// Node times t_i = t_f i / (nodes - 1) and the node controls.
  ControlSchedule schedule(const Eigen::VectorXd& z) const;
  /// Every RK4 step as the NLP sees it (each segment from its own start state).
  Trajectory trajectory(const Eigen::VectorXd& z) const;
  /// Constraint multipliers of another transcription of the same problem with the same nodes and
  /// segments (e.g. on a coarser integration grid) carried over to this one: defects, terminal and
  /// node rows one to one, every-step rows from the nearest row step of the same segment and
  /// constraint (scaled by the ratio of rows, so that the sum over a segment is kept). Variables
  /// and their bound multipliers are laid out alike and need no mapping.
  Eigen::VectorXd mapMultipliers(const MultipleShooting& from, const Eigen::VectorXd& multipliers) const;
  /// The multipliers of a solution z of this transcription (of its rows and of the lower and
  /// upper variable bounds, in SolverResult's convention) as functions of time, for a replan to
  /// start from; empty unless the path rows are every-step ones.
  TimedMultipliers timedMultipliers(const Eigen::VectorXd& z, const Eigen::VectorXd& rows, const Eigen::VectorXd& lower,
                                    const Eigen::VectorXd& upper) const;
  /// `m` read on this grid at final time `final_time_s` (rows, lower and upper bounds sized for
  /// this transcription; zeros where `m` has no series). Every-step path rows only, else false.
  bool readMultipliers(const TimedMultipliers& m, double final_time_s, Eigen::VectorXd& rows, Eigen::VectorXd& lower,
                       Eigen::VectorXd& upper) const;
  /// RK4 steps between two intermediate path rows (TranscriptionOptions::path_row_stride).
  int pathRowStride() const { return stride_; }
  /// Whether every path constraint has its intermediate rows in every segment.
  bool allPathRows() const { return opt_.segment_rows.empty(); }
  /// A group per row for the feasibility polish: the rows of one path constraint at the steps of
  /// one segment share a group (they are nearly dependent); -1 for every other row.
  std::vector<int> rowGroups() const;

 private:
  /// Calls f(is_row, index, kind, time_s, unit) for every row and variable at final time t_f:
  /// the layout timedMultipliers and readMultipliers share (kinds and units: timed_multipliers.h).
  template <typename F>
  void forEachTimedEntry(double t_f, F f) const;
  int controlCol(int node) const { return 3 * node; }
  int timeCol() const { return 3 * nodes_; }
  int stateCol(int node) const { return 3 * nodes_ + 1 + kStateDim * (node - 1); }  ///< shooting node >= 1
  int intervalOf(int segment) const { return segment / per_interval_; }
  /// Intermediate steps of a segment with path rows: j = stride_, 2 stride_, ... < seg_steps_.
  int rowSteps() const { return seg_steps_ / stride_ - 1; }
  /// The first row of intermediate row step q (1-based, at RK4 step q stride_) of segment s; its
  /// rows follow in the order of seg_rows_[s].
  int pathRow(int s, int q) const { return seg_row0_[s] + (q - 1) * static_cast<int>(seg_rows_[s].size()); }
  /// The row of constraint c at row step q of segment s, or -1 when the segment has none of c.
  int pathRow(int s, int q, int c) const;
  SegmentGrid grid(int segment) const;
  State nodeState(const Eigen::VectorXd& z, int node) const;
  /// Segment s's defect rows: its rollout's end `end` less the next node's state, in the scaled
  /// units s_x (the constraint values of evaluate, read by hessian's convexify_above_defect).
  State scaledDefect(const Eigen::VectorXd& z, int segment, const State& end) const;
  /// Columns of a segment's local variables (-1 where x_0 is fixed).
  std::array<int, kLocalDim> localColumns(int segment) const;
  LocalVector localVariables(const Eigen::VectorXd& z, int segment) const;
  /// Gradient over the local variables of sum_r lambda_r c_r for the rows a segment owns (its
  /// defects and intermediate path rows) at local variables w; `ro` is scratch.
  LocalRow localLagrangianGradient(int segment, const LocalVector& w, const Eigen::VectorXd& lambda,
                                   IntervalRollout& ro) const;
  void rollout(const Eigen::VectorXd& z, bool derivatives);
  void buildPattern();

  const AirshipDynamics& model_;
  Scenario scenario_;
  TranscriptionOptions opt_;
  PathConstraintSet constraints_;
  VariableScales scales_;
  int nodes_, steps_, seg_steps_, stride_ = 1, per_interval_, segments_, n_ = 0, m_ = 0;
  std::vector<NlpBlock> var_blocks_, con_blocks_;
  Eigen::VectorXd z_lo_, z_hi_, c_lo_, c_hi_;
  SparsityPattern jac_, hess_;
  int row_terminal_ = 0, row_path_ = 0, row_node_path_ = 0;
  std::vector<std::vector<int>> seg_rows_;  ///< per segment: the path constraints with intermediate rows
  std::vector<int> seg_row0_;               ///< per segment: its first intermediate path row
  std::vector<int> node_constraints_;       ///< path constraints with rows at the shooting nodes (nonlinear ones)
  /// Envelope rows of each control interval: (constraint, side = +1 upper / -1 lower).
  struct EnvelopeRow {
    int constraint;
    double side;
  };
  std::vector<EnvelopeRow> envelope_rows_;
  std::vector<IntervalRollout> rollouts_;  ///< the rollout of the last evaluation, per segment
};

}  // namespace ascent_planner
