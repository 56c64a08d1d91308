/// @file monotone_cubic.h
/// @brief Shape-preserving piecewise cubic Hermite interpolation (Fritsch-Carlson / PCHIP).
#pragma once

#include <vector>

namespace ascent_planner {

/// Value and first two derivatives of a 1-D interpolant at one abscissa.
struct CurveSample {
  double value = 0.0;
  double d1 = 0.0;  ///< first derivative
  double d2 = 0.0;  ///< second derivative (piecewise continuous)
};

/// Monotone piecewise cubic Hermite interpolant (Fritsch & Carlson 1980, the slopes of MATLAB's
/// pchip). The first derivative is continuous inside the data range, the curve never overshoots the
/// data between two levels, and outside the range it holds the end value with zero slope (at an end
/// point itself the slope is the one from inside).
class MonotoneCubic {
 public:
  MonotoneCubic() = default;
  /// @throws std::invalid_argument when fewer than two points are given, sizes differ, a value is
  ///         not finite, or x is not strictly increasing.
  MonotoneCubic(std::vector<double> x, std::vector<double> y);

  CurveSample evaluate(double x) const;
  bool empty() const { return x_.empty(); }
  double xMin() const { return x_.front(); }
  double xMax() const { return x_.back(); }
  const std::vector<double>& x() const { return x_; }
  const std::vector<double>& y() const { return y_; }
  /// dy/dx at each abscissa (inside the range; evaluate() reports zero slope outside it).
  const std::vector<double>& slopes() const { return slope_; }

 private:
  std::vector<double> x_, y_, slope_;
};

}  // namespace ascent_planner
