/// @file equations_of_motion.h
/// @brief The point-mass equations of motion in relative wind axes (Eqs. 4, 7, 9), written once
///        for any scalar type so that the same code yields values and exact Jacobians.
#pragma once

#include <array>
#include <cmath>

#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>

#include "ascent_planner/math/polynomial.h"

namespace ascent_planner {

/// sin and cos of one angle, from one call of the math library: the equations below take each of
/// their four angles' pair once (written naively, 15 pairs per evaluation, each one libm call).
template <typename S>
struct SinCos {
  S sin, cos;
};
inline SinCos<double> sinCos(double x) { return {std::sin(x), std::cos(x)}; }
/// The same for a forward-mode AutoDiff scalar: the values' pair once, the derivatives as Eigen's
/// own sin and cos form them.
template <typename D>
SinCos<Eigen::AutoDiffScalar<D>> sinCos(const Eigen::AutoDiffScalar<D>& x) {
  using AD = Eigen::AutoDiffScalar<D>;
  const SinCos<double> v = sinCos(x.value());
  return {AD(v.sin, x.derivatives() * v.cos), AD(v.cos, x.derivatives() * (-v.sin))};
}

/// Environment and vehicle quantities that depend on the state only through h and gamma.
template <typename S>
struct LocalEnvironment {
  S density;      ///< rho(h), kg/m^3
  S total_mass;   ///< m_T(h) of Eq. 5, kg
  S wind_north;   ///< w_N(h), m/s
  S wind_east;    ///< w_E(h), m/s
  S dwind_north;  ///< dw_N/dh, 1/s
  S dwind_east;   ///< dw_E/dh, 1/s
  S max_thrust;   ///< T_max(h, gamma), N
};

/// Wind variation terms of Eq. 7 in wind axes: dW_I/dt|_w = C_h^w [wdot_N, wdot_E, 0]^T.
template <typename S>
struct WindVariation {
  S wx, wy, wz;
};

/// Eq. 7 (with MODEL-NOTES' reading of the split last term): wdot_N = (dw_N/dh) hdot and
/// likewise for east, projected on the wind axes of Eq. 1.
template <typename S>
WindVariation<S> windVariation(const S& speed, const SinCos<S>& gamma, const SinCos<S>& psi, const SinCos<S>& phi,
                               const LocalEnvironment<S>& env) {
  const S &cg = gamma.cos, &sg = gamma.sin, &cp = psi.cos, &sp = psi.sin, &cf = phi.cos, &sf = phi.sin;
  const S hdot = speed * sg;
  const S wn = env.dwind_north * hdot, we = env.dwind_east * hdot;
  return {wn * cg * cp + we * cg * sp, wn * (sf * sg * cp - cf * sp) + we * (sf * sg * sp + cf * cp),
          wn * (cf * sg * cp + sf * sp) + we * (cf * sg * sp - sf * cp)};
}
/// The same from the angles (rad).
template <typename S>
WindVariation<S> windVariation(const S& speed, const S& gamma, const S& psi, const S& phi,
                               const LocalEnvironment<S>& env) {
  return windVariation(speed, sinCos(gamma), sinCos(psi), sinCos(phi), env);
}

/// State derivative of Eqs. 4 and 9:
///   Vdot     = [(T cos a - D) - (mg - B) sin g] / m_T - wdot_wx
///   gammadot = [(T sin a + L) cos phi - (mg - B) cos g] / (m_T V) + (wdot_wz cos phi + wdot_wy sin phi) / V
///   psidot   = (T sin a + L) sin phi / (m_T V cos g) + (wdot_wz sin phi - wdot_wy cos phi) / (V cos g)
///   xdot = V cos g cos psi + w_N,  ydot = V cos g sin psi + w_E,  hdot = V sin g
/// with T = Tr T_max(h, g), L, D = q Vol^(2/3) C_L, C_D and q = rho V^2 / 2 (Eq. 11).
/// @param net_weight_n mg - B; @param area_m2 Vol^(2/3).
template <typename S>
Eigen::Matrix<S, 6, 1> equationsOfMotion(const Eigen::Matrix<S, 6, 1>& x, const Eigen::Matrix<S, 3, 1>& u,
                                         const LocalEnvironment<S>& env, double net_weight_n, double area_m2,
                                         const std::array<double, 5>& lift_coeff,
                                         const std::array<double, 5>& drag_coeff) {
  const S& V = x(0);
  const S& alpha = u(1);
  const SinCos<S> g = sinCos(x(1)), psi = sinCos(x(2)), a = sinCos(alpha), phi = sinCos(u(2));
  const S T = u(0) * env.max_thrust;
  const S qS = 0.5 * env.density * V * V * area_m2;
  const S L = qS * polynomial(lift_coeff, alpha), D = qS * polynomial(drag_coeff, alpha);
  const WindVariation<S> w = windVariation(V, g, psi, phi, env);
  const S &cg = g.cos, &sg = g.sin, &cf = phi.cos, &sf = phi.sin;
  const S normal = T * a.sin + L;
  Eigen::Matrix<S, 6, 1> xdot;
  xdot(0) = (T * a.cos - D - net_weight_n * sg) / env.total_mass - w.wx;
  xdot(1) = (normal * cf - net_weight_n * cg) / (env.total_mass * V) + (w.wz * cf + w.wy * sf) / V;
  xdot(2) = normal * sf / (env.total_mass * V * cg) + (w.wz * sf - w.wy * cf) / (V * cg);
  xdot(3) = V * cg * psi.cos + env.wind_north;
  xdot(4) = V * cg * psi.sin + env.wind_east;
  xdot(5) = V * sg;
  return xdot;
}

}  // namespace ascent_planner
