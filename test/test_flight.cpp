// Unit tests of the closed loop's core (no ROS): saturation, the tracking LQR along case 2's plan,
// the controller's replanning and plan switch, the simulator's winds, the flight outcome.
#include <cmath>
#include <fstream>
#include <memory>
#include <random>
#include <set>

#include <gtest/gtest.h>
#include <Eigen/Dense>

#include "ascent_planner/control/control_limits.h"
#include "ascent_planner/control/tracking_controller.h"
#include "ascent_planner/control/tracking_lqr.h"
#include "ascent_planner/control/wind_estimator.h"
#include "ascent_planner/control/wind_margin.h"
#include "ascent_planner/dynamics/numdiff.h"
#include "ascent_planner/dynamics/rk4_integrator.h"
#include "ascent_planner/dynamics/simulation.h"
#include "ascent_planner/io/scenario_loader.h"
#include "ascent_planner/io/trajectory_csv.h"
#include "ascent_planner/io/wind_profile_loader.h"
#include "ascent_planner/sim/airship_simulator.h"
#include "ascent_planner/sim/flight_outcome.h"
#include "ascent_planner/sim/sim_wind.h"
#include "test_helpers.h"

using namespace ascent_planner;

namespace {

const Scenario& case2() {
  static const Scenario s = loadScenarios(test::configPath("scenarios.yaml"), test::defaultConfig()).get("case2");
  return s;
}

std::shared_ptr<const AirshipDynamics> modelIn(const std::string& wind) {
  const auto& c = test::defaultConfig();
  return std::make_shared<AirshipDynamics>(c.model, makeWind(c.wind, wind));
}

std::shared_ptr<const AirshipDynamics> jetModel(double scale = 1.0) {
  const auto& c = test::defaultConfig();
  SimWindSpec s;
  s.scale = scale;
  return std::make_shared<AirshipDynamics>(c.model, makeSimWind(c.wind, s));
}

/// Case 2's plan (docs/figures/case2.csv, written by scripts/reproduce_paper): its node controls
/// flown again on its 8000 RK4 steps in the jet stream, i.e. the trajectory the planner returned.
const Trajectory& case2Plan() {
  static const Trajectory t =
      simulate(*jetModel(), case2().boundary.initial, readControlScheduleCsv(ASCENT_TEST_PLAN_CSV), 8000);
  return t;
}

/// Flies `plan` from x0 with the controller in `truth` (1 s steps, as the simulator node does).
Trajectory fly(TrackingController& c, std::shared_ptr<const AirshipDynamics> truth, const State& x0,
               std::vector<State>* errors = nullptr) {
  AirshipSimulator sim(truth, case2().bounds, x0, 1.0);
  for (;;) {
    const TrackingOutput out = c.update(sim.time(), sim.state());
    if (errors) errors->push_back(out.error);
    if (out.finished) break;
    sim.advance(out.command, 1.0);
  }
  return sim.flown();
}

double horizontal(const State& e) { return std::hypot(e(kNorth), e(kEast)); }

}  // namespace

TEST(ControlLimits, SaturatesToTheBoundsOfEquation26) {
  const ConstraintBounds b;
  SaturationFlags f;
  Control u = saturate(Control(1.3, deg2rad(20.0), deg2rad(-7.0)), b, &f);
  EXPECT_DOUBLE_EQ(u(kThrottle), 1.0);
  EXPECT_DOUBLE_EQ(u(kAlpha), deg2rad(16.0));
  EXPECT_DOUBLE_EQ(u(kBank), -deg2rad(5.0));
  EXPECT_TRUE(f.throttle && f.alpha && f.bank);
  u = saturate(Control(0.5, 0.1, 0.05), b, &f);
  EXPECT_EQ(u, Control(0.5, 0.1, 0.05));
  EXPECT_FALSE(f.any());
  EXPECT_THROW(saturate(Control(NAN, 0.0, 0.0), b), std::invalid_argument);
}

