/// @file wind_model.h
/// @brief The interface every wind model implements: a horizontal wind that depends on altitude.
#pragma once

#include <memory>
#include <string>

namespace ascent_planner {

/// Wind toward the east and toward the north (Eq. 15 sign convention) and its altitude derivatives.
/// The second derivatives feed the Jacobian of the wind-variation terms of Eq. 9.
struct WindSample {
  double east_mps = 0.0;
  double north_mps = 0.0;
  double deast_dh = 0.0;     ///< 1/s
  double dnorth_dh = 0.0;    ///< 1/s
  double d2east_dh2 = 0.0;   ///< 1/(m s)
  double d2north_dh2 = 0.0;  ///< 1/(m s)
};

/// A horizontal wind field W_I(h). Because it depends on altitude only, dW/dt = (dW/dh) hdot
/// (MODEL-NOTES "Jet stream").
class WindModel {
 public:
  virtual ~WindModel() = default;
  virtual WindSample at(double altitude_m) const = 0;
  /// Short identifier: "none", "jet_stream" or "profile:<name>".
  virtual std::string name() const = 0;
};

using WindModelPtr = std::shared_ptr<const WindModel>;

/// Calm air: W_I = 0 everywhere.
class CalmWind final : public WindModel {
 public:
  WindSample at(double) const override { return {}; }
  std::string name() const override { return "none"; }
};

}  // namespace ascent_planner
