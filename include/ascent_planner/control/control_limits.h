/// @file control_limits.h
/// @brief Saturation of a command to the control bounds of Eq. 26 (C_I,7-12), shared by the
///        simulator and the tracking controller.
#pragma once

#include "ascent_planner/common/types.h"
#include "ascent_planner/problem/constraint_bounds.h"

namespace ascent_planner {

/// Which components a saturation clipped.
struct SaturationFlags {
  bool throttle = false;
  bool alpha = false;
  bool bank = false;
  bool any() const { return throttle || alpha || bank; }
};

/// Clips u to throttle_min <= Tr <= throttle_max, |alpha| <= alpha_max, |phi| <= bank_max.
/// @throws std::invalid_argument if a component is not finite (a command that cannot be clipped).
Control saturate(const Control& u, const ConstraintBounds& bounds, SaturationFlags* flags = nullptr);

}  // namespace ascent_planner
