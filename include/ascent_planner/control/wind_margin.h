/// @file wind_margin.h
/// @brief The airspace margin a first plan needs for a forecast wind that may be stronger or weaker
///        than forecast: the plan tracked by the time-varying LQR alone in the forecast scaled by
///        1 + sigma and 1 - sigma, and how far those flights cross the airspace's horizontal bounds.
#pragma once

#include "ascent_planner/control/tracking_controller.h"

namespace ascent_planner {

struct WindMargin {
  double margin_m = 0.0;  ///< PlanAscent's airspace_margin for the plan made again (0: none needed)
  /// The largest distance outside the horizontal box of Eq. 26 of the flights in the stronger and
  /// the weaker wind, m (0: inside).
  double stronger_excursion_m = 0.0, weaker_excursion_m = 0.0;
};

/// For each horizontal side of the airspace (north and east bounds of Eq. 26) that a flight of
/// `plan` tracked by the LQR alone (TrackingMode::kLqr with `options`, no replans, the command held
/// over `options.prediction_step_s`) crosses in the model's wind times 1 + sigma or 1 - sigma: the
/// plan's own slack to that bound plus how far the flight crosses it. A plan made that much inside
/// the airspace moves its track inward by as much as the flight overshot. The margin is the
/// largest over the sides and the two winds; 0 in calm air or when both flights stay inside. The
/// LQR alone drifts farther than a flight that replans, so the margin errs on the safe side.
/// @throws std::invalid_argument for sigma outside [0, 1) or a bad plan (TrackingLqr's).
WindMargin windMargin(std::shared_ptr<const AirshipDynamics> model, const Trajectory& plan, const Scenario& scenario,
                      const TrackingControllerOptions& options, double sigma);

}  // namespace ascent_planner
