/// @file jet_stream_wind.h
/// @brief The paper's seventh-order jet-stream polynomial (Eq. 16), fall season, Korea.
#pragma once

#include <array>

#include "ascent_planner/environment/wind_model.h"

namespace ascent_planner {

/// Coefficients of Eq. 16 in ascending powers of the normalized altitude h_bar.
struct JetStreamParameters {
  double mean_altitude_m = 12135.0;  ///< mu_d of the normalization
  double std_altitude_m = 9022.0;    ///< sigma_d of the normalization
  double valid_min_m = 0.0;          ///< data range of the fit (MODEL-NOTES: hold outside)
  double valid_max_m = 26000.0;
  std::array<double, 8> east = {42.6254, -4.4017, -73.9562, 6.3696, 50.2420, -9.1512, -12.5587, 3.770};
  std::array<double, 8> north = {4.5189, -3.3630, -7.6892, 17.7469, 12.8161, -16.180, -4.8683, 4.5571};
};

/// w_E(h_bar), w_N(h_bar) of Eq. 16 with h_bar = (h - mu_d)/sigma_d, held constant (zero slope)
/// outside [valid_min_m, valid_max_m].
class JetStreamWind final : public WindModel {
 public:
  explicit JetStreamWind(const JetStreamParameters& p = JetStreamParameters());
  WindSample at(double altitude_m) const override;
  std::string name() const override { return "jet_stream"; }
  const JetStreamParameters& parameters() const { return p_; }

 private:
  JetStreamParameters p_;
};

}  // namespace ascent_planner
