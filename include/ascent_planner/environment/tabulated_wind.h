/// @file tabulated_wind.h
/// @brief A wind profile tabulated over altitude, interpolated without overshoot and with a
///        continuous first derivative.
#pragma once

#include <string>
#include <vector>

#include "ascent_planner/environment/wind_model.h"
#include "ascent_planner/math/monotone_cubic.h"

namespace ascent_planner {

/// Tabulated profile: levels of (altitude, east, north). Each component is a monotone cubic
/// (PCHIP) in altitude, so dW/dh is continuous and no spurious extremum appears between levels.
/// Outside the table the end value is held with zero slope.
class TabulatedWind final : public WindModel {
 public:
  /// @throws std::invalid_argument on fewer than two levels, sizes that differ, non-finite values
  ///         or altitudes that do not strictly increase.
  TabulatedWind(std::string name, std::vector<double> altitude_m, std::vector<double> east_mps,
                std::vector<double> north_mps);
  WindSample at(double altitude_m) const override;
  std::string name() const override { return "profile:" + name_; }
  double minAltitude() const { return east_.xMin(); }
  double maxAltitude() const { return east_.xMax(); }

 private:
  std::string name_;
  MonotoneCubic east_, north_;
};

}  // namespace ascent_planner
