#include <cmath>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>

#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>

#include "ascent_planner/dynamics/airship_dynamics.h"
#include "ascent_planner/dynamics/equations_of_motion.h"

namespace ascent_planner {

namespace {

/// The rates' AutoDiff directions: V, gamma, psi, h and the three controls. North and east enter
/// no rate (the wind and the atmosphere vary with h only), so their columns of A are zero and
/// carry no direction (7 directions, not 9: the AutoDiff arithmetic is ~2/9 less).
constexpr int kRateDirections = 7;
/// The direction of each state component, -1 for north and east.
constexpr int kStateDirection[kStateDim] = {0, 1, 2, -1, -1, 3};
static_assert(kSpeed == 0 && kGamma == 1 && kHeading == 2 && kNorth == 3 && kEast == 4 && kAltitude == 5,
              "kStateDirection follows the state's layout");
using Derivative = Eigen::Matrix<double, kRateDirections, 1>;
using AD = Eigen::AutoDiffScalar<Derivative>;

void requirePositive(double v, const char* name) {
  if (!std::isfinite(v) || !(v > 0.0))
    throw std::invalid_argument(std::string(name) + " must be a positive finite number (got " + std::to_string(v) +
                                ")");
}
void requireFraction(double v, const char* name) {
  if (!std::isfinite(v) || !(v > 0.0) || v > 1.0)
    throw std::invalid_argument(std::string(name) + " must lie in (0, 1] (got " + std::to_string(v) + ")");
}

}  // namespace

void validate(const ModelParameters& p) {
  requirePositive(p.airship.mass_kg, "airship.mass_kg");
  requirePositive(p.airship.volume_m3, "airship.volume_m3");
  requireFraction(p.airship.buoyancy_to_weight, "airship.buoyancy_to_weight");
  requirePositive(p.airship.thrust_power_w, "airship.thrust_power_w");
  requireFraction(p.airship.propeller_efficiency, "airship.propeller_efficiency");
  requireFraction(p.airship.motor_efficiency, "airship.motor_efficiency");
  requirePositive(p.airship.gravity_mps2, "airship.gravity_mps2");
  for (double m : p.airship.added_mass_per_density_m3)
    if (!std::isfinite(m) || m < 0.0)
      throw std::invalid_argument("airship.added_mass_per_density_m3 must be finite and >= 0");
  for (double c : p.aerodynamics.lift)
    if (!std::isfinite(c)) throw std::invalid_argument("aerodynamics.lift_coefficients must be finite");
  for (double c : p.aerodynamics.drag)
    if (!std::isfinite(c)) throw std::invalid_argument("aerodynamics.drag_coefficients must be finite");
  requirePositive(p.atmosphere.sea_level_temperature_k, "atmosphere.sea_level_temperature_k");
  requirePositive(p.atmosphere.sea_level_pressure_pa, "atmosphere.sea_level_pressure_pa");
  requirePositive(p.atmosphere.gas_constant_j_per_kg_k, "atmosphere.gas_constant_j_per_kg_k");
  requirePositive(p.atmosphere.gravity_mps2, "atmosphere.gravity_mps2");
}

struct AirshipDynamics::ThrustTables {
  ModelParameters parameters;
  std::shared_ptr<const ThrustModel> model;
  std::once_flag extended_once;
  std::shared_ptr<const ThrustModel> extended;
  explicit ThrustTables(const ModelParameters& p)
      : parameters(p),
        model(std::make_shared<ThrustModel>(TrimSolver(p.airship, p.aerodynamics, p.atmosphere), p.thrust_table)) {}
  /// The table over gamma +-3 deg and h -2 km beyond the model's grid, built once.
  std::shared_ptr<const ThrustModel> extendedModel() {
    std::call_once(extended_once, [this] {
      ThrustTableParameters g = parameters.thrust_table;
      g.gamma_min_deg -= 3.0;
      g.gamma_max_deg += 3.0;
      g.altitude_min_m -= 2000.0;
      const ModelParameters& p = parameters;
      extended = std::make_shared<ThrustModel>(TrimSolver(p.airship, p.aerodynamics, p.atmosphere), g);
    });
    return extended;
  }
};

namespace {

FlightEnvironment completed(FlightEnvironment e, const ModelParameters& p) {
  if (!e.atmosphere) e.atmosphere = std::make_shared<StandardAtmosphere>(p.atmosphere);
  if (!e.wind) e.wind = std::make_shared<CalmWind>();
  checkSiteElevation(e.site_elevation_m);
  return e;
}

std::shared_ptr<AirshipDynamics::ThrustTables> thrustTables(const ModelParameters& p) {
  validate(p);
  return std::make_shared<AirshipDynamics::ThrustTables>(p);
}

/// A wind (over altitude above sea level) continued below the ground by its second-order Taylor
/// expansion there: the models hold their value below their data, a kink the optimizer would
/// sit on when a plan flies along the ground.
class GroundExtendedWind final : public WindModel {
 public:
  GroundExtendedWind(WindModelPtr base, double ground_m)
      : base_(std::move(base)), ground_(ground_m), at0_(base_->at(ground_m)) {
    // The one-sided derivatives from above (a table evaluated exactly at its first level holds).
    const WindSample above = base_->at(ground_m + 1e-6);
    at0_.deast_dh = above.deast_dh;
    at0_.dnorth_dh = above.dnorth_dh;
    at0_.d2east_dh2 = above.d2east_dh2;
    at0_.d2north_dh2 = above.d2north_dh2;
  }
  WindSample at(double h) const override {
    if (h >= ground_) return base_->at(h);
    const double d = h - ground_;
    WindSample s = at0_;
    s.east_mps += d * (at0_.deast_dh + 0.5 * d * at0_.d2east_dh2);
    s.north_mps += d * (at0_.dnorth_dh + 0.5 * d * at0_.d2north_dh2);
    s.deast_dh += d * at0_.d2east_dh2;
    s.dnorth_dh += d * at0_.d2north_dh2;
    return s;
  }
  std::string name() const override { return base_->name(); }

