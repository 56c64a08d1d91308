#include <cmath>
#include <random>

#include <gtest/gtest.h>
#include <Eigen/Dense>

#include "ascent_planner/dynamics/airship_dynamics.h"
#include "ascent_planner/dynamics/control_schedule.h"
#include "ascent_planner/dynamics/numdiff.h"
#include "ascent_planner/dynamics/rk4_integrator.h"
#include "ascent_planner/dynamics/simulation.h"
#include "test_helpers.h"

using namespace ascent_planner;

class DynamicsInWind : public ::testing::TestWithParam<std::string> {
 protected:
  AirshipDynamics model() const {
    const auto& c = test::defaultConfig();
    return AirshipDynamics(c.model, makeWind(c.wind, GetParam()));
  }
};

// Every analytic Jacobian against the library's finite-difference checker at random states.
TEST_P(DynamicsInWind, JacobiansMatchFiniteDifferences) {
  const AirshipDynamics m = model();
  std::mt19937 rng(42);
  for (int trial = 0; trial < 300; ++trial) {
    State x;
    Control u;
    test::randomStateControl(rng, x, u);
    StateMatrix A;
    ControlMatrix B;
    const State f = m.rates(x, u, A, B);
    EXPECT_LT((f - m.rates(x, u)).norm(), 1e-12 * (1.0 + f.norm()));
    auto fx = [&](const Eigen::VectorXd& xx) -> Eigen::VectorXd { return m.rates(State(xx), u); };
    auto fu = [&](const Eigen::VectorXd& uu) -> Eigen::VectorXd { return m.rates(x, Control(uu)); };
    const JacobianComparison cx = compareJacobian(A, fx, x, 1e-6);
    const JacobianComparison cu = compareJacobian(B, fu, u, 1e-6);
    EXPECT_LT(cx.max_rel_error, 2e-4) << "state Jacobian, trial " << trial << "\nA=\n" << A;
    EXPECT_LT(cu.max_rel_error, 2e-4) << "control Jacobian, trial " << trial;
  }
}

TEST_P(DynamicsInWind, Rk4StepJacobianMatchesFiniteDifferences) {
  const AirshipDynamics m = model();
  std::mt19937 rng(7);
  for (int trial = 0; trial < 40; ++trial) {
    State x;
    Control ua, um, ub;
    test::randomStateControl(rng, x, ua);
    test::randomStateControl(rng, x, um);
    test::randomStateControl(rng, x, ub);
    // Positions do not enter the rates; at the origin the finite differences of the position rows
    // are not swamped by round-off of 50 km values.
    x(kNorth) = x(kEast) = 0.0;
    const double dt = 20.0;
    Rk4StepJacobian J;
    rk4Step(m, x, ua, um, ub, dt, &J);
    // One vector of all inputs: [x, ua, um, ub, dt].
    Eigen::VectorXd z(16);
    z << x, ua, um, ub, dt;
    auto step = [&](const Eigen::VectorXd& v) -> Eigen::VectorXd {
      return rk4Step(m, State(v.segment<6>(0)), Control(v.segment<3>(6)), Control(v.segment<3>(9)),
                     Control(v.segment<3>(12)), v(15));
    };
    Eigen::MatrixXd analytic(6, 16);
    analytic << J.dx, J.du_start, J.du_mid, J.du_end, J.ddt;
    EXPECT_LT(compareJacobian(analytic, step, z, 1e-6).max_rel_error, 1e-4) << "trial " << trial;
  }
}

