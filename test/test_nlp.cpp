// The NLP layer and the planner's pieces, fast: the transcription's declared sparsity and its
// derivatives against finite differences, the Hessian against differences of the gradient, the
// constraint set the verifier shares, the polish, the optimality check, both backends on a known
// problem, and one small plan per backend.
#include <unistd.h>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Eigenvalues>

#include "ascent_planner/common/thread_cpu_clock.h"
#include "ascent_planner/dynamics/numdiff.h"
#include "ascent_planner/nlp/feasibility_polish.h"
#include "ascent_planner/nlp/ipopt_solver.h"
#include "ascent_planner/nlp/optimality_check.h"
#include "ascent_planner/nlp/slsqp_solver.h"
#include "ascent_planner/planner/ascent_planner.h"
#include "ascent_planner/planner/initial_guess.h"
#include "ascent_planner/problem/path_constraints.h"
#include "ascent_planner/transcription/multiple_shooting.h"
#include "test_helpers.h"

using namespace ascent_planner;

namespace {

Eigen::MatrixXd dense(const NlpProblem& p, const NlpData& d) { return Eigen::MatrixXd(jacobianMatrix(p, d)); }

/// A transcription of a scenario at a perturbed guess, for derivative checks.
struct Fixture {
  Scenario scenario;
  AirshipDynamics model;
  MultipleShooting nlp;
  Eigen::VectorXd z;
  Fixture(const std::string& name, const TranscriptionOptions& to, double tf, unsigned seed)
      : scenario(test::scenarios().get(name)),
        model(test::modelFor(scenario).forOptimization()),
        nlp(model, scenario, to) {
    const InitialGuess g = guidanceGuess(model, scenario);
    z = nlp.encode(g.controls, tf, &g.flown);
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> U(-0.02, 0.02);
    const Eigen::VectorXd lo = nlp.variableLower(), hi = nlp.variableUpper();
    for (int i = 0; i < z.size(); ++i) z(i) = std::clamp(z(i) + U(rng), lo(i) + 1e-6, hi(i) - 1e-6);
  }
};

struct DerivativeCase {
  std::string scenario;
  int steps_per_segment;  ///< 0: a segment per control interval
  PathRows rows;
  int path_row_stride = 1;
  bool some_rows = false;  ///< leave every other (segment, constraint) pair's rows out
};

/// TranscriptionOptions::segment_rows with every other (segment, constraint) pair left out.
std::vector<char> alternateRows(const Scenario& sc, const TranscriptionOptions& to) {
  const int nc = static_cast<int>(PathConstraintSet(sc, test::modelFor(sc)).constraints().size());
  const int segments = (to.nodes - 1) * (to.steps_per_segment > 0 ? to.steps_per_interval / to.steps_per_segment : 1);
  std::vector<char> rows(static_cast<std::size_t>(segments) * nc);
  for (int s = 0; s < segments; ++s)
    for (int c = 0; c < nc; ++c) rows[s * nc + c] = (s + c) % 2;
  return rows;
}

class TranscriptionDerivatives : public ::testing::TestWithParam<DerivativeCase> {};

/// The Hessian tests' grid for a case: 5 nodes of 4 RK4 steps.
TranscriptionOptions hessianOptions(const DerivativeCase& dc) {
  TranscriptionOptions to;
  to.nodes = 5;
  to.steps_per_interval = 4;
  to.steps_per_segment = dc.steps_per_segment;
  to.path_row_stride = dc.path_row_stride;
  if (dc.some_rows) to.segment_rows = alternateRows(test::scenarios().get(dc.scenario), to);
  return to;
}

/// Multipliers of either sign in [-1, 1], the same sequence in every Hessian test.
Eigen::VectorXd randomMultipliers(int rows) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  Eigen::VectorXd lambda(rows);
  for (int i = 0; i < rows; ++i) lambda(i) = U(rng);
  return lambda;
}

// Every entry of a dense central-difference Jacobian lies inside the declared pattern, and the
// analytic values match it; the objective gradient too.
TEST_P(TranscriptionDerivatives, JacobianInsideThePatternAndMatchingFiniteDifferences) {
  TranscriptionOptions to;
  to.nodes = 6;
  to.steps_per_interval = 4;
  to.steps_per_segment = GetParam().steps_per_segment;
  to.path_rows = GetParam().rows;
  to.path_row_stride = GetParam().path_row_stride;
  if (GetParam().some_rows) to.segment_rows = alternateRows(test::scenarios().get(GetParam().scenario), to);
  Fixture f(GetParam().scenario, to, 3000.0, 3);
  NlpData d = f.nlp.createData();
  f.nlp.evaluate(f.z, true, d);
  const Eigen::MatrixXd J = dense(f.nlp, d);
  auto all = [&](const Eigen::VectorXd& zz) -> Eigen::VectorXd {
    NlpData e = f.nlp.createData();
    f.nlp.evaluate(zz, false, e);
    Eigen::VectorXd v(1 + e.constraints.size());
    v << e.objective, e.constraints;
    return v;
  };
  const Eigen::MatrixXd fd = finiteDifferenceJacobian(all, f.z, 1e-7);
  Eigen::MatrixXd pattern = Eigen::MatrixXd::Zero(J.rows(), J.cols());
  for (int k = 0; k < f.nlp.jacobianPattern().nnz(); ++k)
    pattern(f.nlp.jacobianPattern().rows[k], f.nlp.jacobianPattern().cols[k]) = 1.0;
  for (int r = 0; r < J.rows(); ++r) {
    const double scale = std::max(fd.row(r + 1).cwiseAbs().maxCoeff(), 1e-6);
    for (int c = 0; c < J.cols(); ++c) {
      if (pattern(r, c) == 0.0)
        ASSERT_LE(std::abs(fd(r + 1, c)), 1e-8 * scale) << "row " << r << " col " << c << " outside the pattern";
      ASSERT_NEAR(J(r, c), fd(r + 1, c), 2e-4 * scale) << "row " << r << " col " << c;
    }
  }
  const double gs = std::max(d.gradient.cwiseAbs().maxCoeff(), 1e-6);
  for (int c = 0; c < J.cols(); ++c) EXPECT_NEAR(d.gradient(c), fd(0, c), 1e-6 * gs) << "gradient " << c;
}

// The Hessian of sigma f + lambda^T c equals central differences of that Lagrangian's exact
// gradient (random multipliers), entry by entry over its lower-triangular pattern.
TEST_P(TranscriptionDerivatives, HessianMatchesDifferencesOfTheGradient) {
  if (GetParam().rows != PathRows::kEveryStep) GTEST_SKIP() << "the envelope rows have no Hessian";
  TranscriptionOptions to = hessianOptions(GetParam());
  Fixture f(GetParam().scenario, to, 3000.0, 5);
  const Eigen::VectorXd lambda = randomMultipliers(f.nlp.numConstraints());
  const double sigma = 0.7;
  auto lagrangianGradient = [&](const Eigen::VectorXd& zz) -> Eigen::VectorXd {
    NlpData e = f.nlp.createData();
    f.nlp.evaluate(zz, true, e);
    return sigma * e.gradient + jacobianMatrix(f.nlp, e).transpose() * lambda;
  };
  const Eigen::MatrixXd fd = finiteDifferenceJacobian(lagrangianGradient, f.z, 1e-5);
  Eigen::VectorXd values;
  f.nlp.hessian(f.z, sigma, lambda, values);
  const SparsityPattern& hp = f.nlp.hessianPattern();
  ASSERT_EQ(values.size(), hp.nnz());
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(f.nlp.numVariables(), f.nlp.numVariables());
  for (int k = 0; k < hp.nnz(); ++k) {
    ASSERT_GE(hp.rows[k], hp.cols[k]) << "the pattern is the lower triangle";
    H(hp.rows[k], hp.cols[k]) += values(k);
  }
  const Eigen::MatrixXd sym = 0.5 * (fd + fd.transpose());
  const double scale = std::max(sym.cwiseAbs().maxCoeff(), 1e-9);
  for (int r = 0; r < H.rows(); ++r)
    // Both are differences (the transcription's forward, this test's central) of a gradient that
    // is only piecewise smooth (the C1 bicubic thrust surface): they agree to a few 1e-3 of the
    // largest entry.
    for (int c = 0; c <= r; ++c) EXPECT_NEAR(H(r, c), sym(r, c), 5e-3 * scale) << "entry " << r << ", " << c;
}

