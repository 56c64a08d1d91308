#include "ascent_planner/control/wind_margin.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

#include "ascent_planner/environment/scaled_wind.h"
#include "ascent_planner/sim/airship_simulator.h"

namespace ascent_planner {

namespace {
/// North min, north max, east min, east max of a track (m).
using Extremes = std::array<double, 4>;

Extremes extremes(const std::vector<State>& states) {
  Extremes e = {INFINITY, -INFINITY, INFINITY, -INFINITY};
  for (const State& x : states) {
    e[0] = std::min(e[0], x(kNorth));
    e[1] = std::max(e[1], x(kNorth));
    e[2] = std::min(e[2], x(kEast));
    e[3] = std::max(e[3], x(kEast));
  }
  return e;
}

/// The flight of `plan` tracked by the LQR alone in `model`, from the plan's first state, as the
/// simulator node flies it (AirshipSimulator: the command saturated and held for each step).
std::vector<State> lqrFlight(std::shared_ptr<const AirshipDynamics> model, const Trajectory& plan,
                             const Scenario& scenario, TrackingControllerOptions options) {
  options.mode = TrackingMode::kLqr;
  TrackingController c(model, scenario, options);
  c.adoptPlan(plan, 0.0);
  const double dt = options.prediction_step_s;
  AirshipSimulator sim(model, scenario.bounds, plan.states.front(), dt);
  try {
    for (;;) {
      const TrackingOutput out = c.update(sim.time(), sim.state());
      if (out.finished) break;
      sim.advance(out.command, dt);
    }
  } catch (const std::invalid_argument&) {
    // A command or a state that is no longer finite: the flight so far, as far as the model took it.
  }
  return sim.flown().states;
}
}  // namespace

WindMargin windMargin(std::shared_ptr<const AirshipDynamics> model, const Trajectory& plan, const Scenario& scenario,
                      const TrackingControllerOptions& options, double sigma) {
  if (!(sigma >= 0.0 && sigma < 1.0)) throw std::invalid_argument("wind uncertainty must be in [0, 1)");
  if (!model) throw std::invalid_argument("windMargin: no model");
  WindMargin m;
  const WindModelPtr wind = model->environment().wind;
  if (!wind || wind->name() == "none" || sigma == 0.0 || plan.states.empty()) return m;  // nothing to scale
  const ConstraintBounds& b = scenario.bounds;
  const Extremes planned = extremes(plan.states);
  // Each side's slack in the plan (>= 0 for a plan inside the airspace) and its crossing.
  const std::array<double, 4> bound = {b.north_min_m, b.north_max_m, b.east_min_m, b.east_max_m};
  const std::array<double, 4> sign = {-1.0, 1.0, -1.0, 1.0};  // outward
  for (const double factor : {1.0 + sigma, 1.0 - sigma}) {
    const auto scaled = std::make_shared<AirshipDynamics>(model->withWind(std::make_shared<ScaledWind>(wind, factor)));
    const Extremes flown = extremes(lqrFlight(scaled, plan, scenario, options));
    double excursion = 0.0;
    for (int side = 0; side < 4; ++side) {
      const double beyond = sign[side] * (flown[side] - bound[side]);  // > 0: outside
      if (!(beyond > 0.0)) continue;
      excursion = std::max(excursion, beyond);
      const double slack = std::max(0.0, sign[side] * (bound[side] - planned[side]));
      m.margin_m = std::max(m.margin_m, slack + beyond);
    }
    (factor > 1.0 ? m.stronger_excursion_m : m.weaker_excursion_m) = excursion;
  }
  return m;
}

}  // namespace ascent_planner
