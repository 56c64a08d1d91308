#include "ascent_planner/transcription/multiple_shooting.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "ascent_planner/dynamics/simulation.h"
#include "ascent_planner/problem/cost.h"
#include "ascent_planner/problem/terminal_conditions.h"

namespace ascent_planner {

namespace {

/// Runs f(s) for every shooting segment s, in parallel (OpenMP), and rethrows the error of a
/// failed segment with its number (an exception must not leave an OpenMP region).
template <typename F>
void forEachSegment(int segments, F&& f) {
  std::string error;
#ifdef _OPENMP
#pragma omp parallel for schedule(static)
#endif
  for (int s = 0; s < segments; ++s) {
    try {
      f(s);
    } catch (const std::exception& e) {
#ifdef _OPENMP
#pragma omp critical
#endif
      error = "segment " + std::to_string(s) + ": " + e.what();
    }
  }
  if (!error.empty()) throw std::runtime_error(error);
}

/// The projection of symmetric `B` onto the positive semidefinite cone, the nearest such matrix in
/// the Frobenius norm: B's eigenvalues below 0 set to 0 (TranscriptionOptions::convexify_above_defect).
template <int D>
Eigen::Matrix<double, D, D> positiveSemidefinite(const Eigen::Matrix<double, D, D>& B) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, D, D>> es(B);
  return es.eigenvectors() * es.eigenvalues().cwiseMax(0.0).asDiagonal() * es.eigenvectors().transpose();
}

constexpr double kTimeScale = 1.0e4;  ///< s: t_f enters z as t_f / 10^4 s
/// s: t_f's box, from kMinFinalTime (or less: shortestFinalTime) to kMaxFinalTime.
constexpr double kMinFinalTime = 600.0, kMaxFinalTime = 2.0e5;
/// s: the box's lower end at the least (a request from the station to itself; RK4 steps > 0).
constexpr double kShortestFinalTime = 10.0;
/// m, m/s: the altitude spacing the wind is sampled at for its largest speed, and the margin
/// added for what the samples miss between them.
constexpr double kWindSampleM = 100.0, kWindSampleMarginMps = 5.0;

/// The lower end of t_f's box, s: kMinFinalTime, or less for a request that can end sooner. No
/// flight ends before its altitude change at the climb-rate bound (Eq. 26) nor before its
/// horizontal distance at the speed bound plus the strongest wind between the altitude bounds:
/// a mid-flight replan a few kilometres from the station arrives in 1-5 minutes, and a box at
/// 600 s would make it loiter (it then fails to converge, or returns a 600 s loop). The ascents,
/// whose climb alone takes longer, keep kMinFinalTime.
double shortestFinalTime(const AirshipDynamics& model, const Scenario& scenario) {
  const BoundaryConditions& bc = scenario.boundary;
  const ConstraintBounds& b = scenario.bounds;
  double wind = 0.0;
  for (double h = b.altitude_min_m;; h = std::min(h + kWindSampleM, b.altitude_max_m)) {
    const WindSample w = model.wind().at(h);
    wind = std::max(wind, std::hypot(w.east_mps, w.north_mps));
    if (h >= b.altitude_max_m) break;
  }
  const double climb = std::abs(bc.target_altitude_m - bc.initial(kAltitude)) / b.climb_rate_max_mps;
  const double reach = std::hypot(bc.target_north_m - bc.initial(kNorth), bc.target_east_m - bc.initial(kEast)) /
                       (b.speed_max_mps + wind + kWindSampleMarginMps);
  return std::min(kMinFinalTime, std::max({kShortestFinalTime, climb, reach}));
}
/// Terminal rows: gamma and heading in rad, positions in km (so 1e-9 is 1 micrometre).
constexpr double kTerminalRowScale[5] = {1.0, 1.0, 1000.0, 1000.0, 1000.0};
constexpr double kInf = std::numeric_limits<double>::infinity();
/// Forward-difference step of the Hessian blocks, in scaled units (the gradients are exact).
constexpr double kHessianStep = 1e-6;

}  // namespace

