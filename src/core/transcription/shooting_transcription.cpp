#include "ascent_planner/transcription/shooting_transcription.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace ascent_planner {

namespace {
constexpr double kLengthScale = 1000.0;  // terminal position residuals in km
}

ShootingTranscription::ShootingTranscription(const AirshipDynamics& model, const Scenario& scenario,
                                             const TranscriptionOptions& o)
    : model_(model), scenario_(scenario), opt_(o), constraints_(scenario, model), nodes_(o.nodes) {
  if (o.nodes < 2) throw std::invalid_argument("nodes must be at least 2 (got " + std::to_string(o.nodes) + ")");
  if (o.min_total_steps < 1) throw std::invalid_argument("steps must be positive");
  if (o.segments < 1) throw std::invalid_argument("segments must be at least 1");
  steps_ = (o.min_total_steps + intervals() - 1) / intervals();
  const int S = std::min(o.segments, intervals());
  for (int s = 0; s < S; ++s) segment_start_.push_back(static_cast<int>(std::lround(double(s) * intervals() / S)));
  state_scale_ << 10.0, 0.1, 1.0, 1e4, 1e4, 1e4;
}

Control ShootingTranscription::controlScale() const {
  return Control(1.0, scenario_.bounds.alpha_max_rad, scenario_.bounds.bank_max_rad);
}

Eigen::VectorXd ShootingTranscription::lowerBounds() const {
  Eigen::VectorXd lb(numVariables());
  const ConstraintBounds& b = scenario_.bounds;
  for (int i = 0; i < nodes_; ++i) lb.segment<3>(3 * i) << b.throttle_min, -1.0, -1.0;
  lb(3 * nodes_) = opt_.min_final_time_s / opt_.time_scale_s;
  // Segment start states: loose boxes that keep the dynamics regular (V > 0, |gamma| < 80 deg);
  // the path constraints themselves are inequalities.
  State lo;
  lo << 0.5, -deg2rad(80.0), -20 * kPi, b.north_min_m - 1e4, b.east_min_m - 1e4, b.altitude_min_m - 1000.0;
  for (int s = 1; s < segments(); ++s) lb.segment<kStateDim>(stateColumn(s)) = lo.cwiseQuotient(state_scale_);
  return lb;
}

Eigen::VectorXd ShootingTranscription::upperBounds() const {
  Eigen::VectorXd ub(numVariables());
  const ConstraintBounds& b = scenario_.bounds;
  for (int i = 0; i < nodes_; ++i) ub.segment<3>(3 * i) << b.throttle_max, 1.0, 1.0;
  ub(3 * nodes_) = opt_.max_final_time_s / opt_.time_scale_s;
  State hi;
  hi << 2.0 * b.speed_max_mps, deg2rad(80.0), 20 * kPi, b.north_max_m + 1e4, b.east_max_m + 1e4,
      b.altitude_max_m + 1000.0;
  for (int s = 1; s < segments(); ++s) ub.segment<kStateDim>(stateColumn(s)) = hi.cwiseQuotient(state_scale_);
  return ub;
}

State ShootingTranscription::segmentStart(const Eigen::VectorXd& z, int s) const {
  if (s == 0) return scenario_.boundary.initial;
  return z.segment<kStateDim>(stateColumn(s)).cwiseProduct(state_scale_);
}

Eigen::VectorXd ShootingTranscription::encode(const std::vector<Control>& u, double tf,
                                              const Trajectory* states) const {
  if (static_cast<int>(u.size()) != nodes_) throw std::invalid_argument("encode: wrong number of node controls");
  Eigen::VectorXd z(numVariables());
  const Control cs = controlScale();
  for (int i = 0; i < nodes_; ++i) z.segment<3>(3 * i) = u[i].cwiseQuotient(cs);
  z(3 * nodes_) = tf / opt_.time_scale_s;
  if (segments() == 1) return z;
  Trajectory replay;
  if (!states) {  // no state guess: single-shooting replay of the controls
    for (int s = 1; s < segments(); ++s)
      z.segment<kStateDim>(stateColumn(s)) = scenario_.boundary.initial.cwiseQuotient(state_scale_);
    Eigen::VectorXd zs = z;
    ShootingTranscription single(model_, scenario_, [&] {
      TranscriptionOptions o = opt_;
      o.segments = 1;
      return o;
    }());
    replay = single.trajectory(zs.head(3 * nodes_ + 1));
    states = &replay;
  }
  const double t_end = states->time_s.back();
  for (int s = 1; s < segments(); ++s) {
    // State at the segment start, by linear interpolation in time (clamped to the data; a guess
    // that ends early holds its last state).
    const double t = t_end * segment_start_[s] / intervals();
    const auto it = std::upper_bound(states->time_s.begin(), states->time_s.end(), t);
    const std::size_t k =
        std::min<std::size_t>(std::max<std::ptrdiff_t>(it - states->time_s.begin(), 1), states->size() - 1);
    const double t0 = states->time_s[k - 1], t1 = states->time_s[k], w = t1 > t0 ? (t - t0) / (t1 - t0) : 0.0;
    const State x = (1 - w) * states->states[k - 1] + w * states->states[k];
    z.segment<kStateDim>(stateColumn(s)) = x.cwiseQuotient(state_scale_);
  }
  return z;
}