 private:
  WindModelPtr base_;
  double ground_;
  WindSample at0_;
};

}  // namespace

LocalThrust::LocalThrust(std::shared_ptr<const ThrustModel> table, AtmosphereModelPtr site_atmosphere)
    : table_(std::move(table)), atmosphere_(std::move(site_atmosphere)) {}

ThrustSample LocalThrust::maxThrust(double h, double gamma) const {
  const DensityAltitude d = atmosphere_->densityAltitude(h);
  ThrustSample t = table_->maxThrust(d.altitude_m, gamma);
  t.dthrust_dh *= d.daltitude_dh;
  return t;
}

AirshipDynamics::AirshipDynamics(const ModelParameters& p, WindModelPtr wind)
    : AirshipDynamics(p, FlightEnvironment{std::move(wind), nullptr, 0.0}, thrustTables(p), false) {}

AirshipDynamics::AirshipDynamics(const ModelParameters& p, FlightEnvironment environment)
    : AirshipDynamics(p, std::move(environment), thrustTables(p), false) {}

AirshipDynamics::AirshipDynamics(const ModelParameters& p, FlightEnvironment environment,
                                 std::shared_ptr<ThrustTables> tables, bool extended)
    : parameters_(p),
      environment_(completed(std::move(environment), p)),
      atmosphere_(std::make_shared<SiteReferredAtmosphere>(environment_.atmosphere, environment_.site_elevation_m)),
      wind_(std::make_shared<SiteReferredWind>(environment_.wind, environment_.site_elevation_m)),
      aero_(p.aerodynamics, p.airship.volume_m3),
      mass_(p.airship),
      tables_(std::move(tables)),
      extended_(extended),
      thrust_(extended ? tables_->extendedModel() : tables_->model, atmosphere_) {
  validate(p);
}

AirshipDynamics AirshipDynamics::withWind(WindModelPtr wind) const {
  FlightEnvironment e = environment_;
  e.wind = std::move(wind);
  return AirshipDynamics(parameters_, std::move(e), tables_, extended_);
}

AirshipDynamics AirshipDynamics::withEnvironment(FlightEnvironment environment) const {
  return AirshipDynamics(parameters_, std::move(environment), tables_, extended_);
}

AirshipDynamics AirshipDynamics::forOptimization() const {
  FlightEnvironment e = environment_;
  e.wind = std::make_shared<GroundExtendedWind>(environment_.wind, environment_.site_elevation_m);
  return AirshipDynamics(parameters_, std::move(e), tables_, true);
}

State AirshipDynamics::rates(const State& x, const Control& u) const {
  const double h = x(kAltitude);
  const AtmosphereSample atm = atmosphere_->at(h);
  const WindSample w = wind_->at(h);
  LocalEnvironment<double> env{
      atm.density_kgpm3, mass_.at(atm.density_kgpm3).total_mass_kg, w.north_mps, w.east_mps, w.dnorth_dh,
      w.deast_dh,        thrust_.maxThrust(h, x(kGamma)).thrust_n};
  return equationsOfMotion<double>(x, u, env, mass_.netWeight(), aero_.referenceArea(), parameters_.aerodynamics.lift,
                                   parameters_.aerodynamics.drag);
}

State AirshipDynamics::rates(const State& x, const Control& u, StateMatrix& A, ControlMatrix& B) const {
  constexpr int n = kRateDirections;
  Eigen::Matrix<AD, kStateDim, 1> xa;
  Eigen::Matrix<AD, kControlDim, 1> ua;
  for (int i = 0; i < kStateDim; ++i)
    xa(i) = kStateDirection[i] >= 0 ? AD(x(i), n, kStateDirection[i]) : AD(x(i), Derivative::Zero());
  for (int i = 0; i < kControlDim; ++i) ua(i) = AD(u(i), n, n - kControlDim + i);
  const double h = x(kAltitude);
  const AtmosphereSample atm = atmosphere_->at(h);
  const WindSample w = wind_->at(h);
  const ThrustSample th = thrust_.maxThrust(h, x(kGamma));
  const Derivative& dh = xa(kAltitude).derivatives();
  const MassSample ms = mass_.at(atm.density_kgpm3);
  // Each sub-model contributes its value and its analytic slope (chain rule through h, gamma).
  LocalEnvironment<AD> env{AD(atm.density_kgpm3, atm.ddensity_dh * dh),
                           AD(ms.total_mass_kg, ms.dmass_drho * atm.ddensity_dh * dh),
                           AD(w.north_mps, w.dnorth_dh * dh),
                           AD(w.east_mps, w.deast_dh * dh),
                           AD(w.dnorth_dh, w.d2north_dh2 * dh),
                           AD(w.deast_dh, w.d2east_dh2 * dh),
                           AD(th.thrust_n, th.dthrust_dh * dh + th.dthrust_dgamma * xa(kGamma).derivatives())};
  const Eigen::Matrix<AD, kStateDim, 1> f =
      equationsOfMotion<AD>(xa, ua, env, mass_.netWeight(), aero_.referenceArea(), parameters_.aerodynamics.lift,
                            parameters_.aerodynamics.drag);
  State out;
  for (int i = 0; i < kStateDim; ++i) {
    out(i) = f(i).value();
    const Derivative& d = f(i).derivatives();
    for (int j = 0; j < kStateDim; ++j) A(i, j) = kStateDirection[j] >= 0 ? d(kStateDirection[j]) : 0.0;
    B.row(i) = d.tail<kControlDim>().transpose();
  }
  return out;
}

FlightQuantities AirshipDynamics::quantities(const State& x, const Control& u) const {
  FlightQuantities q;
  const double h = x(kAltitude), V = x(kSpeed), g = x(kGamma), psi = x(kHeading);
  q.atmosphere = atmosphere_->at(h);
  q.wind = wind_->at(h);
  q.total_mass_kg = mass_.at(q.atmosphere.density_kgpm3).total_mass_kg;
  q.max_thrust_n = thrust_.maxThrust(h, g).thrust_n;
  q.thrust_n = u(kThrottle) * q.max_thrust_n;
  const double qS = 0.5 * q.atmosphere.density_kgpm3 * V * V * aero_.referenceArea();
  q.lift_n = qS * aero_.lift(u(kAlpha)).value;
  q.drag_n = qS * aero_.drag(u(kAlpha)).value;
  q.climb_rate_mps = V * std::sin(g);
  q.propulsive_power_w = q.thrust_n * V;
  LocalEnvironment<double> env{q.atmosphere.density_kgpm3, q.total_mass_kg, q.wind.north_mps, q.wind.east_mps,
                               q.wind.dnorth_dh,           q.wind.deast_dh, q.max_thrust_n};
  const WindVariation<double> wv = windVariation<double>(V, g, psi, u(kBank), env);
  q.wind_variation_x = wv.wx;
  q.wind_variation_y = wv.wy;
  q.wind_variation_z = wv.wz;
  q.inertial_velocity_north_mps = V * std::cos(g) * std::cos(psi) + q.wind.north_mps;
  q.inertial_velocity_east_mps = V * std::cos(g) * std::sin(psi) + q.wind.east_mps;
  q.inertial_velocity_up_mps = q.climb_rate_mps;
  return q;
}

}  // namespace ascent_planner
