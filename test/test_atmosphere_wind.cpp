#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "ascent_planner/environment/atmosphere.h"
#include "ascent_planner/environment/jet_stream_wind.h"
#include "ascent_planner/environment/tabulated_wind.h"
#include "ascent_planner/math/bicubic_hermite.h"
#include "ascent_planner/math/monotone_cubic.h"
#include "test_helpers.h"

using namespace ascent_planner;

// ISA values at geopotential altitude (ICAO tables; 24 km density from MODEL-NOTES).
struct IsaPoint {
  double h, rho, T, p;
};
class IsaCheck : public ::testing::TestWithParam<IsaPoint> {};

TEST_P(IsaCheck, MatchesPublishedValues) {
  const IsaPoint e = GetParam();
  const AtmosphereSample s = StandardAtmosphere().at(e.h);
  EXPECT_NEAR(s.density_kgpm3, e.rho, 2e-4 * e.rho) << "h = " << e.h;
  EXPECT_NEAR(s.temperature_k, e.T, 0.01);
  if (e.p > 0.0) EXPECT_NEAR(s.pressure_pa, e.p, 5e-4 * e.p);
}
INSTANTIATE_TEST_SUITE_P(
    StandardAtmosphere, IsaCheck,
    ::testing::Values(IsaPoint{0.0, 1.2250, 288.15, 101325.0}, IsaPoint{5000.0, 0.73612, 255.65, 54019.9},
                      IsaPoint{11000.0, 0.36392, 216.65, 22632.1}, IsaPoint{15000.0, 0.19367, 216.65, 12044.6},
                      IsaPoint{20000.0, 0.08803, 216.65, 5474.89}, IsaPoint{24000.0, 0.04627, 220.65, 0.0}));

TEST(Atmosphere, DensitySlopeMatchesFiniteDifference) {
  const StandardAtmosphere atm;
  for (double h : {100.0, 5000.0, 10990.0, 11010.0, 15000.0, 19990.0, 20010.0, 23000.0}) {
    const double d = 0.01;
    const double fd = (atm.at(h + d).density_kgpm3 - atm.at(h - d).density_kgpm3) / (2 * d);
    EXPECT_NEAR(atm.at(h).ddensity_dh, fd, 1e-6 * std::abs(fd)) << "h = " << h;
  }
}

TEST(JetStream, MatchesModelNotesCheckValues) {
  const JetStreamWind w;
  EXPECT_NEAR(w.at(12135.0).east_mps, 42.6254, 1e-9);
  EXPECT_NEAR(w.at(12135.0).north_mps, 4.5189, 1e-9);
  EXPECT_NEAR(w.at(20000.0).east_mps, 7.14, 0.005);
  EXPECT_NEAR(w.at(20000.0).north_mps, 6.36, 0.005);
  // The east component peaks near 42.7 m/s at about 12 km.
  double best = -1e9, best_h = 0.0;
  for (double h = 0.0; h <= 26000.0; h += 10.0)
    if (w.at(h).east_mps > best) best = w.at(h).east_mps, best_h = h;
  EXPECT_NEAR(best, 42.7, 0.1);
  EXPECT_NEAR(best_h, 12000.0, 600.0);
}

TEST(JetStream, HoldsEndValuesOutsideFitRange) {
  const JetStreamWind w;
  EXPECT_DOUBLE_EQ(w.at(-50.0).east_mps, w.at(0.0).east_mps);
  EXPECT_DOUBLE_EQ(w.at(30000.0).north_mps, w.at(26000.0).north_mps);
  EXPECT_EQ(w.at(30000.0).deast_dh, 0.0);
  EXPECT_EQ(w.at(-1.0).dnorth_dh, 0.0);
}

TEST(JetStream, DerivativesMatchFiniteDifference) {
  const JetStreamWind w;
  for (double h = 500.0; h < 26000.0; h += 1234.5) {
    const double d = 0.05;
    const WindSample p = w.at(h + d), m = w.at(h - d), s = w.at(h);
    EXPECT_NEAR(s.deast_dh, (p.east_mps - m.east_mps) / (2 * d), 1e-8);
    EXPECT_NEAR(s.dnorth_dh, (p.north_mps - m.north_mps) / (2 * d), 1e-8);
    EXPECT_NEAR(s.d2east_dh2, (p.deast_dh - m.deast_dh) / (2 * d), 1e-11);
    EXPECT_NEAR(s.d2north_dh2, (p.dnorth_dh - m.dnorth_dh) / (2 * d), 1e-11);
  }
}