MultipleShooting::MultipleShooting(const AirshipDynamics& model, const Scenario& scenario,
                                   const TranscriptionOptions& o)
    : model_(model),
      scenario_(scenario),
      opt_(o),
      constraints_(scenario, model),
      nodes_(o.nodes),
      steps_(o.steps_per_interval) {
  if (nodes_ < 2) throw std::invalid_argument("nodes must be at least 2 (got " + std::to_string(nodes_) + ")");
  if (steps_ < 1) throw std::invalid_argument("steps per interval must be positive");
  seg_steps_ = o.steps_per_segment > 0 ? o.steps_per_segment : steps_;
  if (steps_ % seg_steps_ != 0)
    throw std::invalid_argument("steps per segment (" + std::to_string(seg_steps_) +
                                ") must divide the steps per control interval (" + std::to_string(steps_) + ")");
  if (opt_.path_rows == PathRows::kIntervalEnvelope && seg_steps_ != steps_)
    throw std::invalid_argument("interval envelopes need one shooting segment per control interval");
  stride_ = opt_.path_rows == PathRows::kEveryStep ? opt_.path_row_stride : 1;
  if (stride_ < 1 || seg_steps_ % stride_ != 0)
    throw std::invalid_argument("the path row stride (" + std::to_string(opt_.path_row_stride) +
                                ") must divide the steps per segment (" + std::to_string(seg_steps_) + ")");
  per_interval_ = steps_ / seg_steps_;
  const int N = intervals();
  segments_ = N * per_interval_;
  const ConstraintBounds& b = scenario_.bounds;
  scales_.state << 10.0, 0.1, 1.0, 1.0e4, 1.0e4, 1.0e4;
  scales_.control << 1.0, b.alpha_max_rad, b.bank_max_rad;
  scales_.time = kTimeScale;
  n_ = 3 * nodes_ + 1 + kStateDim * segments_;
  var_blocks_ = {
      {"controls", 0, 3 * nodes_}, {"final_time", timeCol(), 1}, {"states", stateCol(1), kStateDim * segments_}};
  const std::vector<PathConstraint>& pcs = constraints_.constraints();
  const bool every_step = opt_.path_rows == PathRows::kEveryStep;
  const int nc = static_cast<int>(pcs.size());
  if (!opt_.segment_rows.empty() &&
      (!every_step || opt_.segment_rows.size() != static_cast<std::size_t>(segments_) * nc))
    throw std::invalid_argument("segment_rows: one entry per segment and path constraint, every-step rows only");
  seg_rows_.resize(segments_);
  for (int s = 0; s < segments_; ++s)
    for (int c = 0; c < nc; ++c)
      if (opt_.segment_rows.empty() || opt_.segment_rows[s * nc + c]) seg_rows_[s].push_back(c);
  for (int c = 0; c < nc; ++c)
    if (pcs[c].state_index < 0) node_constraints_.push_back(c);

  // Variable bounds: the control bounds of Eq. 26 (C_I,7-12) on the nodes (controls are linear
  // between nodes, so they hold at every step), a box on t_f, and on the node states a loose box
  // that keeps the dynamics regular (V > 0, |gamma| < 80 deg), tightened with every step rows to
  // the path constraints that are a state component (they hold at the nodes as bounds).
  z_lo_.resize(n_);
  z_hi_.resize(n_);
  for (int i = 0; i < nodes_; ++i)
    for (const ControlBound& cb : constraints_.controlBounds()) {
      z_lo_(controlCol(i) + cb.index) = cb.lower / scales_.control(cb.index);
      z_hi_(controlCol(i) + cb.index) = cb.upper / scales_.control(cb.index);
    }
  z_lo_(timeCol()) = shortestFinalTime(model_, scenario_) / kTimeScale;
  z_hi_(timeCol()) = kMaxFinalTime / kTimeScale;
  State lo, hi;
  lo << 0.5, -deg2rad(80.0), -20 * kPi, b.north_min_m - 1e4, b.east_min_m - 1e4, b.altitude_min_m - 1000.0;
  hi << 2.0 * b.speed_max_mps, deg2rad(80.0), 20 * kPi, b.north_max_m + 1e4, b.east_max_m + 1e4,
      b.altitude_max_m + 1000.0;
  const auto lowerOf = [&](const PathConstraint& c) { return c.lower + (opt_.margins ? c.margin : 0.0); };
  const auto upperOf = [&](const PathConstraint& c) { return c.upper - (opt_.margins ? c.margin : 0.0); };
  if (every_step)
    for (const PathConstraint& c : pcs)
      if (c.state_index >= 0) {
        lo(c.state_index) = std::max(lo(c.state_index), lowerOf(c));
        hi(c.state_index) = std::min(hi(c.state_index), upperOf(c));
      }
  for (int k = 1; k <= segments_; ++k) {
    z_lo_.segment<kStateDim>(stateCol(k)) = lo.cwiseQuotient(scales_.state);
    z_hi_.segment<kStateDim>(stateCol(k)) = hi.cwiseQuotient(scales_.state);
  }

  // Rows: defects, terminal, path (intermediate steps of each segment, then the shooting nodes).
  row_terminal_ = kStateDim * segments_;
  row_path_ = row_terminal_ + 5;
  int intermediate = 0, at_nodes = 0;
  if (every_step) {
    for (int s = 0; s < segments_; ++s) {
      seg_row0_.push_back(row_path_ + intermediate);
      intermediate += rowSteps() * static_cast<int>(seg_rows_[s].size());
    }
    at_nodes = segments_ * static_cast<int>(node_constraints_.size());
  } else {
    for (int c = 0; c < static_cast<int>(pcs.size()); ++c) {
      if (std::isfinite(pcs[c].upper)) envelope_rows_.push_back({c, 1.0});
      if (std::isfinite(pcs[c].lower)) envelope_rows_.push_back({c, -1.0});
    }
    intermediate = segments_ * static_cast<int>(envelope_rows_.size());
  }
  row_node_path_ = row_path_ + intermediate;
  m_ = row_node_path_ + at_nodes;
  con_blocks_ = {{"defects", 0, row_terminal_}, {"terminal", row_terminal_, 5}, {"path", row_path_, m_ - row_path_}};
  c_lo_.setZero(m_);
  c_hi_.setZero(m_);
  if (every_step) {
    int r = row_path_;
    for (int s = 0; s < segments_; ++s)
      for (int q = 1; q <= rowSteps(); ++q)
        for (int c : seg_rows_[s]) {
          c_lo_(r) = lowerOf(pcs[c]) / pcs[c].scale;
          c_hi_(r++) = upperOf(pcs[c]) / pcs[c].scale;
        }
    for (int k = 1; k <= segments_; ++k)
      for (int c : node_constraints_) {
        c_lo_(r) = lowerOf(pcs[c]) / pcs[c].scale;
        c_hi_(r++) = upperOf(pcs[c]) / pcs[c].scale;
      }
  } else {
    c_lo_.tail(intermediate).setConstant(-kInf);
  }
  buildPattern();
  rollouts_.resize(segments_);
}