TEST(TrackingLqr, RejectsPlansThatCannotBeFlown) {
  const auto m = jetModel();
  Trajectory one;
  one.time_s = {0.0};
  one.states = {case2().boundary.initial};
  one.controls = {Control(1.0, 0.05, 0.0)};
  EXPECT_THROW(TrackingLqr(*m, one), std::invalid_argument);  // fewer than two points
  Trajectory two = one;
  two.time_s.push_back(10.0);
  two.states.push_back(one.states[0]);
  two.controls.push_back(one.controls[0]);
  EXPECT_NO_THROW(TrackingLqr(*m, two));
  Trajectory bad = two;
  bad.states[1](kAltitude) = NAN;
  EXPECT_THROW(TrackingLqr(*m, bad), std::invalid_argument);
  bad = two;
  bad.controls[0](kBank) = INFINITY;
  EXPECT_THROW(TrackingLqr(*m, bad), std::invalid_argument);
  bad = two;
  bad.time_s[1] = 0.0;  // times must increase
  EXPECT_THROW(TrackingLqr(*m, bad), std::invalid_argument);
  bad = two;
  bad.controls.pop_back();
  EXPECT_THROW(TrackingLqr(*m, bad), std::invalid_argument);
  LqrWeights w;
  w.state_scale(kNorth) = 0.0;
  EXPECT_THROW(TrackingLqr(*m, two, w), std::invalid_argument);
}

TEST(TrackingLqr, HeadingErrorIsWrapped) {
  State x = State::Zero(), ref = State::Zero();
  x(kHeading) = deg2rad(-90.0);
  ref(kHeading) = deg2rad(630.0);  // the same direction, one and a half turns on
  EXPECT_NEAR(trackingError(x, ref)(kHeading), 0.0, 1e-12);
  x(kHeading) = deg2rad(-80.0);
  EXPECT_NEAR(trackingError(x, ref)(kHeading), deg2rad(10.0), 1e-12);
  x(kHeading) = deg2rad(-100.0);
  EXPECT_NEAR(trackingError(x, ref)(kHeading), deg2rad(-10.0), 1e-12);
}

// The step linearization is the exact derivative of the plan's own RK4 step under a held control
// deviation.
TEST(TrackingLqr, LinearizationIsTheDerivativeOfTheRk4Step) {
  const auto m = jetModel();
  const Trajectory& p = case2Plan();
  const TrackingLqr lqr(*m, p);
  for (std::size_t k : {100u, 2500u, 6000u}) {
    const double dt = p.time_s[k + 1] - p.time_s[k];
    const Control ua = p.controls[k], ub = p.controls[k + 1];
    auto step = [&](const Eigen::VectorXd& z) -> Eigen::VectorXd {
      const Control du = z.segment<3>(6);
      return rk4Step(*m, State(z.segment<6>(0)), ua + du, 0.5 * (ua + ub) + du, ub + du, dt);
    };
    Eigen::VectorXd z(9);
    State x = p.states[k];
    x(kNorth) = x(kEast) = 0.0;  // the rates do not depend on position; keeps the differences clean
    z << x, Control::Zero();
    Eigen::MatrixXd AB(6, 9);
    AB << lqr.linearization(k).A, lqr.linearization(k).B;
    EXPECT_LT(compareJacobian(AB, step, z, 1e-6).max_rel_error, 1e-4) << "step " << k;
  }
}

// The wind-shear instability (docs/MODEL.md): along case 2's plan, small errors grow open loop by
// two orders of magnitude; the LQR's closed loop contracts them.
TEST(TrackingLqr, GainsStabiliseTheLinearisedPlan) {
  const auto m = jetModel();
  const TrackingLqr lqr(*m, case2Plan());
  const LqrWeights w;
  const Eigen::DiagonalMatrix<double, kStateDim> S(w.state_scale), Sinv(w.state_scale.cwiseInverse());
  auto transition = [&](std::size_t k0, std::size_t k1, bool closed) {
    StateMatrix P = StateMatrix::Identity();
    for (std::size_t k = k0; k < k1; ++k) {
      const StepLinearization& L = lqr.linearization(k);
      P = (closed ? StateMatrix(L.A - L.B * lqr.gains()[k]) : L.A) * P;
    }
    return (Sinv * P * S).norm();  // in Bryson-scaled units: every component counts alike
  };
  // The climb through the jet (3.7 to 13.7 km).
  EXPECT_GT(transition(1000, 3000, false), 30.0);
  EXPECT_LT(transition(1000, 3000, true), 0.1);
  // The whole plan.
  EXPECT_GT(transition(0, 8000, false), 100.0);
  EXPECT_LT(transition(0, 8000, true), 1e-6);
}

