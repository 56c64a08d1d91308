/// @file tabulated_wind.h
/// @brief A wind profile tabulated over altitude: the levels' monotone cubic ("raw") and, for
///        planning, its least-squares spline over a vertical smoothing scale.
#pragma once

#include <string>
#include <vector>

#include "ascent_planner/environment/wind_model.h"
#include "ascent_planner/math/monotone_cubic.h"
#include "ascent_planner/math/smoothing_spline.h"

namespace ascent_planner {

/// Largest plausible horizontal wind component, m/s. The strongest jet-stream cores measured reach
/// about 120 m/s; a larger value is a unit or data error.
constexpr double kMaxPlausibleWindMps = 150.0;
/// Largest plausible profile altitude (magnitude), m: radiosondes burst at 30-40 km, and the
/// stratosphere ends near 50 km. A larger one is a unit or data error (and a profile spanning it
/// would smooth onto millions of knots).
constexpr double kMaxPlausibleAltitudeM = 100000.0;

/// What a profile's three arrays are called where it came from (messages name them).
struct WindProfileFields {
  std::string altitude = "altitude_m";
  std::string east = "east_mps";
  std::string north = "north_mps";
};

/// Checks a tabulated profile: at least two levels, as many east and north entries as altitudes,
/// every value finite, altitudes strictly increasing, every wind component within
/// +-kMaxPlausibleWindMps. The ROS node's ~wind_profile callback calls it with the message's names.
/// @throws std::invalid_argument naming the field and the entry, e.g. "wind_east[3] = 1e+300 m/s is
///         outside +-150 m/s".
void validateWindProfile(const std::vector<double>& altitude_m, const std::vector<double>& east_mps,
                         const std::vector<double>& north_mps, const WindProfileFields& fields = WindProfileFields());

/// Tabulated profile of (altitude, east, north) levels.
/// - raw: each component a monotone cubic (PCHIP) through the levels (C1, no overshoot between
///   levels), the end value held outside the table;
/// - planned (at()): with smoothing_scale_m > 0, the least-squares cubic spline of the raw curve
///   with knots about smoothing_scale_m apart (SmoothingSpline: C2, features shorter than about two
///   scales removed, slope faded to zero over one scale beyond the ends); with 0, the raw curve. A
///   profile whose levels are all at least one scale apart (a hand-made or climatological table) has
///   nothing shorter than the scale to remove and is planned as given, through its levels.
/// The wind-variation terms of Eq. 9 use the derivative of what at() returns.
class TabulatedWind final : public WindModel {
 public:
  /// @throws std::invalid_argument as validateWindProfile, or for a negative or non-finite scale.
  TabulatedWind(std::string name, std::vector<double> altitude_m, std::vector<double> east_mps,
                std::vector<double> north_mps, double smoothing_scale_m = 0.0);
  WindSample at(double altitude_m) const override;
  /// The monotone cubic through the levels, unsmoothed.
  WindSample rawAt(double altitude_m) const;
  std::string name() const override { return "profile:" + name_; }
  double minAltitude() const { return east_.xMin(); }
  double maxAltitude() const { return east_.xMax(); }
  double smoothingScale() const { return smoothing_scale_m_; }
  /// Whether at() is the smoothed profile (false: the raw one).
  bool smoothed() const { return !smooth_east_.empty(); }

 private:
  std::string name_;
  double smoothing_scale_m_;
  MonotoneCubic east_, north_;
  SmoothingSpline smooth_east_, smooth_north_;
};

}  // namespace ascent_planner