int MultipleShooting::pathRow(int s, int q, int c) const {
  const std::vector<int>& cs = seg_rows_[s];
  const auto it = std::find(cs.begin(), cs.end(), c);
  return it == cs.end() ? -1 : pathRow(s, q) + static_cast<int>(it - cs.begin());
}

std::vector<char> nearPathRows(const PathConstraintSet& set, const Trajectory& tr, int segments, double final_time_s,
                               double distance) {
  const std::vector<PathConstraint>& pcs = set.constraints();
  const int nc = static_cast<int>(pcs.size());
  std::vector<char> near(static_cast<std::size_t>(segments) * nc, 0);
  if (tr.controls.size() != tr.size() || !(final_time_s > 0.0)) return std::vector<char>(near.size(), 1);
  std::vector<char> seen(segments, 0);
  for (std::size_t k = 0; k < tr.size(); ++k) {
    // The step belongs to the segments it bounds (a node to both of its neighbours).
    const double u = tr.time_s[k] / final_time_s * segments;
    const int lo = static_cast<int>(std::floor(u - 1e-9)), hi = static_cast<int>(std::floor(u + 1e-9));
    for (int s = std::max(lo, 0); s <= std::min(hi, segments - 1); ++s) {
      seen[s] = 1;
      for (int c = 0; c < nc; ++c) {
        const PathConstraint& pc = pcs[c];
        const double g = set.evaluate(pc, tr.states[k], tr.controls[k], false).value;
        if (!std::isfinite(g) || g - pc.lower <= distance * pc.scale || pc.upper - g <= distance * pc.scale)
          near[s * nc + c] = 1;
      }
    }
  }
  for (int s = 0; s < segments; ++s)
    if (!seen[s]) std::fill(near.begin() + s * nc, near.begin() + (s + 1) * nc, 1);
  return near;
}

SegmentGrid MultipleShooting::grid(int s) const {
  SegmentGrid g;
  g.first_step = (s % per_interval_) * seg_steps_;
  g.steps = seg_steps_;
  g.steps_per_interval = steps_;
  g.intervals = intervals();
  return g;
}

std::array<int, kLocalDim> MultipleShooting::localColumns(int s) const {
  std::array<int, kLocalDim> cols;
  const int i = intervalOf(s);
  for (int k = 0; k < kStateDim; ++k) cols[kLocalState + k] = s == 0 ? -1 : stateCol(s) + k;
  for (int k = 0; k < kControlDim; ++k) {
    cols[kLocalControlA + k] = controlCol(i) + k;
    cols[kLocalControlB + k] = controlCol(i + 1) + k;
  }
  cols[kLocalTime] = timeCol();
  return cols;
}

void MultipleShooting::buildPattern() {
  // The fill order of evaluate() and hessian(): defects, terminal, intermediate path rows, node
  // path rows; within a row the local columns in order.
  auto addLocal = [&](int row, int s) {
    for (int c : localColumns(s))
      if (c >= 0) jac_.add(row, c);
  };
  for (int s = 0; s < segments_; ++s)
    for (int a = 0; a < kStateDim; ++a) {
      addLocal(kStateDim * s + a, s);
      jac_.add(kStateDim * s + a, stateCol(s + 1) + a);
    }
  for (int k = 0; k < 5; ++k) jac_.add(row_terminal_ + k, stateCol(segments_) + kTerminalStateIndex[k]);
  for (int s = 0, r = row_path_; s < segments_; ++s) {
    const int per_segment = opt_.path_rows == PathRows::kEveryStep ? rowSteps() * static_cast<int>(seg_rows_[s].size())
                                                                   : static_cast<int>(envelope_rows_.size());
    for (int k = 0; k < per_segment; ++k) addLocal(r++, s);
  }
  const std::vector<PathConstraint>& pcs = constraints_.constraints();
  int r = row_node_path_;
  for (int k = 1; k <= segments_ && opt_.path_rows == PathRows::kEveryStep; ++k)
    for (int c : node_constraints_) {
      for (int a = 0; a < kStateDim; ++a) jac_.add(r, stateCol(k) + a);
      if (pcs[c].control_dependent) {
        const int i = intervalOf(k - 1);
        for (int a = 0; a < kControlDim; ++a) jac_.add(r, controlCol(i) + a);
        for (int a = 0; a < kControlDim; ++a) jac_.add(r, controlCol(i + 1) + a);
      }
      ++r;
    }
  // Hessian: the lower triangle of each segment's local block, then of each node row's block
  // (its state and, if it depends on them, its interval's controls).
  auto addBlock = [&](const std::vector<int>& cols) {
    for (std::size_t k = 0; k < cols.size(); ++k)
      for (std::size_t l = 0; l <= k; ++l) hess_.add(std::max(cols[k], cols[l]), std::min(cols[k], cols[l]));
  };
  for (int s = 0; s < segments_; ++s) {
    std::vector<int> cols;
    for (int c : localColumns(s))
      if (c >= 0) cols.push_back(c);
    addBlock(cols);
  }
  for (int k = 1; k <= segments_ && opt_.path_rows == PathRows::kEveryStep && !node_constraints_.empty(); ++k) {
    std::vector<int> cols;
    for (int a = 0; a < kStateDim; ++a) cols.push_back(stateCol(k) + a);
    const int i = intervalOf(k - 1);
    for (int a = 0; a < kControlDim; ++a) cols.push_back(controlCol(i) + a);
    for (int a = 0; a < kControlDim; ++a) cols.push_back(controlCol(i + 1) + a);
    addBlock(cols);
  }
}