// The convexified Hessian (TranscriptionOptions::convexify_above_defect below 0) on the same pattern is
// positive semidefinite and exceeds the exact one by a positive semidefinite matrix (each block's
// negative part removed), at a point where the exact one is indefinite.
TEST_P(TranscriptionDerivatives, ConvexifiedHessianIsTheExactOneWithoutItsNegativeCurvature) {
  if (GetParam().rows != PathRows::kEveryStep) GTEST_SKIP() << "the envelope rows have no Hessian";
  TranscriptionOptions to = hessianOptions(GetParam());
  Fixture f(GetParam().scenario, to, 3000.0, 5);
  to.convexify_above_defect = -1.0;
  MultipleShooting convexified(f.model, f.scenario, to);
  ASSERT_EQ(convexified.hessianPattern().rows, f.nlp.hessianPattern().rows);
  ASSERT_EQ(convexified.hessianPattern().cols, f.nlp.hessianPattern().cols);
  const Eigen::VectorXd lambda = randomMultipliers(f.nlp.numConstraints());
  const auto symmetric = [&](MultipleShooting& nlp) {
    Eigen::VectorXd values;
    nlp.hessian(f.z, 0.7, lambda, values);
    const SparsityPattern& hp = nlp.hessianPattern();
    Eigen::MatrixXd H = Eigen::MatrixXd::Zero(nlp.numVariables(), nlp.numVariables());
    for (int k = 0; k < hp.nnz(); ++k) {
      H(hp.rows[k], hp.cols[k]) += values(k);
      if (hp.rows[k] != hp.cols[k]) H(hp.cols[k], hp.rows[k]) += values(k);
    }
    return H;
  };
  const Eigen::MatrixXd H = symmetric(f.nlp), C = symmetric(convexified);
  const auto smallest = [](const Eigen::MatrixXd& M) {
    return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(M, Eigen::EigenvaluesOnly).eigenvalues().minCoeff();
  };
  const double scale = H.cwiseAbs().maxCoeff();
  // Indefinite, so some block is (a sum of semidefinite blocks is semidefinite) and C differs.
  ASSERT_LT(smallest(H), -1e-6 * scale) << "the exact Hessian is positive semidefinite here: pick another point";
  EXPECT_GE(smallest(C), -1e-9 * scale);
  EXPECT_GE(smallest(C - H), -1e-9 * scale);
  EXPECT_GT((C - H).cwiseAbs().maxCoeff(), 1e-6 * scale);
}

// With TranscriptionOptions::convexify_above_defect the Hessian is the convexified one at a point
// whose largest scaled defect exceeds the threshold and the exact one at a point whose defects do
// not, value for value on the same pattern.
TEST_P(TranscriptionDerivatives, HessianIsConvexifiedFarFromFeasibleAndExactNearIt) {
  if (GetParam().rows != PathRows::kEveryStep) GTEST_SKIP() << "the envelope rows have no Hessian";
  TranscriptionOptions to = hessianOptions(GetParam());
  Fixture f(GetParam().scenario, to, 3000.0, 5);
  NlpData d = f.nlp.createData(false);
  f.nlp.evaluate(f.z, false, d);
  const double worst = d.constraints.head(kStateDim * f.nlp.segments()).cwiseAbs().maxCoeff();
  ASSERT_GT(worst, 1e-6) << "the point is feasible: pick another";
  const Eigen::VectorXd lambda = randomMultipliers(f.nlp.numConstraints());
  const auto values = [&](const TranscriptionOptions& o) {
    MultipleShooting nlp(f.model, f.scenario, o);
    Eigen::VectorXd v;
    nlp.hessian(f.z, 0.7, lambda, v);
    return v;
  };
  TranscriptionOptions convexified = to, far = to, near = to;
  convexified.convexify_above_defect = -1.0;
  far.convexify_above_defect = 0.5 * worst;
  near.convexify_above_defect = 2.0 * worst;
  const Eigen::VectorXd exact = values(to), convex = values(convexified);
  ASSERT_GT((convex - exact).cwiseAbs().maxCoeff(), 1e-6 * exact.cwiseAbs().maxCoeff())
      << "the exact Hessian is convex here: pick another point";
  EXPECT_EQ(values(far), convex) << "largest defect " << worst << " above the threshold: convexified";
  EXPECT_EQ(values(near), exact) << "largest defect " << worst << " below the threshold: exact";
}

INSTANTIATE_TEST_SUITE_P(Scenarios, TranscriptionDerivatives,
                         ::testing::Values(DerivativeCase{"case1", 0, PathRows::kEveryStep},
                                           DerivativeCase{"case2", 0, PathRows::kEveryStep},
                                           DerivativeCase{"case4", 2, PathRows::kEveryStep},
                                           DerivativeCase{"case2_power", 1, PathRows::kEveryStep},
                                           DerivativeCase{"case1_free_gamma", 0, PathRows::kEveryStep},
                                           DerivativeCase{"case2", 0, PathRows::kEveryStep, 2},
                                           DerivativeCase{"case2_power", 0, PathRows::kEveryStep, 4},
                                           DerivativeCase{"case2_power", 0, PathRows::kEveryStep, 2, true},
                                           DerivativeCase{"case4", 2, PathRows::kEveryStep, 1, true},
                                           DerivativeCase{"case1", 0, PathRows::kEveryStep, 1, true},
                                           DerivativeCase{"case2", 0, PathRows::kIntervalEnvelope}));

// The transcription's rows are the constraint set's at every step: the state bounds as variable
// bounds on the nodes, the rest as rows, each kept its margin inside on the optimization's grid.
TEST(Transcription, EveryStepRowsAndNodeBoundsAreTheConstraintSet) {
  const Scenario& sc = test::scenarios().get("case2");
  const AirshipDynamics m = test::modelFor(sc);
  TranscriptionOptions to;
  to.nodes = 4;
  to.steps_per_interval = 5;
  const MultipleShooting nlp(m, sc, to);
  const PathConstraintSet set(sc, m);
  const int nc = static_cast<int>(set.constraints().size());
  // defects 6 x 3, terminal 5, 4 intermediate steps x nc per interval, the climb rate at 3 nodes
  EXPECT_EQ(nlp.numConstraints(), 18 + 5 + 3 * 4 * nc + 3);
  const Eigen::VectorXd zl = nlp.variableLower(), zu = nlp.variableUpper();
  const int x1 = 3 * 4 + 1;  // the first node state
  EXPECT_NEAR(zl(x1 + kAltitude) * 1e4, sc.bounds.altitude_min_m + 0.5, 1e-9);
  EXPECT_NEAR(zu(x1 + kAltitude) * 1e4, sc.bounds.altitude_max_m - 0.5, 1e-9);
  EXPECT_NEAR(zu(x1 + kGamma) * 0.1, sc.bounds.gamma_max_rad - 5e-5, 1e-12);
  TranscriptionOptions exact = to;
  exact.margins = false;
  EXPECT_NEAR(MultipleShooting(m, sc, exact).variableUpper()(x1 + kGamma) * 0.1, sc.bounds.gamma_max_rad, 1e-12);
}

// t_f's box starts at 600 s for an ascent, lower for a request that can end sooner: no earlier
// than its altitude change at the climb-rate bound and its distance at the speed bound plus the
// strongest wind, and never below 10 s.
TEST(Transcription, TheFinalTimesBoxStartsWhereTheRequestCouldEnd) {
  TranscriptionOptions to;
  to.nodes = 4;
  to.steps_per_interval = 5;
  const auto lowerEnd = [&](const Scenario& sc) {
    const MultipleShooting nlp(test::modelFor(sc), sc, to);
    return nlp.variableLower()(3 * to.nodes) * 1e4;  // t_f follows the node controls, in units of 10^4 s
  };
  const Scenario& ascent = test::scenarios().get("case2");
  EXPECT_NEAR(lowerEnd(ascent), 600.0, 1e-9);
  Scenario near = test::scenarios().get("case1");  // calm air, 1 km from the station at its altitude
  near.boundary.initial << 18.5, 0.0, deg2rad(270.0), 0.0, 1000.0, near.boundary.target_altitude_m;
  const double t_near = lowerEnd(near);
  EXPECT_LT(t_near, 1000.0 / near.bounds.speed_max_mps);
  EXPECT_GT(t_near, 10.0);
  Scenario climb = near;  // 3 km below it: 375 s at 8 m/s
  climb.boundary.initial(kAltitude) -= 3000.0;
  EXPECT_NEAR(lowerEnd(climb), 3000.0 / near.bounds.climb_rate_max_mps, 1e-9);
  Scenario jet = near;  // the strongest wind of the jet stream (42.7 m/s east near 12 km) lowers it
  jet.wind = "jet_stream";
  EXPECT_LT(lowerEnd(jet), 1000.0 / (near.bounds.speed_max_mps + 42.6));
  Scenario there = near;  // from the station to itself
  there.boundary.initial(kEast) = there.boundary.target_east_m;
  EXPECT_NEAR(lowerEnd(there), 10.0, 1e-9);
}

