// Slow end-to-end solves with the default planner options (config/planner.yaml): the paper's four
// cases, real soundings, a mid-flight replan, and the requests that must fail.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "ascent_planner/environment/scaled_wind.h"
#include "ascent_planner/planner/ascent_planner.h"
#include "ascent_planner/transcription/multiple_shooting.h"
#include "test_helpers.h"

using namespace ascent_planner;

namespace {

const std::string kSounding = std::string(ASCENT_TEST_DATA_DIR) + "/soundings/camborne-03808-2012-06-22-12Z.txt";

/// Each scenario planned once per test binary with the default options (cold start).
const PlanResult& planFor(const std::string& name) {
  static std::map<std::string, PlanResult> cache;
  auto it = cache.find(name);
  if (it == cache.end()) {
    const Scenario& sc = test::scenarios().get(name);
    it = cache.emplace(name, planAscent(test::modelFor(sc), sc, test::planOptions())).first;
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

/// The returned controls integrated 4x finer still end within 50 m of the station.
void expectFinerReplayOnTarget(const PlanResult& r) {
  const VerificationReport fine = verifyPlan(test::modelFor(r.scenario), r.scenario, r.schedule, 4 * r.steps);
  const State& xf = fine.trajectory.states.back();
  const BoundaryConditions& bc = r.scenario.boundary;
  EXPECT_LE(std::hypot(xf(kNorth) - bc.target_north_m, xf(kEast) - bc.target_east_m), 50.0) << r.scenario.name;
  EXPECT_LE(std::abs(xf(kAltitude) - bc.target_altitude_m), 50.0) << r.scenario.name;
}

/// The first stage of `r` named `name`, or nullptr.
const StageReport* findStage(const PlanResult& r, const std::string& name) {
  const auto it = std::find_if(r.stages.begin(), r.stages.end(), [&](const StageReport& s) { return s.name == name; });
  return it == r.stages.end() ? nullptr : &*it;
}

/// The names of `r`'s stages, in order.
std::vector<std::string> stageNames(const PlanResult& r) {
  std::vector<std::string> names;
  for (const StageReport& st : r.stages) names.push_back(st.name);
  return names;
}

/// Whether `s` begins with `prefix` (a stage name with its prefix: direct_, into_wind_, ...).
bool startsWith(const std::string& s, const char* prefix) { return s.rfind(prefix, 0) == 0; }

}  // namespace

// Each of Table 3's cases from a cold start: verified to the paper's tolerances on the returned
// (refined) grid, every step inside Eq. 26 and the gamma limit, robust to a 4x finer integration.
class PaperCases : public ::testing::TestWithParam<std::string> {};
TEST_P(PaperCases, ConvergeVerifiedOnTheRefinedGridAndRobustToFinerIntegration) {
  const PlanResult& r = planFor(GetParam());
  ASSERT_TRUE(r.success) << r.message;
  EXPECT_EQ(r.status, PlanStatus::kSuccess);
  EXPECT_EQ(r.solver_status, SolverStatus::kConverged);
  EXPECT_TRUE(r.first_order_optimal) << r.kkt_residual;
  expectPapersTolerances(r.verification);
  const PlanOptions po = test::planOptions();
  EXPECT_EQ(r.steps, static_cast<int>(r.trajectory.size()) - 1);
  EXPECT_GE(r.steps, po.min_total_steps * po.refine_steps_factor);
  for (const State& x : r.trajectory.states) {
    ASSERT_GE(x(kAltitude), -1e-6);
    ASSERT_LE(x(kAltitude), 24000.0 + 1e-6);
    ASSERT_LE(std::abs(x(kSpeed) * std::sin(x(kGamma))), 8.0 + 1e-6);
    ASSERT_LE(std::abs(x(kGamma)), deg2rad(10.0) + 1e-6);
    ASSERT_LE(x(kEast), 185000.0 + 1e-6);
  }
  expectFinerReplayOnTarget(r);
}
INSTANTIATE_TEST_SUITE_P(Table3, PaperCases, ::testing::Values("case1", "case2", "case3", "case4"));

// Case 1 is MODEL-NOTES' independent reference (4.41 h) and the helix of Sec. V; the same request
// gives the same plan (to round-off: the segments are integrated on two threads).
TEST(Planner, Case1IsTheReferenceHelix) {
  const PlanResult& r = planFor("case1");
  ASSERT_TRUE(r.success) << r.message;
  EXPECT_NEAR(r.final_time_s / 3600.0, 4.41, 0.05);
  EXPECT_LE(r.verification.max_north_m, 60000.0);
  EXPECT_LE(std::max(r.verification.max_east_m, -r.verification.min_east_m), 40000.0);
  const Scenario& sc = test::scenarios().get("case1");
  EXPECT_NEAR(planAscent(test::modelFor(sc), sc, test::planOptions()).final_time_s, r.final_time_s, 1e-6);
}

// Table 3's trends: the jet stream costs time, and weighting the energy trades time for energy;
// each weighted plan beats the minimum-time plan on its own cost.
TEST(Planner, Table3TrendsHoldBetweenConvergedPlans) {
  const PlanResult &c1 = planFor("case1"), &c2 = planFor("case2"), &c3 = planFor("case3"), &c4 = planFor("case4");
  for (const PlanResult* r : {&c1, &c2, &c3, &c4}) {
    ASSERT_TRUE(r->success) << r->scenario.name << ": " << r->message;
    // Every Ipopt stage stops at Ipopt's scaled constraint tolerance 1e-5 (0.1 m, 1e-6 rad); the
    // plan is the requested grid's point polished onto the constraints on the 8x finer grid, and
    // a first-order point of the NLP.
    const StageReport* solve = findStage(*r, "solve");
    const StageReport* refine = findStage(*r, "refine");
    ASSERT_NE(solve, nullptr) << stagesSummary(r->stages);
    ASSERT_NE(refine, nullptr) << stagesSummary(r->stages);
    EXPECT_EQ(solve->status, "CONVERGED");
    EXPECT_LT(solve->max_violation, 1e-5) << r->scenario.name << ": " << stagesSummary(r->stages);
    EXPECT_EQ(refine->status, "REFINED");
    EXPECT_LT(refine->max_violation, 1e-9) << r->scenario.name << ": " << stagesSummary(r->stages);
    EXPECT_TRUE(r->first_order_optimal) << r->scenario.name << ": residual " << r->kkt_residual;
  }
  EXPECT_LT(c1.final_time_s, c2.final_time_s);
  EXPECT_LT(c2.final_time_s, c3.final_time_s);
  EXPECT_LT(c3.final_time_s, c4.final_time_s);
  EXPECT_LT(c3.energy, c2.energy);
  EXPECT_LT(c4.energy, c3.energy);
  EXPECT_LT(c3.cost, c2.final_time_s + 1.0 * c2.energy);
  EXPECT_LT(c4.cost, c2.final_time_s + 100.0 * c2.energy);
  // Sec. V: the jet stream carries the airship far east before it can turn back.
  EXPECT_GT(c2.verification.max_east_m, 50000.0);
}

// A request without the gamma limit is planned as its twin with the limit, whose plan meets every
// constraint of the request: returned verified against the request (whose rows have no gamma
// limit), the twin's stages renamed, and not claimed a first-order point of the request.
TEST(Planner, ARequestWithoutTheGammaLimitReturnsThePlanOfItsTwinWithIt) {
  const Scenario& sc = test::scenarios().get("case1_free_gamma");
  ASSERT_FALSE(sc.gamma_limit);
  const PlanResult r = planAscent(test::modelFor(sc), sc, test::planOptions());
  ASSERT_TRUE(r.success) << r.message;
  const PlanResult& twin = planFor("case1");
  EXPECT_FALSE(r.scenario.gamma_limit);
  EXPECT_FALSE(r.first_order_optimal);
  EXPECT_TRUE(twin.first_order_optimal);
  EXPECT_NEAR(r.final_time_s, twin.final_time_s, 1e-6);
  expectPapersTolerances(r.verification);
  double max_gamma = 0.0;
  for (const State& x : r.trajectory.states) max_gamma = std::max(max_gamma, std::abs(x(kGamma)));
  EXPECT_LE(max_gamma, sc.bounds.gamma_max_rad + 1e-6);
  EXPECT_NE(findStage(r, "gamma_limited_refine"), nullptr) << stagesSummary(r.stages);
  EXPECT_EQ(findStage(r, "refine"), nullptr) << stagesSummary(r.stages);
  EXPECT_NE(r.message.find("planned with the gamma limit"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("not of this one"), std::string::npos) << r.message;
}

// NLopt's SLSQP, the paper's SQP family, plans case 1 too (on its interval-envelope rows), to its
// own convergence: its one stage has only the plan's deadline (no Ipopt stage limit cuts it).
TEST(Planner, SlsqpPlansCase1) {
  const Scenario& sc = test::scenarios().get("case1");
  PlanOptions po = test::planOptions();
  po.backend = SolverBackend::kSlsqp;
  const PlanResult r = planAscent(test::modelFor(sc), sc, po);
  ASSERT_TRUE(r.success) << r.message;
  EXPECT_EQ(r.solver_status, SolverStatus::kConverged) << r.message;
  expectPapersTolerances(r.verification);
  // Its interval envelopes are conservative (never below the steps' maximum): a few % slower.
  EXPECT_LT(r.final_time_s / 3600.0, 1.06 * 4.41);
}

// Many nodes on few steps (201 nodes on the default 1000 RK4 steps: 5 per interval, none fewer
// to give): the coarse solve and the wind continuation run on a fifth of the nodes, and the
// requested grid starts from that plan and its multipliers read by time. Case 2 plans, verified,
// no slower an ascent than on the default 41 nodes (whose controls the finer grid can represent).
// On segments of 5 row steps the rows are left out only twice as far from their bounds as on the
// default grid's 25 (screenDistance): the solution does not come near a bound left out, so the
// requested grid is solved once (with the default grid's distance it came near one and was
// solved again: "solve_screened" then "solve").
TEST(Planner, ManyNodesOnFewStepsStartFromACoarseGridOfFewerNodes) {
  const PlanResult& c2 = planFor("case2");
  ASSERT_TRUE(c2.success) << c2.message;
  PlanOptions po = test::planOptions();
  po.nodes = 201;
  const PlanResult r = planAscent(test::modelFor(c2.scenario), c2.scenario, po);
  ASSERT_TRUE(r.success) << r.message;
  expectPapersTolerances(r.verification);
  expectFinerReplayOnTarget(r);
  ASSERT_FALSE(r.stages.empty());
  EXPECT_EQ(r.stages.front().name, "coarse");
  EXPECT_EQ(r.stages.front().nodes, 41);
  const StageReport* solve = findStage(r, "solve");
  ASSERT_NE(solve, nullptr);
  EXPECT_EQ(solve->nodes, 201);
  EXPECT_EQ(findStage(r, "solve_screened"), nullptr) << stagesSummary(r.stages);
  EXPECT_LE(r.final_time_s, c2.final_time_s);
}

// A coarse grid (here case 1's coarse solve, 6 RK4 steps per control interval) has its
// intermediate path rows at every second step: its plan only starts the requested grid, which has
// a row at every step, and its iterations are mostly MUMPS factorizing a KKT row per path row.
TEST(Planner, ACoarseGridHasItsPathRowsAtEverySecondStep) {
  const PlanResult& r = planFor("case1");
  ASSERT_TRUE(r.success) << r.message;
  ASSERT_FALSE(r.stages.empty());
  const StageReport& coarse = r.stages.front();
  ASSERT_EQ(coarse.name, "coarse") << stagesSummary(r.stages);
  const int spi = coarse.steps / (coarse.nodes - 1);
  ASSERT_EQ(spi % 2, 0) << "the test needs a coarse grid of an even number of steps per interval: " << spi;
  TranscriptionOptions to;
  to.nodes = coarse.nodes;
  to.steps_per_interval = spi;
  to.path_rows = PathRows::kEveryStep;
  to.path_row_stride = 2;
  const AirshipDynamics model = test::modelFor(r.scenario);
  EXPECT_EQ(coarse.rows, MultipleShooting(model, r.scenario, to).numConstraints());
  to.path_row_stride = 1;
  EXPECT_LT(coarse.rows, MultipleShooting(model, r.scenario, to).numConstraints());
  const StageReport* solve = findStage(r, "solve");
  ASSERT_NE(solve, nullptr);
  EXPECT_GT(solve->rows, coarse.rows);  // the requested grid: 1000 steps, a row at every one
}

// A grid four times finer than the default (100 RK4 steps per control interval) has its path rows
// at every 4th step, as dense as the default grid's: it converges to the default grid's ascent
// (with a row at every step it ended at a 10.8 h flight that failed the verification), and the
// plan it returns, on 8x its steps, holds every path constraint at every step.
TEST(Planner, AFourTimesFinerGridConvergesToTheSameAscent) {
  const PlanResult& c2 = planFor("case2");
  ASSERT_TRUE(c2.success) << c2.message;
  PlanOptions po = test::planOptions();
  po.min_total_steps = 4 * po.min_total_steps;
  const PlanResult r = planAscent(test::modelFor(c2.scenario), c2.scenario, po);
  ASSERT_TRUE(r.success) << r.message;
  EXPECT_TRUE(r.first_order_optimal) << r.kkt_residual;
  expectPapersTolerances(r.verification);
  expectFinerReplayOnTarget(r);
  const StageReport* solve = findStage(r, "solve");
  ASSERT_NE(solve, nullptr) << stagesSummary(r.stages);
  EXPECT_EQ(solve->status, "CONVERGED");
  EXPECT_GE(solve->steps, po.min_total_steps);
  EXPECT_EQ(r.steps, solve->steps * po.refine_steps_factor);
  EXPECT_NEAR(r.final_time_s, c2.final_time_s, 2e-3 * c2.final_time_s);
}
// A mid-flight replan: half way along case 2's plan, warm-started from the plan shifted there,
// it plans and verifies from that state.
TEST(Planner, MidFlightReplanFromTheShiftedPlan) {
  const PlanResult& c2 = planFor("case2");
  ASSERT_TRUE(c2.success) << c2.message;
  const State from = c2.trajectory.states[c2.trajectory.size() / 2];
  Scenario sc = c2.scenario;
  sc.boundary.initial = from;
  PlanOptions po = test::planOptions();
  po.warm_start = shiftedWarmStart(c2, from);
  ASSERT_TRUE(po.warm_start);
  const PlanResult r = planAscent(test::modelFor(sc), sc, po);
  ASSERT_TRUE(r.success) << r.message;
  expectPapersTolerances(r.verification);
  EXPECT_TRUE(r.trajectory.states.front().isApprox(from));
  // The rest of the old plan is a feasible candidate: the replan takes no longer than it.
  EXPECT_LE(r.final_time_s, c2.final_time_s - c2.trajectory.time_s[c2.trajectory.size() / 2] + 60.0);
}

// Requests a few kilometres from the station, at its altitude (a tracking controller's last
// replans): they arrive in one to five minutes. With t_f's box at 600 s they had to loiter, and
// neither planned (NOT_CONVERGED): calm air 1 km east of the station heading west, and the jet
// stream 3 km south-west of it with the wind behind (the station's arrival heading 48 deg).
TEST(Planner, ARequestNearTheStationArrivesInMinutes) {
  Scenario calm = test::scenarios().get("case1");
  calm.boundary.initial << 18.5, 0.0, deg2rad(270.0), 0.0, 1000.0, calm.boundary.target_altitude_m;
  Scenario jet = test::scenarios().get("case2");
  jet.boundary.initial << 18.5, 0.0, deg2rad(48.0), -2000.0, -2230.0, jet.boundary.target_altitude_m;
  jet.boundary.target_heading_rad = deg2rad(48.0);
  for (Scenario sc : {calm, jet}) {
    SCOPED_TRACE(sc.name);
    validateScenario(sc, test::defaultConfig());
    const AirshipDynamics model = test::modelFor(sc);
    const PlanResult r = planAscent(model, sc, test::planOptions());
    ASSERT_TRUE(r.success) << r.message;
    expectPapersTolerances(r.verification);
    expectFinerReplayOnTarget(r);
    const BoundaryConditions& bc = sc.boundary;
    const double distance = std::hypot(bc.initial(kNorth) - bc.target_north_m, bc.initial(kEast) - bc.target_east_m);
    const WindSample w = model.wind().at(bc.target_altitude_m);
    EXPECT_LT(r.final_time_s, 300.0);
    // No faster than the speed bound with the wind behind; in calm air about the straight line at
    // the level trim speed at 20 km (18.5 m/s).
    EXPECT_GT(r.final_time_s, distance / (sc.bounds.speed_max_mps + std::hypot(w.east_mps, w.north_mps)));
    if (sc.wind == "none") EXPECT_NEAR(r.final_time_s, distance / 18.5, 0.1 * distance / 18.5);
  }
}

// A replan repeats itself, to the last bit, whatever the process solved before it (a node's replan
// in its third hour is the replan planned alone): MUMPS' SCOTCH ordering starts every solve from
// the same random state.
TEST(Planner, AReplanIsTheSameWhateverTheProcessSolvedBefore) {
  const PlanResult& c2 = planFor("case2");
  ASSERT_TRUE(c2.success) << c2.message;
  const auto replan = [&c2](std::size_t at) {
    const State from = c2.trajectory.states[at];
    Scenario sc = c2.scenario;
    sc.boundary.initial = from;
    PlanOptions po = test::planOptions();
    po.warm_start = shiftedWarmStart(c2, from);
    return planAscent(test::modelFor(sc), sc, po);
  };
  const std::size_t half = c2.trajectory.size() / 2;
  const PlanResult first = replan(half);
  ASSERT_TRUE(first.success) << first.message;
  ASSERT_TRUE(replan(half / 2).success);
  const PlanResult again = replan(half);
  ASSERT_TRUE(again.success) << again.message;
  EXPECT_EQ(again.iterations, first.iterations);
  EXPECT_EQ(again.final_time_s, first.final_time_s);
}

// A replan from a plan whose heading has wound a full turn on (a plan that turned past north):
// the request's initial heading arrives wrapped into [0, 2 pi) (validateScenario), and the warm
// start still plans from it directly, on the plan's branch of the heading.
TEST(Planner, AReplanFromAPlanThatTurnedAFullCircleStartsOnItsBranch) {
  const PlanResult& c2 = planFor("case2");
  ASSERT_TRUE(c2.success) << c2.message;
  PlanResult wound = c2;
  for (State& x : wound.trajectory.states) x(kHeading) += 2.0 * kPi;
  const State from = wound.trajectory.states[wound.trajectory.size() / 2];
  Scenario sc = c2.scenario;
  sc.boundary.initial = from;
  validateScenario(sc, test::defaultConfig());
  ASSERT_LT(sc.boundary.initial(kHeading), 2.0 * kPi);  // wrapped, a turn away from the plan's
  PlanOptions po = test::planOptions();
  po.warm_start = shiftedWarmStart(wound, from);
  ASSERT_TRUE(po.warm_start);
  const PlanResult r = planAscent(test::modelFor(sc), sc, po);
  ASSERT_TRUE(r.success) << r.message;
  ASSERT_FALSE(r.stages.empty());
  // The warm start itself (its solve, maybe first with rows left out), no failed warm_ stages.
  EXPECT_EQ(r.stages.front().name.rfind("solve", 0), 0u) << stagesSummary(r.stages);
  EXPECT_NEAR(r.trajectory.states.front()(kHeading), sc.boundary.initial(kHeading), 1e-9);
}

// A mid-flight replan in a wind the plan did not know (a new estimate: the jet 15 % stronger),
// warm-started from the plan made in the forecast's jet: the plan's remainder is re-solved in its
// own wind, then carried to the new one by the wind continuation; the plan verifies in the new wind.
TEST(Planner, AReplanInAStrongerJetContinuesFromThePlansWind) {
  const PlanResult& c2 = planFor("case2");
  ASSERT_TRUE(c2.success) << c2.message;
  const std::size_t k = c2.trajectory.size() / 4;
  const State from = c2.trajectory.states[k];
  Scenario sc = c2.scenario;
  sc.boundary.initial = from;
  const AirshipDynamics forecast = test::modelFor(c2.scenario);
  const AirshipDynamics stronger = forecast.withWind(std::make_shared<ScaledWind>(forecast.environment().wind, 1.15));
  PlanOptions po = test::planOptions();
  po.warm_start = shiftedWarmStart(c2, from);
  ASSERT_TRUE(po.warm_start);
  po.warm_start->wind = forecast.environment().wind;
  const PlanResult r = planAscent(stronger, sc, po);
  ASSERT_TRUE(r.success) << r.message;
  expectPapersTolerances(r.verification);
  std::vector<std::string> stages;
  for (const StageReport& s : r.stages) stages.push_back(s.name);
  ASSERT_GE(stages.size(), 3u);
  EXPECT_EQ(stages.front(), "wind_0");                                         // the remainder in its own wind
  EXPECT_NE(std::find(stages.begin(), stages.end(), "wind_1"), stages.end());  // the new wind reached
  EXPECT_TRUE(r.trajectory.states.front().isApprox(from));
  // In the same wind the warm start goes straight to the requested grid. Far from this wind's
  // solution, its solve with the path rows the start keeps far from their bounds left out
  // ("solve_screened") ends near one of them, and the requested grid is solved again from there
  // (re-screened: "solve_screened" again, or with every row) until a solve ("solve") converges.
  po.warm_start->wind = stronger.environment().wind;
  const PlanResult same = planAscent(stronger, sc, po);
  ASSERT_TRUE(same.success) << same.message;
  ASSERT_GE(same.stages.size(), 2u);
  const std::string summary = stagesSummary(same.stages);
  for (const StageReport& s : same.stages)
    EXPECT_TRUE(s.name == "solve" || s.name == "solve_screened" || s.name == "refine") << summary;
  const auto screened = std::find_if(same.stages.rbegin(), same.stages.rend(),
                                     [](const StageReport& s) { return s.name == "solve_screened"; });
  ASSERT_NE(screened, same.stages.rend()) << summary;
  ASSERT_NE(screened, same.stages.rbegin()) << summary;
  EXPECT_EQ((screened - 1)->name, "solve") << summary;
  EXPECT_EQ((screened - 1)->status, "CONVERGED") << summary;
  EXPECT_EQ(same.stages.front().name, "solve_screened") << summary;
}

// Mid-flight replans into jets 30 % and 60 % stronger than their plan's, 5 km up, where the
// airship can no longer stay inside the airspace's eastern bound: they fail, and fail the short
// way (a replanning controller waits for them): the continuation from the plan's wind takes its
// one step and does not halve it (x1.6: the step fails), and from the guess there is no wind
// continuation (a cold request from the same state has one) and the requested grid is not tried
// after a coarse solve that is no good start (x1.3), nor when the guess is too long for a coarse
// solve (x1.6: it never arrives).
TEST(Planner, AReplanThatCannotCarryOverFailsWithoutTheLongWay) {
  const PlanResult& c2 = planFor("case2");
  ASSERT_TRUE(c2.success) << c2.message;
  std::size_t k = 0;
  while (k + 1 < c2.trajectory.size() && c2.trajectory.states[k](kAltitude) < 5000.0) ++k;
  const State from = c2.trajectory.states[k];
  Scenario sc = c2.scenario;
  sc.boundary.initial = from;
  const AirshipDynamics forecast = test::modelFor(c2.scenario);
  for (double scale : {1.3, 1.6}) {
    SCOPED_TRACE("jet x" + std::to_string(scale));
    const AirshipDynamics stronger =
        forecast.withWind(std::make_shared<ScaledWind>(forecast.environment().wind, scale));
    PlanOptions po = test::planOptions();
    po.warm_start = shiftedWarmStart(c2, from);
    ASSERT_TRUE(po.warm_start);
    po.warm_start->wind = forecast.environment().wind;
    const PlanResult r = planAscent(stronger, sc, po);
    EXPECT_FALSE(r.success) << "planned: pick a stronger jet";
    std::vector<std::string> names;
    std::ostringstream all;
    for (const StageReport& s : r.stages) names.push_back(s.name), all << s.name << ' ';
    const auto has = [&](const std::string& n) { return std::find(names.begin(), names.end(), n) != names.end(); };
    ASSERT_TRUE(has("warm_wind_1")) << all.str();  // the continuation's one step was tried ...
    for (const std::string& n : names)             // ... and not halved
      if (n.rfind("warm_wind_", 0) == 0) EXPECT_TRUE(n == "warm_wind_0" || n == "warm_wind_1") << all.str();
    // A coarse solve from the guess is a good start when converged or within the planner's
    // near-feasible violation (0.1 scaled); else, or without one, no requested grid follows.
    const StageReport* coarse = findStage(r, "coarse");
    if (!coarse || (coarse->status != "CONVERGED" && coarse->max_violation > 0.1))
      EXPECT_FALSE(has("solve")) << all.str();
    EXPECT_EQ(coarse != nullptr, scale == 1.3) << all.str();  // the two cases this checks
    EXPECT_FALSE(has("wind_0")) << all.str();                 // from the guess the short way: no wind continuation
    EXPECT_NE(r.message.find("from the guess after the warm start failed"), std::string::npos) << r.message;
  }
}

// The shared radiosonde sounding (smoothed, its own density, its station's elevation) plans for
// the weights of cases 2-4, and so does the sounding cut at 15 km when its last wind is held.
TEST(Planner, TheSharedSoundingPlansForCases2To4AndCutWithHoldWind) {
  std::ifstream in(kSounding);
  ASSERT_TRUE(in) << kSounding;
  std::stringstream cut;
  std::string line;
  int dashes = 0;
  while (std::getline(in, line)) {  // drop the table's rows above 15 km
    if (line.rfind("-----", 0) == 0) ++dashes;
    if (dashes == 2 && line.size() > 14) {  // as docs/WINDS.md's awk: a numeric HGHT above 15 km
      double h = 0.0;
      std::istringstream(line.substr(7, 7)) >> h;
      if (h > 15000.0) continue;
    }
    cut << line << '\n';
  }
  const std::string cut_path = testing::TempDir() + "/camborne_to_15km.txt";
  std::ofstream(cut_path) << cut.str();
  for (const std::string& file : {kSounding, cut_path})
    for (const char* name : {"case2", "case3", "case4"}) {
      Scenario sc = test::scenarios().get(name);
      sc.wind = "file:" + file;
      sc.hold_wind_above_profile = file == cut_path;
      validateScenario(sc, test::defaultConfig());
      const PlanResult r = planAscent(test::modelFor(sc), sc, test::planOptions());
      EXPECT_TRUE(r.success) << name << " in " << file << ": " << r.message;
      if (r.success) expectPapersTolerances(r.verification);
    }
}

namespace {
// A station in `sc`'s wind and weights: altitude, north, east (m), the arrival heading and the
// launch heading (rad), as `sweep` draws them; planned with the default options.
PlanResult planStation(Scenario sc, double altitude_m, double north_m, double east_m, double heading_rad,
                       double launch_heading_rad, const PlanOptions& po = test::planOptions()) {
  sc.boundary.target_altitude_m = altitude_m;
  sc.boundary.target_north_m = north_m;
  sc.boundary.target_east_m = east_m;
  sc.boundary.target_heading_rad = heading_rad;
  sc.boundary.initial(kHeading) = launch_heading_rad;
  validateScenario(sc, test::defaultConfig());
  return planAscent(test::modelFor(sc), sc, po);
}
}  // namespace

// A station in the jet stream (one of `sweep --seed 1`'s) that the guidance law's guess cannot
// start: climbing through a jet stronger than the airship it drifts far downwind and never
// arrives. The wind continuation plans it from calm air up to the full jet stream.
TEST(Planner, AJetStreamStationTheGuessCannotStartPlansByWindContinuation) {
  const PlanResult r =
      planStation(test::scenarios().get("case3"), 18779.8, 29131.8, -36965.3, deg2rad(167.152), deg2rad(82.9306));
  ASSERT_TRUE(r.success) << r.message;
  expectPapersTolerances(r.verification);
  expectFinerReplayOnTarget(r);
  bool calm = false, full = false;
  for (const StageReport& st : r.stages) {
    calm = calm || (st.name == "wind_0" && st.status == "CONVERGED");
    full = full || (st.name == "wind_1" && st.status == "CONVERGED");
  }
  EXPECT_TRUE(calm && full) << "planned without the continuation: the guess has improved, pick a harder station";
}

// A jet-stream station (`sweep --seed 6`'s station_jet_2: 21.0 km up, 13.2 km S, 31.2 km W,
// arriving at 56 deg, eta 1) whose coarse solve from the guess, with a shooting segment per
// control interval, is no good start, with the exact Hessian and with it convexified far from
// feasible. Once the wind continuation has solved calm air, the same coarse solve with a shooting
// node at every RK4 step converges from the same guess, and the requested grid (a segment per
// interval again) plans from it, with no step of the wind.
TEST(Planner, AJetStreamStationWhoseCoarseSolveFailsPlansWithANodeAtEveryStep) {
  Scenario sc = test::scenarios().get("case2");
  sc.eta = 1.0;
  const PlanResult r = planStation(sc, 21040.103736218327, -13202.930612418371, -31222.344659696249,
                                   deg2rad(56.021435523496272), deg2rad(260.75834202401523));
  ASSERT_TRUE(r.success) << r.message;
  expectPapersTolerances(r.verification);
  expectFinerReplayOnTarget(r);
  const std::vector<std::string> names = stageNames(r);
  ASSERT_GE(names.size(), 5u) << stagesSummary(r.stages);
  EXPECT_EQ(names[0], "coarse");
  EXPECT_NE(r.stages[0].status, "CONVERGED") << "the guess started it: pick a harder station";
  EXPECT_EQ(names[1], "coarse_convexified");
  EXPECT_NE(r.stages[1].status, "CONVERGED") << "the convexified Hessian started it: pick a harder station";
  EXPECT_EQ(names[2], "wind_0");
  EXPECT_EQ(r.stages[2].status, "CONVERGED") << stagesSummary(r.stages);
  const StageReport* every_step = findStage(r, "coarse_every_step");
  ASSERT_NE(every_step, nullptr) << stagesSummary(r.stages);
  EXPECT_EQ(every_step->status, "CONVERGED") << stagesSummary(r.stages);
  EXPECT_EQ(every_step->steps, r.stages[0].steps);  // the coarse solve's grid, a node at each of its steps
  for (const std::string& n : names) EXPECT_NE(n, "wind_0.5") << stagesSummary(r.stages);  // the wind never scaled
  EXPECT_EQ(names.back(), "refine");
  EXPECT_NEAR(r.cost, r.scenario.xi * r.final_time_s + r.scenario.eta * r.energy, 1e-6 * r.cost);
}

// A jet-stream station (`sweep --seed 4`'s station_jet_2: 15.0 km up, 8.7 km N, 16.6 km W,
// arriving at 217 deg, eta 1) below the jet's core, where the wind is stronger than the airship.
// The wind continuation from calm air converges, part of the way to the full wind, to a plan whose
// controls, replayed from the start, end tens of kilometres from the station: a branch the jet's
// wind-shear instability makes irreproducible, whose plan (a 9.1 h flight) the verifier refused
// after the requested grid and two refinements before. The continuation stops at that step, and
// the plan arriving into the wind, turned to the request's heading, plans the request.
TEST(Planner, AWindContinuationStopsOnABranchItsReplayDoesNotReproduce) {
  const PlanResult r = planStation(test::scenarios().get("case3"), 15041.27320047353, 8682.7790233591222,
                                   -16620.439006118293, deg2rad(217.48749741213962), deg2rad(141.03583036432582));
  ASSERT_TRUE(r.success) << r.message;
  expectPapersTolerances(r.verification);
  expectFinerReplayOnTarget(r);
  EXPECT_EQ(r.message.rfind("from a plan arriving into the wind (", 0), 0u) << r.message;
  // The guidance law's route is its wind continuation alone: no requested grid, no refinement.
  std::vector<const StageReport*> direct;
  for (const StageReport& st : r.stages)
    if (startsWith(st.name, "direct_")) direct.push_back(&st);
  ASSERT_GE(direct.size(), 2u) << stagesSummary(r.stages);
  for (const StageReport* st : direct) EXPECT_TRUE(startsWith(st->name, "direct_wind_")) << stagesSummary(r.stages);
  // It ends on a step with wind whose solve converged, and says why it went no further.
  const StageReport& stop = *direct.back();
  EXPECT_NE(stop.name, "direct_wind_0") << stagesSummary(r.stages);
  EXPECT_EQ(stop.status, "IRREPRODUCIBLE") << stagesSummary(r.stages);
  EXPECT_NE(stop.detail.find("a branch the replay does not reproduce"), std::string::npos) << stop.detail;
}

// A jet-stream station (`sweep --seed 8`'s station_jet_0: 15.1 km up, 31.3 km S, 14.7 km W,
// arriving at 294 deg, minimum time) where the wind is stronger than the airship. Its wind
// continuation converges at half the wind to a plan whose controls, replayed from the start, end
// about 0.2 km from the station: less than the 1 km the step in the whole wind is allowed, more
// than the 50 m the verifier accepts of a plan. A step in part of the wind only starts the next
// step on its branch (before, the step in the whole wind stopped it, 174 km off), so the
// continuation stops there, and a later start plans the request.
TEST(Planner, AWindContinuationStopsInPartOfTheWindOnABranchItsReplayDoesNotReproduce) {
  const PlanResult r = planStation(test::scenarios().get("case2"), 15088.915506142061, -31267.251391842758,
                                   -14697.962844673697, deg2rad(293.92606243284143), deg2rad(152.04629116779708));
  ASSERT_TRUE(r.success) << r.message;
  expectPapersTolerances(r.verification);
  expectFinerReplayOnTarget(r);
  const StageReport* stop = findStage(r, "direct_wind_0.5");
  ASSERT_NE(stop, nullptr) << stagesSummary(r.stages);
  EXPECT_EQ(stop->status, "IRREPRODUCIBLE") << stagesSummary(r.stages);
  // The step's replay ended between the verifier's 50 m and the whole wind's 1 km.
  const std::string end = "its controls end ";
  const std::size_t at = stop->detail.find(end);
  ASSERT_NE(at, std::string::npos) << stop->detail;
  const double miss_km = std::stod(stop->detail.substr(at + end.size()));
  EXPECT_GT(miss_km, 0.05) << stop->detail;
  EXPECT_LT(miss_km, 1.0) << stop->detail;
  // The continuation went no further: no step after it on that route.
  for (const StageReport& st : r.stages) {
    EXPECT_NE(st.name, "direct_wind_1") << stagesSummary(r.stages);
    EXPECT_NE(st.name, "direct_wind_0.75") << stagesSummary(r.stages);
  }
}

// A refinement the verifier passes on its own grid whose controls, integrated 4x finer, still miss
// the station (seed 4's station_jet_12: 17.9 km up, 48.5 km N, 14.8 km W, eta = 1): its stage
// names that miss as the reason it was refused, and the refinement on twice the steps is the plan.
TEST(Planner, ARefinementTheFinerReplayRefusesNamesItsMiss) {
  const PlanResult r = planStation(test::scenarios().get("case3"), 17850.984720335655, 48549.131082505686,
                                   -14829.663513288608, deg2rad(304.8200178812188), deg2rad(264.03881224439471));
  ASSERT_TRUE(r.success) << r.message;
  expectPapersTolerances(r.verification);
  expectFinerReplayOnTarget(r);
  std::vector<const StageReport*> refines;
  for (const StageReport& st : r.stages)
    if (st.name == "refine") refines.push_back(&st);
  ASSERT_EQ(refines.size(), 2u) << stagesSummary(r.stages);
  EXPECT_EQ(refines[0]->status, "REFINE_FAILED");
  EXPECT_NE(refines[0]->detail.find("verified: "), std::string::npos) << refines[0]->detail;
  const std::string end = "integrated 4x finer the controls end ";
  const std::size_t at = refines[0]->detail.find(end);
  ASSERT_NE(at, std::string::npos) << refines[0]->detail;
  EXPECT_GT(std::stod(refines[0]->detail.substr(at + end.size())), 50.0) << refines[0]->detail;
  EXPECT_EQ(refines[1]->status, "REFINED");
  EXPECT_EQ(refines[1]->steps, 2 * refines[0]->steps);
  EXPECT_EQ(refines[1]->detail.find(end), std::string::npos) << refines[1]->detail;
  EXPECT_EQ(r.steps, refines[1]->steps);
}

// A request from a state mid-flight with no plan to start from (case 2's station from 15.0 km
// up, 70 km east, climbing at the gamma limit heading 225 deg: the jet x0.8 flight of
// scripts/closed_loop at 7800 s): the guidance law's guess cannot start it, and the wind
// continuation, from calm air up to the full jet stream, plans it (before, mid-flight requests had
// no continuation and this one ended NOT_CONVERGED in 0.1 s).
TEST(Planner, AMidFlightRequestTheGuessCannotStartPlansByWindContinuation) {
  Scenario sc = test::scenarios().get("case2");
  sc.boundary.initial << 9.9286, deg2rad(9.99), deg2rad(224.5302), 8972.46, 69773.30, 14971.13;
  validateScenario(sc, test::defaultConfig());
  const PlanResult r = planAscent(test::modelFor(sc), sc, test::planOptions());
  ASSERT_TRUE(r.success) << r.message;
  expectPapersTolerances(r.verification);
  expectFinerReplayOnTarget(r);
  EXPECT_TRUE(r.trajectory.states.front().isApprox(sc.boundary.initial));
  const StageReport* coarse = findStage(r, "coarse");
  ASSERT_NE(coarse, nullptr) << stagesSummary(r.stages);
  EXPECT_NE(coarse->status, "CONVERGED") << "the guess started it: pick a harder state";
  const StageReport* full = findStage(r, "wind_1");
  ASSERT_NE(full, nullptr) << stagesSummary(r.stages);
  EXPECT_EQ(full->status, "CONVERGED") << stagesSummary(r.stages);
}

// A station in the jet stream (`sweep --seed 3`'s station_jet_24: 17.2 km up, 29.8 km S, 47.7 km
// E, eta 100) where the wind, 23 m/s, is stronger than the airship: the guidance law's climb
// drifts out of the airspace and never gets back, and the wind continuation stops short of the
// full jet. Planned again from an upwind guess (a cruise above the station, where the airship
// gains on the wind, then the descent), the request plans; the first plan's stages come first.
TEST(Planner, AJetStreamStationTheContinuationCannotReachPlansFromAnUpwindGuess) {
  const PlanResult r = planStation(test::scenarios().get("case4"), 17213.132374378616, -29791.018709613716,
                                   47728.443527159907, deg2rad(300.68867184511203), deg2rad(52.673840080136664));
  ASSERT_TRUE(r.success) << r.message;
  expectPapersTolerances(r.verification);
  expectFinerReplayOnTarget(r);
  ASSERT_FALSE(r.stages.empty());
  EXPECT_EQ(r.stages.front().name.rfind("direct_", 0), 0u) << "the guidance law planned it: pick a harder station";
  EXPECT_EQ(r.stages.back().name, "refine");
  EXPECT_NE(r.message.find("upwind guess"), std::string::npos) << r.message;
}

// The same station, cancelled from the progress callback at the upwind plan's first iteration
// (the first stage after the wind continuation's that is none of its): the plan ends at once,
// CANCELLED, never a success, with the first plan's stages and the cancelled one's after them.
TEST(Planner, CancellingDuringAnUpwindPlanEndsThePlan) {
  PlanOptions po = test::planOptions();
  bool continued = false;
  std::string cancelled_in;
  std::chrono::steady_clock::time_point cancelled_at;
  po.on_iteration = [&](const IterationInfo& info) {
    if (!cancelled_in.empty()) return false;
    if (info.stage.rfind("wind_", 0) == 0) {
      continued = true;
      return true;
    }
    if (!continued) return true;
    cancelled_in = info.stage;
    cancelled_at = std::chrono::steady_clock::now();
    return false;
  };
  const PlanResult r = planStation(test::scenarios().get("case4"), 17213.132374378616, -29791.018709613716,
                                   47728.443527159907, deg2rad(300.68867184511203), deg2rad(52.673840080136664), po);
  const double after_cancel_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - cancelled_at).count();
  ASSERT_EQ(cancelled_in, "coarse") << "the upwind plan never started: " << r.message;
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.status, PlanStatus::kCancelled) << r.message;
  EXPECT_LT(after_cancel_s, 0.5);  // issue 10: a cancelled solve returns within 0.5 s
  ASSERT_FALSE(r.stages.empty());
  EXPECT_EQ(r.stages.front().name.rfind("wind_", 0), 0u) << stagesSummary(r.stages);
  EXPECT_EQ(r.stages.back().name, "upwind_coarse") << stagesSummary(r.stages);
  EXPECT_NE(r.message.find("from an upwind guess too: CANCELLED"), std::string::npos) << r.message;
}

// A jet-stream station (`sweep --seed 3`'s station_jet_0: 15.6 km up, 40.8 km N, 45.4 km W) whose
// wind continuation's calm-air solve, like its calm-air twin's coarse solve, fails with the exact
// Hessian: retried with the limited-memory one (`wind_0_limited_memory`), the continuation
// carries it to the full jet and the request plans.
TEST(Planner, AContinuationWhoseCalmAirSolveFailsStartsFromTheLimitedMemoryOne) {
  const PlanResult r = planStation(test::scenarios().get("case2"), 15565.799043608453, 40793.885096203943,
                                   -45440.570480444338, deg2rad(204.95207728443154), deg2rad(157.34229850616794));
  ASSERT_TRUE(r.success) << r.message;
  expectPapersTolerances(r.verification);
  expectFinerReplayOnTarget(r);
  const std::vector<std::string> names = stageNames(r);
  ASSERT_GE(names.size(), 3u) << stagesSummary(r.stages);
  EXPECT_EQ(names[0], "wind_0") << "the calm-air solve planned: pick a harder station";
  EXPECT_EQ(names[1], "wind_0_limited_memory") << stagesSummary(r.stages);
  EXPECT_EQ(r.stages[1].status, "CONVERGED") << stagesSummary(r.stages);
}

// A jet-stream station (`sweep --seed 2`'s station_jet_30: 15.1 km up, 52.2 km N, 13.1 km W,
// arriving at 328 deg) that neither the guidance law's guess (its wind continuation follows a
// branch whose open-loop replay misses: a 6 h plan the verifier refused, now an IRREPRODUCIBLE
// step) nor the upwind guesses plan: planned arriving into the
// wind, then that plan's arrival heading continued to the request's, it plans.
TEST(Planner, AStationNoGuessPlansIsPlannedArrivingIntoTheWindThenTurned) {
  const PlanResult r = planStation(test::scenarios().get("case2"), 15128.882121457835, 52204.287351032428,
                                   -13129.718386834444, deg2rad(327.83598613280833), deg2rad(295.00753518631689));
  ASSERT_TRUE(r.success) << r.message;
  expectPapersTolerances(r.verification);
  expectFinerReplayOnTarget(r);
  EXPECT_EQ(r.message.rfind("from a plan arriving into the wind (", 0), 0u) << r.message;
  // direct_* (and upwind_*), then into_wind_*, then heading_0 ... heading_1, then the requested grid.
  std::size_t k = 0;
  for (; k < r.stages.size() && !startsWith(r.stages[k].name, "into_wind_"); ++k)
    EXPECT_TRUE(startsWith(r.stages[k].name, "direct_") || startsWith(r.stages[k].name, "upwind_"))
        << stagesSummary(r.stages);
  ASSERT_GT(k, 0u) << stagesSummary(r.stages);
  while (k < r.stages.size() && startsWith(r.stages[k].name, "into_wind_")) ++k;
  ASSERT_LT(k, r.stages.size()) << stagesSummary(r.stages);
  EXPECT_EQ(r.stages[k].name, "heading_0") << stagesSummary(r.stages);
  std::size_t last_heading = k;
  while (last_heading + 1 < r.stages.size() && startsWith(r.stages[last_heading + 1].name, "heading_")) ++last_heading;
  EXPECT_EQ(r.stages[last_heading].name, "heading_1") << stagesSummary(r.stages);
  EXPECT_EQ(r.stages[last_heading].status, "CONVERGED") << stagesSummary(r.stages);
  EXPECT_EQ(r.stages.back().name, "refine") << stagesSummary(r.stages);
}

namespace {
// The stages of `r`, a plan made from a related request's plan (fromRelatedRequest): the
// request's own stages (direct_*), the related request's (`prefix`*), then the request's solve on
// the requested grid from that plan (a warm start: no coarse stage; `solve_screened` first when
// the screened rows did not hold), verified on the request's own station.
void expectPlannedFromRelatedRequest(const PlanResult& r, const char* prefix, double altitude_m, double north_m,
                                     double east_m) {
  std::size_t k = 0;
  for (; k < r.stages.size() && startsWith(r.stages[k].name, "direct_"); ++k) {
  }
  ASSERT_GT(k, 0u) << stagesSummary(r.stages);
  ASSERT_LT(k, r.stages.size()) << stagesSummary(r.stages);
  EXPECT_TRUE(startsWith(r.stages[k].name, prefix)) << stagesSummary(r.stages);
  while (k < r.stages.size() && startsWith(r.stages[k].name, prefix)) ++k;
  ASSERT_LT(k, r.stages.size()) << stagesSummary(r.stages);
  EXPECT_TRUE(r.stages[k].name == "solve" || r.stages[k].name == "solve_screened") << stagesSummary(r.stages);
  EXPECT_EQ(r.stages.back().name, "refine") << stagesSummary(r.stages);
  const State& xf = r.trajectory.states.back();
  EXPECT_LT(std::hypot(xf(kNorth) - north_m, xf(kEast) - east_m), 0.1);
  EXPECT_LT(std::abs(xf(kAltitude) - altitude_m), 0.1);
}
}  // namespace

// A jet-stream station (`sweep --seed 1`'s station_jet_24: 18.2 km up, 47.1 km S, 1.2 km E,
// arriving at 37 deg, eta 100) that no start of its own plans (from the guess its wind
// continuation stops short of the full jet; the plan arriving into the wind, and that plan turned
// to the requested heading, fail their verification): its minimum-time twin (eta 0) plans, and
// from that plan the request itself plans, at its own cost.
TEST(Planner, AnEnergyWeightedRequestNoStartPlansIsPlannedFromItsMinimumTimeTwin) {
  const Scenario sc = test::scenarios().get("case4");
  ASSERT_GT(sc.eta, 0.0);
  const PlanResult r = planStation(sc, 18170.506306029634, -47116.162999732114, 1177.2333838503764, 0.64173459202750605,
                                   1.8140676452798778);
  ASSERT_TRUE(r.success) << r.message;
  expectPapersTolerances(r.verification);
  expectFinerReplayOnTarget(r);
  EXPECT_EQ(r.message.rfind("from a plan of the request with no energy term (eta = 0)", 0), 0u) << r.message;
  expectPlannedFromRelatedRequest(r, "min_time_", 18170.506306029634, -47116.162999732114, 1177.2333838503764);
  // The plan is the request's: its cost weighs the energy (J = xi t_f + eta E, Eq. 23).
  EXPECT_NEAR(r.cost, sc.xi * r.final_time_s + sc.eta * r.energy, 1e-6 * r.cost);
}

// A jet-stream station (`sweep --seed 10`'s station_jet_24: 15.0 km up, 24.5 km S, 58.4 km E,
// arriving at 86 deg, eta 100) that no start of its own plans, nor its minimum-time twin (eta 0):
// the station moved 10 m toward the launch point plans, and from that plan the request itself
// plans, verified on its own station.
TEST(Planner, AStationNoStartPlansIsPlannedFromTheStationTenMetresAway) {
  Scenario sc = test::scenarios().get("case2");
  sc.eta = 100.0;
  const PlanResult r = planStation(sc, 15023.328684677872, -24546.943043754538, 58426.694370067111,
                                   deg2rad(85.799777756458425), deg2rad(264.02273195076793));
  ASSERT_TRUE(r.success) << r.message;
  expectPapersTolerances(r.verification);
  expectFinerReplayOnTarget(r);
  EXPECT_EQ(r.message.rfind("from a plan of the station moved 10 m toward the start", 0), 0u) << r.message;
  expectPlannedFromRelatedRequest(r, "displaced_", 15023.328684677872, -24546.943043754538, 58426.694370067111);
  // The twin came first and did not plan: its stages are among the failed attempts before.
  EXPECT_TRUE(std::any_of(r.stages.begin(), r.stages.end(), [](const StageReport& st) {
    return startsWith(st.name, "direct_min_time_");
  })) << stagesSummary(r.stages);
}

// A calm-air station (`sweep --seed 3`'s station_calm_17: 17.9 km up, 3.1 km N, 9.0 km W) whose
// coarse solve from the guess fails with the exact Hessian (it diverges): with no wind
// continuation to follow, the coarse solve is tried again with the limited-memory Hessian, and the
// request plans.
TEST(Planner, ACalmAirStationWhoseCoarseSolveFailsPlansWithTheLimitedMemoryHessian) {
  Scenario calm = test::scenarios().get("case2");
  calm.wind = "none";
  calm.eta = 1.0;
  const PlanResult r = planStation(calm, 17893.204941490701, 3133.3199620390442, -9032.4059055032194,
                                   5.1508342315335165, 3.5894879165272089);
  ASSERT_TRUE(r.success) << r.message;
  expectPapersTolerances(r.verification);
  expectFinerReplayOnTarget(r);
  const std::vector<std::string> names = stageNames(r);
  ASSERT_GE(names.size(), 3u);
  EXPECT_EQ(names[0], "coarse");
  EXPECT_EQ(names[1], "coarse_limited_memory") << "the first coarse solve planned: pick a harder station";
}

// A calm-air station (`sweep --seed 9`'s station_calm_15: 19.1 km up, 2.3 km N, 40.4 km E,
// arriving at 3 deg) whose coarse solve from the guess diverges with Ipopt's adaptive barrier,
// with the exact Hessian and with the limited-memory one: with the barrier lowered monotonically
// (`coarse_monotone`) it converges, and the request plans.
TEST(Planner, ACalmAirStationWhoseCoarseSolvesDivergePlansWithAMonotoneBarrier) {
  const PlanResult r = planStation(test::scenarios().get("case1"), 19143.576321618792, 2341.6757141030976,
                                   40362.207021114358, 0.051176820625998994, 2.1178329007559094);
  ASSERT_TRUE(r.success) << r.message;
  expectPapersTolerances(r.verification);
  expectFinerReplayOnTarget(r);
  const std::vector<std::string> names = stageNames(r);
  ASSERT_GE(names.size(), 4u) << stagesSummary(r.stages);
  EXPECT_EQ(names[0], "coarse");
  EXPECT_EQ(names[1], "coarse_limited_memory") << "the first coarse solve planned: pick a harder station";
  EXPECT_NE(r.stages[1].status, "CONVERGED") << stagesSummary(r.stages);
  EXPECT_EQ(names[2], "coarse_monotone") << stagesSummary(r.stages);
  EXPECT_EQ(r.stages[2].status, "CONVERGED") << stagesSummary(r.stages);
  EXPECT_EQ(names[3], "solve") << stagesSummary(r.stages);
}

// A jet-stream station (`sweep --seed 4`'s station_jet_26: 22.2 km up, 0.5 km N, 13.8 km E,
// arriving at 49 deg) whose coarse solve from the guess ends in a numerical failure with the exact
// Hessian: tried once more with it convexified far from feasible (`coarse_convexified`), it
// converges, and the requested grid plans from it with no wind continuation from calm air.
TEST(Planner, AJetStreamStationWhoseCoarseSolveFailsPlansWithTheConvexifiedHessian) {
  const PlanResult r = planStation(test::scenarios().get("case2"), 22173.534841341716, 468.11799518461339,
                                   13778.333881162325, deg2rad(48.508432595545827), deg2rad(169.90850273097885));
  ASSERT_TRUE(r.success) << r.message;
  expectPapersTolerances(r.verification);
  expectFinerReplayOnTarget(r);
  const std::vector<std::string> names = stageNames(r);
  ASSERT_GE(names.size(), 3u) << stagesSummary(r.stages);
  EXPECT_EQ(names[0], "coarse");
  EXPECT_NE(r.stages[0].status, "CONVERGED") << "the first coarse solve planned: pick a harder station";
  EXPECT_EQ(names[1], "coarse_convexified") << stagesSummary(r.stages);
  EXPECT_EQ(r.stages[1].status, "CONVERGED") << stagesSummary(r.stages);
  EXPECT_TRUE(startsWith(names[2], "solve")) << stagesSummary(r.stages);
  EXPECT_TRUE(std::none_of(names.begin(), names.end(), [](const std::string& n) { return startsWith(n, "wind_"); }))
      << stagesSummary(r.stages);
}

// A jet-stream station (`sweep --seed 1`'s station_jet_8: 20.3 km up, 24.2 km S, 6.5 km W,
// arriving at 80 deg, eta 10) whose coarse solve from the guess fails with the exact Hessian and
// whose `coarse_convexified` retry stalls near feasible (it ran to 400 iterations before its cap,
// 2e-6 from feasible): it stops on kMaxConvexifiedRetryIterations (or, on a slow machine, its
// seconds first), and the requested grid plans from its point with no wind continuation.
TEST(Planner, AConvexifiedRetryThatStallsNearFeasibleStopsOnItsIterationLimitAndPlans) {
  Scenario sc = test::scenarios().get("case2");
  sc.eta = 10.0;
  const PlanResult r = planStation(sc, 20285.085799151773, -24180.564160975657, -6463.8599116231126,
                                   deg2rad(79.964837488751058), deg2rad(26.411102730119921));
  ASSERT_TRUE(r.success) << r.message;
  expectPapersTolerances(r.verification);
  expectFinerReplayOnTarget(r);
  const std::vector<std::string> names = stageNames(r);
  ASSERT_GE(names.size(), 3u) << stagesSummary(r.stages);
  EXPECT_EQ(names[0], "coarse");
  EXPECT_NE(r.stages[0].status, "CONVERGED") << "the first coarse solve planned: pick a harder station";
  EXPECT_EQ(names[1], "coarse_convexified") << stagesSummary(r.stages);
  EXPECT_LE(r.stages[1].iterations, kMaxConvexifiedRetryIterations) << stagesSummary(r.stages);
  EXPECT_TRUE(r.stages[1].status == "ITERATION_LIMIT" || r.stages[1].status == "TIME_LIMIT")
      << "the retry converged: pick a station whose retry stalls; " << stagesSummary(r.stages);
  EXPECT_TRUE(startsWith(names[2], "solve")) << stagesSummary(r.stages);
  EXPECT_TRUE(std::none_of(names.begin(), names.end(), [](const std::string& n) { return startsWith(n, "wind_"); }))
      << stagesSummary(r.stages);
}

// A jet-stream station (`sweep --seed 4`'s station_jet_34: 18.6 km up, 1.9 km S, 11.4 km W,
// arriving at 343 deg, eta 100) whose last requested-grid solve, from the heading continuation's
// converged end, stalls near feasible at the same t_f (it ran to 400 iterations before the cap):
// it stops on kMaxRequestedGridIterations (or, on a slow machine, its seconds first), and its point
// is polished and verified. Every requested-grid solve of the plan, its screened attempts
// included, stays within the cap.
TEST(Planner, ARequestedGridSolveThatStallsNearFeasibleStopsOnItsIterationLimitAndPlans) {
  const PlanResult r = planStation(test::scenarios().get("case4"), 18612.965540135432, -1871.5039680846821,
                                   -11374.372275056376, deg2rad(342.70935144956815), deg2rad(5.9341026246756456));
  ASSERT_TRUE(r.success) << r.message;
  expectPapersTolerances(r.verification);
  expectFinerReplayOnTarget(r);
  // Requested-grid solves, by prefix (each start's own): the iterations of consecutive
  // `<prefix>solve_screened` / `<prefix>solve` stages.
  std::string group;
  int iterations = 0;
  const StageReport* last_solve = nullptr;
  for (const StageReport& st : r.stages) {
    const std::size_t at = st.name.rfind("solve");
    const bool solve = at != std::string::npos && (st.name.compare(at, std::string::npos, "solve") == 0 ||
                                                   st.name.compare(at, std::string::npos, "solve_screened") == 0);
    if (!solve) {
      group.clear();
      iterations = 0;
      continue;
    }
    const std::string prefix = st.name.substr(0, at);
    if (prefix != group) iterations = 0;
    group = prefix;
    iterations += st.iterations;
    EXPECT_LE(iterations, kMaxRequestedGridIterations) << st.name << ": " << stagesSummary(r.stages);
    if (prefix.empty()) last_solve = &st;
  }
  ASSERT_NE(last_solve, nullptr) << stagesSummary(r.stages);
  EXPECT_TRUE(last_solve->status == "ITERATION_LIMIT" || last_solve->status == "TIME_LIMIT")
      << "the plan's requested grid converged: pick a station whose solve stalls; " << stagesSummary(r.stages);
  EXPECT_EQ(r.stages.back().name, "refine") << stagesSummary(r.stages);
}

// Infeasible requests fail fast with a reason, never with success.
TEST(Planner, AnEasternBoundOfFiveKilometresInTheJetStreamFailsFast) {
  Scenario sc = test::scenarios().get("case2");
  sc.bounds.east_max_m = 5000.0;
  const PlanResult r = planAscent(test::modelFor(sc), sc, test::planOptions());
  EXPECT_FALSE(r.success);
  EXPECT_NE(r.status, PlanStatus::kSuccess);
  EXPECT_NE(r.message.find("east_max"), std::string::npos) << r.message;  // names what it ran into
  EXPECT_LT(r.solve_time_s, 20.0);  // generous for a loaded CI machine; docs/BENCHMARKS.md has the timing
}

TEST(Planner, AStationAboveTheCeilingIsRejectedBeforeSolving) {
  Scenario sc = test::scenarios().get("case2");
  sc.boundary.target_altitude_m = 25000.0;
  try {
    validateScenario(sc, test::defaultConfig());
    FAIL() << "accepted a station above the ceiling";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("target.altitude_m"), std::string::npos) << e.what();
  }
}