State MultipleShooting::nodeState(const Eigen::VectorXd& z, int node) const {
  if (node == 0) return scenario_.boundary.initial;
  return z.segment<kStateDim>(stateCol(node)).cwiseProduct(scales_.state);
}

State MultipleShooting::scaledDefect(const Eigen::VectorXd& z, int segment, const State& end) const {
  return (end - nodeState(z, segment + 1)).cwiseQuotient(scales_.state);
}

double MultipleShooting::finalTime(const Eigen::VectorXd& z) const { return z(timeCol()) * kTimeScale; }

std::vector<Control> MultipleShooting::nodeControls(const Eigen::VectorXd& z) const {
  std::vector<Control> u(nodes_);
  for (int i = 0; i < nodes_; ++i) u[i] = z.segment<kControlDim>(controlCol(i)).cwiseProduct(scales_.control);
  return u;
}

ControlSchedule MultipleShooting::schedule(const Eigen::VectorXd& z) const {
  const double tf = finalTime(z);
  std::vector<double> t(nodes_);
  for (int i = 0; i < nodes_; ++i) t[i] = tf * i / intervals();
  return ControlSchedule(t, nodeControls(z));
}

LocalVector MultipleShooting::localVariables(const Eigen::VectorXd& z, int s) const {
  const int i = intervalOf(s);
  LocalVector w;
  w.head<kStateDim>() = nodeState(z, s).cwiseQuotient(scales_.state);
  w.segment<kControlDim>(kLocalControlA) = z.segment<kControlDim>(controlCol(i));
  w.segment<kControlDim>(kLocalControlB) = z.segment<kControlDim>(controlCol(i + 1));
  w(kLocalTime) = z(timeCol());
  return w;
}

void MultipleShooting::rollout(const Eigen::VectorXd& z, bool derivatives) {
  const std::vector<Control> u = nodeControls(z);
  const double tf = finalTime(z);
  if (!(tf > 0.0) || !std::isfinite(tf)) throw std::runtime_error("final time must be positive and finite");
  const double dt = tf / totalSteps();
  forEachSegment(segments_, [&](int s) {
    const int i = intervalOf(s);
    rolloutInterval(model_, nodeState(z, s), u[i], u[i + 1], dt, grid(s), scales_, derivatives, rollouts_[s]);
  });
}

