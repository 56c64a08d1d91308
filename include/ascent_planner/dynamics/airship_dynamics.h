/// @file airship_dynamics.h
/// @brief The VIA-200 flight model: atmosphere, wind, mass, aerodynamics and thrust feeding the
///        equations of motion, with analytic Jacobians.
#pragma once

#include <memory>

#include "ascent_planner/common/types.h"
#include "ascent_planner/environment/atmosphere.h"
#include "ascent_planner/environment/flight_environment.h"
#include "ascent_planner/environment/wind_model.h"
#include "ascent_planner/vehicle/aerodynamics.h"
#include "ascent_planner/vehicle/airship_parameters.h"
#include "ascent_planner/vehicle/mass_model.h"
#include "ascent_planner/vehicle/thrust_model.h"

namespace ascent_planner {

/// Every parameter of the flight model (Tables 1-2, Eqs. 10, 13, 16 and the thrust grid).
struct ModelParameters {
  AirshipParameters airship;
  AerodynamicParameters aerodynamics;
  AtmosphereParameters atmosphere;
  ThrustTableParameters thrust_table;
};

/// Everything a user or a tracking controller may want to see at one instant, besides the state.
struct FlightQuantities {
  AtmosphereSample atmosphere;
  WindSample wind;
  double total_mass_kg = 0.0;
  double max_thrust_n = 0.0;
  double thrust_n = 0.0;
  double lift_n = 0.0;
  double drag_n = 0.0;
  double climb_rate_mps = 0.0;
  double propulsive_power_w = 0.0;  ///< T V
  double wind_variation_x = 0.0;    ///< wdot_wx of Eq. 7, m/s^2
  double wind_variation_y = 0.0;    ///< wdot_wy
  double wind_variation_z = 0.0;    ///< wdot_wz
  double inertial_velocity_north_mps = 0.0;
  double inertial_velocity_east_mps = 0.0;
  double inertial_velocity_up_mps = 0.0;
};

/// T_max at an altitude above the launch site: the trimmed-thrust table (built in the ISA over
/// altitude above sea level, Sec. III.B, Fig. 5) read at the density altitude of the local air,
/// which in the ISA is h + site elevation. Trimmed flight depends on the air only through its
/// density, so the table holds for a sounding's atmosphere too.
class LocalThrust {
 public:
  LocalThrust(std::shared_ptr<const ThrustModel> table, AtmosphereModelPtr site_atmosphere);
  /// T_max(h, gamma) with dT/dh through the density altitude (chain rule).
  ThrustSample maxThrust(double altitude_m, double gamma_rad) const;
  const ThrustModel& table() const { return *table_; }
  std::shared_ptr<const ThrustModel> tablePtr() const { return table_; }

 private:
  std::shared_ptr<const ThrustModel> table_;
  AtmosphereModelPtr atmosphere_;
};

/// The flight model in one environment. Every altitude it takes is the planner's h, above the
/// launch site; the atmosphere, the wind and the thrust table are looked up at h + site elevation
/// (MODEL-NOTES frames: h = 0 on the ground). atmosphere(), wind() and thrust() are those views
/// (they take h); environment() holds the models over altitude above sea level.
class AirshipDynamics {
 public:
  /// Builds the thrust table (a few milliseconds): the ISA of `parameters`, a site at sea level.
  /// @throws on an invalid parameter.
  AirshipDynamics(const ModelParameters& parameters, WindModelPtr wind);
  /// The same in an environment (its null atmosphere is the ISA of `parameters`, null wind calm).
  /// @throws std::invalid_argument also for a site elevation outside [-500, 6000] m.
  AirshipDynamics(const ModelParameters& parameters, FlightEnvironment environment);
  /// The same vehicle, atmosphere and site in another wind (above sea level); the thrust table is
  /// shared, not rebuilt.
  AirshipDynamics withWind(WindModelPtr wind) const;
  /// The same vehicle in another environment; the thrust table is shared, not rebuilt.
  AirshipDynamics withEnvironment(FlightEnvironment environment) const;
  /// The model the optimizer differentiates: identical inside the model's domain (|gamma| within
  /// the thrust table, h >= 0), continued smoothly outside it, where the model itself holds its
  /// end values (MODEL-NOTES: the thrust table clamps gamma and h, the winds hold below the
  /// ground). Plans ride those edges for hours (the gamma limit is the table's edge, the jet cases
  /// fly along the ground), and a Newton-type solver cannot converge on a kink; the returned
  /// trajectory is always re-integrated and verified on this model, not on the extension. The
  /// thrust table is tabulated over gamma +-3 deg and h -2 km beyond its grid (built on the first
  /// call and shared by every copy); winds below the ground continue as their second-order
  /// Taylor expansion at the ground.
  AirshipDynamics forOptimization() const;

  /// xdot = f(x, u), Eqs. 4 and 9.
  State rates(const State& x, const Control& u) const;
  /// xdot and its exact Jacobians A = df/dx, B = df/du (forward-mode automatic differentiation
  /// through the same code, using the analytic slopes of every sub-model).
  State rates(const State& x, const Control& u, StateMatrix& A, ControlMatrix& B) const;
  FlightQuantities quantities(const State& x, const Control& u) const;

  const ModelParameters& parameters() const { return parameters_; }
  /// The air at altitude h above the launch site.
  const AtmosphereModel& atmosphere() const { return *atmosphere_; }
  /// The wind at altitude h above the launch site.
  const WindModel& wind() const { return *wind_; }
  WindModelPtr windPtr() const { return wind_; }
  /// T_max at altitude h above the launch site.
  const LocalThrust& thrust() const { return thrust_; }
  const Aerodynamics& aerodynamics() const { return aero_; }
  const MassModel& mass() const { return mass_; }
  /// The launch site's elevation above sea level, m (the ceiling above the site is
  /// constraints.altitude_max_m minus this).
  double siteElevation() const { return environment_.site_elevation_m; }
  /// Wind and atmosphere over altitude above sea level, and the site.
  const FlightEnvironment& environment() const { return environment_; }

  /// The thrust tables of a vehicle, shared by every copy: the model's, and (built on demand)
  /// the optimizer's extended one. Opaque outside airship_dynamics.cpp.
  struct ThrustTables;

 private:
  AirshipDynamics(const ModelParameters& p, FlightEnvironment environment, std::shared_ptr<ThrustTables> tables,
                  bool extended);

  ModelParameters parameters_;
  FlightEnvironment environment_;
  AtmosphereModelPtr atmosphere_;  // site-referred views of environment_
  WindModelPtr wind_;
  Aerodynamics aero_;
  MassModel mass_;
  std::shared_ptr<ThrustTables> tables_;
  bool extended_ = false;  ///< the optimizer's extended model (forOptimization)
  LocalThrust thrust_;
};

/// Checks the parameters (positive volume and mass, efficiencies in (0, 1], finite values).
/// @throws std::invalid_argument naming the offending field.
void validate(const ModelParameters& p);

}  // namespace ascent_planner
