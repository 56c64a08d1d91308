/// @file wind_estimator.h
/// @brief The wind measured along the flight, binned in altitude and blended into a prior wind
///        model: the profile the controller's replans are made in.
#pragma once

#include <map>
#include <string>

#include "ascent_planner/environment/wind_model.h"
#include "ascent_planner/io/config_loader.h"

namespace ascent_planner {

/// Mean measured wind per altitude bin. The profile it gives is the bins' means where the airship has
/// flown and, elsewhere, the prior plus the offset (measured - prior) of the nearest measured bin,
/// fading linearly to the prior over fade_m. In a wind that depends on altitude only (the model's,
/// Eq. 7) every level flown once is known for the rest of the flight: the final approach, flown
/// between 20 and 24 km, is planned in the wind measured there on the way up.
class WindEstimator {
 public:
  /// @throws std::invalid_argument for a null prior or a bin or fade that is not positive.
  explicit WindEstimator(WindModelPtr prior, double bin_m = 250.0, double fade_m = 2000.0);
  /// The prior (e.g. a new wind profile); the measurements stay.
  void setPrior(WindModelPtr prior);
  /// One measurement at altitude h (m): east and north components (m/s). Non-finite values are ignored.
  void add(double altitude_m, double east_mps, double north_mps);
  bool empty() const { return bins_.empty(); }
  /// Levels every bin_m from min_altitude_m to max_altitude_m (bin centres of measured bins).
  WindProfileData profile(double min_altitude_m, double max_altitude_m, const std::string& name) const;

 private:
  struct Bin {
    double east = 0.0, north = 0.0;
    int count = 0;
  };
  WindModelPtr prior_;
  double bin_m_, fade_m_;
  std::map<long, Bin> bins_;
};

}  // namespace ascent_planner