void MultipleShooting::evaluate(const Eigen::VectorXd& z, bool derivatives, NlpData& d) {
  const int N = intervals(), S = seg_steps_;
  if (derivatives && d.jacobian.size() != jac_.nnz())
    throw std::invalid_argument("MultipleShooting: derivatives need a data object made with them");
  rollout(z, derivatives);
  d.has_derivatives = derivatives;
  const std::vector<Control> u = nodeControls(z);
  const double tf = finalTime(z), dti = tf / N;
  const Eigen::Matrix<double, 1, kControlDim> cs = scales_.control.transpose();

  // Cost (Eq. 23) over t_ref (xi + eta / 2).
  const double js = 1.0 / (scenario_.xi + 0.5 * scenario_.eta);
  double energy = 0.0;
  if (derivatives) d.gradient.setZero();
  for (int i = 0; i < N; ++i) {
    energy += intervalEnergy(u[i], u[i + 1], dti);
    if (derivatives && scenario_.eta > 0.0) {
      const double w = js * scenario_.eta / kTimeScale;
      d.gradient.segment<kControlDim>(controlCol(i)) +=
          w * intervalEnergyGradientA(u[i], u[i + 1], dti).cwiseProduct(scales_.control);
      d.gradient.segment<kControlDim>(controlCol(i + 1)) +=
          w * intervalEnergyGradientB(u[i], u[i + 1], dti).cwiseProduct(scales_.control);
    }
  }
  d.objective = js * cost(scenario_, tf, energy) / kTimeScale;
  if (derivatives) d.gradient(timeCol()) = js * (scenario_.xi + scenario_.eta * energy / tf);

  int nz = 0;  // running index into the Jacobian values, in buildPattern() order
  auto putLocal = [&](int s, const LocalRow& row) {
    for (int k = s == 0 ? kLocalControlA : 0; k < kLocalDim; ++k) d.jacobian(nz++) = row(k);
  };
  // d(g(x_j, u_j) / scale)/d(local variables) at step j of segment s.
  auto pathRow = [&](int s, int j, const PathConstraint& c, const ConstraintValue& g) {
    const double f = grid(s).fraction(j);
    LocalRow row = g.dx * rollouts_[s].S[j];
    if (c.control_dependent) {
      row.segment<kControlDim>(kLocalControlA) += (1 - f) * g.du.cwiseProduct(cs);
      row.segment<kControlDim>(kLocalControlB) += f * g.du.cwiseProduct(cs);
    }
    return LocalRow(row / c.scale);
  };

  // Defects: continuity of each segment's end with the next shooting node.
  for (int s = 0; s < segments_; ++s) {
    d.constraints.segment<kStateDim>(kStateDim * s) = scaledDefect(z, s, rollouts_[s].x[S]);
    if (!derivatives) continue;
    const LocalJacobian& J = rollouts_[s].S[S];
    for (int a = 0; a < kStateDim; ++a) {
      putLocal(s, J.row(a) / scales_.state(a));
      d.jacobian(nz++) = -1.0;
    }
  }

  // Terminal conditions (Eq. 25) at the last node.
  const Eigen::Matrix<double, 5, 1> res = terminalResiduals(scenario_.boundary, nodeState(z, segments_));
  for (int k = 0; k < 5; ++k) {
    d.constraints(row_terminal_ + k) = res(k) / kTerminalRowScale[k];
    if (derivatives) d.jacobian(nz++) = scales_.state(kTerminalStateIndex[k]) / kTerminalRowScale[k];
  }

  // Path constraints (Eq. 26).
  const std::vector<PathConstraint>& pcs = constraints_.constraints();
  int r = row_path_;
  if (opt_.path_rows == PathRows::kEveryStep) {
    for (int s = 0; s < segments_; ++s)
      for (int j = stride_; j < S; j += stride_)
        for (int ci : seg_rows_[s]) {
          const PathConstraint& c = pcs[ci];
          const ConstraintValue g = constraints_.evaluate(c, rollouts_[s].x[j], rollouts_[s].u[j], derivatives);
          d.constraints(r++) = g.value / c.scale;
          if (derivatives) putLocal(s, pathRow(s, j, c, g));
        }
    for (int k = 1; k <= segments_; ++k) {  // at the shooting nodes: the nonlinear ones as rows
      const int i = intervalOf(k - 1);
      const double f = grid(k - 1).fraction(S);
      const State x = nodeState(z, k);
      const Control uk = (1 - f) * u[i] + f * u[i + 1];
      for (int ci : node_constraints_) {
        const PathConstraint& c = pcs[ci];
        const ConstraintValue g = constraints_.evaluate(c, x, uk, derivatives);
        d.constraints(r++) = g.value / c.scale;
        if (!derivatives) continue;
        for (int a = 0; a < kStateDim; ++a) d.jacobian(nz++) = g.dx(a) * scales_.state(a) / c.scale;
        if (c.control_dependent) {
          for (int a = 0; a < kControlDim; ++a) d.jacobian(nz++) = (1 - f) * g.du(a) * cs(a) / c.scale;
          for (int a = 0; a < kControlDim; ++a) d.jacobian(nz++) = f * g.du(a) * cs(a) / c.scale;
        }
      }
    }
  } else {
    // KS envelope per side over the segment's steps: max_j v_j + ln(sum_j exp(rho (v_j - max))) /
    // rho, v_j = side (g_j - bound) / scale; its gradient is the softmax-weighted sum.
    const double rho = opt_.envelope_sharpness;
    std::vector<double> v(S);
    for (int s = 0; s < segments_; ++s)
      for (const EnvelopeRow& er : envelope_rows_) {
        const PathConstraint& c = pcs[er.constraint];
        const double back = opt_.margins ? c.margin : 0.0;
        const double bound = er.side > 0 ? c.upper - back : c.lower + back;
        double top = -kInf;
        for (int j = 1; j <= S; ++j) {
          v[j - 1] =
              er.side * (constraints_.evaluate(c, rollouts_[s].x[j], rollouts_[s].u[j], false).value - bound) / c.scale;
          top = std::max(top, v[j - 1]);
        }
        double sum = 0.0;
        for (double vj : v) sum += std::exp(rho * (vj - top));
        d.constraints(r++) = top + std::log(sum) / rho;
        if (!derivatives) continue;
        LocalRow row = LocalRow::Zero();
        for (int j = 1; j <= S; ++j) {
          const double w = std::exp(rho * (v[j - 1] - top)) / sum;
          if (w > 1e-14)
            row +=
                (w * er.side) * pathRow(s, j, c, constraints_.evaluate(c, rollouts_[s].x[j], rollouts_[s].u[j], true));
        }
        putLocal(s, row);
      }
  }
  if (derivatives && nz != jac_.nnz())
    throw std::logic_error("MultipleShooting: Jacobian fill does not match its pattern");
}

LocalRow MultipleShooting::localLagrangianGradient(int s, const LocalVector& w, const Eigen::VectorXd& lambda,
                                                   IntervalRollout& ro) const {
  const int S = seg_steps_;
  const State x0 = w.head<kStateDim>().cwiseProduct(scales_.state);
  const Control ua = w.segment<kControlDim>(kLocalControlA).cwiseProduct(scales_.control);
  const Control ub = w.segment<kControlDim>(kLocalControlB).cwiseProduct(scales_.control);
  const double dt = w(kLocalTime) * kTimeScale / totalSteps();
  const SegmentGrid gr = grid(s);
  rolloutInterval(model_, x0, ua, ub, dt, gr, scales_, true, ro);
  LocalRow g = LocalRow::Zero();
  for (int a = 0; a < kStateDim; ++a) g += (lambda(kStateDim * s + a) / scales_.state(a)) * ro.S[S].row(a);
  const std::vector<PathConstraint>& pcs = constraints_.constraints();
  const Eigen::Matrix<double, 1, kControlDim> cs = scales_.control.transpose();
  int r = pathRow(s, 1);
  for (int j = stride_; j < S; j += stride_) {
    const double f = gr.fraction(j);
    for (int ci : seg_rows_[s]) {
      const double mu = lambda(r++);
      if (mu == 0.0) continue;
      const PathConstraint& c = pcs[ci];
      const ConstraintValue v = constraints_.evaluate(c, ro.x[j], ro.u[j], true);
      g += (mu / c.scale) * (v.dx * ro.S[j]);
      if (c.control_dependent) {
        g.segment<kControlDim>(kLocalControlA) += (mu / c.scale) * (1 - f) * v.du.cwiseProduct(cs);
        g.segment<kControlDim>(kLocalControlB) += (mu / c.scale) * f * v.du.cwiseProduct(cs);
      }
    }
  }
  return g;
}

