/// @file sim_wind.h
/// @brief The simulator's own wind, which the plan did not know: a base wind (the jet stream of
///        Eq. 16, a sounding or CSV profile, a named profile or calm air) times a factor, plus
///        optional seeded turbulence.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "ascent_planner/environment/scaled_wind.h"
#include "ascent_planner/environment/wind_model.h"
#include "ascent_planner/io/config_loader.h"

namespace ascent_planner {

/// Frozen turbulence: each component is a sum of cosine modes in altitude,
///   w'(h) = sum_i a_i cos(k_i h + phi_i),
/// with wavenumbers log-spaced between 2 pi / max_wavelength_m and 2 pi / min_wavelength_m
/// (jittered), random phases, and amplitudes a_i^2 ~ k_i^(-2/3) (a Kolmogorov k^(-5/3) energy
/// spectrum sampled per log interval) scaled so that the RMS of each component is rms_mps. It is a
/// function of altitude, as every wind of the model is (Eq. 7 takes dW/dt = dW/dh hdot), so it
/// adds shear and its rate terms consistently. The same seed gives the same field.
struct TurbulenceParameters {
  double rms_mps = 1.0;
  double min_wavelength_m = 200.0;
  double max_wavelength_m = 5000.0;
  int modes = 48;
  std::uint64_t seed = 0;
};

/// A base wind plus frozen turbulence.
class TurbulentWind final : public WindModel {
 public:
  /// @throws std::invalid_argument for a null base or a parameter out of range.
  TurbulentWind(WindModelPtr base, const TurbulenceParameters& p);
  WindSample at(double altitude_m) const override;
  std::string name() const override;

 private:
  struct Mode {
    double k, east_amplitude, east_phase, north_amplitude, north_phase;
  };
  WindModelPtr base_;
  TurbulenceParameters p_;
  std::vector<Mode> modes_;
};

/// The simulator's `sim_wind`: source none | jet_stream | profile:<name> | file:<path> (read by
/// makeWind, so a bad file gives the planner's line-numbered InputError), times `scale`, plus
/// turbulence of `turbulence_rms_mps` seeded with `seed` when that RMS is positive.
struct SimWindSpec {
  std::string source = "jet_stream";
  double scale = 1.0;
  double turbulence_rms_mps = 0.0;
  std::uint64_t seed = 0;
};

/// @throws InputError for an unknown source or an unreadable file, std::invalid_argument for a
///         scale or RMS that is negative or not finite.
WindModelPtr makeSimWind(const WindConfig& config, const SimWindSpec& spec);

}  // namespace ascent_planner