// Flown in the plan's own wind from a perturbed start, the feed-forward alone drifts away while the
// LQR's error decays to metres.
TEST(TrackingLqr, ClosedLoopErrorDecaysFromAPerturbedStart) {
  const auto m = jetModel();
  State x0 = case2().boundary.initial;
  x0(kSpeed) += 0.5;
  x0(kHeading) += deg2rad(5.0);
  x0(kNorth) += 300.0;
  x0(kEast) -= 300.0;
  x0(kAltitude) += 30.0;
  TrackingControllerOptions o;
  o.mode = TrackingMode::kLqr;
  TrackingController lqr(m, case2(), o);
  lqr.adoptPlan(case2Plan(), 0.0);
  std::vector<State> e;
  fly(lqr, m, x0, &e);
  const double e0 = horizontal(e.front());
  EXPECT_LT(horizontal(e[e.size() / 2]), 0.5 * e0);
  EXPECT_LT(horizontal(e.back()), 100.0);
  EXPECT_LT(std::abs(e.back()(kAltitude)), 5.0);
  o.mode = TrackingMode::kOpenLoop;
  TrackingController open(m, case2(), o);
  open.adoptPlan(case2Plan(), 0.0);
  e.clear();
  fly(open, m, x0, &e);
  EXPECT_GT(horizontal(e.back()), 10.0 * e0);
}

// In a wind 10 % weaker than the plan's, feedback ends far closer to the station than the plan
// flown open loop.
TEST(TrackingLqr, FeedbackBeatsFeedForwardInAWindThePlanDidNotKnow) {
  const auto plan_wind = jetModel(), truth = jetModel(0.9);
  TrackingControllerOptions o;
  o.mode = TrackingMode::kOpenLoop;
  TrackingController open(plan_wind, case2(), o);
  open.adoptPlan(case2Plan(), 0.0);
  const FlightOutcome a = flightOutcome(fly(open, truth, case2().boundary.initial), case2().boundary, case2().bounds);
  o.mode = TrackingMode::kLqr;
  TrackingController lqr(plan_wind, case2(), o);
  lqr.adoptPlan(case2Plan(), 0.0);
  const FlightOutcome b = flightOutcome(fly(lqr, truth, case2().boundary.initial), case2().boundary, case2().bounds);
  EXPECT_GT(a.final_position_error_m, 5000.0);
  EXPECT_LT(b.final_position_error_m, 0.5 * a.final_position_error_m);
  EXPECT_LT(b.final_altitude_error_m, a.final_altitude_error_m);
}

// The first plan's margin for a forecast off by 20 %: case 2's plan, tracked by the LQR alone in
// the jet x1.2, is carried beyond the 185 km bound (docs/RESULTS.md's table: 25.8 km); in the jet
// x0.8 it stays inside. The margin is the plan's slack to that bound plus the crossing.
TEST(WindMargin, IsThePlansSlackPlusWhereTheLqrAloneCrossesTheAirspace) {
  TrackingControllerOptions o;
  const Trajectory& plan = case2Plan();
  const WindMargin m = windMargin(jetModel(), plan, case2(), o, 0.2);
  double east = -INFINITY;
  for (const State& x : plan.states) east = std::max(east, x(kEast));
  const double slack = case2().bounds.east_max_m - east;
  EXPECT_GT(slack, 30000.0);  // 146 km east at its farthest
  EXPECT_GT(m.stronger_excursion_m, 10000.0);
  EXPECT_LT(m.stronger_excursion_m, 40000.0);
  EXPECT_EQ(m.weaker_excursion_m, 0.0);
  EXPECT_NEAR(m.margin_m, slack + m.stronger_excursion_m, 1e-6);
  EXPECT_EQ(windMargin(jetModel(), plan, case2(), o, 0.0).margin_m, 0.0);       // no uncertainty
  EXPECT_EQ(windMargin(modelIn("none"), plan, case2(), o, 0.2).margin_m, 0.0);  // calm air scales to itself
  EXPECT_THROW(windMargin(jetModel(), plan, case2(), o, 1.0), std::invalid_argument);
  EXPECT_THROW(windMargin(jetModel(), plan, case2(), o, -0.1), std::invalid_argument);
}

TEST(TrackingController, ParsesTheControllerNames) {
  EXPECT_EQ(parseTrackingMode("open_loop"), TrackingMode::kOpenLoop);
  EXPECT_EQ(parseTrackingMode("lqr"), TrackingMode::kLqr);
  EXPECT_EQ(parseTrackingMode("lqr_replan"), TrackingMode::kLqrReplan);
  EXPECT_THROW(parseTrackingMode("pid"), std::invalid_argument);
  TrackingControllerOptions o;
  o.blend_time_s = -1.0;
  EXPECT_THROW(TrackingController(jetModel(), case2(), o), std::invalid_argument);
}