// A cancelled plan (on_iteration returns false) stops at once: no later phase, no success.
TEST(Planner, CancellingFromTheProgressCallbackStopsThePlan) {
  const Scenario& sc = test::scenarios().get("case4");
  PlanOptions po = test::planOptions();
  int calls = 0;
  po.on_iteration = [&calls](const IterationInfo&) { return ++calls < 5; };
  const PlanResult r = planAscent(test::modelFor(sc), sc, po);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.status, PlanStatus::kCancelled);
  EXPECT_EQ(calls, 5);
  ASSERT_EQ(r.stages.size(), 1u);
  EXPECT_NE(r.message.find("CANCELLED"), std::string::npos) << r.message;
}

// The time limit ends a plan in time wherever it falls. Each iteration is slowed by 40 ms in the
// progress callback, so case 4 (60-90 iterations of the coarse stage and as many of the solve) needs
// well over 4 s on any machine and the 1.5 s limit falls inside its coarse or solve stage, however
// fast or loaded the machine (a limit taken from an earlier run's timing let a faster second run
// finish). TIMEOUT, and no stage runs on past it (a failed solve's point is not polished).
TEST(Planner, TheTimeLimitEndsThePlanInTime) {
  const Scenario& sc = test::scenarios().get("case4");
  PlanOptions po = test::planOptions();
  po.max_time_s = 1.5;
  int iterations = 0;
  po.on_iteration = [&iterations](const IterationInfo&) {
    ++iterations;
    std::this_thread::sleep_for(std::chrono::milliseconds(40));
    return true;
  };
  const PlanResult r = planAscent(test::modelFor(sc), sc, po);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.status, PlanStatus::kTimeout) << r.message;
  EXPECT_GT(iterations, 0) << "the limit fell before any solve";
  EXPECT_LE(r.solve_time_s, po.max_time_s + 0.5) << r.message;
}

