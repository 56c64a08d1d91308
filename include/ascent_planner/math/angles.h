/// @file angles.h
/// @brief Angles read from inputs: plausibility and wrapping.
#pragma once

namespace ascent_planner {

/// Largest |angle| accepted from an input, rad. Beyond it a double no longer holds an angle to
/// better than 1e-10 rad once wrapped: such a value is a unit or data error, not a heading.
constexpr double kMaxInputAngleRad = 1.0e6;

/// The angle wrapped into [0, 2 pi) (headings are measured from north toward east).
double wrapToTwoPi(double angle_rad);

}  // namespace ascent_planner