/// `nlp` at the guidance-law guess's controls and flight over 3000 s: the point and its row values.
std::pair<Eigen::VectorXd, Eigen::VectorXd> rowsAtGuess(MultipleShooting& nlp, const AirshipDynamics& m,
                                                        const Scenario& sc) {
  const InitialGuess g = guidanceGuess(m, sc);
  const Eigen::VectorXd z = nlp.encode(g.controls, 3000.0, &g.flown);
  NlpData d = nlp.createData(false);
  nlp.evaluate(z, false, d);
  return {z, d.constraints};
}

// Path rows at every k-th step: the same rows as at every step, at those steps only (the
// shooting nodes keep their bounds and rows); a stride that does not divide a segment is refused.
TEST(Transcription, StridedPathRowsAreTheEveryStepRowsAtThoseSteps) {
  const Scenario& sc = test::scenarios().get("case2_power");
  const AirshipDynamics m = test::modelFor(sc).forOptimization();
  TranscriptionOptions to;
  to.nodes = 4;
  to.steps_per_interval = 6;
  MultipleShooting every(m, sc, to);
  TranscriptionOptions st = to;
  st.path_row_stride = 3;
  MultipleShooting strided(m, sc, st);
  EXPECT_EQ(strided.pathRowStride(), 3);
  const int nc = static_cast<int>(PathConstraintSet(sc, m).constraints().size());
  const int node_rows = every.numConstraints() - (18 + 5 + 3 * 5 * nc);  // the nonlinear ones at the 3 nodes
  ASSERT_GT(node_rows, 0);
  EXPECT_EQ(strided.numConstraints(), 18 + 5 + 3 * 1 * nc + node_rows);  // one row step (step 3) per interval
  EXPECT_EQ(strided.variableLower(), every.variableLower());
  EXPECT_EQ(strided.variableUpper(), every.variableUpper());
  const auto [z, ce] = rowsAtGuess(every, m, sc);
  const auto [zs, cs] = rowsAtGuess(strided, m, sc);
  ASSERT_EQ(zs, z);
  const int path = 18 + 5;
  EXPECT_EQ(cs.head(path), ce.head(path));  // defects and terminal rows
  for (int i = 0; i < 3; ++i)               // interval i's row step is every-step row step 3 (the third of five)
    for (int c = 0; c < nc; ++c) EXPECT_EQ(cs(path + i * nc + c), ce(path + (i * 5 + 2) * nc + c)) << i << ", " << c;
  EXPECT_EQ(cs.tail(node_rows), ce.tail(node_rows));
  EXPECT_EQ(strided.constraintLower().tail(node_rows), every.constraintLower().tail(node_rows));

  // Multipliers carried from every step to every third: each row from the every-step row at its
  // step (the row's index as its multiplier here), times 3, so that a segment keeps its sum.
  Eigen::VectorXd index(every.numConstraints());
  for (int i = 0; i < index.size(); ++i) index(i) = i;
  const Eigen::VectorXd mapped = strided.mapMultipliers(every, index);
  for (int i = 0; i < 3; ++i)
    for (int c = 0; c < nc; ++c)
      EXPECT_DOUBLE_EQ(mapped(path + i * nc + c), 3.0 * (path + (i * 5 + 2) * nc + c)) << i << ", " << c;
  EXPECT_EQ(mapped.head(path), index.head(path));
  EXPECT_EQ(mapped.tail(node_rows), index.tail(node_rows));  // node rows one to one

  st.path_row_stride = 4;
  EXPECT_THROW(MultipleShooting(m, sc, st), std::invalid_argument);
  st.path_row_stride = 0;
  EXPECT_THROW(MultipleShooting(m, sc, st), std::invalid_argument);
}

// Rows left out of segments (segment_rows): the other rows are the full transcription's, in its
// order; multipliers carried over give the left-out rows nothing, and the left-out rows read
// back from the timed multipliers as zeros. An empty mask keeps every row; a mask of the wrong
// size, or for interval envelopes, is refused.
TEST(Transcription, RowsLeftOutOfASegmentAreTheOtherRowsWithoutThem) {
  const Scenario& sc = test::scenarios().get("case2");
  const AirshipDynamics m = test::modelFor(sc).forOptimization();
  TranscriptionOptions to;
  to.nodes = 4;
  to.steps_per_interval = 4;
  MultipleShooting full(m, sc, to);
  TranscriptionOptions lo = to;
  lo.segment_rows = alternateRows(sc, to);
  MultipleShooting some(m, sc, lo);
  EXPECT_TRUE(full.allPathRows());
  EXPECT_FALSE(some.allPathRows());
  const int nc = static_cast<int>(full.constraints().constraints().size());
  int left = 0;
  for (char k : lo.segment_rows) left += !k;
  EXPECT_EQ(full.numConstraints() - some.numConstraints(), 3 * left);  // 3 intermediate steps per segment
  const auto [z, cf] = rowsAtGuess(full, m, sc);
  const auto [zs, cs] = rowsAtGuess(some, m, sc);
  ASSERT_EQ(zs, z);
  const int path = 3 * 6 + 5;
  EXPECT_EQ(cs.head(path), cf.head(path));
  int r = path;
  for (int s = 0; s < 3; ++s)
    for (int q = 0; q < 3; ++q)
      for (int c = 0; c < nc; ++c)
        if (lo.segment_rows[s * nc + c]) {
          EXPECT_EQ(cs(r), cf(path + (s * 3 + q) * nc + c)) << s << ", " << q << ", " << c;
          ++r;
        }
  const int node_rows = some.numConstraints() - r;
  EXPECT_EQ(cs.tail(node_rows), cf.tail(node_rows));

  // Multipliers (each row's index in the full transcription) carried to the other and back.
  Eigen::VectorXd index(full.numConstraints());
  for (int i = 0; i < index.size(); ++i) index(i) = i;
  const Eigen::VectorXd down = some.mapMultipliers(full, index);
  r = path;
  for (int s = 0; s < 3; ++s)
    for (int q = 0; q < 3; ++q)
      for (int c = 0; c < nc; ++c)
        if (lo.segment_rows[s * nc + c])
          EXPECT_EQ(down(r++), path + (s * 3 + q) * nc + c) << s << ", " << q << ", " << c;
  EXPECT_EQ(down.head(path), index.head(path));
  EXPECT_EQ(down.tail(node_rows), index.tail(node_rows));
  const Eigen::VectorXd up = full.mapMultipliers(some, down);
  for (int s = 0; s < 3; ++s)
    for (int q = 0; q < 3; ++q)
      for (int c = 0; c < nc; ++c) {
        const int i = path + (s * 3 + q) * nc + c;
        EXPECT_EQ(up(i), lo.segment_rows[s * nc + c] ? i : 0.0) << s << ", " << q << ", " << c;
      }
  const Eigen::VectorXd none = Eigen::VectorXd::Zero(some.numVariables());
  Eigen::VectorXd back, bl, bu;
  ASSERT_TRUE(full.readMultipliers(some.timedMultipliers(z, down, none, none), 3000.0, back, bl, bu));
  EXPECT_EQ(back, up);

  lo.segment_rows.pop_back();
  EXPECT_THROW(MultipleShooting(m, sc, lo), std::invalid_argument);
  lo.segment_rows = alternateRows(sc, to);
  lo.path_rows = PathRows::kIntervalEnvelope;
  EXPECT_THROW(MultipleShooting(m, sc, lo), std::invalid_argument);
}

