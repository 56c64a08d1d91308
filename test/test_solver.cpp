#include <cmath>
#include <map>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "ascent_planner/dynamics/numdiff.h"
#include "ascent_planner/io/scenario_loader.h"
#include "ascent_planner/planner/ascent_planner.h"
#include "ascent_planner/nlp/feasibility_polish.h"
#include "ascent_planner/transcription/shooting_transcription.h"
#include "test_helpers.h"

using namespace ascent_planner;

namespace {
const ScenarioSet& scenarios() {
  static const ScenarioSet s = loadScenarios(test::configPath("scenarios.yaml"), test::defaultConfig());
  return s;
}
AirshipDynamics modelFor(const Scenario& s) {
  return AirshipDynamics(test::defaultConfig().model, makeWind(test::defaultConfig().wind, s.wind));
}

/// Each scenario planned once per test binary with the default options (cold start), shared by
/// the end-to-end tests below.
const PlanResult& planFor(const std::string& name) {
  static std::map<std::string, PlanResult> cache;
  auto it = cache.find(name);
  if (it == cache.end()) {
    const Scenario& sc = scenarios().get(name);
    it = cache.emplace(name, planAscent(modelFor(sc), sc, PlanOptions())).first;
  }
  return it->second;
}

/// The paper's terminal tolerances (0.1 m, 0.1 deg) and every path constraint within 1e-6.
void expectPapersTolerances(const VerificationReport& v) {
  EXPECT_LE(v.terminal_position_error_m, 0.1);
  EXPECT_LE(v.terminal_altitude_error_m, 0.1);
  EXPECT_LE(v.terminal_gamma_error_deg, 0.1);
  EXPECT_LE(v.terminal_heading_error_deg, 0.1);
  EXPECT_LE(v.max_violation, 1e-6) << v.worst_constraint;
}
}  // namespace

// The gradient of the objective and of every constraint matches finite differences at random
// points, for single and multiple shooting and every scenario option.
struct GradientCase {
  std::string scenario;
  int segments;
  double sharpness = 0.0;  ///< 0: per-interval maxima; > 0: their KS envelope
};
class TranscriptionGradients : public ::testing::TestWithParam<GradientCase> {};