void MultipleShooting::hessian(const Eigen::VectorXd& z, double sigma, const Eigen::VectorXd& lambda,
                               Eigen::VectorXd& values) {
  if (opt_.path_rows != PathRows::kEveryStep)
    throw std::logic_error("MultipleShooting: the Hessian is of every-step rows only (hasHessian)");
  const int N = intervals(), S = seg_steps_;
  using Block = Eigen::Matrix<double, kLocalDim, kLocalDim>;
  std::vector<Block> blocks(segments_, Block::Zero());
  std::vector<double> defects(segments_, 0.0);  // each segment's largest, scaled
  // Segment blocks: forward differences of the exact local Lagrangian gradient.
  forEachSegment(segments_, [&](int s) {
    IntervalRollout ro;
    const LocalVector w0 = localVariables(z, s);
    const LocalRow g0 = localLagrangianGradient(s, w0, lambda, ro);
    defects[s] = scaledDefect(z, s, ro.x[S]).cwiseAbs().maxCoeff();
    Block H = Block::Zero();
    for (int k = s == 0 ? kLocalControlA : 0; k < kLocalDim; ++k) {
      // North and east enter the dynamics and the constraints linearly: no curvature.
      if (k == kLocalState + kNorth || k == kLocalState + kEast) continue;
      LocalVector wp = w0;
      wp(k) += kHessianStep;
      H.row(k) = (localLagrangianGradient(s, wp, lambda, ro) - g0) / kHessianStep;
    }
    blocks[s] = 0.5 * (H + H.transpose());
  });
  // The energy term of the cost, exact (quadratic in the controls, linear in t_f per interval),
  // in the block of each interval's first segment.
  if (scenario_.eta > 0.0 && sigma != 0.0) {
    const double js = 1.0 / (scenario_.xi + 0.5 * scenario_.eta), tf = finalTime(z);
    const std::vector<Control> u = nodeControls(z);
    for (int i = 0; i < N; ++i) {
      Block& B = blocks[i * per_interval_];
      for (int c = 0; c < kControlDim; ++c) {
        const double cs = scales_.control(c), e = sigma * js * scenario_.eta / kTimeScale * tf / N * cs * cs;
        const int a = kLocalControlA + c, b = kLocalControlB + c;
        B(a, a) += e / 3.0;
        B(b, b) += e / 3.0;
        B(a, b) += e / 6.0;
        B(b, a) += e / 6.0;
        const double t = sigma * js * scenario_.eta / N * cs / 6.0;
        B(kLocalTime, a) += t * (2 * u[i](c) + u[i + 1](c));
        B(a, kLocalTime) += t * (2 * u[i](c) + u[i + 1](c));
        B(kLocalTime, b) += t * (u[i](c) + 2 * u[i + 1](c));
        B(b, kLocalTime) += t * (u[i](c) + 2 * u[i + 1](c));
      }
    }
  }
  const bool convexify = *std::max_element(defects.begin(), defects.end()) > opt_.convexify_above_defect;
  if (convexify) {
    // The first segment's state block is no variable (x_0 is given): not part of its projection.
    blocks[0].topRows<kStateDim>().setZero();
    blocks[0].leftCols<kStateDim>().setZero();
    forEachSegment(segments_, [&](int s) { blocks[s] = positiveSemidefinite(blocks[s]); });
  }
  values.resize(hess_.nnz());
  int nz = 0;
  for (int s = 0; s < segments_; ++s) {
    const std::array<int, kLocalDim> cols = localColumns(s);
    for (int k = 0; k < kLocalDim; ++k)
      for (int l = 0; l <= k; ++l)
        if (cols[k] >= 0 && cols[l] >= 0) values(nz++) = blocks[s](k, l);
  }
  // Node rows: central differences of their exact gradients over (x_k, u_i, u_i+1).
  if (opt_.path_rows == PathRows::kEveryStep && !node_constraints_.empty()) {
    const std::vector<PathConstraint>& pcs = constraints_.constraints();
    const std::vector<Control> u = nodeControls(z);
    using NodeBlock = Eigen::Matrix<double, 12, 12>;
    using NodeVec = Eigen::Matrix<double, 12, 1>;
    for (int k = 1; k <= segments_; ++k) {
      const int i = intervalOf(k - 1), r0 = row_node_path_ + (k - 1) * static_cast<int>(node_constraints_.size());
      const double f = grid(k - 1).fraction(S);
      NodeVec w0;
      w0 << z.segment<kStateDim>(stateCol(k)), z.segment<kControlDim>(controlCol(i)),
          z.segment<kControlDim>(controlCol(i + 1));
      auto gradient = [&](const NodeVec& w) {
        const State x = w.head<kStateDim>().cwiseProduct(scales_.state);
        const Control ua = w.segment<kControlDim>(6).cwiseProduct(scales_.control),
                      ub = w.segment<kControlDim>(9).cwiseProduct(scales_.control);
        const Control uk = (1 - f) * ua + f * ub;
        NodeVec g = NodeVec::Zero();
        for (std::size_t q = 0; q < node_constraints_.size(); ++q) {
          const PathConstraint& c = pcs[node_constraints_[q]];
          const double mu = lambda(r0 + static_cast<int>(q));
          if (mu == 0.0) continue;
          const ConstraintValue v = constraints_.evaluate(c, x, uk, true);
          g.head<kStateDim>() += (mu / c.scale) * v.dx.transpose().cwiseProduct(scales_.state);
          g.segment<kControlDim>(6) += (mu / c.scale) * (1 - f) * v.du.transpose().cwiseProduct(scales_.control);
          g.segment<kControlDim>(9) += (mu / c.scale) * f * v.du.transpose().cwiseProduct(scales_.control);
        }
        return g;
      };
      NodeBlock H;
      for (int q = 0; q < 12; ++q) {
        NodeVec wp = w0, wm = w0;
        wp(q) += kHessianStep;
        wm(q) -= kHessianStep;
        H.col(q) = (gradient(wp) - gradient(wm)) / (2 * kHessianStep);
      }
      H = (0.5 * (H + H.transpose())).eval();
      if (convexify) H = positiveSemidefinite(H);
      for (int a = 0; a < 12; ++a)
        for (int b = 0; b <= a; ++b) values(nz++) = H(a, b);
    }
  }
}