TEST(TrackingController, ValidatesEveryScalarOptionByItsParameterName) {
  std::set<std::string> names;
  for (const TrackingScalarOption& s : trackingScalarOptions()) {
    EXPECT_TRUE(names.insert(s.param).second) << s.param;
    TrackingControllerOptions o;
    EXPECT_NO_THROW(validate(o)) << s.param;  // the defaults are valid
    for (double bad : {-1.0, std::nan(""), double(INFINITY)}) {
      o.*s.field = bad;
      try {
        validate(o);
        ADD_FAILURE() << s.param << " = " << bad << " accepted";
      } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find(s.param), std::string::npos) << e.what();
      }
    }
    o.*s.field = 0.0;
    if (s.positive)
      EXPECT_THROW(validate(o), std::invalid_argument) << s.param;
    else
      EXPECT_NO_THROW(validate(o)) << s.param;
  }
  EXPECT_EQ(names.size(), 13u);  // every double of TrackingControllerOptions but the LQR weights
}

TEST(TrackingController, AsksForTheFirstPlanAndKeepsThePreviousOneOnABadPlan) {
  TrackingController c(jetModel(), case2(), TrackingControllerOptions());
  const State x0 = case2().boundary.initial;
  auto r = c.replanRequest(0.0, x0);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->reason, "first plan");
  EXPECT_DOUBLE_EQ(r->start_time_s, 0.0);
  EXPECT_EQ(r->initial_state, x0);
  EXPECT_TRUE(c.waitingForReplan(0.0));
  EXPECT_FALSE(c.replanRequest(0.0, x0));  // one at a time
  EXPECT_TRUE(c.completeReplan(r->id, &case2Plan()));
  EXPECT_TRUE(c.hasPlan());
  EXPECT_EQ(c.plansAdopted(), 1);
  EXPECT_EQ(c.replans(), 0);
  Trajectory bad = case2Plan();
  bad.states[10](kSpeed) = NAN;
  EXPECT_THROW(c.adoptPlan(bad, 100.0), std::invalid_argument);
  const TrackingOutput out = c.update(200.0, case2Plan().states[0]);
  EXPECT_DOUBLE_EQ(out.plan_time_s, 200.0);  // still the first plan, from t = 0
  EXPECT_EQ(c.plansAdopted(), 1);
}

