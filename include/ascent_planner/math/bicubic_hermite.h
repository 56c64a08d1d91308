/// @file bicubic_hermite.h
/// @brief Bicubic Hermite interpolation on a rectangular grid from nodal values and derivatives.
#pragma once

#include <vector>

namespace ascent_planner {

/// Value and gradient of a 2-D interpolant.
struct SurfaceSample {
  double value = 0.0;
  double dx = 0.0;
  double dy = 0.0;
};

/// Bicubic Hermite surface: on each cell the unique bicubic matching f, f_x, f_y and f_xy at the
/// four corners. With exact nodal derivatives the surface is C1 across cell edges (no kinks for a
/// line search to stall on) and fourth-order accurate. Queries outside the grid are clamped to it
/// (value held, the derivative across the clamped direction is zero).
class BicubicHermite {
 public:
  BicubicHermite() = default;
  /// Arrays are row-major with index i * ny + j for (x_i, y_j).
  /// @throws std::invalid_argument on inconsistent sizes or a non-increasing grid.
  BicubicHermite(std::vector<double> x, std::vector<double> y, std::vector<double> f, std::vector<double> fx,
                 std::vector<double> fy, std::vector<double> fxy);

  SurfaceSample evaluate(double x, double y) const;
  bool empty() const { return x_.empty(); }

 private:
  std::vector<double> x_, y_, f_, fx_, fy_, fxy_;
};

}  // namespace ascent_planner
