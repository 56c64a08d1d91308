#include "ascent_planner/transcription/interval_rollout.h"

#include <stdexcept>

#include "ascent_planner/dynamics/rk4_integrator.h"

namespace ascent_planner {

void rolloutInterval(const AirshipDynamics& model, const State& x0, const Control& ua, const Control& ub, double dt,
                     const SegmentGrid& g, const VariableScales& sc, bool derivatives, IntervalRollout& out) {
  const int M = g.steps;
  out.x.resize(M + 1);
  out.u.resize(M + 1);
  out.x[0] = x0;
  out.u[0] = (1 - g.fraction(0)) * ua + g.fraction(0) * ub;
  if (derivatives) {
    out.S.resize(M + 1);
    out.S[0].setZero();
    out.S[0].leftCols<kStateDim>() = sc.state.asDiagonal();
  }
  const Eigen::DiagonalMatrix<double, kControlDim> D(sc.control);
  const double dt_dtime = sc.time / (g.intervals * g.steps_per_interval);  // d(dt)/d(t_f / time scale)
  Rk4StepJacobian J;
  for (int j = 0; j < M; ++j) {
    const double sa = g.fraction(j), sb = g.fraction(j + 1), sm = 0.5 * (sa + sb);
    const Control u_start = (1 - sa) * ua + sa * ub, u_mid = (1 - sm) * ua + sm * ub, u_end = (1 - sb) * ua + sb * ub;
    out.x[j + 1] = rk4Step(model, out.x[j], u_start, u_mid, u_end, dt, derivatives ? &J : nullptr);
    out.u[j + 1] = u_end;
    if (!out.x[j + 1].allFinite()) throw std::runtime_error("trajectory diverged (non-finite state)");
    if (!derivatives) continue;
    const LocalJacobian& S = out.S[j];
    LocalJacobian& Sn = out.S[j + 1];
    Sn.noalias() = J.dx * S;
    Sn.middleCols<kControlDim>(kLocalControlA).noalias() +=
        ((1 - sa) * J.du_start + (1 - sm) * J.du_mid + (1 - sb) * J.du_end) * D;
    Sn.middleCols<kControlDim>(kLocalControlB).noalias() += (sa * J.du_start + sm * J.du_mid + sb * J.du_end) * D;
    Sn.col(kLocalTime) += J.ddt * dt_dtime;
  }
}

}  // namespace ascent_planner
