#include "ascent_planner/math/monotone_cubic.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "hermite_basis.h"

namespace ascent_planner {

using detail::cellIndex;
using detail::checkGrid;
using detail::HermiteBasis;

MonotoneCubic::MonotoneCubic(std::vector<double> x, std::vector<double> y) : x_(std::move(x)), y_(std::move(y)) {
  checkGrid(x_, "MonotoneCubic");
  if (y_.size() != x_.size()) throw std::invalid_argument("MonotoneCubic: x and y sizes differ");
  for (double v : y_)
    if (!std::isfinite(v)) throw std::invalid_argument("MonotoneCubic: ordinate is not finite");
  const std::size_t n = x_.size();
  std::vector<double> h(n - 1), delta(n - 1);
  for (std::size_t k = 0; k + 1 < n; ++k) {
    h[k] = x_[k + 1] - x_[k];
    delta[k] = (y_[k + 1] - y_[k]) / h[k];
  }
  slope_.assign(n, 0.0);
  if (n == 2) {
    slope_[0] = slope_[1] = delta[0];
    return;
  }
  for (std::size_t k = 1; k + 1 < n; ++k) {
    if (delta[k - 1] * delta[k] <= 0.0) continue;  // local extremum: flat, no overshoot
    const double w1 = 2 * h[k] + h[k - 1], w2 = h[k] + 2 * h[k - 1];
    slope_[k] = (w1 + w2) / (w1 / delta[k - 1] + w2 / delta[k]);
  }
  // Shape-preserving three-point end slopes.
  auto endSlope = [](double h0, double h1, double d0, double d1) {
    double m = ((2 * h0 + h1) * d0 - h0 * d1) / (h0 + h1);
    if (m * d0 <= 0.0) return 0.0;
    if (d0 * d1 <= 0.0 && std::abs(m) > 3 * std::abs(d0)) return 3 * d0;
    return m;
  };
  slope_[0] = endSlope(h[0], h[1], delta[0], delta[1]);
  slope_[n - 1] = endSlope(h[n - 2], h[n - 3], delta[n - 2], delta[n - 3]);
}

CurveSample MonotoneCubic::evaluate(double xq) const {
  CurveSample s;
  if (x_.empty()) return s;
  if (xq < x_.front()) {
    s.value = y_.front();
    return s;
  }
  if (xq > x_.back()) {
    s.value = y_.back();
    return s;
  }
  const std::size_t k = cellIndex(x_, xq);
  const double hk = x_[k + 1] - x_[k];
  const HermiteBasis B((xq - x_[k]) / hk);
  const double c[4] = {y_[k], hk * slope_[k], y_[k + 1], hk * slope_[k + 1]};
  for (int i = 0; i < 4; ++i) {
    s.value += B.b[i] * c[i];
    s.d1 += B.db[i] * c[i];
    s.d2 += B.ddb[i] * c[i];
  }
  s.d1 /= hk;
  s.d2 /= hk * hk;
  return s;
}

}  // namespace ascent_planner
