#include "ascent_planner/vehicle/thrust_model.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "ascent_planner/common/types.h"

namespace ascent_planner {

ThrustModel::ThrustModel(const TrimSolver& trim, const ThrustTableParameters& g) : grid_(g) {
  if (!(g.altitude_step_m > 0.0) || !(g.gamma_step_deg > 0.0) || !(g.altitude_max_m > g.altitude_min_m) ||
      !(g.gamma_max_deg > g.gamma_min_deg))
    throw std::invalid_argument("thrust_table: steps must be positive and each maximum above its minimum");
  std::vector<double> hs, gs;
  const int nh = static_cast<int>(std::lround((g.altitude_max_m - g.altitude_min_m) / g.altitude_step_m)) + 1;
  const int ng = static_cast<int>(std::lround((g.gamma_max_deg - g.gamma_min_deg) / g.gamma_step_deg)) + 1;
  for (int i = 0; i < nh; ++i) hs.push_back(g.altitude_min_m + i * (g.altitude_max_m - g.altitude_min_m) / (nh - 1));
  for (int j = 0; j < ng; ++j)
    gs.push_back(deg2rad(g.gamma_min_deg + j * (g.gamma_max_deg - g.gamma_min_deg) / (ng - 1)));
  std::vector<double> f(nh * ng), fh(nh * ng), fg(nh * ng), fhg(nh * ng);
  const double dg = 1e-5;  // rad, central difference of the exact dT/dh for the cross derivative
  double v_row = 10.0, a_row = 0.03;
  for (int i = 0; i < nh; ++i) {
    double v = v_row, a = a_row;
    for (int j = 0; j < ng; ++j) {
      const TrimPoint p = trim.solve(hs[i], gs[j], v, a);
      const TrimPoint pp = trim.solve(hs[i], gs[j] + dg, p.speed_mps, p.alpha_rad);
      const TrimPoint pm = trim.solve(hs[i], gs[j] - dg, p.speed_mps, p.alpha_rad);
      if (!p.converged || !pp.converged || !pm.converged) {
        std::ostringstream os;
        os << "thrust_table: trim did not converge at h = " << hs[i] << " m, gamma = " << rad2deg(gs[j]) << " deg";
        throw std::runtime_error(os.str());
      }
      const int k = i * ng + j;
      f[k] = p.thrust_n;
      fh[k] = p.dthrust_dh;
      fg[k] = p.dthrust_dgamma;
      fhg[k] = (pp.dthrust_dh - pm.dthrust_dh) / (2 * dg);
      v = p.speed_mps;
      a = p.alpha_rad;
      if (j == 0) {
        v_row = v;
        a_row = a;
      }
    }
  }
  table_ = BicubicHermite(hs, gs, f, fh, fg, fhg);
}

ThrustSample ThrustModel::maxThrust(double h, double gamma) const {
  const SurfaceSample s = table_.evaluate(h, gamma);
  return {s.value, s.dx, s.dy};
}

}  // namespace ascent_planner