TEST_P(TranscriptionGradients, MatchFiniteDifferences) {
  const Scenario& sc = scenarios().get(GetParam().scenario);
  const AirshipDynamics m = modelFor(sc);
  TranscriptionOptions to;
  to.nodes = 7;
  to.min_total_steps = 60;
  to.segments = GetParam().segments;
  to.aggregation_sharpness = GetParam().sharpness;
  ShootingTranscription nlp(m, sc, to);
  const InitialGuess g = initialGuess(m, sc, to.nodes);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(-0.05, 0.05);
  for (int trial = 0; trial < 3; ++trial) {
    // Horizons of 0.5-1.1 h: long unstable arcs in the jet stream make central differences
    // themselves inaccurate (the analytic sensitivities are exact; see test_dynamics).
    Eigen::VectorXd z = nlp.encode(g.controls.controls(), 2000.0 + 1000.0 * trial, nullptr);
    for (int i = 0; i < 3 * to.nodes; ++i) z(i) = std::clamp(z(i) + U(rng), nlp.lowerBounds()(i), nlp.upperBounds()(i));
    NlpEvaluation e;
    nlp.evaluate(z, true, e);
    auto all = [&](const Eigen::VectorXd& zz) -> Eigen::VectorXd {
      NlpEvaluation ee;
      nlp.evaluate(zz, false, ee);
      Eigen::VectorXd v(1 + ee.equalities.size() + ee.inequalities.size());
      v << ee.objective, ee.equalities, ee.inequalities;
      return v;
    };
    Eigen::MatrixXd analytic(1 + e.equalities.size() + e.inequalities.size(), nlp.numVariables());
    analytic << e.gradient.transpose(), e.equality_jacobian, e.inequality_jacobian;
    const Eigen::MatrixXd fd = finiteDifferenceJacobian(all, z, 1e-7);
    // Per-interval maxima are piecewise smooth: compare rows whose arg-max does not switch
    // within the finite-difference step (almost all of them), and require that nearly all match.
    int rows_ok = 0;
    for (int r = 0; r < analytic.rows(); ++r) {
      const double scale = std::max(fd.row(r).cwiseAbs().maxCoeff(), 1e-8);
      // 1e-3 of the row scale: a missing term or a sign error is O(1); central differences over a
      // whole trajectory with a clamped thrust table (|gamma| = 10 deg) reach ~1e-4 here. The
      // model and RK4-step Jacobians are checked to 1e-7 / 1e-4 in test_dynamics.
      if ((analytic.row(r) - fd.row(r)).cwiseAbs().maxCoeff() <= 1e-3 * scale)
        ++rows_ok;
      else if (r <= static_cast<int>(e.equalities.size()))  // objective and equalities are smooth
        ADD_FAILURE() << "row " << r << " analytic " << analytic.row(r) << "\nfd " << fd.row(r);
    }
    EXPECT_GE(rows_ok, static_cast<int>(0.97 * analytic.rows())) << "trial " << trial;
    // The KS envelope is smooth: a mismatch there is a bug, not an arg-max switch.
    if (GetParam().sharpness > 0.0) EXPECT_GE(rows_ok, analytic.rows() - 1) << "trial " << trial;
  }
}
INSTANTIATE_TEST_SUITE_P(Scenarios, TranscriptionGradients,
                         // Single shooting only in calm air: through the jet stream its terminal
                         // sensitivities reach 4e5 per radian and central differences are no
                         // longer a valid reference.
                         ::testing::Values(GradientCase{"case1", 1}, GradientCase{"case2", 6}, GradientCase{"case2", 3},
                                           GradientCase{"case4", 3}, GradientCase{"case2_power", 3},
                                           GradientCase{"case1_free_gamma", 2}, GradientCase{"case1", 1, 200.0},
                                           GradientCase{"case2", 3, 200.0}, GradientCase{"case4", 3, 50.0}));

TEST(Transcription, EnergyIntegralIsExactForLinearControls) {
  const Scenario& sc = scenarios().get("case3");
  const AirshipDynamics m = modelFor(sc);
  TranscriptionOptions to;
  to.nodes = 3;
  to.segments = 1;
  ShootingTranscription nlp(m, sc, to);
  // Tr: 0 -> 1 -> 0, alpha 0.1 rad constant, phi 0 over t_f = 2000 s:
  // int 1/2 Tr^2 = 1/2 * 2 * (1000/3) and int 1/2 alpha^2 = 1/2 * 0.01 * 2000.
  const Eigen::VectorXd z = nlp.encode({Control(0, 0.1, 0), Control(1, 0.1, 0), Control(0, 0.1, 0)}, 2000.0, nullptr);
  EXPECT_NEAR(nlp.energy(z), 1000.0 / 3.0 + 10.0, 1e-9);
}

TEST(FeasibilityPolish, RestoresFeasibilityOfALinearisedSystem) {
  // A toy problem: c(z) = z0^2 + z1 - 1 = 0, z1 <= 0.2, bounds [-2, 2].
  struct Toy : NlpProblem {
    int numVariables() const override { return 2; }
    int numEqualities() const override { return 1; }
    int numInequalities() const override { return 1; }
    Eigen::VectorXd lowerBounds() const override { return Eigen::Vector2d(-2, -2); }
    Eigen::VectorXd upperBounds() const override { return Eigen::Vector2d(2, 2); }
    void evaluate(const Eigen::VectorXd& z, bool grad, NlpEvaluation& e) override {
      e.objective = z.squaredNorm();
      e.equalities = Eigen::VectorXd::Constant(1, z(0) * z(0) + z(1) - 1);
      e.inequalities = Eigen::VectorXd::Constant(1, z(1) - 0.2);
      e.has_gradients = grad;
      if (grad) {
        e.gradient = 2 * z;
        e.equality_jacobian = Eigen::RowVector2d(2 * z(0), 1);
        e.inequality_jacobian = Eigen::RowVector2d(0, 1);
      }
    }
  } toy;
  const PolishResult r = polishFeasibility(toy, Eigen::Vector2d(0.5, 0.5), 1e-12);
  EXPECT_TRUE(r.converged);
  EXPECT_NEAR(r.z(0) * r.z(0) + r.z(1), 1.0, 1e-12);
  EXPECT_LE(r.z(1), 0.2 + 1e-12);
}