Eigen::VectorXd MultipleShooting::encode(const ControlSchedule& controls, double tf, const Trajectory* states) const {
  const int N = intervals();
  Eigen::VectorXd z(n_);
  const double tg = controls.endTime() - controls.startTime();
  for (int i = 0; i < nodes_; ++i)
    z.segment<kControlDim>(controlCol(i)) =
        controls.at(controls.startTime() + tg * i / N).cwiseQuotient(scales_.control);
  z(timeCol()) = tf / kTimeScale;
  Trajectory replay;
  if (!states) {  // no state guess: replay the controls from x0 on this grid, up to any divergence
    const Trajectory sim = simulate(model_, scenario_.boundary.initial, schedule(z), totalSteps());
    for (std::size_t k = 0; k < sim.size() && sim.states[k].allFinite(); ++k) {
      replay.time_s.push_back(sim.time_s[k]);
      replay.states.push_back(sim.states[k]);
    }
    states = &replay;
  }
  // Shooting node k at t_f k / K on the trajectory's clock (held at its end if it ends early).
  const double t0 = states->time_s.front(), t1 = states->time_s.back();
  for (int k = 1; k <= segments_; ++k) {
    const double t = std::min(t0 + tf * k / segments_, t1);
    const auto it = std::upper_bound(states->time_s.begin(), states->time_s.end(), t);
    const std::size_t q =
        std::min<std::size_t>(std::max<std::ptrdiff_t>(it - states->time_s.begin(), 1), states->size() - 1);
    const double ta = states->time_s[q - 1], tb = states->time_s[q];
    const double w = tb > ta ? std::clamp((t - ta) / (tb - ta), 0.0, 1.0) : 0.0;
    const State x = (1 - w) * states->states[q - 1] + w * states->states[q];
    z.segment<kStateDim>(stateCol(k)) = x.cwiseQuotient(scales_.state);
  }
  return z;
}

Eigen::VectorXd MultipleShooting::mapMultipliers(const MultipleShooting& from, const Eigen::VectorXd& l) const {
  if (from.segments_ != segments_ || from.nodes_ != nodes_ || from.opt_.path_rows != opt_.path_rows ||
      from.constraints_.constraints().size() != constraints_.constraints().size() || l.size() != from.m_)
    throw std::invalid_argument("mapMultipliers: the transcriptions differ in layout");
  Eigen::VectorXd out = Eigen::VectorXd::Zero(m_);
  out.head(row_path_) = l.head(from.row_path_);  // defects and terminal rows
  out.tail(m_ - row_node_path_) = l.tail(from.m_ - from.row_node_path_);
  if (opt_.path_rows != PathRows::kEveryStep) {
    out.segment(row_path_, row_node_path_ - row_path_) =
        l.segment(from.row_path_, from.row_node_path_ - from.row_path_);
    return out;
  }
  // Row step q of R + 1 intervals of a segment sits at the fraction q / (R + 1) of it; a
  // constraint the other grid leaves out of the segment starts at 0.
  const int R = rowSteps(), Rf = from.rowSteps();
  if (Rf < 1) return out;  // the other has no intermediate rows
  for (int s = 0; s < segments_; ++s)
    for (int q = 1; q <= R; ++q) {
      const int qf = std::clamp(static_cast<int>(std::lround(double(q) * (Rf + 1) / (R + 1))), 1, Rf);
      for (std::size_t k = 0; k < seg_rows_[s].size(); ++k) {
        const int rf = from.pathRow(s, qf, seg_rows_[s][k]);
        if (rf >= 0) out(pathRow(s, q) + static_cast<int>(k)) = l(rf) * double(Rf + 1) / (R + 1);
      }
    }
  return out;
}

namespace {
/// The kinds of TimedMultipliers' series: a base per block plus the component, the terminal
/// condition or the path constraint's index.
constexpr int kKindDefect = 0, kKindTerminal = 100, kKindPath = 200, kKindControl = 300, kKindFinalTime = 400,
              kKindState = 500;
}  // namespace

