/// @file scaled_wind.h
/// @brief A wind field times a constant factor: the simulator's wind the plan did not know
///        (jet x1.2), and the planner's wind continuation (calm air -> the requested wind).
#pragma once

#include <string>

#include "ascent_planner/environment/wind_model.h"

namespace ascent_planner {

/// A wind field times a constant factor (values and altitude derivatives alike).
class ScaledWind final : public WindModel {
 public:
  /// @throws std::invalid_argument for a null base or a factor that is not finite.
  ScaledWind(WindModelPtr base, double factor);
  WindSample at(double altitude_m) const override;
  std::string name() const override;

 private:
  WindModelPtr base_;
  double factor_;
};

}  // namespace ascent_planner
