#include "ascent_planner/math/angles.h"

#include <cmath>

#include "ascent_planner/common/types.h"

namespace ascent_planner {

double wrapToTwoPi(double angle_rad) {
  double a = std::fmod(angle_rad, 2.0 * kPi);
  if (a < 0.0) a += 2.0 * kPi;
  return a >= 2.0 * kPi ? 0.0 : a;  // fmod of a tiny negative angle plus 2 pi can round up to 2 pi
}

double branchShift(double reference_rad, double angle_rad) {
  return 2.0 * kPi * std::round((reference_rad - angle_rad) / (2.0 * kPi));
}

}  // namespace ascent_planner
