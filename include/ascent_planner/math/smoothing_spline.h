/// @file smoothing_spline.h
/// @brief Least-squares cubic spline with uniform knots: a profile smoothed over a chosen scale,
///        with continuous first and second derivatives.
#pragma once

#include <vector>

#include "ascent_planner/math/monotone_cubic.h"

namespace ascent_planner {

/// The cubic spline with uniform knots (spacing at most `knot_spacing`, dividing [x_0, x_N] evenly)
/// closest in the least-squares sense, integral of (s(x) - p(x))^2 over [x_0, x_N], to the monotone
/// cubic p through the data. Fitting the interpolant instead of the rows weights the data by the
/// distance they cover, not by how densely they were sampled, and keeps the fit well posed where
/// the rows are sparser than the knots. Features shorter than about two knot spacings are removed;
/// the spline and its first two derivatives are continuous.
///
/// Outside [x_0, x_N] the slope decays linearly to zero over one knot spacing and the value is held
/// after that, so the first derivative stays continuous at the ends too (the held value differs
/// from the end value by half the end slope times the spacing).
class SmoothingSpline {
 public:
  SmoothingSpline() = default;
  /// @throws std::invalid_argument when knot_spacing is not positive and finite or `data` is empty.
  SmoothingSpline(const MonotoneCubic& data, double knot_spacing);

  CurveSample evaluate(double x) const;
  bool empty() const { return coeff_.empty(); }
  double xMin() const { return x0_; }
  double xMax() const { return x0_ + spacing_ * intervals_; }
  /// The knot spacing actually used, <= the requested one.
  double knotSpacing() const { return spacing_; }

 private:
  CurveSample inside(double x) const;

  double x0_ = 0.0, spacing_ = 0.0;
  int intervals_ = 0;
  std::vector<double> coeff_;  ///< B-spline coefficients, intervals_ + 3 of them
};

}  // namespace ascent_planner