std::vector<Control> ShootingTranscription::nodeControls(const Eigen::VectorXd& z) const {
  std::vector<Control> u(nodes_);
  const Control s = controlScale();
  for (int i = 0; i < nodes_; ++i) u[i] = z.segment<3>(3 * i).cwiseProduct(s);
  return u;
}

ControlSchedule ShootingTranscription::schedule(const Eigen::VectorXd& z) const {
  const double tf = finalTime(z);
  std::vector<double> t(nodes_);
  for (int i = 0; i < nodes_; ++i) t[i] = tf * i / intervals();
  return ControlSchedule(t, nodeControls(z));
}

double ShootingTranscription::energy(const Eigen::VectorXd& z) const {
  const std::vector<Control> u = nodeControls(z);
  const double dt = finalTime(z) / intervals();
  double e = 0.0;
  for (int i = 0; i < intervals(); ++i)
    for (int c = 0; c < kControlDim; ++c) {
      const double a = u[i](c), b = u[i + 1](c);
      e += 0.5 * dt * (a * a + a * b + b * b) / 3.0;  // int over the interval of the linear segment squared
    }
  return e;
}

Trajectory ShootingTranscription::trajectory(const Eigen::VectorXd& z) const {
  const std::vector<Control> u = nodeControls(z);
  const double dt = finalTime(z) / totalSteps();
  Trajectory tr;
  tr.time_s.push_back(0.0);
  tr.states.push_back(scenario_.boundary.initial);
  tr.controls.push_back(u[0]);
  for (int s = 0; s < segments(); ++s) {
    State x = segmentStart(z, s);
    const int i1 = s + 1 < segments() ? segment_start_[s + 1] : intervals();
    for (int i = segment_start_[s]; i < i1; ++i)
      for (int j = 0; j < steps_; ++j) {
        const double sa = double(j) / steps_, sm = (j + 0.5) / steps_, sb = double(j + 1) / steps_;
        const Control ub = (1 - sb) * u[i] + sb * u[i + 1];
        x = rk4Step(model_, x, (1 - sa) * u[i] + sa * u[i + 1], (1 - sm) * u[i] + sm * u[i + 1], ub, dt);
        tr.time_s.push_back((i * steps_ + j + 1) * dt);
        tr.states.push_back(x);
        tr.controls.push_back(ub);
      }
  }
  return tr;
}

int ShootingTranscription::screen(const Eigen::VectorXd& z, double margin, int max_count) {
  const std::vector<PathConstraint>& types = constraints_.active();
  const int nc = static_cast<int>(types.size());
  individual_row_.assign(static_cast<std::size_t>(totalSteps()) * nc, -1);
  individual_count_ = 0;
  Trajectory tr;
  try {
    tr = trajectory(z);
  } catch (const std::exception&) {
    return 0;
  }
  for (int k = 0; k < totalSteps() && individual_count_ < max_count; ++k) {
    const State& x = tr.states[k + 1];  // the state at the end of step k
    if (!x.allFinite()) break;
    for (int c = 0; c < nc && individual_count_ < max_count; ++c) {
      const double v =
          constraints_.evaluate(types[c], x, tr.controls[k + 1], false).value / constraints_.scale(types[c]);
      if (v > -margin) individual_row_[k * nc + c] = individual_count_++;
    }
  }
  return individual_count_;
}

