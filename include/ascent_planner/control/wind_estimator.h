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
/// flown and, elsewhere, the prior times its measured strength s plus the offset (measured - s prior)
/// of the nearest measured bin, fading linearly to s prior over fade_m. In a wind that depends on
/// altitude only (the model's, Eq. 7) every level flown once is known for the rest of the flight:
/// the final approach, flown between 20 and 24 km, is planned in the wind measured there on the way
/// up. The strength s is the least-squares ratio of the measured to the prior wind over the measured
/// bins, shrunk to 1 by prior_weight (m/s)^2 of prior wind squared: s = (sum m.p + w) / (sum p.p + w),
/// clamped to [0, kMaxStrength]: the posterior mean of s for a prior s ~ N(1, sigma_s^2) and bins
/// measured with an error sigma_m, prior_weight = (sigma_m / sigma_s)^2; the default 100 (m/s)^2 is
/// a forecast's strength known to 20 % and kBinErrorMps = 2 m/s per bin (turbulence and the
/// bin's spread). Where the measurements scatter about s times the prior by more than that (the
/// root mean square per component of measured - s prior), sigma_m is that scatter: the weight
/// grows by (scatter / kBinErrorMps)^2, and a prior whose shape the measured winds do not follow
/// is rescaled little (a sounding's 15 m/s at 1 km against a jet forecast's 3 m/s there says
/// nothing about the forecast's core at 12 km). A
/// forecast's jet stream is more often too weak or too strong than misplaced: flown through its
/// lower flank, the airship learns how strong the core above will be before it gets there, instead
/// of replanning in the forecast's core until it flies into it.
class WindEstimator {
 public:
  /// @throws std::invalid_argument for a null prior, a bin or fade that is not positive or a prior
  ///         weight that is negative.
  explicit WindEstimator(WindModelPtr prior, double bin_m = 250.0, double fade_m = 2000.0,
                         double prior_weight_m2ps2 = 100.0);
  /// The prior (e.g. a new wind profile); the measurements stay.
  void setPrior(WindModelPtr prior);
  /// One measurement at altitude h (m): east and north components (m/s). Non-finite values are ignored.
  void add(double altitude_m, double east_mps, double north_mps);
  bool empty() const { return bins_.empty(); }
  /// The prior's measured strength s (1 with no measurement).
  double strength() const;
  static constexpr double kMaxStrength = 3.0;
  /// m/s: the error of a bin's mean the prior weight assumes (see the class comment).
  static constexpr double kBinErrorMps = 2.0;
  /// Levels every bin_m from min_altitude_m to max_altitude_m (bin centres of measured bins).
  WindProfileData profile(double min_altitude_m, double max_altitude_m, const std::string& name) const;

 private:
  struct Bin {
    double east = 0.0, north = 0.0;
    int count = 0;
  };
  WindModelPtr prior_;
  double bin_m_, fade_m_, prior_weight_;
  std::map<long, Bin> bins_;
};

}  // namespace ascent_planner
