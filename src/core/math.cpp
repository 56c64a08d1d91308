#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "ascent_planner/common/types.h"
#include "ascent_planner/math/bicubic_hermite.h"
#include "ascent_planner/math/monotone_cubic.h"

namespace ascent_planner {

double wrapToPi(double angle_rad) {
  double a = std::fmod(angle_rad + kPi, 2.0 * kPi);
  if (a < 0.0) a += 2.0 * kPi;
  return a - kPi;
}

namespace {

/// Cubic Hermite basis functions on [0, 1] and their first two derivatives:
/// b[0] = h00, b[1] = h10, b[2] = h01, b[3] = h11.
struct HermiteBasis {
  double b[4], db[4], ddb[4];
  explicit HermiteBasis(double t) {
    const double t2 = t * t, t3 = t2 * t;
    b[0] = 2 * t3 - 3 * t2 + 1;
    b[1] = t3 - 2 * t2 + t;
    b[2] = -2 * t3 + 3 * t2;
    b[3] = t3 - t2;
    db[0] = 6 * t2 - 6 * t;
    db[1] = 3 * t2 - 4 * t + 1;
    db[2] = -6 * t2 + 6 * t;
    db[3] = 3 * t2 - 2 * t;
    ddb[0] = 12 * t - 6;
    ddb[1] = 6 * t - 4;
    ddb[2] = -12 * t + 6;
    ddb[3] = 6 * t - 2;
  }
};

/// Index k of the cell [x_k, x_{k+1}] containing xq (xq already inside the range).
std::size_t cellIndex(const std::vector<double>& x, double xq) {
  auto it = std::upper_bound(x.begin(), x.end(), xq);
  std::size_t k = static_cast<std::size_t>(std::distance(x.begin(), it));
  k = (k == 0) ? 0 : k - 1;
  return std::min(k, x.size() - 2);
}

void checkGrid(const std::vector<double>& x, const char* what) {
  if (x.size() < 2) throw std::invalid_argument(std::string(what) + ": needs at least two points");
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i])) throw std::invalid_argument(std::string(what) + ": value is not finite");
    if (i > 0 && !(x[i] > x[i - 1]))
      throw std::invalid_argument(std::string(what) + ": abscissae must be strictly increasing (index " +
                                  std::to_string(i) + ")");
  }
}

}  // namespace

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
  if (xq <= x_.front()) {
    s.value = y_.front();
    return s;
  }
  if (xq >= x_.back()) {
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