template <typename F>
void MultipleShooting::forEachTimedEntry(double t_f, F f) const {
  const int S = seg_steps_;
  const double h = t_f / totalSteps(), interval = t_f / intervals();
  for (int s = 0; s < segments_; ++s)
    for (int a = 0; a < kStateDim; ++a) f(true, kStateDim * s + a, kKindDefect + a, (s + 1) * S * h, 1.0);
  for (int k = 0; k < 5; ++k) f(true, row_terminal_ + k, kKindTerminal + k, t_f, 1.0);
  for (int s = 0; s < segments_; ++s)  // a row per stride_ steps: its multiplier over stride_ h of time
    for (int p = 1; p <= rowSteps(); ++p)
      for (std::size_t q = 0; q < seg_rows_[s].size(); ++q)
        f(true, pathRow(s, p) + static_cast<int>(q), kKindPath + seg_rows_[s][q], (s * S + p * stride_) * h,
          stride_ * h);
  for (int k = 1; k <= segments_; ++k)
    for (std::size_t q = 0; q < node_constraints_.size(); ++q)
      f(true, row_node_path_ + (k - 1) * static_cast<int>(node_constraints_.size()) + static_cast<int>(q),
        kKindPath + node_constraints_[q], k * S * h, stride_ * h);
  for (int i = 0; i < nodes_; ++i)
    for (int a = 0; a < kControlDim; ++a) f(false, controlCol(i) + a, kKindControl + a, i * interval, interval);
  f(false, timeCol(), kKindFinalTime, t_f, 1.0);
  for (int k = 1; k <= segments_; ++k)
    for (int a = 0; a < kStateDim; ++a) f(false, stateCol(k) + a, kKindState + a, k * S * h, stride_ * h);
}

TimedMultipliers MultipleShooting::timedMultipliers(const Eigen::VectorXd& z, const Eigen::VectorXd& rows,
                                                    const Eigen::VectorXd& lower, const Eigen::VectorXd& upper) const {
  TimedMultipliers m;
  if (opt_.path_rows != PathRows::kEveryStep || rows.size() != m_ || lower.size() != n_ || upper.size() != n_) return m;
  forEachTimedEntry(finalTime(z), [&](bool is_row, int i, int kind, double t, double unit) {
    if (is_row) {
      TimedMultipliers::add(m.rows, kind, t, rows(i) / unit);
    } else {
      TimedMultipliers::add(m.lower, kind, t, lower(i) / unit);
      TimedMultipliers::add(m.upper, kind, t, upper(i) / unit);
    }
  });
  // A constraint left out of a segment (segment_rows) had no multiplier there: zeros, so that
  // the series does not interpolate across the segment.
  const double h = finalTime(z) / totalSteps();
  for (int s = 0; s < segments_ && !allPathRows(); ++s)
    for (int c = 0; c < static_cast<int>(constraints_.constraints().size()); ++c)
      if (pathRow(s, 1, c) < 0)
        for (int p = 1; p <= rowSteps(); ++p)
          TimedMultipliers::add(m.rows, kKindPath + c, (s * seg_steps_ + p * stride_) * h, 0.0);
  m.sortByTime();  // a path constraint's node rows come after its intermediate ones
  return m;
}

bool MultipleShooting::readMultipliers(const TimedMultipliers& m, double final_time_s, Eigen::VectorXd& rows,
                                       Eigen::VectorXd& lower, Eigen::VectorXd& upper) const {
  if (opt_.path_rows != PathRows::kEveryStep || m.empty()) return false;
  rows.setZero(m_);
  lower.setZero(n_);
  upper.setZero(n_);
  forEachTimedEntry(final_time_s, [&](bool is_row, int i, int kind, double t, double unit) {
    if (is_row) {
      rows(i) = unit * TimedMultipliers::at(m.rows, kind, t);
    } else {
      lower(i) = unit * TimedMultipliers::at(m.lower, kind, t);
      upper(i) = unit * TimedMultipliers::at(m.upper, kind, t);
    }
  });
  return true;
}

std::vector<int> MultipleShooting::rowGroups() const {
  std::vector<int> g(m_, -1);
  if (opt_.path_rows != PathRows::kEveryStep) return g;
  const int nc = static_cast<int>(constraints_.constraints().size());
  for (int s = 0; s < segments_; ++s)
    for (int q = 1; q <= rowSteps(); ++q)
      for (std::size_t k = 0; k < seg_rows_[s].size(); ++k)
        g[pathRow(s, q) + static_cast<int>(k)] = s * nc + seg_rows_[s][k];
  return g;
}

Trajectory MultipleShooting::trajectory(const Eigen::VectorXd& z) const {
  const std::vector<Control> u = nodeControls(z);
  const double dt = finalTime(z) / totalSteps();
  Trajectory tr;
  tr.time_s.push_back(0.0);
  tr.states.push_back(scenario_.boundary.initial);
  tr.controls.push_back(u[0]);
  IntervalRollout ro;
  for (int s = 0; s < segments_; ++s) {
    const int i = intervalOf(s);
    rolloutInterval(model_, nodeState(z, s), u[i], u[i + 1], dt, grid(s), scales_, false, ro);
    for (int j = 1; j <= seg_steps_; ++j) {
      tr.time_s.push_back((s * seg_steps_ + j) * dt);
      tr.states.push_back(ro.x[j]);
      tr.controls.push_back(ro.u[j]);
    }
  }
  return tr;
}

}  // namespace ascent_planner
