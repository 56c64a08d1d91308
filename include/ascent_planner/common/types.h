/// @file types.h
/// @brief State, control and index conventions shared by the whole core library.
///
/// State x = [V, gamma, psi, x_north, y_east, h] and control u = [Tr, alpha, phi] (Eq. 17 with the
/// throttle Tr in place of the thrust T, Sec. III.B). SI units and radians throughout.
#pragma once

#include <Eigen/Core>

namespace ascent_planner {

constexpr int kStateDim = 6;
constexpr int kControlDim = 3;

using State = Eigen::Matrix<double, kStateDim, 1>;
using Control = Eigen::Matrix<double, kControlDim, 1>;
using StateMatrix = Eigen::Matrix<double, kStateDim, kStateDim>;
using ControlMatrix = Eigen::Matrix<double, kStateDim, kControlDim>;

/// Index of each state component.
enum StateIndex : int { kSpeed = 0, kGamma = 1, kHeading = 2, kNorth = 3, kEast = 4, kAltitude = 5 };
/// Index of each control component.
enum ControlIndex : int { kThrottle = 0, kAlpha = 1, kBank = 2 };

constexpr double kPi = 3.14159265358979323846;
inline constexpr double deg2rad(double deg) { return deg * kPi / 180.0; }
inline constexpr double rad2deg(double rad) { return rad * 180.0 / kPi; }

/// Wraps an angle to [-pi, pi).
double wrapToPi(double angle_rad);

}  // namespace ascent_planner
