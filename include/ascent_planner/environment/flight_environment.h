/// @file flight_environment.h
/// @brief The air a plan flies in: wind and atmosphere over altitude above sea level, and the
///        launch site's elevation that refers the planner's altitudes to them.
#pragma once

#include <string>

#include "ascent_planner/environment/atmosphere.h"
#include "ascent_planner/environment/wind_model.h"

namespace ascent_planner {

/// Launch-site elevations accepted, m above sea level: from the Dead Sea shore to above the highest
/// radiosonde stations. Anything else is a unit or data error.
constexpr double kMinSiteElevationM = -500.0;
constexpr double kMaxSiteElevationM = 6000.0;

/// Wind and atmosphere as functions of the altitude above sea level, and the launch site. The
/// planner's altitude h is above the site (h = 0 on the ground); the air is looked up at
/// h + site_elevation_m (AirshipDynamics does it).
struct FlightEnvironment {
  WindModelPtr wind;              ///< nullptr: calm air
  AtmosphereModelPtr atmosphere;  ///< nullptr: the ISA of the model's parameters
  double site_elevation_m = 0.0;  ///< m above sea level
};

/// @throws std::invalid_argument "<field> must be finite and in [-500, 6000] m (got ...)".
void checkSiteElevation(double site_elevation_m, const std::string& field = "site_elevation_m");

/// A wind model seen from the launch site: at(h) is the wind at h + site elevation.
class SiteReferredWind final : public WindModel {
 public:
  SiteReferredWind(WindModelPtr above_sea_level, double site_elevation_m)
      : wind_(std::move(above_sea_level)), site_(site_elevation_m) {}
  WindSample at(double altitude_m) const override { return wind_->at(altitude_m + site_); }
  std::string name() const override { return wind_->name(); }
  const WindModel& aboveSeaLevel() const { return *wind_; }

 private:
  WindModelPtr wind_;
  double site_;
};

/// An atmosphere seen from the launch site: at(h) is the air at h + site elevation.
class SiteReferredAtmosphere final : public AtmosphereModel {
 public:
  SiteReferredAtmosphere(AtmosphereModelPtr above_sea_level, double site_elevation_m)
      : atmosphere_(std::move(above_sea_level)), site_(site_elevation_m) {}
  AtmosphereSample at(double altitude_m) const override { return atmosphere_->at(altitude_m + site_); }
  DensityAltitude densityAltitude(double altitude_m) const override {
    return atmosphere_->densityAltitude(altitude_m + site_);
  }
  std::string name() const override { return atmosphere_->name(); }
  const AtmosphereModel& aboveSeaLevel() const { return *atmosphere_; }

 private:
  AtmosphereModelPtr atmosphere_;
  double site_;
};

}  // namespace ascent_planner
