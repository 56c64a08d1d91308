/// @file airship_dynamics.h
/// @brief The VIA-200 flight model: atmosphere, wind, mass, aerodynamics and thrust feeding the
///        equations of motion, with analytic Jacobians.
#pragma once

#include <memory>

#include "ascent_planner/common/types.h"
#include "ascent_planner/environment/atmosphere.h"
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

class AirshipDynamics {
 public:
  /// Builds the thrust table (a few milliseconds). @throws on an invalid parameter.
  AirshipDynamics(const ModelParameters& parameters, WindModelPtr wind);
  /// The same vehicle in another wind; the thrust table is shared, not rebuilt.
  AirshipDynamics withWind(WindModelPtr wind) const;
  /// The model the optimizer differentiates: identical inside the model's domain (|gamma| within
  /// the thrust table, h >= 0), continued smoothly outside it, where the model itself holds its
  /// end values (MODEL-NOTES: the thrust table clamps gamma and h, the winds hold below the
  /// ground). Plans ride those edges for hours (the gamma limit is the table's edge, the jet cases
  /// fly along the ground), and a Newton-type solver cannot converge on a kink; the returned
  /// trajectory is always re-integrated and verified on this model, not on the extension. The
  /// thrust table is tabulated over gamma +-3 deg and h -2 km beyond its grid (built on the first
  /// call and shared by every copy); winds below the ground continue as their second-order
  /// Taylor expansion at h = 0.
  AirshipDynamics forOptimization() const;

  /// xdot = f(x, u), Eqs. 4 and 9.
  State rates(const State& x, const Control& u) const;
  /// xdot and its exact Jacobians A = df/dx, B = df/du (forward-mode automatic differentiation
  /// through the same code, using the analytic slopes of every sub-model).
  State rates(const State& x, const Control& u, StateMatrix& A, ControlMatrix& B) const;
  FlightQuantities quantities(const State& x, const Control& u) const;

  const ModelParameters& parameters() const { return parameters_; }
  const StandardAtmosphere& atmosphere() const { return atmosphere_; }
  const WindModel& wind() const { return *wind_; }
  WindModelPtr windPtr() const { return wind_; }
  const ThrustModel& thrust() const { return *thrust_; }
  const Aerodynamics& aerodynamics() const { return aero_; }
  const MassModel& mass() const { return mass_; }

 private:
  /// The thrust tables of a vehicle: the model's, and (built on demand) the extended one.
  struct ThrustTables;
  AirshipDynamics(const ModelParameters& p, WindModelPtr wind, std::shared_ptr<ThrustTables> tables, bool extended);

  ModelParameters parameters_;
  StandardAtmosphere atmosphere_;
  Aerodynamics aero_;
  MassModel mass_;
  std::shared_ptr<ThrustTables> tables_;
  const ThrustModel* thrust_ = nullptr;  ///< the model's table or the extended one
  WindModelPtr wind_;
};

/// Checks the parameters (positive volume and mass, efficiencies in (0, 1], finite values).
/// @throws std::invalid_argument naming the offending field.
void validate(const ModelParameters& p);

}  // namespace ascent_planner
