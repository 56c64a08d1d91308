/// @file cost.h
/// @brief The cost of Eq. 23, J = xi t_f + eta int 1/2 |u|^2 dt, with u = (Tr, alpha, phi) in
///        [0, 1] and radians (MODEL-NOTES), for controls linear in time between nodes.
#pragma once

#include "ascent_planner/common/types.h"
#include "ascent_planner/dynamics/control_schedule.h"
#include "ascent_planner/problem/scenario.h"

namespace ascent_planner {

/// int over [0, dt] of 1/2 |u(t)|^2 for u linear from a to b: dt (|a|^2 + a.b + |b|^2) / 6, s.
inline double intervalEnergy(const Control& a, const Control& b, double dt) {
  return dt * (a.squaredNorm() + a.dot(b) + b.squaredNorm()) / 6.0;
}
/// Its gradients with respect to a and b (times dt; divide by dt for d/d(dt) use intervalEnergy/dt).
inline Control intervalEnergyGradientA(const Control& a, const Control& b, double dt) {
  return dt * (2.0 * a + b) / 6.0;
}
inline Control intervalEnergyGradientB(const Control& a, const Control& b, double dt) {
  return dt * (a + 2.0 * b) / 6.0;
}

/// The energy integral of a schedule (linear between its rows), s.
double controlEnergy(const ControlSchedule& schedule);

/// xi t_f + eta energy, s.
inline double cost(const Scenario& s, double final_time_s, double energy) {
  return s.xi * final_time_s + s.eta * energy;
}

}  // namespace ascent_planner