// The requested grid's solve stopped by its own limit (StageTimeLimits::solve_s, in CPU time, here
// 1 ms: the planner's floor of 0.05 s) is a solve that did not converge, never a TIMEOUT of the plan: the
// message names the limit, and a plan is returned only when the polish makes the stopped point
// feasible and the verifier passes it, then not first-order optimal.
TEST(Planner, TheRequestedGridsSolveLimitEndsItsSolveAsNotConverged) {
  const Scenario& sc = test::scenarios().get("case1");
  PlanOptions po = test::planOptions();
  po.stage_time_limits.solve_s = 1e-3;
  const PlanResult r = planAscent(test::modelFor(sc), sc, po);
  EXPECT_NE(r.status, PlanStatus::kTimeout) << r.message;
  EXPECT_NE(r.message.find("the requested grid's solve limit"), std::string::npos) << r.message;
  const StageReport* solve = findStage(r, "solve");
  ASSERT_NE(solve, nullptr) << stagesSummary(r.stages);
  EXPECT_EQ(solve->status, "TIME_LIMIT");
  EXPECT_LT(solve->solve_time_s, 2.0);  // 0.05 s and one iteration, generous for a loaded machine
  if (r.success) {
    EXPECT_TRUE(r.verification.ok());
    EXPECT_FALSE(r.first_order_optimal) << r.message;
  } else {
    EXPECT_EQ(r.status, PlanStatus::kNotConverged) << r.message;
  }
}