// Newton's law (Eqs. 5-8) rebuilt in the local-level frame must hold for the rates of Eq. 9:
// m_T dV_I/dt = C_h^w^T [T cos a - D, 0, -(T sin a + L)]^T + (mg - B) k_h.
TEST_P(DynamicsInWind, NewtonsLawHoldsForEquation9) {
  const AirshipDynamics m = model();
  std::mt19937 rng(3);
  for (int trial = 0; trial < 200; ++trial) {
    State x;
    Control u;
    test::randomStateControl(rng, x, u);
    const State xd = m.rates(x, u);
    const FlightQuantities q = m.quantities(x, u);
    const double V = x(kSpeed), g = x(kGamma), p = x(kHeading), phi = u(kBank), a = u(kAlpha);
    const double Vd = xd(kSpeed), gd = xd(kGamma), pd = xd(kHeading), hd = xd(kAltitude);
    // d/dt of V_I = [V cg cp + w_N, V cg sp + w_E, -V sg] with dw/dt = (dw/dh) hdot.
    Eigen::Vector3d acc(Vd * std::cos(g) * std::cos(p) - V * std::sin(g) * gd * std::cos(p) -
                            V * std::cos(g) * std::sin(p) * pd + q.wind.dnorth_dh * hd,
                        Vd * std::cos(g) * std::sin(p) - V * std::sin(g) * gd * std::sin(p) +
                            V * std::cos(g) * std::cos(p) * pd + q.wind.deast_dh * hd,
                        -Vd * std::sin(g) - V * std::cos(g) * gd);
    Eigen::Matrix3d C;  // C_h^w of Eq. 1
    const double cg = std::cos(g), sg = std::sin(g), cp = std::cos(p), sp = std::sin(p), cf = std::cos(phi),
                 sf = std::sin(phi);
    C << cg * cp, cg * sp, -sg, sf * sg * cp - cf * sp, sf * sg * sp + cf * cp, sf * cg, cf * sg * cp + sf * sp,
        cf * sg * sp - sf * cp, cf * cg;
    const Eigen::Vector3d F_w(q.thrust_n * std::cos(a) - q.drag_n, 0.0, -(q.thrust_n * std::sin(a) + q.lift_n));
    const Eigen::Vector3d F = C.transpose() * F_w + Eigen::Vector3d(0, 0, m.mass().netWeight());
    const Eigen::Vector3d residual = q.total_mass_kg * acc - F;
    EXPECT_LT(residual.norm(), 1e-8 * (F.norm() + m.mass().netWeight())) << "trial " << trial;
  }
}

INSTANTIATE_TEST_SUITE_P(Winds, DynamicsInWind, ::testing::Values("none", "jet_stream", "profile:paper_fall_2km"),
                         [](const ::testing::TestParamInfo<std::string>& i) {
                           std::string n = i.param;
                           for (char& c : n)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return n;
                         });

// A steady level turn in calm air has a known answer: a circle flown at constant V and psidot.
// RK4 must converge to it at fourth order.
TEST(Rk4, ConvergesAtFourthOrderOnASteadyTurn) {
  const auto& c = test::defaultConfig();
  const AirshipDynamics m(c.model, nullptr);
  const double h = 15000.0, V = 14.0, phi = deg2rad(5.0);
  State x;
  x << V, 0.0, 0.0, 0.0, 0.0, h;
  // Newton on (Tr, alpha) so that Vdot = gammadot = 0.
  Control u(0.5, 0.05, phi);
  for (int it = 0; it < 30; ++it) {
    StateMatrix A;
    ControlMatrix B;
    const State f = m.rates(x, u, A, B);
    Eigen::Matrix2d J;
    J << B(0, 0), B(0, 1), B(1, 0), B(1, 1);
    const Eigen::Vector2d d = J.partialPivLu().solve(Eigen::Vector2d(f(0), f(1)));
    u(0) -= d(0);
    u(1) -= d(1);
  }
  const State f = m.rates(x, u);
  ASSERT_LT(std::abs(f(0)) + std::abs(f(1)), 1e-12);
  ASSERT_GT(u(0), 0.0);
  ASSERT_LT(u(0), 1.0);
  const double omega = f(kHeading), R = V / omega, T = 3000.0;
  auto exact = [&](double t) { return Eigen::Vector2d(R * std::sin(omega * t), R * (1.0 - std::cos(omega * t))); };
  auto error = [&](int steps) {
    const ControlSchedule s({0.0, T}, {u, u});
    const Trajectory tr = simulate(m, x, s, steps);
    const State& xf = tr.states.back();
    return (Eigen::Vector2d(xf(kNorth), xf(kEast)) - exact(T)).norm();
  };
  const double e1 = error(5), e2 = error(10), e3 = error(20);
  EXPECT_LT(e3, 1e-3);
  EXPECT_NEAR(std::log2(e1 / e2), 4.0, 0.3);
  EXPECT_NEAR(std::log2(e2 / e3), 4.0, 0.3);
}

TEST(ControlSchedule, InterpolatesLinearlyAndRejectsBadRows) {
  const ControlSchedule s({0.0, 10.0}, {Control(0, 0, 0), Control(1, 0.2, -0.1)});
  EXPECT_NEAR(s.at(2.5)(0), 0.25, 1e-15);
  EXPECT_NEAR(s.at(2.5)(1), 0.05, 1e-15);
  EXPECT_NEAR(s.at(20.0)(2), -0.1, 1e-15);
  EXPECT_THROW(ControlSchedule({0.0, 0.0}, {Control::Zero(), Control::Zero()}), std::invalid_argument);
  EXPECT_THROW(ControlSchedule({0.0, 1.0}, {Control::Zero(), Control(NAN, 0, 0)}), std::invalid_argument);
}
