#include "ascent_planner/math/smoothing_spline.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/Cholesky>
#include <Eigen/Core>

namespace ascent_planner {

namespace {

/// The four uniform cubic B-splines that are non-zero on one knot interval, at local u in [0, 1],
/// with their first and second derivatives in u.
struct UniformBasis {
  double b[4], db[4], ddb[4];
  explicit UniformBasis(double u) {
    const double v = 1.0 - u, u2 = u * u, u3 = u2 * u;
    b[0] = v * v * v / 6.0;
    b[1] = (3.0 * u3 - 6.0 * u2 + 4.0) / 6.0;
    b[2] = (-3.0 * u3 + 3.0 * u2 + 3.0 * u + 1.0) / 6.0;
    b[3] = u3 / 6.0;
    db[0] = -0.5 * v * v;
    db[1] = 0.5 * (3.0 * u2 - 4.0 * u);
    db[2] = 0.5 * (-3.0 * u2 + 2.0 * u + 1.0);
    db[3] = 0.5 * u2;
    ddb[0] = v;
    ddb[1] = 3.0 * u - 2.0;
    ddb[2] = 1.0 - 3.0 * u;
    ddb[3] = u;
  }
};

// Four-point Gauss-Legendre rule on [0, 1]: exact for the degree-6 products of two cubics.
constexpr double kGaussNodes[4] = {0.0694318442029737, 0.3300094782075719, 0.6699905217924281, 0.9305681557970263};
constexpr double kGaussWeights[4] = {0.1739274225687269, 0.3260725774312731, 0.3260725774312731, 0.1739274225687269};

}  // namespace

SmoothingSpline::SmoothingSpline(const MonotoneCubic& data, double knot_spacing) {
  if (!std::isfinite(knot_spacing) || !(knot_spacing > 0.0))
    throw std::invalid_argument("SmoothingSpline: knot spacing must be positive and finite");
  if (data.empty()) throw std::invalid_argument("SmoothingSpline: no data");
  x0_ = data.xMin();
  const double span = data.xMax() - data.xMin();
  intervals_ = std::max(1, static_cast<int>(std::ceil(span / knot_spacing - 1e-9)));
  spacing_ = span / intervals_;
  const int m = intervals_ + 3;
  // Normal equations G c = r with G_jk = int B_j B_k dx and r_j = int B_j p dx, integrated exactly
  // on the pieces between consecutive knots and data abscissae (both are cubic on each piece).
  std::vector<double> breaks = data.x();
  for (int i = 0; i <= intervals_; ++i) breaks.push_back(x0_ + i * spacing_);
  std::sort(breaks.begin(), breaks.end());
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(m, m);
  Eigen::VectorXd r = Eigen::VectorXd::Zero(m);
  for (std::size_t k = 0; k + 1 < breaks.size(); ++k) {
    const double a = breaks[k], len = std::min(breaks[k + 1], xMax()) - a;
    if (!(len > 1e-12 * std::max(1.0, span))) continue;
    const int cell = std::min(intervals_ - 1, static_cast<int>(std::floor((a + 0.5 * len - x0_) / spacing_)));
    for (int q = 0; q < 4; ++q) {
      const double x = a + kGaussNodes[q] * len, w = kGaussWeights[q] * len;
      const UniformBasis B((x - x0_) / spacing_ - cell);
      const double p = data.evaluate(x).value;
      for (int i = 0; i < 4; ++i) {
        r(cell + i) += w * B.b[i] * p;
        for (int j = 0; j < 4; ++j) G(cell + i, cell + j) += w * B.b[i] * B.b[j];
      }
    }
  }
  const Eigen::VectorXd c = G.ldlt().solve(r);
  coeff_.assign(c.data(), c.data() + m);
}

CurveSample SmoothingSpline::inside(double x) const {
  const double t = (x - x0_) / spacing_;
  const int cell = std::min(intervals_ - 1, std::max(0, static_cast<int>(std::floor(t))));
  const UniformBasis B(t - cell);
  CurveSample s;
  for (int i = 0; i < 4; ++i) {
    s.value += coeff_[cell + i] * B.b[i];
    s.d1 += coeff_[cell + i] * B.db[i];
    s.d2 += coeff_[cell + i] * B.ddb[i];
  }
  s.d1 /= spacing_;
  s.d2 /= spacing_ * spacing_;
  return s;
}

CurveSample SmoothingSpline::evaluate(double x) const {
  if (coeff_.empty()) return {};
  const double lo = xMin(), hi = xMax(), L = spacing_;
  if (x >= lo && x <= hi) return inside(x);
  // Beyond an end: the end slope s decays linearly to zero over L, w = v + s (t - t^2 / (2 L)).
  const bool above = x > hi;
  const CurveSample e = inside(above ? hi : lo);
  const double t = std::min(std::abs(x - (above ? hi : lo)), L), dir = above ? 1.0 : -1.0;
  CurveSample s;
  s.value = e.value + dir * e.d1 * (t - t * t / (2.0 * L));
  s.d1 = e.d1 * (1.0 - t / L);
  s.d2 = t < L ? -dir * e.d1 / L : 0.0;
  return s;
}

}  // namespace ascent_planner