TEST(TabulatedWind, InterpolatesWithoutOvershootAndWithContinuousSlope) {
  const std::vector<double> h = {0, 1000, 2000, 4000, 6000, 9000, 12000};
  const std::vector<double> e = {0, 5, 5, 20, 40, 41, 10};
  const std::vector<double> n = {2, 1, 0, -1, -1, 3, 3};
  const TabulatedWind w("test", h, e, n);
  for (std::size_t k = 0; k + 1 < h.size(); ++k) {
    const double lo = std::min(e[k], e[k + 1]), hi = std::max(e[k], e[k + 1]);
    for (double s = 0.0; s <= 1.0; s += 0.05) {
      const double v = w.at(h[k] + s * (h[k + 1] - h[k])).east_mps;
      EXPECT_GE(v, lo - 1e-12);
      EXPECT_LE(v, hi + 1e-12);
    }
  }
  for (std::size_t k = 1; k + 1 < h.size(); ++k) {  // first derivative continuous across knots
    EXPECT_NEAR(w.at(h[k] - 1e-7).deast_dh, w.at(h[k] + 1e-7).deast_dh, 1e-8);
    EXPECT_NEAR(w.at(h[k] - 1e-7).dnorth_dh, w.at(h[k] + 1e-7).dnorth_dh, 1e-8);
  }
  for (double q = 100.0; q < 12000.0; q += 777.0) {
    const double d = 1e-3;
    EXPECT_NEAR(w.at(q).deast_dh, (w.at(q + d).east_mps - w.at(q - d).east_mps) / (2 * d), 1e-7);
    EXPECT_NEAR(w.at(q).d2north_dh2, (w.at(q + d).dnorth_dh - w.at(q - d).dnorth_dh) / (2 * d), 1e-7);
  }
  EXPECT_DOUBLE_EQ(w.at(20000.0).east_mps, 10.0);  // held above the table
  EXPECT_EQ(w.at(20000.0).deast_dh, 0.0);
}

TEST(TabulatedWind, SampledJetStreamProfileTracksThePolynomial) {
  const auto& cfg = test::defaultConfig();
  const WindModelPtr table = makeWind(cfg.wind, "profile:paper_fall_2km");
  const JetStreamWind poly(cfg.wind.jet_stream);
  for (double h = 0.0; h <= 24000.0; h += 500.0) {
    EXPECT_NEAR(table->at(h).east_mps, poly.at(h).east_mps, 1.6) << h;  // 2 km sampling of a 7th-order fit
    EXPECT_NEAR(table->at(h).north_mps, poly.at(h).north_mps, 1.6) << h;
  }
}

TEST(TabulatedWind, RejectsBadTables) {
  EXPECT_THROW(TabulatedWind("x", {0, 1000, 1000}, {1, 2, 3}, {1, 2, 3}), std::invalid_argument);
  EXPECT_THROW(TabulatedWind("x", {0}, {1}, {1}), std::invalid_argument);
  EXPECT_THROW(TabulatedWind("x", {0, 1}, {1, NAN}, {1, 2}), std::invalid_argument);
  EXPECT_THROW(TabulatedWind("x", {0, 1}, {1, 2, 3}, {1, 2}), std::invalid_argument);
}

TEST(BicubicHermite, ReproducesBicubicPolynomialsExactly) {
  // f = x^3 y^2 - 2 x y^3 + x + 1 is bicubic: Hermite interpolation with exact nodal data is exact.
  auto f = [](double x, double y) { return x * x * x * y * y - 2 * x * y * y * y + x + 1; };
  auto fx = [](double x, double y) { return 3 * x * x * y * y - 2 * y * y * y + 1; };
  auto fy = [](double x, double y) { return 2 * x * x * x * y - 6 * x * y * y; };
  auto fxy = [](double x, double y) { return 6 * x * x * y - 6 * y * y; };
  std::vector<double> xs = {-1, 0, 0.5, 2}, ys = {-2, -1, 1, 3}, F, FX, FY, FXY;
  for (double x : xs)
    for (double y : ys) F.push_back(f(x, y)), FX.push_back(fx(x, y)), FY.push_back(fy(x, y)), FXY.push_back(fxy(x, y));
  const BicubicHermite b(xs, ys, F, FX, FY, FXY);
  for (double x = -0.9; x < 2.0; x += 0.37)
    for (double y = -1.9; y < 3.0; y += 0.41) {
      const SurfaceSample s = b.evaluate(x, y);
      EXPECT_NEAR(s.value, f(x, y), 1e-10);
      EXPECT_NEAR(s.dx, fx(x, y), 1e-9);
      EXPECT_NEAR(s.dy, fy(x, y), 1e-9);
    }
}
