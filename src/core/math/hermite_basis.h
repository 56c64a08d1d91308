// Internal helper (not installed): the cubic Hermite basis and grid lookups shared by the
// 1-D and 2-D interpolants.
#pragma once

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace ascent_planner {
namespace detail {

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
inline std::size_t cellIndex(const std::vector<double>& x, double xq) {
  auto it = std::upper_bound(x.begin(), x.end(), xq);
  std::size_t k = static_cast<std::size_t>(std::distance(x.begin(), it));
  k = (k == 0) ? 0 : k - 1;
  return std::min(k, x.size() - 2);
}

inline void checkGrid(const std::vector<double>& x, const char* what) {
  if (x.size() < 2) throw std::invalid_argument(std::string(what) + ": needs at least two points");
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i])) throw std::invalid_argument(std::string(what) + ": value is not finite");
    if (i > 0 && !(x[i] > x[i - 1]))
      throw std::invalid_argument(std::string(what) + ": abscissae must be strictly increasing (index " +
                                  std::to_string(i) + ")");
  }
}

}  // namespace detail
}  // namespace ascent_planner
