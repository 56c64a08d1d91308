/// @file scaled_wind.h
/// @brief Any wind model multiplied by a factor: the homotopy parameter of the planner's
///        no-wind-to-wind continuation.
#pragma once

#include <string>

#include "ascent_planner/environment/wind_model.h"

namespace ascent_planner {

/// W_s(h) = s W(h), with every derivative scaled alike.
class ScaledWind final : public WindModel {
 public:
  ScaledWind(WindModelPtr base, double scale) : base_(std::move(base)), scale_(scale) {}
  WindSample at(double altitude_m) const override {
    WindSample w = base_->at(altitude_m);
    w.east_mps *= scale_;
    w.north_mps *= scale_;
    w.deast_dh *= scale_;
    w.dnorth_dh *= scale_;
    w.d2east_dh2 *= scale_;
    w.d2north_dh2 *= scale_;
    return w;
  }
  std::string name() const override { return base_->name() + "*" + std::to_string(scale_); }

 private:
  WindModelPtr base_;
  double scale_;
};

}  // namespace ascent_planner