// nearPathRows marks the (segment, constraint) pairs a trajectory comes within the distance of a
// bound: the calm-air guess starts on the ground (altitude, first segment only) and never comes
// near the airspace's bounds; segments the trajectory does not reach, or one without controls,
// keep every row.
TEST(Transcription, NearPathRowsMarksTheConstraintsATrajectoryComesCloseTo) {
  const Scenario& sc = test::scenarios().get("case1");
  const AirshipDynamics m = test::modelFor(sc).forOptimization();
  const PathConstraintSet set(sc, m);
  const InitialGuess g = guidanceGuess(m, sc);
  const double tf = g.flown.time_s.back();
  const int segments = 10, nc = static_cast<int>(set.constraints().size());
  const std::vector<char> near = nearPathRows(set, g.flown, segments, tf, 1.0);
  ASSERT_EQ(near.size(), static_cast<std::size_t>(segments * nc));
  for (int c = 0; c < nc; ++c) {
    const PathQuantity q = set.constraints()[c].quantity;
    if (q == PathQuantity::kAltitude) EXPECT_TRUE(near[c]) << "the ground, at the start";
    if (q == PathQuantity::kAltitude) EXPECT_FALSE(near[4 * nc + c]) << "mid-flight, far above the ground";
    for (int s = 0; s < segments; ++s)
      if (q == PathQuantity::kNorth || q == PathQuantity::kEast || q == PathQuantity::kClimbRate)
        EXPECT_FALSE(near[s * nc + c]) << s;
  }
  const std::vector<char> longer = nearPathRows(set, g.flown, segments, 2.0 * tf, 1.0);
  for (int c = 0; c < nc; ++c) EXPECT_TRUE(longer[(segments - 1) * nc + c]) << "beyond the trajectory";
  Trajectory bare = g.flown;
  bare.controls.clear();
  for (char k : nearPathRows(set, bare, segments, tf, 1.0)) EXPECT_TRUE(k);
}

