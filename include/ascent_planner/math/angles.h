/// @file angles.h
/// @brief Angles read from inputs: plausibility and wrapping.
#pragma once

namespace ascent_planner {

/// Largest |angle| accepted from an input, rad. Beyond it a double no longer holds an angle to
/// better than 1e-10 rad once wrapped: such a value is a unit or data error, not a heading.
constexpr double kMaxInputAngleRad = 1.0e6;

/// The angle wrapped into [0, 2 pi) (headings are measured from north toward east).
double wrapToTwoPi(double angle_rad);

/// The whole turns (a multiple of 2 pi, rad) that put `angle_rad` on the branch nearest
/// `reference_rad`: angle + branchShift(reference, angle) is within pi of the reference.
double branchShift(double reference_rad, double angle_rad);

}  // namespace ascent_planner
