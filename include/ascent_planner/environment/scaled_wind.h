/// @file scaled_wind.h
/// @brief A wind field times a constant factor (the simulator's wind the plan did not know, jet
///        x1.2), and the blend of two wind fields (the planner's wind continuation: calm air or the
///        wind a replan's previous plan was made in -> the requested wind).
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

/// (1 - lambda) from + lambda to, values and altitude derivatives alike: lambda = 0 is `from`,
/// 1 is `to`.
class BlendedWind final : public WindModel {
 public:
  /// @throws std::invalid_argument for a null wind or a lambda that is not finite.
  BlendedWind(WindModelPtr from, WindModelPtr to, double lambda);
  WindSample at(double altitude_m) const override;
  std::string name() const override;

 private:
  WindModelPtr from_, to_;
  double lambda_;
};

/// The largest difference of two winds' components (m/s) on altitudes every step_m from h0_m to
/// h1_m: whether a replan's wind is the one its previous plan was made in.
double maxWindDifference(const WindModel& a, const WindModel& b, double h0_m, double h1_m, double step_m = 50.0);

}  // namespace ascent_planner