TEST(TimedMultipliers, InterpolateHoldBeyondTheEndsAndShiftTheClock) {
  TimedMultipliers m;
  TimedMultipliers::add(m.rows, 7, 10.0, 1.0);
  TimedMultipliers::add(m.rows, 7, 20.0, 3.0);
  TimedMultipliers::add(m.rows, 7, 5.0, 1.0);  // out of order: sorted below
  m.sortByTime();
  EXPECT_DOUBLE_EQ(TimedMultipliers::at(m.rows, 7, 15.0), 2.0);
  EXPECT_DOUBLE_EQ(TimedMultipliers::at(m.rows, 7, 7.5), 1.0);
  EXPECT_DOUBLE_EQ(TimedMultipliers::at(m.rows, 7, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(TimedMultipliers::at(m.rows, 7, 99.0), 3.0);
  EXPECT_DOUBLE_EQ(TimedMultipliers::at(m.rows, 8, 15.0), 0.0);  // a kind it does not have
  const TimedMultipliers s = m.shifted(10.0);
  EXPECT_DOUBLE_EQ(TimedMultipliers::at(s.rows, 7, 5.0), 2.0);
}

// The multipliers read back on the grid they came from are the same vectors; on a grid with twice
// the steps a path constraint's multipliers keep their sum over the horizon (each row stands for
// half the time), and defects and terminal rows (costates) keep their values.
TEST(TimedMultipliers, RoundTripOnTheSameGridAndDensitiesOnAFinerOne) {
  const Scenario& sc = test::scenarios().get("case2");
  const AirshipDynamics m = test::modelFor(sc).forOptimization();
  TranscriptionOptions to;
  to.nodes = 5;
  to.steps_per_interval = 4;
  const MultipleShooting a(m, sc, to);
  const InitialGuess g = guidanceGuess(m, sc);
  const double tf = 4000.0;
  const Eigen::VectorXd z = a.encode(g.controls, tf, &g.flown);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  Eigen::VectorXd rows(a.numConstraints()), lo(a.numVariables()), hi(a.numVariables());
  for (int i = 0; i < rows.size(); ++i) rows(i) = U(rng);
  for (int i = 0; i < lo.size(); ++i) lo(i) = U(rng), hi(i) = U(rng);
  const TimedMultipliers tm = a.timedMultipliers(z, rows, lo, hi);
  ASSERT_FALSE(tm.empty());
  Eigen::VectorXd r2, lo2, hi2;
  ASSERT_TRUE(a.readMultipliers(tm, tf, r2, lo2, hi2));
  EXPECT_LT((r2 - rows).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((lo2 - lo).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((hi2 - hi).cwiseAbs().maxCoeff(), 1e-12);

  // A constant multiplier density: 2 per row on the 4-step grid is 1 per row on the 8-step one.
  const Eigen::VectorXd two = Eigen::VectorXd::Constant(a.numConstraints(), 2.0);
  const Eigen::VectorXd none = Eigen::VectorXd::Zero(a.numVariables());
  TranscriptionOptions fine_o = to;
  fine_o.steps_per_interval = 8;
  const MultipleShooting fine(m, sc, fine_o);
  ASSERT_TRUE(fine.readMultipliers(a.timedMultipliers(z, two, none, none), tf, r2, lo2, hi2));
  const NlpBlock& path = fine.constraintBlocks()[2];
  ASSERT_EQ(path.name, "path");
  for (int i = path.offset; i < path.offset + path.size; ++i) EXPECT_NEAR(r2(i), 1.0, 1e-12) << i;
  for (int i = 0; i < path.offset; ++i) EXPECT_NEAR(r2(i), 2.0, 1e-12) << i;  // defects, terminal

  // On the 8-step grid with a row at every other step (and at the nodes), each row stands for two
  // steps' time again.
  fine_o.path_row_stride = 2;
  const MultipleShooting strided(m, sc, fine_o);
  ASSERT_TRUE(strided.readMultipliers(a.timedMultipliers(z, two, none, none), tf, r2, lo2, hi2));
  const NlpBlock& spath = strided.constraintBlocks()[2];
  for (int i = spath.offset; i < spath.offset + spath.size; ++i) EXPECT_NEAR(r2(i), 2.0, 1e-12) << i;

  // Interval envelopes (SLSQP) have no timed multipliers.
  TranscriptionOptions env = to;
  env.path_rows = PathRows::kIntervalEnvelope;
  const MultipleShooting e(m, sc, env);
  EXPECT_TRUE(e.timedMultipliers(e.encode(g.controls, tf, &g.flown), Eigen::VectorXd::Zero(e.numConstraints()),
                                 Eigen::VectorXd::Zero(e.numVariables()), Eigen::VectorXd::Zero(e.numVariables()))
                  .empty());
}

TEST(PathConstraints, TheCeilingIsAboveSeaLevelAndTheNamesAreTheVerifiers) {
  Scenario sc = test::scenarios().get("case1");
  FlightEnvironment env;
  env.site_elevation_m = 1300.0;
  const AirshipDynamics m(test::defaultConfig().model, env);
  const PathConstraintSet set(sc, m);
  const PathConstraint& h = set.constraints().front();
  EXPECT_EQ(h.quantity, PathQuantity::kAltitude);
  EXPECT_DOUBLE_EQ(h.upper, 24000.0 - 1300.0);
  const char* name = "";
  EXPECT_GT(violation(h, 23000.0, &name), 0.0);
  EXPECT_STREQ(name, "altitude_max");
  EXPECT_LT(violation(h, 22000.0, &name), 0.0);
  EXPECT_GT(violation(h, -1.0, &name), 0.0);
  EXPECT_STREQ(name, "altitude_min");
  // The verifier reports by those names.
  const ControlSchedule level({0.0, 60.0}, {Control(1.0, 0.05, 0.0), Control(1.0, 0.05, 0.0)});
  sc.boundary.initial(kAltitude) = 23000.0;  // 300 m above the ceiling over this site
  const VerificationReport v = verifyPlan(m, sc, level, 6);
  EXPECT_FALSE(v.path_ok);
  EXPECT_EQ(v.worst_constraint, "altitude_max");
}

// Where a plan's time went, one line for the node's log and the CLI's progress: each stage in order.
TEST(Planner, TheStagesSummaryListsEachStageInOrder) {
  EXPECT_EQ(stagesSummary({}), "");
  StageReport coarse, refine;
  coarse.name = "coarse", coarse.status = "CONVERGED", coarse.iterations = 50, coarse.solve_time_s = 0.5;
  coarse.max_violation = 1e-7;
  refine.name = "refine", refine.status = "REFINED", refine.iterations = 3, refine.solve_time_s = 0.25;
  EXPECT_EQ(stagesSummary({coarse, refine}),
            "coarse CONVERGED 50 it 0.5 s, violation 1e-07; refine REFINED 3 it 0.25 s, violation 0");
}

// The verifier's one-line summary names what failed, its parts separated by one "; ".
TEST(Verifier, TheSummaryNamesWhatFailed) {
  VerificationReport r;
  r.terminal_position_error_m = 0.27, r.terminal_ok = false, r.path_ok = true;
  EXPECT_EQ(r.summary().rfind("verification failed: terminal errors 0.27 m horizontal", 0), 0u) << r.summary();
  EXPECT_EQ(r.summary().back(), 'g') << r.summary();  // "... deg heading", nothing dangling
  r.path_ok = false, r.worst_constraint = "east_max", r.max_violation = 12.5, r.worst_time_s = 100.0;
  EXPECT_NE(r.summary().find("deg heading; constraint east_max violated by 12.5 at t = 100 s"), std::string::npos)
      << r.summary();
  r.terminal_ok = true;
  EXPECT_EQ(r.summary(), "verification failed: constraint east_max violated by 12.5 at t = 100 s");
  r.path_ok = true;
  EXPECT_EQ(r.summary().rfind("verified: terminal errors", 0), 0u) << r.summary();
}

/// min (z0 - 1)^2 + (z1 - 2)^2 s.t. z0 + z1 = 2, z0 - z1 <= 1, z in [-5, 5]^2: the solution is
/// (0.5, 1.5) with the equality active and the inequality not.
struct Toy : NlpProblem {
  std::vector<NlpBlock> vb{{"z", 0, 2}}, cb{{"eq", 0, 1}, {"in", 1, 1}};
  SparsityPattern pat, hess;
  bool throw_at_eval = false;
  Toy() {
    pat.add(0, 0), pat.add(0, 1), pat.add(1, 0), pat.add(1, 1);
    hess.add(0, 0), hess.add(1, 1);
  }
  int numVariables() const override { return 2; }
  int numConstraints() const override { return 2; }
  const std::vector<NlpBlock>& variableBlocks() const override { return vb; }
  const std::vector<NlpBlock>& constraintBlocks() const override { return cb; }
  Eigen::VectorXd variableLower() const override { return Eigen::Vector2d(-5, -5); }
  Eigen::VectorXd variableUpper() const override { return Eigen::Vector2d(5, 5); }
  Eigen::VectorXd constraintLower() const override {
    return Eigen::Vector2d(2, -std::numeric_limits<double>::infinity());
  }
  Eigen::VectorXd constraintUpper() const override { return Eigen::Vector2d(2, 1); }
  const SparsityPattern& jacobianPattern() const override { return pat; }
  bool hasHessian() const override { return true; }
  const SparsityPattern& hessianPattern() const override { return hess; }
  void evaluate(const Eigen::VectorXd& z, bool deriv, NlpData& d) override {
    if (throw_at_eval) throw std::runtime_error("cannot evaluate here");
    d.objective = std::pow(z(0) - 1, 2) + std::pow(z(1) - 2, 2);
    d.constraints << z(0) + z(1), z(0) - z(1);
    d.has_derivatives = deriv;
    if (deriv) {
      d.gradient << 2 * (z(0) - 1), 2 * (z(1) - 2);
      d.jacobian << 1, 1, 1, -1;
    }
  }
  void hessian(const Eigen::VectorXd&, double sigma, const Eigen::VectorXd&, Eigen::VectorXd& v) override {
    v = Eigen::Vector2d(2 * sigma, 2 * sigma);
  }
};

// The Jacobian as a row-major matrix from a pattern declared in any order: entries land at their
// coordinates, a coordinate declared twice is summed, a row with no entries stays empty.
TEST(NlpProblem, TheJacobianMatrixSumsDuplicatesAndKeepsEmptyRows) {
  struct Scrambled : Toy {
    Scrambled() {
      pat = SparsityPattern();
      pat.add(3, 1), pat.add(0, 2), pat.add(0, 0), pat.add(3, 0), pat.add(0, 2), pat.add(1, 1);
    }
    int numConstraints() const override { return 4; }
    int numVariables() const override { return 3; }
  } p;
  NlpData d = p.createData();
  d.jacobian << 1.0, 2.0, 3.0, 4.0, 5.0, 6.0;
  const SparseMatrixRM J = jacobianMatrix(p, d);
  ASSERT_TRUE(J.isCompressed());
  Eigen::MatrixXd expected = Eigen::MatrixXd::Zero(4, 3);
  expected(3, 1) = 1.0, expected(0, 2) = 2.0 + 5.0, expected(0, 0) = 3.0, expected(3, 0) = 4.0, expected(1, 1) = 6.0;
  EXPECT_EQ(Eigen::MatrixXd(J), expected);
  EXPECT_EQ(J.nonZeros(), 5);
  for (int i = 0; i < J.outerSize(); ++i)  // columns ascending within each row
    for (int k = J.outerIndexPtr()[i] + 1; k < J.outerIndexPtr()[i + 1]; ++k)
      EXPECT_LT(J.innerIndexPtr()[k - 1], J.innerIndexPtr()[k]);
  // An assembler filled again holds the new values only.
  JacobianAssembler a(p);
  EXPECT_EQ(Eigen::MatrixXd(a.fill(d)), expected);
  d.jacobian *= -2.0;
  EXPECT_EQ(Eigen::MatrixXd(a.fill(d)), -2.0 * expected);
}

// A values-only data object holds no Jacobian storage and serves evaluations without
// derivatives; asking it for derivatives is an error, not a write past its end. The problem's
// assembler is built once and shared: the same object at every call, refilled from each data.
TEST(NlpProblem, AValuesOnlyDataObjectAndTheSharedAssembler) {
  TranscriptionOptions to;
  to.nodes = 4;
  to.steps_per_interval = 3;
  Fixture f("case2", to, 3000.0, 5);
  NlpData values = f.nlp.createData(false), full = f.nlp.createData();
  EXPECT_EQ(values.jacobian.size(), 0);
  EXPECT_EQ(full.jacobian.size(), f.nlp.jacobianPattern().nnz());
  f.nlp.evaluate(f.z, false, values);
  f.nlp.evaluate(f.z, true, full);
  EXPECT_TRUE(values.constraints.isApprox(full.constraints, 1e-12));
  EXPECT_NEAR(values.objective, full.objective, 1e-12 * std::abs(full.objective));
  EXPECT_THROW(f.nlp.evaluate(f.z, true, values), std::invalid_argument);
  JacobianAssembler& a = f.nlp.jacobianAssembler();
  EXPECT_EQ(&a, &f.nlp.jacobianAssembler());
  EXPECT_THROW(a.fill(values), std::invalid_argument);
  // The pattern's coordinates summed into a dense matrix, independently of the assembler.
  const SparsityPattern& pat = f.nlp.jacobianPattern();
  Eigen::MatrixXd expected = Eigen::MatrixXd::Zero(f.nlp.numConstraints(), f.nlp.numVariables());
  for (int k = 0; k < pat.nnz(); ++k) expected(pat.rows[k], pat.cols[k]) += full.jacobian(k);
  EXPECT_EQ(Eigen::MatrixXd(a.fill(full)), expected);
}

TEST(Backends, BothSolveAKnownProblemAndIpoptReturnsItsMultipliers) {
  for (SolverBackend b : {SolverBackend::kIpopt, SolverBackend::kSlsqp}) {
    Toy toy;
    const SolverResult r = makeSolver(b)->solve(toy, Eigen::Vector2d(3, -1), SolverOptions());
    EXPECT_EQ(r.status, SolverStatus::kConverged) << toString(b) << ": " << r.detail;
    EXPECT_NEAR(r.z(0), 0.5, 1e-6) << toString(b);
    EXPECT_NEAR(r.z(1), 1.5, 1e-6) << toString(b);
    const OptimalityReport kkt = checkOptimality(toy, r.z, &r);
    EXPECT_LT(kkt.stationarity, 1e-6) << toString(b);
    EXPECT_EQ(kkt.backend_multipliers, b == SolverBackend::kIpopt);
  }
  // Away from the solution the residual is not small.
  Toy toy;
  EXPECT_GT(checkOptimality(toy, Eigen::Vector2d(1.0, 1.0)).stationarity, 0.1);
}

TEST(Backends, LimitsCancellationAndEvaluationErrorsMapToTheNeutralStatus) {
  for (SolverBackend b : {SolverBackend::kIpopt, SolverBackend::kSlsqp}) {
    Toy toy;
    SolverOptions o;
    o.max_iterations = 1;
    EXPECT_EQ(makeSolver(b)->solve(toy, Eigen::Vector2d(3, -1), o).status, SolverStatus::kIterationLimit)
        << toString(b);
    SolverOptions c;
    c.on_iteration = [](const IterationInfo&) { return false; };
    EXPECT_EQ(makeSolver(b)->solve(toy, Eigen::Vector2d(3, -1), c).status, SolverStatus::kCancelled) << toString(b);
    // Iterations that each sleep `ms`: wall time without CPU time.
    const auto sleeping = [](int ms) {
      return [ms](const IterationInfo&) {
        std::this_thread::sleep_for(std::chrono::milliseconds(ms));
        return true;
      };
    };
    SolverOptions t;  // an iteration that outlasts the time limit ends the solve there
    t.max_time_s = 0.02;
    t.on_iteration = sleeping(50);
    const SolverResult late = makeSolver(b)->solve(toy, Eigen::Vector2d(3, -1), t);
    EXPECT_EQ(late.status, SolverStatus::kTimeLimit) << toString(b) << ": " << late.detail;
    EXPECT_LT(late.solve_time_s, 1.0) << toString(b);
    // The CPU-time limit counts the solving thread's work, not its waiting: iterations that sleep
    // 100 ms each converge inside 150 ms of CPU time (the toy's own solve takes a few ms, ~30 ms
    // under the sanitizers) though they take longer by the wall clock; ones that compute for
    // 200 ms each stop there.
    SolverOptions waits;
    waits.max_cpu_time_s = 0.15;
    waits.on_iteration = sleeping(100);
    const SolverResult slept = makeSolver(b)->solve(toy, Eigen::Vector2d(3, -1), waits);
    EXPECT_EQ(slept.status, SolverStatus::kConverged) << toString(b) << ": " << slept.detail;
    EXPECT_GT(slept.solve_time_s, waits.max_cpu_time_s) << toString(b);
    EXPECT_LT(slept.solve_cpu_s, waits.max_cpu_time_s) << toString(b);
    SolverOptions works = waits;
    works.on_iteration = [](const IterationInfo&) {
      const double until = threadCpuSeconds() + 0.2;
      volatile double x = 0.0;
      while (threadCpuSeconds() < until) x = x + 1.0;
      return true;
    };
    const SolverResult busy = makeSolver(b)->solve(toy, Eigen::Vector2d(3, -1), works);
    EXPECT_EQ(busy.status, SolverStatus::kTimeLimit) << toString(b) << ": " << busy.detail;
    EXPECT_GE(busy.solve_cpu_s, 0.2) << toString(b);
    EXPECT_LE(busy.iterations, 2) << toString(b);  // SLSQP holds its limits at its next point

    if (b == SolverBackend::kIpopt) {  // a dual infeasibility beyond the bound: diverging
      SolverOptions d;
      d.max_dual_infeasibility = 1e-3;
      const SolverResult r = makeSolver(b)->solve(toy, Eigen::Vector2d(3, -1), d);
      EXPECT_EQ(r.status, SolverStatus::kNumericalFailure) << r.detail;
      EXPECT_NE(r.detail.find("diverging: dual infeasibility"), std::string::npos) << r.detail;
    }
    toy.throw_at_eval = true;
    const SolverResult e = makeSolver(b)->solve(toy, Eigen::Vector2d(3, -1), SolverOptions());
    EXPECT_TRUE(e.status == SolverStatus::kEvaluationError || e.status == SolverStatus::kInvalidProblem)
        << toString(b) << ": " << toString(e.status) << " " << e.detail;
    EXPECT_FALSE(e.converged());
  }
  EXPECT_EQ(parseSolverBackend("ipopt"), SolverBackend::kIpopt);
  EXPECT_THROW(parseSolverBackend("cplex"), std::invalid_argument);
}

// Ipopt reads no options file: an `ipopt.opt` in the working directory (one that would stop every
// solve after its first iteration) changes nothing.
TEST(Backends, IpoptIgnoresAnOptionsFileInTheWorkingDirectory) {
  namespace fs = std::filesystem;
  const fs::path before = fs::current_path();
  const fs::path dir = fs::temp_directory_path() / ("ascent_ipopt_opt_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "ipopt.opt") << "max_iter 1\nprint_level 5\n";
  fs::current_path(dir);
  Toy toy;
  const SolverResult r = makeSolver(SolverBackend::kIpopt)->solve(toy, Eigen::Vector2d(3, -1), SolverOptions());
  fs::current_path(before);
  fs::remove_all(dir);
  EXPECT_EQ(r.status, SolverStatus::kConverged) << r.detail;
  EXPECT_GT(r.iterations, 1);
  EXPECT_NEAR(r.z(0), 0.5, 1e-6);
}

// Unsets kIpoptOptionsFileVariable when it goes out of scope: the variable never outlives a test,
// whatever the test asserts.
struct UnsetIpoptOptionsFile {
  ~UnsetIpoptOptionsFile() { ::unsetenv(kIpoptOptionsFileVariable); }
};

// The options file named by kIpoptOptionsFileVariable is read after the planner's options and
// overrides them (here: one iteration); a file that cannot be read, or an option Ipopt does not
// know, ends the solve before any iteration instead of being ignored.
TEST(Backends, IpoptReadsTheOptionsFileTheEnvironmentNames) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("ascent_ipopt_env_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "one_iteration.opt") << "max_iter 1\n";
  std::ofstream(dir / "unknown.opt") << "no_such_ipopt_option 1\n";
  const UnsetIpoptOptionsFile unset;
  const auto solveWith = [&](const fs::path& file) {
    ::setenv(kIpoptOptionsFileVariable, file.c_str(), 1);
    Toy toy;
    return makeSolver(SolverBackend::kIpopt)->solve(toy, Eigen::Vector2d(3, -1), SolverOptions());
  };
  const SolverResult one = solveWith(dir / "one_iteration.opt");
  EXPECT_EQ(one.status, SolverStatus::kIterationLimit) << one.detail;
  EXPECT_LE(one.iterations, 1);
  const SolverResult missing = solveWith(dir / "missing.opt");
  EXPECT_EQ(missing.status, SolverStatus::kInvalidProblem);
  EXPECT_NE(missing.detail.find("cannot read"), std::string::npos) << missing.detail;
  const SolverResult unknown = solveWith(dir / "unknown.opt");
  EXPECT_EQ(unknown.status, SolverStatus::kInvalidProblem) << unknown.detail;
  fs::remove_all(dir);
  const SolverResult plain = solveWith("");  // empty: no file read, as if unset
  EXPECT_EQ(plain.status, SolverStatus::kConverged) << plain.detail;
}

namespace {
// lg(mu) of Ipopt's iterations 0, 1, ... of a solve of Toy from `z0` with `o`, read from Ipopt's
// iteration log, which an options file named by kIpoptOptionsFileVariable writes to a file.
std::vector<double> barriersOfToySolve(const SolverOptions& o, const Eigen::Vector2d& z0) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("ascent_ipopt_mu_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path log = dir / "ipopt.log";
  std::ofstream(dir / "log.opt") << "output_file " << log.string() << "\nfile_print_level 5\n";
  const UnsetIpoptOptionsFile unset;
  ::setenv(kIpoptOptionsFileVariable, (dir / "log.opt").c_str(), 1);
  Toy toy;
  const SolverResult r = makeSolver(SolverBackend::kIpopt)->solve(toy, z0, o);
  EXPECT_EQ(r.status, SolverStatus::kConverged) << r.detail;
  EXPECT_NEAR(r.z(0), 0.5, 1e-6);
  std::vector<double> lg_mu;
  std::ifstream in(log);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream row(line);
    std::string iter, objective, inf_pr, inf_du, mu;
    if (row >> iter >> objective >> inf_pr >> inf_du >> mu && iter == std::to_string(lg_mu.size()))
      lg_mu.push_back(std::stod(mu));
  }
  fs::remove_all(dir);
  return lg_mu;
}
}  // namespace

// A warm start from a neighbouring problem's solution (a continuation step) restarts Ipopt's
// barrier at kNeighbourBarrier and lowers it monotonically; a warm start near this problem's own
// solution keeps Ipopt's adaptive barrier from 1e-6.
TEST(Backends, IpoptRestartsTheBarrierOfANeighbouringStart) {
  const auto barriers = [&](bool neighbour) {
    SolverOptions o;
    o.warm_start = true;
    o.warm_from_neighbour = neighbour;
    return barriersOfToySolve(o, Eigen::Vector2d(0.6, 1.4));
  };
  const std::vector<double> neighbour = barriers(true);
  ASSERT_GE(neighbour.size(), 2u);
  EXPECT_NEAR(neighbour[0], std::log10(kNeighbourBarrier), 0.05);
  for (size_t k = 1; k < neighbour.size(); ++k) EXPECT_LE(neighbour[k], neighbour[k - 1]) << "iteration " << k;
  const std::vector<double> near = barriers(false);
  ASSERT_GE(near.size(), 2u);
  EXPECT_LT(near[1], -5.5);  // adaptive, from mu_init 1e-6
}

// A cold solve with SolverOptions::monotone_barrier follows Ipopt's monotone rule from its mu_init
// 0.1: the barrier held until its subproblem is solved, then mu <- min(0.2 mu, mu^1.5). Ipopt's
// adaptive rule (the default) picks its own values from the first iterations on.
TEST(Backends, IpoptLowersTheBarrierMonotonicallyWhenAsked) {
  const auto followsMonotoneRule = [](const std::vector<double>& lg_mu) {
    // The rule's values from 0.1 down to the floor, tol / (barrier_tol_factor + 1) = 1e-8 / 11.
    std::vector<double> rule{-1.0};
    for (double mu = 0.1; mu > 1e-8 / 11.0;) {
      mu = std::max(1e-8 / 11.0, std::min(0.2 * mu, std::pow(mu, 1.5)));
      rule.push_back(std::log10(mu));
    }
    // Ipopt prints lg(mu) to one decimal; it may lower the barrier more than once an iteration.
    std::size_t j = 0;
    for (double v : lg_mu) {
      while (j < rule.size() && std::abs(v - rule[j]) > 0.051) ++j;
      if (j == rule.size()) return false;
    }
    return !lg_mu.empty();
  };
  SolverOptions o;
  o.monotone_barrier = true;
  const std::vector<double> monotone = barriersOfToySolve(o, Eigen::Vector2d(3, -1));
  ASSERT_GE(monotone.size(), 3u);
  EXPECT_TRUE(followsMonotoneRule(monotone)) << ::testing::PrintToString(monotone);
  const std::vector<double> adaptive = barriersOfToySolve(SolverOptions(), Eigen::Vector2d(3, -1));
  EXPECT_FALSE(followsMonotoneRule(adaptive)) << ::testing::PrintToString(adaptive);
}

// MUMPS' SCOTCH ordering runs on one thread (ipopt_solver.cpp): with a thread per core, how the
// threads interleaved changed the ordering, and with it a plan's iterations from one run to the next.
TEST(Backends, ScotchOrdersOnOneThread) {
  const char* threads = std::getenv("SCOTCH_PTHREAD_NUMBER");
  ASSERT_NE(threads, nullptr);
  EXPECT_STREQ(threads, "1");
}

// The pivot tolerance reaches MUMPS through Ipopt: a valid one solves as before, one Ipopt
// rejects (mumps_pivtol must lie in [0, 1]) ends before any iteration.
TEST(Backends, IpoptTakesThePivotTolerance) {
  Toy toy;
  SolverOptions o;
  o.pivot_tolerance = 1e-10;
  const SolverResult r = makeSolver(SolverBackend::kIpopt)->solve(toy, Eigen::Vector2d(3, -1), o);
  EXPECT_EQ(r.status, SolverStatus::kConverged) << r.detail;
  EXPECT_NEAR(r.z(0), 0.5, 1e-6);
  o.pivot_tolerance = 2.0;
  const SolverResult bad = makeSolver(SolverBackend::kIpopt)->solve(toy, Eigen::Vector2d(3, -1), o);
  EXPECT_EQ(bad.status, SolverStatus::kInvalidProblem) << bad.detail;
  EXPECT_EQ(bad.iterations, 0);
}

TEST(FeasibilityPolish, RestoresTheEqualityAndKeepsTheBox) {
  Toy toy;
  const PolishResult r = polishFeasibility(toy, Eigen::Vector2d(4.9, 0.0), 1e-12);
  ASSERT_TRUE(r.converged);
  EXPECT_NEAR(r.z(0) + r.z(1), 2.0, 1e-12);
  EXPECT_LE(r.z(0) - r.z(1), 1.0 + 1e-12);  // the violated inequality pinned to its bound
  EXPECT_LE(r.z(0), 5.0);
  // Equalities only: the inequality is left as it is.
  const PolishResult e = polishFeasibility(toy, Eigen::Vector2d(4.9, 0.0), 1e-12, PolishRows::kEqualities);
  EXPECT_NEAR(e.z(0) + e.z(1), 2.0, 1e-12);
  EXPECT_GT(e.z(0) - e.z(1), 1.0);
}

/// Two rows of one group (as one path constraint at neighbouring RK4 steps): z0 <= 1 and
/// z0 + 0.1 z1^2 <= 1, no equality, z in [-5, 5]^2.
struct GroupToy : NlpProblem {
  std::vector<NlpBlock> vb{{"z", 0, 2}}, cb{{"in", 0, 2}};
  SparsityPattern pat, hess;
  GroupToy() { pat.add(0, 0), pat.add(1, 0), pat.add(1, 1); }
  int numVariables() const override { return 2; }
  int numConstraints() const override { return 2; }
  const std::vector<NlpBlock>& variableBlocks() const override { return vb; }
  const std::vector<NlpBlock>& constraintBlocks() const override { return cb; }
  Eigen::VectorXd variableLower() const override { return Eigen::Vector2d(-5, -5); }
  Eigen::VectorXd variableUpper() const override { return Eigen::Vector2d(5, 5); }
  Eigen::VectorXd constraintLower() const override { return Eigen::Vector2d::Constant(-HUGE_VAL); }
  Eigen::VectorXd constraintUpper() const override { return Eigen::Vector2d(1, 1); }
  const SparsityPattern& jacobianPattern() const override { return pat; }
  bool hasHessian() const override { return false; }
  const SparsityPattern& hessianPattern() const override { return hess; }
  void evaluate(const Eigen::VectorXd& z, bool deriv, NlpData& d) override {
    d.objective = 0.0;
    d.constraints << z(0), z(0) + 0.1 * z(1) * z(1);
    d.has_derivatives = deriv;
    if (deriv) {
      d.gradient.setZero();
      d.jacobian << 1, 1, 0.2 * z(1);
    }
  }
  void hessian(const Eigen::VectorXd&, double, const Eigen::VectorXd&, Eigen::VectorXd&) override {}
};

// The first iteration pins the group's worst row to its bound; the curvature leaves it violated
// by the step's second-order term, and the second pushes it inside by that much: feasible in two
// steps, inside by a margin, not crawling onto the bound.
TEST(FeasibilityPolish, PushesAGroupViolatedAgainInsideItsBound) {
  GroupToy toy;
  const std::vector<int> one_group = {0, 0};
  const PolishResult r = polishFeasibility(toy, Eigen::Vector2d(1.2, 1.0), 1e-12, PolishRows::kAll, &one_group);
  ASSERT_TRUE(r.converged);
  EXPECT_LE(r.iterations, 2);
  const double second = r.z(0) + 0.1 * r.z(1) * r.z(1);
  EXPECT_LT(second, 1.0 - 1e-4);  // inside by about the first step's second-order term
  EXPECT_GT(second, 1.0 - 1e-2);  // not far: the move stays of the order of the violation
  EXPECT_LT(r.z(0), 1.0);
}

TEST(GuidanceGuess, FliesToTheStationAtTheArrivalHeading) {
  for (const char* name : {"case1", "case2"}) {
    const Scenario& sc = test::scenarios().get(name);
    const InitialGuess g = guidanceGuess(test::modelFor(sc), sc);
    const State& x = g.flown.states.back();
    EXPECT_LT(std::hypot(x(kNorth), x(kEast)), 10000.0) << name;
    EXPECT_NEAR(x(kAltitude), 20000.0, 50.0) << name;
    EXPECT_LT(std::abs(wrapToPi(x(kHeading) - sc.boundary.target_heading_rad)), deg2rad(45.0)) << name;
    EXPECT_DOUBLE_EQ(g.controls.endTime(), g.final_time_s);
  }
}

// A station 17.5 km up near the launch in the jet stream, launched heading south: the guidance
// law's climb drifts ~160 km east and never gets back (the wind there, 20 m/s, is stronger than
// the airship), out of the airspace. The upwind guess flies a positioning leg west first and
// climbs from there, inside the airspace the whole way; in calm air there is no upwind guess.
TEST(GuidanceGuess, ClimbsFromUpwindWhereTheJetIsStrongerThanTheAirship) {
  Scenario sc = test::scenarios().get("case2");
  BoundaryConditions& bc = sc.boundary;
  bc.target_altitude_m = 17500.0;
  bc.target_north_m = 2900.0;
  bc.target_east_m = -6800.0;
  bc.target_heading_rad = deg2rad(83.0);
  bc.initial(kHeading) = deg2rad(192.0);
  const AirshipDynamics m = test::modelFor(sc);
  const InitialGuess direct = guidanceGuess(m, sc);
  double direct_east = 0.0;
  for (const State& s : direct.flown.states) direct_east = std::max(direct_east, s(kEast));
  EXPECT_TRUE(!direct.arrived || direct_east > sc.bounds.east_max_m);
  const std::vector<InitialGuess> up = upwindGuesses(m, sc);
  ASSERT_FALSE(up.empty());
  const InitialGuess& g = up.front();
  EXPECT_TRUE(g.arrived);
  EXPECT_DOUBLE_EQ(g.controls.endTime(), g.final_time_s);
  const State& x = g.flown.states.back();
  EXPECT_LT(std::hypot(x(kNorth) - bc.target_north_m, x(kEast) - bc.target_east_m), 10000.0);
  EXPECT_NEAR(x(kAltitude), bc.target_altitude_m, 50.0);
  double west = 0.0;
  for (const State& s : g.flown.states) {
    EXPECT_LE(s(kEast), sc.bounds.east_max_m);
    EXPECT_GE(s(kEast), sc.bounds.east_min_m);
    EXPECT_LE(s(kNorth), sc.bounds.north_max_m);
    EXPECT_GE(s(kNorth), sc.bounds.north_min_m);
    west = std::min(west, s(kEast));
  }
  EXPECT_LT(west, -100000.0);  // the climb began far upwind (west) of the station
  Scenario calm = sc;
  calm.wind = "none";
  EXPECT_TRUE(upwindGuesses(test::modelFor(calm), calm).empty());
}

namespace {
/// A plan under `schedule` that flies north at 2 m/s, a step every dt s up to the schedule's end.
PlanResult northboundPlan(const ControlSchedule& schedule, double dt) {
  PlanResult p;
  p.schedule = schedule;
  for (double t = 0.0; t <= schedule.endTime() + 1e-9; t += dt) {
    p.trajectory.time_s.push_back(t);
    State x = State::Zero();
    x(kNorth) = 2.0 * t;
    p.trajectory.states.push_back(x);
    p.trajectory.controls.push_back(schedule.at(t));
  }
  return p;
}
}  // namespace

TEST(Replanning, TheShiftedWarmStartStartsAtTheReportedState) {
  PlanResult p = northboundPlan(
      ControlSchedule({0.0, 100.0, 200.0}, {Control(1, 0, 0), Control(0.5, 0.1, 0), Control(0, 0, 0)}), 50.0);
  State from = State::Zero();
  from(kNorth) = 205.0;
  const std::optional<WarmStart> w = shiftedWarmStart(p, from);
  ASSERT_TRUE(w);
  EXPECT_DOUBLE_EQ(w->controls.startTime(), 0.0);
  EXPECT_DOUBLE_EQ(w->controls.endTime(), 100.0);
  EXPECT_TRUE(w->controls.controls().front().isApprox(Control(0.5, 0.1, 0)));
  EXPECT_TRUE(w->states.states.front().isApprox(from));
  EXPECT_DOUBLE_EQ(w->states.time_s.front(), 0.0);
  EXPECT_TRUE(w->multipliers.empty());  // the plan had none

  // The plan's multipliers come along on the new clock (t = 0 at the step nearest `from`).
  TimedMultipliers::add(p.multipliers.rows, 0, 100.0, 1.0);
  TimedMultipliers::add(p.multipliers.rows, 0, 200.0, 3.0);
  const std::optional<WarmStart> wm = shiftedWarmStart(p, from);
  ASSERT_TRUE(wm);
  EXPECT_DOUBLE_EQ(TimedMultipliers::at(wm->multipliers.rows, 0, 50.0), 2.0);  // the plan at t = 150 s
}

// With five nodes, a state near t = 110 s starts the warm start at the node at 100 s, on the plan's
// own node times (four nodes left); without keep_mesh, at the nearest step with the nodes after it.
TEST(Replanning, TheShiftedWarmStartKeepsThePlansMeshFromItsNearestNode) {
  std::vector<double> t;
  std::vector<Control> u;
  for (int i = 0; i <= 4; ++i) t.push_back(100.0 * i), u.push_back(Control(0.2 * i, 0.0, 0.0));
  PlanResult p = northboundPlan(ControlSchedule(t, u), 10.0);
  State from = State::Zero();
  from(kNorth) = 224.0;
  const std::optional<WarmStart> w = shiftedWarmStart(p, from);
  ASSERT_TRUE(w);
  EXPECT_EQ(w->nodes, 4);
  EXPECT_EQ(w->controls.times(), (std::vector<double>{0.0, 100.0, 200.0, 300.0}));
  EXPECT_TRUE(w->controls.controls().front().isApprox(Control(0.2, 0.0, 0.0)));
  EXPECT_TRUE(w->states.states.front().isApprox(from));
  EXPECT_DOUBLE_EQ(w->states.time_s[1], 10.0);  // the plan's step at 110 s
  EXPECT_DOUBLE_EQ(w->states.states[1](kNorth), 220.0);

  const std::optional<WarmStart> re = shiftedWarmStart(p, from, false);
  ASSERT_TRUE(re);
  EXPECT_EQ(re->nodes, 0);
  EXPECT_EQ(re->controls.times(), (std::vector<double>{0.0, 90.0, 190.0, 290.0}));  // from the step at 110 s

  // A heading on another branch (a request's, wrapped to [0, 2 pi)) moves the remainder onto it.
  for (State& x : p.trajectory.states) x(kHeading) = 7.0;
  from(kHeading) = 7.0 - 2.0 * kPi + 0.01;
  const std::optional<WarmStart> wrapped = shiftedWarmStart(p, from);
  ASSERT_TRUE(wrapped);
  EXPECT_NEAR(wrapped->states.states[1](kHeading), 7.0 - 2.0 * kPi, 1e-12);

  from(kNorth) = 660.0;  // nearest node 300 s: two nodes left, too few for a mesh of its own
  EXPECT_EQ(shiftedWarmStart(p, from)->nodes, 0);
}

// One small plan per backend, end to end: case 1 on a coarse integration grid is verified (Ipopt
// on every-step rows, SLSQP on interval envelopes).
TEST(Planner, OneSmallPlanPerBackendIsVerified) {
  const Scenario& sc = test::scenarios().get("case1");
  const AirshipDynamics m = test::modelFor(sc);
  for (SolverBackend b : {SolverBackend::kIpopt, SolverBackend::kSlsqp}) {
    PlanOptions po = test::planOptions();
    po.backend = b;
    po.nodes = b == SolverBackend::kIpopt ? 41 : 11;
    po.min_total_steps = b == SolverBackend::kIpopt ? 200 : 100;
    po.refine_steps_factor = 1;
    po.max_time_s = 60.0;
    const PlanResult r = planAscent(m, sc, po);
    EXPECT_TRUE(r.success) << toString(b) << ": " << r.message;
    EXPECT_TRUE(r.verification.ok()) << r.verification.summary();
    EXPECT_EQ(r.steps, po.min_total_steps);
    EXPECT_EQ(r.backend, b);
    EXPECT_GT(r.final_time_s, 3.5 * 3600.0);
  }
}

TEST(Planner, BadOptionsAreAnInvalidRequestNamingTheField) {
  const Scenario& sc = test::scenarios().get("case1");
  PlanOptions po = test::planOptions();
  po.nodes = 0;
  const PlanResult r = planAscent(test::modelFor(sc), sc, po);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.status, PlanStatus::kInvalidRequest);
  EXPECT_NE(r.message.find("nodes"), std::string::npos) << r.message;
}

}  // namespace