// The polish's least-norm step respects the box: a variable the step would push past its bound is
// fixed there and the others take up the rest, and an inequality near its bound may move inward.
TEST(FeasibilityPolish, FixesVariablesAtTheirBoundsAndLetsInactiveRowsMoveInward) {
  // c(z) = z0 + z1 - 3 = 0, g(z) = z1 - z0 <= 0 (starts 1e-12 from its bound), box [0, 2]^2.
  struct Toy : NlpProblem {
    int numVariables() const override { return 2; }
    int numEqualities() const override { return 1; }
    int numInequalities() const override { return 1; }
    Eigen::VectorXd lowerBounds() const override { return Eigen::Vector2d(0, 0); }
    Eigen::VectorXd upperBounds() const override { return Eigen::Vector2d(2, 2); }
    void evaluate(const Eigen::VectorXd& z, bool grad, NlpEvaluation& e) override {
      e.objective = 0.0;
      e.equalities = Eigen::VectorXd::Constant(1, z(0) + z(1) - 3);
      e.inequalities = Eigen::VectorXd::Constant(1, z(1) - z(0));
      e.has_gradients = grad;
      if (grad) {
        e.gradient = Eigen::Vector2d::Zero();
        e.equality_jacobian = Eigen::RowVector2d(1, 1);
        e.inequality_jacobian = Eigen::RowVector2d(-1, 1);
      }
    }
  } toy;
  const PolishResult r = polishFeasibility(toy, Eigen::Vector2d(1.0, 1.0 - 1e-12), 1e-12);
  ASSERT_TRUE(r.converged);
  // Least norm from (1, 1): (1.5, 1.5) is on the inequality's bound, so it is feasible.
  EXPECT_NEAR(r.z(0) + r.z(1), 3.0, 1e-12);
  EXPECT_LE(r.z(1) - r.z(0), 1e-12);
  // From (1.95, 0.0): the least-norm step (+0.525, +0.525) leaves the box; z0 stops at 2.
  const PolishResult b = polishFeasibility(toy, Eigen::Vector2d(1.95, 0.0), 1e-12);
  ASSERT_TRUE(b.converged);
  EXPECT_NEAR(b.z(0), 2.0, 1e-12);
  EXPECT_NEAR(b.z(1), 1.0, 1e-12);
}

// End-to-end: the paper's case 1 from a cold start. Converged status, the paper's terminal
// tolerances, every path constraint at every step, and the controls re-integrated with 4x finer
// steps still reach the target within 50 m.
TEST(Planner, Case1ConvergesVerifiedAndRobustToFinerIntegration) {
  const Scenario& sc = scenarios().get("case1");
  const AirshipDynamics m = modelFor(sc);
  PlanOptions po;
  const PlanResult& r = planFor("case1");
  ASSERT_TRUE(r.success) << r.message;
  EXPECT_TRUE(r.status == "FTOL_REACHED" || r.status == "XTOL_REACHED" || r.status == "SUCCESS") << r.status;
  const VerificationReport& v = r.verification;
  expectPapersTolerances(v);
  EXPECT_GE(r.steps, 1000);
  // Re-check independently of the report: every step of the returned trajectory.
  for (std::size_t k = 0; k < r.trajectory.size(); ++k) {
    const State& x = r.trajectory.states[k];
    ASSERT_GE(x(kAltitude), -1e-6);
    ASSERT_LE(x(kAltitude), 24000.0 + 1e-6);
    ASSERT_LE(std::abs(x(kSpeed) * std::sin(x(kGamma))), 8.0 + 1e-6);
    ASSERT_LE(std::abs(x(kGamma)), deg2rad(10.0) + 1e-6);
    ASSERT_LE(x(kEast), 185000.0);
  }
  const VerificationReport fine = verifyPlan(m, sc, r.schedule, 4 * r.steps);
  const State& xf = fine.trajectory.states.back();
  EXPECT_LE(std::hypot(xf(kNorth), xf(kEast)), 50.0);
  EXPECT_LE(std::abs(xf(kAltitude) - 20000.0), 50.0);
  // MODEL-NOTES: an independent reference gives case 1 in 4.41 h with the angle limit.
  EXPECT_NEAR(r.final_time_s / 3600.0, 4.41, 0.05);
  // Sec. V: a helix inside 60 km north and +-40 km east.
  EXPECT_LE(v.max_north_m, 60000.0);
  EXPECT_LE(std::max(v.max_east_m, -v.min_east_m), 40000.0);
  // Deterministic: the same request gives the same answer.
  const PlanResult again = planAscent(m, sc, po);
  EXPECT_EQ(again.final_time_s, r.final_time_s);
}