// Replanning: thresholds, the minimum interval, the lead time and the predicted start state.
TEST(TrackingController, RequestsAReplanWhenTheErrorPassesAThreshold) {
  const auto m = jetModel();
  TrackingControllerOptions o;
  o.replan_position_error_m = 1000.0;
  o.replan_altitude_error_m = 100.0;
  o.replan_lead_time_s = 60.0;
  o.min_replan_interval_s = 600.0;
  TrackingController c(m, case2(), o);
  c.adoptPlan(case2Plan(), 0.0);
  const double t = 3000.0;
  const State ref = c.currentLqr()->reference(t);
  EXPECT_FALSE(c.replanRequest(t, ref));  // on the plan: nothing to do
  State x = ref;
  x(kAltitude) += 50.0;
  x(kNorth) += 900.0;
  EXPECT_FALSE(c.replanRequest(t, x));  // below both thresholds
  x(kAltitude) += 60.0;                 // 110 m
  auto r = c.replanRequest(t, x);
  ASSERT_TRUE(r);
  EXPECT_NE(r->reason.find("altitude"), std::string::npos);
  EXPECT_DOUBLE_EQ(r->start_time_s, t + 60.0);
  // The start state is the closed loop flown for the lead time in the controller's model.
  TrackingController twin(m, case2(), o);
  twin.adoptPlan(case2Plan(), 0.0);
  EXPECT_LT((r->initial_state - twin.predict(t, x, 60.0)).cwiseAbs().maxCoeff(), 1e-9);
  AirshipSimulator sim(m, case2().bounds, x, 1.0, t);
  for (int i = 0; i < 60; ++i) sim.advance(twin.update(sim.time(), sim.state()).command, 1.0);
  EXPECT_LT((r->initial_state - sim.state()).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_FALSE(c.waitingForReplan(t + 59.0));
  EXPECT_TRUE(c.waitingForReplan(t + 60.0));
  EXPECT_FALSE(c.completeReplan(r->id, nullptr));  // a failure: the current plan stays
  EXPECT_EQ(c.replanFailures(), 1);
  EXPECT_FALSE(c.waitingForReplan(t + 60.0));
  EXPECT_FALSE(c.replanRequest(t + 300.0, x));                     // within the minimum interval
  EXPECT_TRUE(c.replanRequest(t + 300.0, x, "new wind profile"));  // forced
  TrackingController late(m, case2(), o);
  late.adoptPlan(case2Plan(), 0.0);
  State far = late.currentLqr()->reference(18600.0);
  far(kNorth) += 5000.0;
  EXPECT_FALSE(late.replanRequest(18600.0, far));  // too little of the plan left
  o.mode = TrackingMode::kLqr;
  TrackingController lqr_only(m, case2(), o);
  lqr_only.adoptPlan(case2Plan(), 0.0);
  EXPECT_FALSE(lqr_only.replanRequest(t, x));
}

// Near the plan's end the thresholds and the interval shrink to their final values.
TEST(TrackingController, ReplansMoreOftenOnTheFinalApproach) {
  TrackingControllerOptions o;
  TrackingController c(jetModel(), case2(), o);
  const ReplanThresholds cruise = c.replanThresholds(2.0 * o.final_approach_s);
  EXPECT_DOUBLE_EQ(cruise.position_error_m, o.replan_position_error_m);
  EXPECT_DOUBLE_EQ(cruise.altitude_error_m, o.replan_altitude_error_m);
  EXPECT_DOUBLE_EQ(cruise.interval_s, o.min_replan_interval_s);
  const ReplanThresholds half = c.replanThresholds(0.5 * o.final_approach_s);
  EXPECT_DOUBLE_EQ(half.position_error_m, 0.5 * (o.replan_position_error_m + o.final_position_error_m));
  const ReplanThresholds end = c.replanThresholds(0.0);
  EXPECT_DOUBLE_EQ(end.position_error_m, o.final_position_error_m);
  EXPECT_DOUBLE_EQ(end.altitude_error_m, o.final_altitude_error_m);
  EXPECT_DOUBLE_EQ(end.interval_s, o.final_replan_interval_s);
  // 600 m off with 20 min to go: below the cruise threshold, above the one in force.
  c.adoptPlan(case2Plan(), 0.0);
  const double t = case2Plan().time_s.back() - 1200.0;
  State x = c.currentLqr()->reference(t);
  x(kEast) += 600.0;
  EXPECT_TRUE(c.replanRequest(t, x));
}

// The replan's start state is clamped into what the planner accepts (Eq. 26, the gamma limit).
TEST(TrackingController, ReplanStatesAreInsideThePlannersBounds) {
  TrackingControllerOptions o;
  o.replan_lead_time_s = 0.0;
  TrackingController c(jetModel(), case2(), o);
  c.adoptPlan(case2Plan(), 0.0);
  State x = c.currentLqr()->reference(3000.0);
  x(kGamma) = deg2rad(14.0);
  x(kEast) = 200000.0;
  x(kAltitude) += 500.0;
  auto r = c.replanRequest(3000.0, x);
  ASSERT_TRUE(r);
  EXPECT_DOUBLE_EQ(r->initial_state(kGamma), deg2rad(10.0));
  EXPECT_DOUBLE_EQ(r->initial_state(kEast), 185000.0);
  EXPECT_DOUBLE_EQ(r->initial_state(kAltitude), x(kAltitude));
}

// A new plan takes over at its start time and the command moves to it without a jump.
TEST(TrackingController, SwitchesPlansWithoutAJumpInTheCommands) {
  const auto m = jetModel();
  const Trajectory& p = case2Plan();
  // The second plan: case 2's controls from the switch on with the bank mirrored and 1 deg more angle
  // of attack, flown from where the airship will be at the switch: another feed-forward there.
  const double ts = 6000.0;
  auto second = [&](const State& x_switch) {
    const ControlSchedule s = readControlScheduleCsv(ASCENT_TEST_PLAN_CSV);
    std::vector<double> times;
    std::vector<Control> controls;
    for (std::size_t i = 0; i < s.times().size(); ++i)
      if (s.times()[i] >= ts) {
        times.push_back(s.times()[i] - ts);
        const Control& u = s.controls()[i];
        controls.push_back(Control(u(kThrottle), u(kAlpha) + deg2rad(1.0), -u(kBank)));
      }
    return simulate(*m, x_switch, ControlSchedule(times, controls), 4000);
  };
  auto commands = [&](double blend_time_s) {
    TrackingControllerOptions o;
    o.blend_time_s = blend_time_s;
    TrackingController c(m, case2(), o);
    c.adoptPlan(p, 0.0);
    AirshipSimulator sim(m, case2().bounds, c.currentLqr()->reference(ts - 120.0), 1.0, ts - 120.0);
    std::vector<Control> u;
    bool adopted = false;
    while (sim.time() < ts + 240.0) {
      if (!adopted && sim.time() >= ts - 60.0) {  // the answer arrives before the switch
        c.adoptPlan(second(c.predict(sim.time(), sim.state(), ts - sim.time())), ts);
        adopted = true;
      }
      const TrackingOutput out = c.update(sim.time(), sim.state());
      if (sim.time() >= ts) EXPECT_NEAR(out.plan_time_s, sim.time() - ts, 1e-9);
      u.push_back(out.command);
      sim.advance(out.command, 1.0);
    }
    double largest = 0.0;  // the largest change of the command in one second, scaled by its bounds
    const Control scale(1.0, deg2rad(16.0), deg2rad(5.0));
    for (std::size_t k = 1; k < u.size(); ++k)
      largest = std::max(largest, (u[k] - u[k - 1]).cwiseQuotient(scale).cwiseAbs().maxCoeff());
    return largest;
  };
  const double jump = commands(0.0), blended = commands(60.0);
  EXPECT_GT(jump, 0.2);  // without the blend the new feed-forward jumps in
  EXPECT_LT(blended, 0.25 * jump);
  EXPECT_LT(blended, 0.05);
}

// The replans' wind: measured where the airship has flown, the prior elsewhere, and the CSV the
// planner reads back.
TEST(WindEstimator, KnowsTheLevelsFlownAndFadesToThePriorAbove) {
  const WindModelPtr prior = makeWind(test::defaultConfig().wind, "jet_stream");
  // A prior weight so large that the strength stays 1: the offset alone.
  WindEstimator est(prior, 250.0, 2000.0, 1e12);
  EXPECT_TRUE(est.empty());
  for (double h = 0.0; h < 5000.0; h += 5.0) {  // a climb to 5 km in the jet plus 2 m/s east, -1 m/s north
    const WindSample w = prior->at(h);
    est.add(h, w.east_mps + 2.0, w.north_mps - 1.0);
  }
  est.add(100.0, NAN, 0.0);  // ignored
  EXPECT_NEAR(est.strength(), 1.0, 1e-6);
  const WindProfileData p = est.profile(0.0, 26000.0, "estimated");
  ASSERT_EQ(p.altitude_m.size(), 105u);  // bin centres 125 m ... 26125 m
  for (std::size_t i = 0; i < p.altitude_m.size(); ++i) {
    const double h = p.altitude_m[i];
    const WindSample w = prior->at(h);
    if (h < 5000.0) {  // a bin's mean is its centre's value to within the profile's curvature
      EXPECT_NEAR(p.east_mps[i], w.east_mps + 2.0, 0.05) << h;
      EXPECT_NEAR(p.north_mps[i], w.north_mps - 1.0, 0.05) << h;
    } else if (h > 4875.0 + 2000.0) {
      EXPECT_NEAR(p.east_mps[i], w.east_mps, 1e-6) << h;  // faded out: the prior
    } else {                                              // the offset fading over 2 km above the top bin (4875 m)
      const double weight = 1.0 - (h - 4875.0) / 2000.0;
      EXPECT_NEAR(p.east_mps[i], w.east_mps + 2.0 * weight, 0.05) << h;
      EXPECT_NEAR(p.north_mps[i], w.north_mps - 1.0 * weight, 0.05) << h;
    }
  }
  const std::string path = ::testing::TempDir() + "/estimated_wind.csv";
  writeWindProfileCsv(path, p);
  const LoadedWindProfile back = loadWindProfile(path);
  ASSERT_EQ(back.wind.altitude_m.size(), p.altitude_m.size());
  EXPECT_NEAR(back.wind.east_mps[7], p.east_mps[7], 1e-9);
  EXPECT_THROW(WindEstimator(nullptr), std::invalid_argument);
  EXPECT_THROW(WindEstimator(prior, 250.0, 2000.0, -1.0), std::invalid_argument);
}

// A jet stronger than the forecast, measured on its lower flank, is expected stronger above too:
// the prior's strength is the measured one, shrunk to 1 while the prior winds flown are weak.
TEST(WindEstimator, LearnsThePriorsStrengthFromItsLowerFlank) {
  const WindModelPtr prior = makeWind(test::defaultConfig().wind, "jet_stream");
  const auto climb = [&](WindEstimator& est, double top_m, double factor) {
    for (double h = 0.0; h < top_m; h += 5.0) {
      const WindSample w = prior->at(h);
      est.add(h, factor * w.east_mps, factor * w.north_mps);
    }
  };
  WindEstimator exact(prior, 250.0, 2000.0, 0.0);  // no shrinkage: the least-squares ratio itself
  EXPECT_DOUBLE_EQ(exact.strength(), 1.0);         // nothing measured
  climb(exact, 5000.0, 1.2);
  EXPECT_NEAR(exact.strength(), 1.2, 1e-3);
  const WindProfileData p = exact.profile(0.0, 26000.0, "estimated");
  for (std::size_t i = 0; i < p.altitude_m.size(); ++i) {  // every level, the core above included: 1.2 x
    const WindSample w = prior->at(p.altitude_m[i]);
    EXPECT_NEAR(p.east_mps[i], 1.2 * w.east_mps, 0.05 + 0.01 * std::abs(w.east_mps)) << p.altitude_m[i];
  }
  WindEstimator low(prior), high(prior);  // the default shrinkage
  climb(low, 500.0, 1.2);
  climb(high, 8000.0, 1.2);
  EXPECT_GT(low.strength(), 1.0);
  EXPECT_LT(low.strength(), 1.05);  // a few weak levels: still nearly the prior
  EXPECT_GT(high.strength(), 1.15);
  EXPECT_LT(high.strength(), 1.2);
  WindEstimator opposite(prior, 250.0, 2000.0, 0.0);
  climb(opposite, 8000.0, -1.0);
  EXPECT_DOUBLE_EQ(opposite.strength(), 0.0);  // clamped: never a reversed prior
}

// Winds that do not follow the prior's shape say little about its strength: a low-level wind
// 12 m/s stronger than a jet forecast's (a sounding's surface flow) is an offset, not a jet twice
// as strong, while the same levels scaled exactly still give the scale.
TEST(WindEstimator, DoesNotRescaleAPriorWhoseShapeTheWindsDoNotFollow) {
  const WindModelPtr prior = makeWind(test::defaultConfig().wind, "jet_stream");
  WindEstimator offset(prior), scaled(prior);
  double mp = 0.0, pp = 0.0;  // the ratio the residuals are not allowed to inflate
  for (double h = 0.0; h < 1000.0; h += 5.0) {
    const WindSample w = prior->at(h);
    offset.add(h, w.east_mps + 12.0, w.north_mps);
    scaled.add(h, 1.2 * w.east_mps, 1.2 * w.north_mps);
  }
  for (int k = 0; k < 4; ++k) {
    const WindSample w = prior->at(125.0 + 250.0 * k);
    const WindSample m = {w.east_mps + 12.0, w.north_mps};
    mp += m.east_mps * w.east_mps + m.north_mps * w.north_mps;
    pp += w.east_mps * w.east_mps + w.north_mps * w.north_mps;
  }
  ASSERT_GT((mp + 100.0) / (pp + 100.0), 1.5);  // the ratio with the nominal weight alone
  EXPECT_GT(offset.strength(), 1.0);
  EXPECT_LT(offset.strength(), 1.15);
  EXPECT_GT(scaled.strength(), 1.0);  // exactly scaled: the nominal shrinkage of a few weak levels
  EXPECT_NEAR(scaled.strength(), (1.2 * pp + 100.0) / (pp + 100.0), 0.01);  // bin means, not centres
  // The offset is kept where it was measured and fades above.
  const WindProfileData p = offset.profile(0.0, 26000.0, "estimated");
  EXPECT_NEAR(p.east_mps[1], prior->at(p.altitude_m[1]).east_mps + 12.0, 0.05);
}

TEST(SimWind, ScalesValuesAndDerivatives) {
  const auto& c = test::defaultConfig();
  SimWindSpec s;
  s.scale = 1.2;
  const WindModelPtr w = makeSimWind(c.wind, s), base = makeWind(c.wind, "jet_stream");
  for (double h : {500.0, 12135.0, 21000.0}) {
    const WindSample a = w->at(h), b = base->at(h);
    EXPECT_NEAR(a.east_mps, 1.2 * b.east_mps, 1e-12);
    EXPECT_NEAR(a.north_mps, 1.2 * b.north_mps, 1e-12);
    EXPECT_NEAR(a.deast_dh, 1.2 * b.deast_dh, 1e-15);
    EXPECT_NEAR(a.d2north_dh2, 1.2 * b.d2north_dh2, 1e-18);
  }
  EXPECT_NEAR(w->at(12135.0).east_mps, 1.2 * 42.6254, 1e-3);
  s.scale = -1.0;
  EXPECT_THROW(makeSimWind(c.wind, s), std::invalid_argument);
}

TEST(SimWind, TurbulenceIsSeededWithTheRequestedRmsAndExactSlopes) {
  const auto& c = test::defaultConfig();
  SimWindSpec s;
  s.source = "none";
  s.turbulence_rms_mps = 1.5;
  s.seed = 7;
  const WindModelPtr a = makeSimWind(c.wind, s), b = makeSimWind(c.wind, s);
  s.seed = 8;
  const WindModelPtr other = makeSimWind(c.wind, s);
  double sum2 = 0.0, diff = 0.0;
  int n = 0;
  for (double h = 0.0; h <= 26000.0; h += 5.0, ++n) {
    const WindSample wa = a->at(h);
    EXPECT_EQ(wa.east_mps, b->at(h).east_mps);  // same seed, same field
    sum2 += wa.east_mps * wa.east_mps + wa.north_mps * wa.north_mps;
    diff = std::max(diff, std::abs(wa.east_mps - other->at(h).east_mps));
  }
  EXPECT_NEAR(std::sqrt(sum2 / (2 * n)), 1.5, 0.4);  // the RMS of a finite sum of modes over 26 km
  EXPECT_GT(diff, 0.5);
  for (double h : {1234.0, 9876.0}) {  // slopes against central differences
    const double d = 0.01;
    const WindSample w = a->at(h), up = a->at(h + d), dn = a->at(h - d);
    EXPECT_NEAR(w.deast_dh, (up.east_mps - dn.east_mps) / (2 * d), 1e-6);
    EXPECT_NEAR(w.dnorth_dh, (up.north_mps - dn.north_mps) / (2 * d), 1e-6);
    EXPECT_NEAR(w.d2east_dh2, (up.deast_dh - dn.deast_dh) / (2 * d), 1e-8);
  }
}

// A wind file the simulator cannot parse gives the planner's line-numbered error.
TEST(SimWind, ABadFileGivesThePlannersLineNumberedError) {
  const std::string path = ::testing::TempDir() + "/bad_sim_wind.csv";
  std::ofstream(path) << "altitude_m,wind_east_mps,wind_north_mps\n0,1,0\n1000,abc,0\n";
  SimWindSpec s;
  s.source = "file:" + path;
  std::string planner_error, sim_error;
  try {
    makeWind(test::defaultConfig().wind, s.source);
  } catch (const InputError& e) {
    planner_error = e.what();
  }
  try {
    makeSimWind(test::defaultConfig().wind, s);
  } catch (const InputError& e) {
    sim_error = e.what();
  }
  EXPECT_NE(sim_error.find(path + ":3:"), std::string::npos) << sim_error;
  EXPECT_EQ(sim_error, planner_error);
}

TEST(AirshipSimulator, SaturatesTheCommandAndIntegratesByRk4) {
  const auto m = jetModel();
  const State x0 = case2().boundary.initial;
  AirshipSimulator sim(m, case2().bounds, x0, 0.5);
  const SaturationFlags f = sim.advance(Control(1.4, 0.05, deg2rad(9.0)), 1.0);
  EXPECT_TRUE(f.throttle && f.bank && !f.alpha);
  const Control applied(1.0, 0.05, deg2rad(5.0));
  EXPECT_EQ(sim.appliedCommand(), applied);
  State x = x0;
  for (int i = 0; i < 2; ++i) x = rk4Step(*m, x, applied, applied, applied, 0.5);
  EXPECT_LT((sim.state() - x).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_DOUBLE_EQ(sim.time(), 1.0);
  const Trajectory t = sim.flown();
  ASSERT_EQ(t.size(), 3u);  // two steps and the current state
  EXPECT_DOUBLE_EQ(t.time_s[1], 0.5);
  EXPECT_THROW(sim.advance(Control(NAN, 0.0, 0.0), 1.0), std::invalid_argument);
}

TEST(FlightOutcome, MeasuresTheStationErrorsAndTheAirspaceExcursion) {
  const Scenario& s = case2();
  Trajectory t;
  State x;
  x << 20.0, 0.0, deg2rad(-80.0), 300.0, -400.0, 20030.0;  // heading -80 deg: 10 deg off 270 deg
  State out = x;
  out(kEast) = s.bounds.east_max_m + 1234.0;
  out(kAltitude) = s.bounds.altitude_max_m + 10.0;
  t.time_s = {0.0, 10.0, 20.0};
  t.states = {x, out, x};
  t.controls.assign(3, Control::Zero());
  const FlightOutcome o = flightOutcome(t, s.boundary, s.bounds);
  EXPECT_DOUBLE_EQ(o.final_position_error_m, 500.0);
  EXPECT_NEAR(o.final_altitude_error_m, 30.0, 1e-9);
  EXPECT_NEAR(o.final_heading_error_deg, 10.0, 1e-9);
  EXPECT_NEAR(o.max_airspace_excursion_m, 1234.0, 1e-9);
  EXPECT_DOUBLE_EQ(airspaceExcursion(x, s.bounds), 0.0);
}