void ShootingTranscription::evaluate(const Eigen::VectorXd& z, bool grad, NlpEvaluation& out) {
  const int n = numVariables(), N = intervals(), M = steps_, tcol = 3 * nodes_, S = segments();
  const std::vector<PathConstraint>& types = constraints_.active();
  const int nc = static_cast<int>(types.size());
  const std::vector<Control> u = nodeControls(z);
  const Control cs = controlScale();
  const double tref = opt_.time_scale_s, tf = finalTime(z), dt = tf / (N * M);
  if (!(tf > 0.0) || !std::isfinite(tf)) throw std::invalid_argument("final time must be positive");
  const int n_defects = kStateDim * (S - 1);

  out.has_gradients = grad;
  const int m_agg = N * nc;
  const double rho = opt_.aggregation_sharpness;
  out.inequalities.setConstant(numInequalities(), -std::numeric_limits<double>::infinity());
  Eigen::VectorXd ks_sum;  // per aggregated row: sum_k exp(rho (g_k - running max))
  if (rho > 0.0) ks_sum.setZero(m_agg);
  out.equalities.setZero(numEqualities());
  if (grad) {
    out.gradient.setZero(n);
    out.equality_jacobian.setZero(numEqualities(), n);
    out.inequality_jacobian.setZero(numInequalities(), n);
  }

  // Cost (Eq. 23) with the energy integral exact for linear segments.
  double e = 0.0;
  const double dti = tf / N;
  for (int i = 0; i < N; ++i)
    for (int c = 0; c < kControlDim; ++c) {
      const double a = u[i](c), b = u[i + 1](c);
      e += 0.5 * dti * (a * a + a * b + b * b) / 3.0;
      if (grad) {
        out.gradient(3 * i + c) += scenario_.eta * 0.5 * dti * (2 * a + b) / 3.0 * cs(c) / tref;
        out.gradient(3 * (i + 1) + c) += scenario_.eta * 0.5 * dti * (a + 2 * b) / 3.0 * cs(c) / tref;
      }
    }
  // J / (t_ref (xi + eta/2)): O(1) whatever the weights (the energy rate is at most ~0.6 at full
  // throttle), so SLSQP's first steps and merit function see the same scale in every case.
  const double js = 1.0 / (scenario_.xi + 0.5 * scenario_.eta);
  out.objective = js * (scenario_.xi * tf + scenario_.eta * e) / tref;
  if (grad) {
    out.gradient.head(3 * nodes_) *= js;
    out.gradient(tcol) = js * (scenario_.xi + scenario_.eta * e / tf);  // d(J/tref)/d(tf/tref)
  }

  // Forward propagation of each segment with sensitivities Sx = dx/dz (6 x n). Within segment s
  // only its start-state columns, the columns of nodes already reached and t_f are non-zero.
  Eigen::Matrix<double, kStateDim, Eigen::Dynamic> Sx;
  Rk4StepJacobian J;
  const Eigen::DiagonalMatrix<double, 3> D(cs);
  State x;
  for (int s = 0; s < S; ++s) {
    const int i0 = segment_start_[s], i1 = s + 1 < S ? segment_start_[s + 1] : N;
    x = segmentStart(z, s);
    if (grad) {
      Sx.setZero(kStateDim, n);
      if (s > 0) Sx.middleCols<kStateDim>(stateColumn(s)) = state_scale_.asDiagonal();
    }
    for (int i = i0; i < i1; ++i) {
      const int c0 = 3 * i0, cw = 3 * (i + 2) - c0;  // node columns reached so far in this segment
      for (int j = 0; j < M; ++j) {
        const double sa = double(j) / M, sm = (j + 0.5) / M, sb = double(j + 1) / M;
        const Control ua = (1 - sa) * u[i] + sa * u[i + 1], um = (1 - sm) * u[i] + sm * u[i + 1],
                      ub = (1 - sb) * u[i] + sb * u[i + 1];
        x = rk4Step(model_, x, ua, um, ub, dt, grad ? &J : nullptr);
        if (!x.allFinite()) throw std::runtime_error("trajectory diverged (non-finite state)");
        if (grad) {
          Sx.middleCols(c0, cw) = (J.dx * Sx.middleCols(c0, cw)).eval();
          Sx.col(tcol) = (J.dx * Sx.col(tcol) + J.ddt * (tref / (N * M))).eval();
          if (s > 0)
            Sx.middleCols<kStateDim>(stateColumn(s)) = (J.dx * Sx.middleCols<kStateDim>(stateColumn(s))).eval();
          Sx.middleCols<3>(3 * i) += ((1 - sa) * J.du_start + (1 - sm) * J.du_mid + (1 - sb) * J.du_end) * D;
          Sx.middleCols<3>(3 * (i + 1)) += (sa * J.du_start + sm * J.du_mid + sb * J.du_end) * D;
        }
        // Path constraints at the end of this step: a screened pair has its own row, the others
        // feed their type's maximum over the interval.
        const int step = i * M + j;
        for (int c = 0; c < nc; ++c) {
          const int own = individual_row_.empty() ? -1 : individual_row_[step * nc + c];
          const int row = own >= 0 ? m_agg + own : i * nc + c;
          const double scale = constraints_.scale(types[c]);
          const ConstraintValue g = constraints_.evaluate(types[c], x, ub, grad);
          const double v = g.value / scale;
          // d(g / scale)/dz, added to the row with weight w.
          const auto add_gradient = [&](double w) {
            out.inequality_jacobian.row(row) += (w / scale) * (g.dx * Sx);
            if (g.du.squaredNorm() > 0.0) {
              out.inequality_jacobian.row(row).segment<3>(3 * i) +=
                  (w * (1 - sb) / scale) * g.du.cwiseProduct(cs.transpose());
              out.inequality_jacobian.row(row).segment<3>(3 * (i + 1)) +=
                  (w * sb / scale) * g.du.cwiseProduct(cs.transpose());
            }
          };
          if (own < 0 && rho > 0.0) {  // KS envelope: running max, rescaled sum and weighted gradient
            double& top = out.inequalities(row);
            double w = 1.0;
            if (v > top) {
              const double r = std::isinf(top) ? 0.0 : std::exp(rho * (top - v));
              ks_sum(row) *= r;
              if (grad) out.inequality_jacobian.row(row) *= r;
              top = v;
            } else {
              w = std::exp(rho * (v - top));
            }
            ks_sum(row) += w;
            if (grad && w > 1e-14) add_gradient(w);
          } else if (own >= 0 || v > out.inequalities(row)) {
            out.inequalities(row) = v;
            if (grad) {
              out.inequality_jacobian.row(row).setZero();
              add_gradient(1.0);
            }
          }
        }
      }
    }
    if (s + 1 < S) {  // continuity: end of segment s = start of segment s + 1
      const State next = segmentStart(z, s + 1);
      out.equalities.segment<kStateDim>(kStateDim * s) = (x - next).cwiseQuotient(state_scale_);
      if (grad) {
        out.equality_jacobian.middleRows<kStateDim>(kStateDim * s) = state_scale_.cwiseInverse().asDiagonal() * Sx;
        out.equality_jacobian.block<kStateDim, kStateDim>(kStateDim * s, stateColumn(s + 1)) -=
            Eigen::Matrix<double, kStateDim, kStateDim>::Identity();
      }
    }
  }

  // An interval whose steps are all screened leaves its maximum empty: a constant, inactive row.
  for (int r = 0; r < m_agg; ++r) {
    if (std::isinf(out.inequalities(r))) {
      out.inequalities(r) = -1.0;
    } else if (rho > 0.0) {
      out.inequalities(r) += std::log(ks_sum(r)) / rho;
      if (grad) out.inequality_jacobian.row(r) /= ks_sum(r);
    }
  }

  // Terminal conditions (Eq. 25) on the last segment's end.
  const BoundaryConditions& bc = scenario_.boundary;
  out.equalities.segment<5>(n_defects) << x(kGamma) - bc.target_gamma_rad,
      wrapToPi(x(kHeading) - bc.target_heading_rad), (x(kNorth) - bc.target_north_m) / kLengthScale,
      (x(kEast) - bc.target_east_m) / kLengthScale, (x(kAltitude) - bc.target_altitude_m) / kLengthScale;
  if (grad) {
    out.equality_jacobian.row(n_defects + 0) = Sx.row(kGamma);
    out.equality_jacobian.row(n_defects + 1) = Sx.row(kHeading);
    out.equality_jacobian.row(n_defects + 2) = Sx.row(kNorth) / kLengthScale;
    out.equality_jacobian.row(n_defects + 3) = Sx.row(kEast) / kLengthScale;
    out.equality_jacobian.row(n_defects + 4) = Sx.row(kAltitude) / kLengthScale;
  }
}

}  // namespace ascent_planner
