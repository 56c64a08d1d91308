#include "ascent_planner/math/bicubic_hermite.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "hermite_basis.h"

namespace ascent_planner {

using detail::cellIndex;
using detail::checkGrid;
using detail::HermiteBasis;

BicubicHermite::BicubicHermite(std::vector<double> x, std::vector<double> y, std::vector<double> f,
                               std::vector<double> fx, std::vector<double> fy, std::vector<double> fxy)
    : x_(std::move(x)),
      y_(std::move(y)),
      f_(std::move(f)),
      fx_(std::move(fx)),
      fy_(std::move(fy)),
      fxy_(std::move(fxy)) {
  checkGrid(x_, "BicubicHermite x");
  checkGrid(y_, "BicubicHermite y");
  const std::size_t n = x_.size() * y_.size();
  if (f_.size() != n || fx_.size() != n || fy_.size() != n || fxy_.size() != n)
    throw std::invalid_argument("BicubicHermite: nodal arrays must have nx * ny entries");
}

SurfaceSample BicubicHermite::evaluate(double xq, double yq) const {
  SurfaceSample s;
  if (x_.empty()) return s;
  const bool clamp_x = xq < x_.front() || xq > x_.back();
  const bool clamp_y = yq < y_.front() || yq > y_.back();
  xq = std::clamp(xq, x_.front(), x_.back());
  yq = std::clamp(yq, y_.front(), y_.back());
  const std::size_t i = cellIndex(x_, xq), j = cellIndex(y_, yq);
  const double hx = x_[i + 1] - x_[i], hy = y_[j + 1] - y_[j];
  const HermiteBasis Bx((xq - x_[i]) / hx), By((yq - y_[j]) / hy);
  const std::size_t ny = y_.size();
  for (int a = 0; a < 2; ++a) {
    for (int b = 0; b < 2; ++b) {
      const std::size_t idx = (i + a) * ny + (j + b);
      // Corner a uses the value basis 2a (h00 or h01) and the slope basis 2a + 1 (h10 or h11).
      const int va = 2 * a, sa = 2 * a + 1, vb = 2 * b, sb = 2 * b + 1;
      const double coeff[4] = {f_[idx], hx * fx_[idx], hy * fy_[idx], hx * hy * fxy_[idx]};
      const int basis_x[4] = {va, sa, va, sa};
      const int basis_y[4] = {vb, vb, sb, sb};
      for (int t = 0; t < 4; ++t) {
        s.value += coeff[t] * Bx.b[basis_x[t]] * By.b[basis_y[t]];
        s.dx += coeff[t] * Bx.db[basis_x[t]] * By.b[basis_y[t]];
        s.dy += coeff[t] * Bx.b[basis_x[t]] * By.db[basis_y[t]];
      }
    }
  }
  s.dx = clamp_x ? 0.0 : s.dx / hx;
  s.dy = clamp_y ? 0.0 : s.dy / hy;
  return s;
}

}  // namespace ascent_planner
