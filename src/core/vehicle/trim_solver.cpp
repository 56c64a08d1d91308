#include "ascent_planner/vehicle/trim_solver.h"

#include <cmath>

#include <Eigen/Dense>

namespace ascent_planner {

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

}  // namespace ascent_planner