// Case 2 (the jet stream) from a cold start: converged and verified to the paper's tolerances.
TEST(Planner, Case2ConvergesAndVerifies) {
  const Scenario& sc = scenarios().get("case2");
  const AirshipDynamics m = modelFor(sc);
  const PlanResult& r = planFor("case2");
  ASSERT_TRUE(r.success) << r.message;
  const VerificationReport& v = r.verification;
  expectPapersTolerances(v);
  EXPECT_LE(v.max_east_m, 185000.0);
  // Sec. V: the jet stream carries the airship far east before it can turn back.
  EXPECT_GT(v.max_east_m, 50000.0);
  // The jet stream costs time: slower than case 1's 4.41 h.
  EXPECT_GT(r.final_time_s / 3600.0, 4.6);
  // Returned on the refined grid, and every step inside the airspace and the ceiling.
  EXPECT_GE(r.steps, 1000);
  EXPECT_EQ(r.steps, static_cast<int>(r.trajectory.size()) - 1);
  for (const State& x : r.trajectory.states) {
    ASSERT_GE(x(kAltitude), -1e-6);
    ASSERT_LE(x(kAltitude), 24000.0 + 1e-6);
    ASSERT_LE(std::abs(x(kSpeed) * std::sin(x(kGamma))), 8.0 + 1e-6);
    ASSERT_LE(std::abs(x(kGamma)), deg2rad(10.0) + 1e-6);
  }
  // Open-loop unstable through the jet, yet the controls re-integrated with 4x finer steps still
  // reach the target within 50 m: the trajectory is the controls' flow, not an artefact of the step.
  const VerificationReport fine = verifyPlan(m, sc, r.schedule, 4 * r.steps);
  const State& xf = fine.trajectory.states.back();
  EXPECT_LE(std::hypot(xf(kNorth), xf(kEast)), 50.0);
  EXPECT_LE(std::abs(xf(kAltitude) - 20000.0), 50.0);
}

// Whatever the scenario, success is only ever reported for a verified trajectory.
class PaperCases : public ::testing::TestWithParam<std::string> {};
TEST_P(PaperCases, SuccessImpliesVerifiedTrajectory) {
  const Scenario& sc = scenarios().get(GetParam());
  const AirshipDynamics m = modelFor(sc);
  const PlanResult& r = planFor(GetParam());
  const VerificationReport v = verifyPlan(m, sc, r.schedule, r.steps);
  EXPECT_EQ(r.success, v.ok() && r.nodes == PlanOptions().nodes &&
                           (r.status == "FTOL_REACHED" || r.status == "XTOL_REACHED" || r.status == "SUCCESS"))
      << r.message;
  EXPECT_FALSE(r.message.empty());
  if (!r.success)
    EXPECT_TRUE(r.message.find("not converged") != std::string::npos ||
                r.message.find("verification failed") != std::string::npos)
        << r.message;
}
INSTANTIATE_TEST_SUITE_P(Table3, PaperCases, ::testing::Values("case2", "case3", "case4"));

