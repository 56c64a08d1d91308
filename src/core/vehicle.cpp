#include <cmath>
#include <sstream>
#include <stdexcept>

#include <Eigen/Dense>

#include "ascent_planner/common/types.h"
#include "ascent_planner/vehicle/aerodynamics.h"
#include "ascent_planner/vehicle/thrust_model.h"
#include "ascent_planner/vehicle/trim_solver.h"

namespace ascent_planner {

namespace {
CoefficientSample polynomial(const std::array<double, 5>& c, double a) {
  CoefficientSample s;
  for (int k = 4; k >= 0; --k) {
    s.dalpha = s.dalpha * a + s.value;
    s.value = s.value * a + c[k];
  }
  return s;
}
}  // namespace

Aerodynamics::Aerodynamics(const AerodynamicParameters& p, double volume_m3)
    : p_(p), area_m2_(std::cbrt(volume_m3 * volume_m3)) {}

CoefficientSample Aerodynamics::lift(double alpha_rad) const { return polynomial(p_.lift, alpha_rad); }
CoefficientSample Aerodynamics::drag(double alpha_rad) const { return polynomial(p_.drag, alpha_rad); }

TrimSolver::TrimSolver(const AirshipParameters& airship, const AerodynamicParameters& aero,
                       const AtmosphereParameters& atmosphere)
    : airship_(airship), aero_(aero, airship.volume_m3), atmosphere_(atmosphere) {}

TrimPoint TrimSolver::solve(double h, double gamma, double V, double alpha) const {
  const double P = airship_.propulsivePower(), W = airship_.netWeight(), S = aero_.referenceArea();
  const AtmosphereSample atm = atmosphere_.at(h);
  const double rho = atm.density_kgpm3;
  TrimPoint out;
  Eigen::Vector2d r;
  Eigen::Matrix2d J;
  auto evaluate = [&](double v, double a) {
    const double T = P / v, q = 0.5 * rho * v * v;
    const CoefficientSample cl = aero_.lift(a), cd = aero_.drag(a);
    r << T * std::cos(a) - q * S * cd.value - W * std::sin(gamma),
        T * std::sin(a) + q * S * cl.value - W * std::cos(gamma);
    J << -P / (v * v) * std::cos(a) - rho * v * S * cd.value, -T * std::sin(a) - q * S * cd.dalpha,
        -P / (v * v) * std::sin(a) + rho * v * S * cl.value, T * std::cos(a) + q * S * cl.dalpha;
  };
  for (out.iterations = 0; out.iterations < 100; ++out.iterations) {
    evaluate(V, alpha);
    if (r.cwiseAbs().maxCoeff() < 1e-9 * W) {
      out.converged = true;
      break;
    }
    Eigen::Vector2d step = -J.partialPivLu().solve(r);
    // Damping: keep the speed positive and the angle-of-attack step below 0.1 rad.
    double scale = 1.0;
    if (V + step(0) < 0.5 * V) scale = std::min(scale, 0.5 * V / std::abs(step(0)));
    if (std::abs(step(1)) > 0.1) scale = std::min(scale, 0.1 / std::abs(step(1)));
    V += scale * step(0);
    alpha += scale * step(1);
  }
  out.speed_mps = V;
  out.alpha_rad = alpha;
  out.thrust_n = P / V;
  // Implicit function theorem: dz/dp = -J^{-1} dr/dp for p = h, gamma.
  const CoefficientSample cl = aero_.lift(alpha), cd = aero_.drag(alpha);
  Eigen::Matrix<double, 2, 2> rp;
  rp << -0.5 * atm.ddensity_dh * V * V * S * cd.value, -W * std::cos(gamma),
      0.5 * atm.ddensity_dh * V * V * S * cl.value, W * std::sin(gamma);
  const Eigen::Matrix2d dz = -J.partialPivLu().solve(rp);
  out.dthrust_dh = -P / (V * V) * dz(0, 0);
  out.dthrust_dgamma = -P / (V * V) * dz(0, 1);
  return out;
}

TrimPoint TrimSolver::solveAtSpeed(double h, double gamma, double V) const {
  const double W = airship_.netWeight(), qS = 0.5 * atmosphere_.at(h).density_kgpm3 * V * V * aero_.referenceArea();
  TrimPoint out;
  out.speed_mps = V;
  double a = 0.05;
  // T(a) from the axial equation; Newton on the normal equation in alpha.
  auto residual = [&](double al, double& T) {
    T = (qS * aero_.drag(al).value + W * std::sin(gamma)) / std::cos(al);
    return T * std::sin(al) + qS * aero_.lift(al).value - W * std::cos(gamma);
  };
  for (out.iterations = 0; out.iterations < 60; ++out.iterations) {
    double T, T2;
    const double f = residual(a, T);
    if (std::abs(f) < 1e-9 * W) {
      out.converged = true;
      out.thrust_n = T;
      break;
    }
    const double d = 1e-7, df = (residual(a + d, T2) - f) / d;
    a -= f / df;
  }
  out.alpha_rad = a;
  return out;
}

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
