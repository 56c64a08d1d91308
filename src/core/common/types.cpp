#include "ascent_planner/common/types.h"

#include <cmath>

namespace ascent_planner {

double wrapToPi(double angle_rad) {
  double a = std::fmod(angle_rad + kPi, 2.0 * kPi);
  if (a < 0.0) a += 2.0 * kPi;
  return a - kPi;
}

}  // namespace ascent_planner
