#include <cmath>

#include <gtest/gtest.h>

#include "ascent_planner/dynamics/airship_dynamics.h"
#include "ascent_planner/vehicle/trim_solver.h"
#include "test_helpers.h"

using namespace ascent_planner;

struct TrimCheck {
  double h_m, gamma_deg, speed, alpha_deg, thrust;
};
class TrimCheckPoints : public ::testing::TestWithParam<TrimCheck> {};

// MODEL-NOTES "Thrust": check points of the reconstruction, each within 0.5 %.
TEST_P(TrimCheckPoints, WithinHalfPercent) {
  const TrimCheck c = GetParam();
  const auto& m = test::defaultConfig().model;
  const TrimPoint p = TrimSolver(m.airship, m.aerodynamics, m.atmosphere).solve(c.h_m, deg2rad(c.gamma_deg));
  ASSERT_TRUE(p.converged);
  EXPECT_NEAR(p.speed_mps, c.speed, 0.005 * c.speed);
  EXPECT_NEAR(rad2deg(p.alpha_rad), c.alpha_deg, 0.005 * c.alpha_deg);
  EXPECT_NEAR(p.thrust_n, c.thrust, 0.005 * c.thrust);
  EXPECT_NEAR(p.thrust_n * p.speed_mps, m.airship.propulsivePower(), 1e-6);
}
INSTANTIATE_TEST_SUITE_P(ModelNotes, TrimCheckPoints,
                         ::testing::Values(TrimCheck{0.0, 0.0, 8.43, 1.43, 7477.0},
                                           TrimCheck{20000.0, 0.0, 18.5, 5.43, 3401.0},
                                           TrimCheck{24000.0, -10.0, 26.3, 5.07, 2391.0}));

TEST(TrimSolver, SensitivitiesMatchFiniteDifferences) {
  const auto& m = test::defaultConfig().model;
  const TrimSolver trim(m.airship, m.aerodynamics, m.atmosphere);
  for (double h : {500.0, 9000.0, 16000.0, 23000.0})
    for (double g : {-8.0, 0.0, 7.0}) {
      const TrimPoint p = trim.solve(h, deg2rad(g));
      const double dh = 1.0, dg = 1e-5;
      const double fdh = (trim.solve(h + dh, deg2rad(g)).thrust_n - trim.solve(h - dh, deg2rad(g)).thrust_n) / (2 * dh);
      const double fdg = (trim.solve(h, deg2rad(g) + dg).thrust_n - trim.solve(h, deg2rad(g) - dg).thrust_n) / (2 * dg);
      EXPECT_NEAR(p.dthrust_dh, fdh, 1e-5 * std::abs(fdh) + 1e-9);
      EXPECT_NEAR(p.dthrust_dgamma, fdg, 1e-5 * std::abs(fdg) + 1e-6);
    }
}

TEST(ThrustModel, TableMatchesTrimBetweenNodesAndIsSmooth) {
  const auto& m = test::defaultConfig().model;
  const AirshipDynamics model(m, nullptr);
  const TrimSolver trim(m.airship, m.aerodynamics, m.atmosphere);
  for (double h = 123.0; h < 25900.0; h += 1711.0)
    for (double g = -9.7; g < 10.0; g += 2.3) {
      const double exact = trim.solve(h, deg2rad(g)).thrust_n;
      const ThrustSample s = model.thrust().maxThrust(h, deg2rad(g));
      EXPECT_NEAR(s.thrust_n, exact, 1e-4 * exact) << h << " " << g;
      const double dh = 0.5, dg = 1e-6;
      EXPECT_NEAR(s.dthrust_dh,
                  (model.thrust().maxThrust(h + dh, deg2rad(g)).thrust_n -
                   model.thrust().maxThrust(h - dh, deg2rad(g)).thrust_n) /
                      (2 * dh),
                  1e-6 + 1e-5 * std::abs(s.dthrust_dh));
      EXPECT_NEAR(s.dthrust_dgamma,
                  (model.thrust().maxThrust(h, deg2rad(g) + dg).thrust_n -
                   model.thrust().maxThrust(h, deg2rad(g) - dg).thrust_n) /
                      (2 * dg),
                  1e-3 + 1e-5 * std::abs(s.dthrust_dgamma));
    }
  // Across a cell edge the slope is continuous (no kink for a line search to stall on).
  const double edge = 10000.0;
  EXPECT_NEAR(model.thrust().maxThrust(edge - 1e-6, 0.05).dthrust_dh,
              model.thrust().maxThrust(edge + 1e-6, 0.05).dthrust_dh, 1e-6);
  // gamma is clamped to the table: held beyond +-10 deg.
  EXPECT_DOUBLE_EQ(model.thrust().maxThrust(5000.0, deg2rad(14.0)).thrust_n,
                   model.thrust().maxThrust(5000.0, deg2rad(10.0)).thrust_n);
}

TEST(MassModel, AddedMassFollowsEquation5) {
  const auto& m = test::defaultConfig().model;
  const AirshipDynamics model(m, nullptr);
  const double m0 = model.mass().at(model.atmosphere().at(0.0).density_kgpm3).total_mass_kg;
  const double m20 = model.mass().at(model.atmosphere().at(20000.0).density_kgpm3).total_mass_kg;
  EXPECT_NEAR(m0 / 1000.0, 645.0, 0.5);                // MODEL-NOTES: about 645 t at sea level
  EXPECT_NEAR(m20 / 1000.0, 66.5, 0.2);                // and 66.5 t at 20 km
  EXPECT_NEAR(model.mass().netWeight(), 6392.0, 1.0);  // mg - B = 0.03 m g
}

TEST(Aerodynamics, LiftToDragPeaksNearTenDegrees) {
  const auto& m = test::defaultConfig().model;
  const Aerodynamics aero(m.aerodynamics, m.airship.volume_m3);
  EXPECT_NEAR(aero.referenceArea(), 4133.0, 1.0);
  double best = 0.0, best_a = 0.0;
  for (double a = 0.5; a <= 16.0; a += 0.1) {
    const double ld = aero.lift(deg2rad(a)).value / aero.drag(deg2rad(a)).value;
    if (ld > best) best = ld, best_a = a;
  }
  EXPECT_NEAR(best_a, 10.0, 1.5);  // Fig. 9
}