// Table 3's trends: the jet stream costs time, and weighting the control energy trades time for
// energy: t_f(1) < t_f(2) < t_f(3) < t_f(4) and energy(2) > energy(3) > energy(4), each plan
// converged from a cold start and verified to the paper's tolerances.
TEST(Planner, Table3TrendsHoldBetweenConvergedPlans) {
  const PlanResult& c1 = planFor("case1");
  const PlanResult& c2 = planFor("case2");
  const PlanResult& c3 = planFor("case3");
  const PlanResult& c4 = planFor("case4");
  for (const PlanResult* r : {&c1, &c2, &c3, &c4}) {
    ASSERT_TRUE(r->success) << r->scenario.name << ": " << r->message;
    expectPapersTolerances(r->verification);
  }
  EXPECT_LT(c1.final_time_s, c2.final_time_s);
  EXPECT_LT(c2.final_time_s, c3.final_time_s);
  EXPECT_LT(c3.final_time_s, c4.final_time_s);
  EXPECT_LT(c3.energy, c2.energy);
  EXPECT_LT(c4.energy, c3.energy);
  // Each weighted plan beats the minimum-time plan on its own cost (t_f + eta energy).
  EXPECT_LT(c3.cost, c2.final_time_s + 1.0 * c2.energy);
  EXPECT_LT(c4.cost, c2.final_time_s + 100.0 * c2.energy);
  // The controls of every case, re-integrated with 4x finer steps, still reach the target within 50 m.
  for (const PlanResult* r : {&c3, &c4}) {
    const VerificationReport fine = verifyPlan(modelFor(r->scenario), r->scenario, r->schedule, 4 * r->steps);
    const State& xf = fine.trajectory.states.back();
    EXPECT_LE(std::hypot(xf(kNorth), xf(kEast)), 50.0) << r->scenario.name;
    EXPECT_LE(std::abs(xf(kAltitude) - 20000.0), 50.0) << r->scenario.name;
  }
}

// Infeasible requests end with a failure status and a clear message, never with success.
TEST(Planner, TargetAboveCeilingIsRejected) {
  Scenario sc = scenarios().get("case2");
  sc.boundary.target_altitude_m = 25000.0;
  EXPECT_THROW(validateScenario(sc, test::defaultConfig()), std::invalid_argument);
  try {
    validateScenario(sc, test::defaultConfig());
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("target.altitude_m"), std::string::npos);
  }
}

TEST(Planner, ZeroNodesIsAFailureWithAMessage) {
  const Scenario& sc = scenarios().get("case1");
  PlanOptions po;
  po.nodes = 0;
  const PlanResult r = planAscent(modelFor(sc), sc, po);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.status, "INVALID_REQUEST");
  EXPECT_NE(r.message.find("nodes"), std::string::npos);
}

// A cancelled plan (on_iteration returns false) stops at once: no later phase, no success.
TEST(Planner, CancellingFromTheProgressCallbackStopsEveryPhase) {
  const Scenario& sc = scenarios().get("case4");  // three phases when not cancelled
  PlanOptions po;
  int calls = 0;
  po.on_iteration = [&calls](const IterationInfo&) { return ++calls < 5; };
  const PlanResult r = planAscent(modelFor(sc), sc, po);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.status, "FORCED_STOP");
  EXPECT_EQ(calls, 5);
  ASSERT_EQ(r.stages.size(), 1u);
  EXPECT_NE(r.message.find("not converged"), std::string::npos) << r.message;
}

TEST(Planner, EasternBoundOfFiveKilometresInTheJetStreamNeverSucceeds) {
  Scenario sc = scenarios().get("case2");
  sc.bounds.east_max_m = 5000.0;
  PlanOptions po;
  po.max_time_s = 20.0;
  const PlanResult r = planAscent(modelFor(sc), sc, po);
  EXPECT_FALSE(r.success);
  EXPECT_FALSE(r.message.empty());
}
