#include "ascent_planner/control/control_limits.h"

#include <algorithm>
#include <stdexcept>

namespace ascent_planner {

Control saturate(const Control& u, const ConstraintBounds& b, SaturationFlags* flags) {
  if (!u.allFinite()) throw std::invalid_argument("command has a component that is not finite");
  const Control lo(b.throttle_min, -b.alpha_max_rad, -b.bank_max_rad);
  const Control hi(b.throttle_max, b.alpha_max_rad, b.bank_max_rad);
  const Control c = u.cwiseMax(lo).cwiseMin(hi);
  if (flags) {
    flags->throttle = c(kThrottle) != u(kThrottle);
    flags->alpha = c(kAlpha) != u(kAlpha);
    flags->bank = c(kBank) != u(kBank);
  }
  return c;
}

}  // namespace ascent_planner
