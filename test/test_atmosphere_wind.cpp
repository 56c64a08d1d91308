#include <algorithm>
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "ascent_planner/dynamics/numdiff.h"
#include "ascent_planner/environment/atmosphere.h"
#include "ascent_planner/environment/jet_stream_wind.h"
#include "ascent_planner/environment/scaled_wind.h"
#include "ascent_planner/environment/sounding_atmosphere.h"
#include "ascent_planner/environment/tabulated_wind.h"
#include "ascent_planner/math/angles.h"
#include "ascent_planner/math/bicubic_hermite.h"
#include "ascent_planner/math/monotone_cubic.h"
#include "ascent_planner/math/smoothing_spline.h"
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

// The wind continuation's and the simulator's scaled wind: every component and derivative times
// the factor (lambda = 0 is calm air), and a bad base or factor refused.
TEST(ScaledWind, ScalesValuesAndEveryAltitudeDerivative) {
  const auto jet = std::make_shared<JetStreamWind>();
  for (double factor : {0.0, 0.5, 1.2}) {
    const ScaledWind w(jet, factor);
    for (double h : {0.0, 5000.0, 12135.0, 23000.0}) {
      const WindSample a = jet->at(h), b = w.at(h);
      EXPECT_DOUBLE_EQ(b.east_mps, factor * a.east_mps);
      EXPECT_DOUBLE_EQ(b.north_mps, factor * a.north_mps);
      EXPECT_DOUBLE_EQ(b.deast_dh, factor * a.deast_dh);
      EXPECT_DOUBLE_EQ(b.dnorth_dh, factor * a.dnorth_dh);
      EXPECT_DOUBLE_EQ(b.d2east_dh2, factor * a.d2east_dh2);
      EXPECT_DOUBLE_EQ(b.d2north_dh2, factor * a.d2north_dh2);
    }
  }
  EXPECT_THROW(ScaledWind(nullptr, 1.0), std::invalid_argument);
  EXPECT_THROW(ScaledWind(jet, std::nan("")), std::invalid_argument);
}

TEST(BlendedWind, BlendsValuesAndEveryAltitudeDerivative) {
  const auto jet = std::make_shared<JetStreamWind>();
  const auto strong = std::make_shared<ScaledWind>(jet, 1.3);
  for (double lambda : {0.0, 0.25, 1.0}) {
    const BlendedWind w(jet, strong, lambda);
    for (double h : {0.0, 5000.0, 12135.0, 23000.0}) {
      const WindSample a = jet->at(h), b = strong->at(h), m = w.at(h);
      const auto mix = [lambda](double x, double y) { return (1.0 - lambda) * x + lambda * y; };
      EXPECT_DOUBLE_EQ(m.east_mps, mix(a.east_mps, b.east_mps));
      EXPECT_DOUBLE_EQ(m.north_mps, mix(a.north_mps, b.north_mps));
      EXPECT_DOUBLE_EQ(m.deast_dh, mix(a.deast_dh, b.deast_dh));
      EXPECT_DOUBLE_EQ(m.dnorth_dh, mix(a.dnorth_dh, b.dnorth_dh));
      EXPECT_DOUBLE_EQ(m.d2east_dh2, mix(a.d2east_dh2, b.d2east_dh2));
      EXPECT_DOUBLE_EQ(m.d2north_dh2, mix(a.d2north_dh2, b.d2north_dh2));
    }
  }
  // Blended from calm air it is the scaled wind (the ground continuation's).
  const WindSample half = BlendedWind(std::make_shared<CalmWind>(), jet, 0.5).at(12135.0);
  EXPECT_DOUBLE_EQ(half.east_mps, ScaledWind(jet, 0.5).at(12135.0).east_mps);
  EXPECT_THROW(BlendedWind(nullptr, jet, 0.5), std::invalid_argument);
  EXPECT_THROW(BlendedWind(jet, jet, std::nan("")), std::invalid_argument);
  // The largest difference: 0.3 of the jet's largest component on the grid.
  double peak = 0.0;
  for (double h = 0.0; h <= 24000.0; h += 50.0)
    peak = std::max({peak, std::abs(jet->at(h).east_mps), std::abs(jet->at(h).north_mps)});
  EXPECT_NEAR(maxWindDifference(*jet, *strong, 0.0, 24000.0), 0.3 * peak, 1e-9);
  EXPECT_DOUBLE_EQ(maxWindDifference(*jet, *jet, 0.0, 24000.0), 0.0);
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
  EXPECT_THROW(TabulatedWind("x", {0, 1}, {1, 151}, {1, 2}), std::invalid_argument);
  EXPECT_THROW(TabulatedWind("x", {0, 1}, {1, 2}, {1, 2}, -1.0), std::invalid_argument);
  EXPECT_THROW(TabulatedWind("x", {0, 1}, {1, 2}, {1, 2}, NAN), std::invalid_argument);
}

namespace {
std::string windProfileError(const std::vector<double>& h, const std::vector<double>& e, const std::vector<double>& n) {
  try {
    validateWindProfile(h, e, n, {"altitude", "wind_east", "wind_north"});
  } catch (const std::invalid_argument& x) {
    return x.what();
  }
  return "";
}
}  // namespace

TEST(WindProfileValidation, NamesTheFieldAndEntryOfEveryBadValue) {
  EXPECT_EQ(windProfileError({0, 1000}, {1, 150}, {-150, 0}), "");  // the limits themselves are plausible
  EXPECT_EQ(windProfileError({0, 1000, 2000}, {1, 2, 1e300}, {0, 0, 0}),
            "wind_east[2] = 1e+300 m/s is outside +-150 m/s");
  EXPECT_EQ(windProfileError({0, 1000}, {1, 2}, {0, -150.5}), "wind_north[1] = -150.5 m/s is outside +-150 m/s");
  EXPECT_EQ(windProfileError({0, 1000}, {NAN, 2}, {0, 0}), "wind_east[0] is not finite");
  EXPECT_EQ(windProfileError({0, INFINITY}, {1, 2}, {0, 0}), "altitude[1] is not finite");
  EXPECT_NE(windProfileError({0, 1000, 500}, {1, 2, 3}, {0, 0, 0}).find("altitude[2] must exceed"), std::string::npos);
  EXPECT_EQ(windProfileError({0}, {1}, {0}), "altitude needs at least two levels");
  EXPECT_EQ(windProfileError({0, 1}, {1}, {0, 0}), "wind_east must have as many entries as altitude");
  EXPECT_EQ(windProfileError({0, 1}, {1, 2}, {0, 0, 0}), "wind_north must have as many entries as altitude");
}

// ---------------------------------------------------------------------------------------------
// Least-squares smoothing spline.

TEST(SmoothingSpline, ReproducesAStraightProfileExactly) {
  // The monotone cubic through collinear levels is the line; the line is a cubic spline, so the
  // least-squares fit returns it whatever the knot spacing.
  const MonotoneCubic line({0.0, 130.0, 900.0, 4100.0, 9000.0}, {2.0, 2.26, 3.8, 10.2, 20.0});
  for (double scale : {250.0, 1000.0, 5000.0, 20000.0}) {
    const SmoothingSpline s(line, scale);
    EXPECT_LE(s.knotSpacing(), scale);
    for (double h = 0.0; h <= 9000.0; h += 137.0) {
      EXPECT_NEAR(s.evaluate(h).value, 2.0 + 0.002 * h, 1e-9) << scale << " " << h;
      EXPECT_NEAR(s.evaluate(h).d1, 0.002, 1e-12);
    }
  }
}

TEST(SmoothingSpline, RemovesShortWavesAndKeepsLongOnes) {
  // A 20 km trend plus a 300 m ripple, sampled every 50 m: a 1 km scale keeps the trend and damps the ripple.
  std::vector<double> h, v;
  for (double x = 0.0; x <= 20000.0; x += 50.0) {
    h.push_back(x);
    v.push_back(20.0 * std::sin(kPi * x / 20000.0) + 3.0 * std::sin(2.0 * kPi * x / 300.0));
  }
  const SmoothingSpline s(MonotoneCubic(h, v), 1000.0);
  double worst = 0.0;
  for (double x = 1000.0; x <= 19000.0; x += 10.0)
    worst = std::max(worst, std::abs(s.evaluate(x).value - 20.0 * std::sin(kPi * x / 20000.0)));
  EXPECT_LT(worst, 0.3);  // 3 m/s of ripple down to < 10 %
}

TEST(SmoothingSpline, IsC2InsideAndC1AcrossTheEnds) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(-10.0, 10.0), D(20.0, 600.0);
  std::vector<double> h = {0.0}, v = {U(rng)};
  while (h.back() < 15000.0) h.push_back(h.back() + D(rng)), v.push_back(U(rng));
  const SmoothingSpline s(MonotoneCubic(h, v), 700.0);
  const double L = s.knotSpacing(), e = 1e-7;
  for (double k = s.xMin() + L; k < s.xMax(); k += L) {  // at every inner knot
    EXPECT_NEAR(s.evaluate(k - e).value, s.evaluate(k + e).value, 1e-8);
    EXPECT_NEAR(s.evaluate(k - e).d1, s.evaluate(k + e).d1, 1e-9);
    EXPECT_NEAR(s.evaluate(k - e).d2, s.evaluate(k + e).d2, 1e-9);
  }
  for (double x = 10.0; x < s.xMax() + 2 * L; x += 311.0) {  // derivatives, the end fade included
    const double d = 1e-3;
    EXPECT_NEAR(s.evaluate(x).d1, (s.evaluate(x + d).value - s.evaluate(x - d).value) / (2 * d), 1e-6) << x;
  }
  for (double end : {s.xMin(), s.xMax(), s.xMax() + L, s.xMin() - L}) {  // C1 where the fade starts and stops
    EXPECT_NEAR(s.evaluate(end - e).value, s.evaluate(end + e).value, 1e-6);
    EXPECT_NEAR(s.evaluate(end - e).d1, s.evaluate(end + e).d1, 1e-6);
  }
  const CurveSample top = s.evaluate(s.xMax()), held = s.evaluate(s.xMax() + 5 * L);
  EXPECT_EQ(held.d1, 0.0);
  EXPECT_NEAR(held.value, top.value + 0.5 * top.d1 * L, 1e-9);
  EXPECT_THROW(SmoothingSpline(MonotoneCubic(h, v), 0.0), std::invalid_argument);
}

TEST(TabulatedWind, ZeroScaleIsTheRawProfileAndAPositiveOneIsSmoothed) {
  const std::vector<double> h = {0, 300, 600, 900, 1200, 1500, 1800}, e = {0, 10, 0, 10, 0, 10, 0},
                            n = {1, 1, 1, 1, 1, 1, 1};
  const TabulatedWind raw("r", h, e, n), smooth("s", h, e, n, 1000.0);
  for (double q = 0.0; q <= 1800.0; q += 50.0) {
    EXPECT_EQ(raw.at(q).east_mps, raw.rawAt(q).east_mps);
    EXPECT_EQ(smooth.rawAt(q).east_mps, raw.at(q).east_mps);
  }
  EXPECT_LT(std::abs(smooth.at(600.0).deast_dh), 0.5 * std::abs(raw.at(450.0).deast_dh));
  EXPECT_EQ(smooth.smoothingScale(), 1000.0);
  EXPECT_TRUE(smooth.smoothed());
  EXPECT_FALSE(raw.smoothed());
  // Levels at least one scale apart have nothing shorter than the scale: planned through the levels.
  const TabulatedWind coarse("c", {0, 10000, 26000}, {1, 1.5, 2}, {0, 0, 0}, 2000.0);
  EXPECT_FALSE(coarse.smoothed());
  EXPECT_EQ(coarse.at(0.0).east_mps, 1.0);
  EXPECT_EQ(coarse.at(7000.0).east_mps, coarse.rawAt(7000.0).east_mps);
}

TEST(Angles, WrapIntoZeroToTwoPi) {
  EXPECT_DOUBLE_EQ(wrapToTwoPi(deg2rad(270.0)), deg2rad(270.0));
  EXPECT_NEAR(wrapToTwoPi(-1.0), 2 * kPi - 1.0, 1e-15);
  EXPECT_NEAR(wrapToTwoPi(7.0), 7.0 - 2 * kPi, 1e-15);
  EXPECT_NEAR(wrapToTwoPi(-1e-18), 0.0, 1e-15);
  EXPECT_LT(wrapToTwoPi(-1e-18), 2 * kPi);
  EXPECT_NEAR(wrapToTwoPi(1e5 * 2 * kPi + 0.5), 0.5, 1e-9);
}

TEST(Angles, BranchShiftPutsAnAngleWithinPiOfTheReference) {
  EXPECT_EQ(branchShift(1.0, 1.2), 0.0);
  EXPECT_NEAR(branchShift(0.3, 0.3 + 2 * kPi), -2 * kPi, 1e-15);         // a plan that turned past north
  EXPECT_NEAR(branchShift(6.0, -0.2), 2 * kPi, 1e-15);                   // the other way
  EXPECT_NEAR(branchShift(0.1, 0.1 - 3 * 2 * kPi), 3 * 2 * kPi, 1e-13);  // three turns
  for (double a : {-20.0, -3.0, 0.0, 2.5, 9.0, 40.0}) EXPECT_LE(std::abs(a + branchShift(1.5, a) - 1.5), kPi + 1e-12);
}

// ---------------------------------------------------------------------------------------------
// Density altitude, the sounding atmosphere and the launch site.

TEST(Atmosphere, AltitudeOfDensityInvertsTheIsa) {
  const StandardAtmosphere atm;
  for (double h : {-300.0, 0.0, 1300.0, 10999.0, 11001.0, 16300.0, 20500.0, 25000.0, 30000.0})
    EXPECT_NEAR(atm.altitudeOfDensity(atm.at(h).density_kgpm3), h, 1e-6) << h;
  EXPECT_THROW(atm.altitudeOfDensity(0.0), std::invalid_argument);
  EXPECT_THROW(atm.altitudeOfDensity(NAN), std::invalid_argument);
}

namespace {
// A warm, humid synthetic sounding from 1,300 m to 14 km (ISA + 8 K, so it is lighter than the ISA).
SoundingLevels warmSounding() {
  const StandardAtmosphere isa;
  SoundingLevels l;
  const double R = 287.05, g = 9.80665;
  double p = 86000.0;
  for (double h = 1300.0; h <= 14000.0; h += 500.0) {
    const double T = isa.at(h).temperature_k + 8.0;
    if (h > 1300.0) p *= std::exp(-g * 500.0 / (R * T));  // hydrostatic, near enough
    l.altitude_m.push_back(h);
    l.pressure_pa.push_back(p);
    l.temperature_k.push_back(T);
    l.dew_point_k.push_back(h < 6000.0 ? T - 3.0 : NAN);
  }
  return l;
}
}  // namespace

TEST(SoundingAtmosphere, LevelsAreExactAndTheTopBlendsIntoTheIsa) {
  const SoundingLevels l = warmSounding();
  const SoundingAtmosphere a("warm", l);
  const double R = 287.05;
  for (std::size_t i = 0; i < l.size(); ++i) {
    const double Tv = virtualTemperature(l.temperature_k[i], l.pressure_pa[i], l.dew_point_k[i]);
    EXPECT_NEAR(a.at(l.altitude_m[i]).density_kgpm3, l.pressure_pa[i] / (R * Tv), 1e-12);
    EXPECT_NEAR(a.at(l.altitude_m[i]).pressure_pa, l.pressure_pa[i], 1e-6);
    if (std::isnan(l.dew_point_k[i]))
      EXPECT_EQ(Tv, l.temperature_k[i]);
    else
      EXPECT_GT(Tv, l.temperature_k[i]);  // moist air is lighter
  }
  // Continuous value and slope at the top, the ISA one blend length above it, the ratio held below.
  const double top = a.maxAltitude(), L = SoundingAtmosphere::kDefaultBlendLengthM, e = 1e-6;
  for (double x : {top, top + L}) {
    EXPECT_NEAR(a.at(x - e).density_kgpm3, a.at(x + e).density_kgpm3, 1e-10);
    EXPECT_NEAR(a.at(x - e).ddensity_dh, a.at(x + e).ddensity_dh, 1e-10 * std::abs(a.at(x).ddensity_dh) + 1e-14);
  }
  for (double x : {top + L, top + L + 100.0, 24000.0}) {
    EXPECT_NEAR(a.at(x).density_kgpm3, a.isa().at(x).density_kgpm3, 1e-12) << x;
    EXPECT_NEAR(a.at(x).temperature_k, a.isa().at(x).temperature_k, 1e-9);
  }
  const double ratio0 = a.at(1300.0).density_kgpm3 / a.isa().at(1300.0).density_kgpm3;
  EXPECT_NEAR(a.at(500.0).density_kgpm3 / a.isa().at(500.0).density_kgpm3, ratio0, 1e-12);
  EXPECT_LT(ratio0, 0.99);                           // 8 K warmer than the ISA: lighter
  for (double x = 400.0; x < 20000.0; x += 433.0) {  // d(rho)/dh everywhere, inside and out
    const double d = 1e-2;
    EXPECT_NEAR(a.at(x).ddensity_dh, (a.at(x + d).density_kgpm3 - a.at(x - d).density_kgpm3) / (2 * d),
                1e-6 * std::abs(a.at(x).ddensity_dh))
        << x;
  }
  for (double x : {1400.0, 5000.0, 13000.0}) {  // the density altitude has the same density in the ISA
    const DensityAltitude d = a.densityAltitude(x);
    EXPECT_NEAR(a.isa().at(d.altitude_m).density_kgpm3, a.at(x).density_kgpm3, 1e-12);
    const double dd = 1e-2;
    EXPECT_NEAR(d.daltitude_dh,
                (a.densityAltitude(x + dd).altitude_m - a.densityAltitude(x - dd).altitude_m) / (2 * dd), 1e-6);
  }
}

TEST(SoundingAtmosphere, RejectsBadLevelsNamingTheField) {
  auto error = [](SoundingLevels l) {
    try {
      SoundingAtmosphere("x", l);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const SoundingLevels ok = warmSounding();
  EXPECT_EQ(error(ok), "");
  SoundingLevels l = ok;
  l.pressure_pa[3] = l.pressure_pa[2];
  EXPECT_NE(error(l).find("pressure_pa[3] must decrease"), std::string::npos);
  l = ok;
  l.temperature_k[1] = 400.0;
  EXPECT_NE(error(l).find("temperature_k[1]"), std::string::npos);
  l = ok;
  l.dew_point_k[0] = l.temperature_k[0] + 1.0;
  EXPECT_NE(error(l).find("dew_point_k[0]"), std::string::npos);
  l = ok;
  l.altitude_m[2] = l.altitude_m[1];
  EXPECT_NE(error(l).find("altitude_m[2]"), std::string::npos);
  l = ok;
  l.pressure_pa.pop_back();
  EXPECT_NE(error(l).find("differ in size"), std::string::npos);
}

namespace {
/// Dynamic pressure q = L / (S C_L(alpha)) that the model's quantities() report.
double dynamicPressure(const AirshipDynamics& m, double h, double V, double alpha) {
  State x;
  x << V, 0.0, 1.0, 0.0, 0.0, h;
  const FlightQuantities q = m.quantities(x, Control(1.0, alpha, 0.0));
  return q.lift_n / (m.aerodynamics().referenceArea() * m.aerodynamics().lift(alpha).value);
}
}  // namespace

TEST(LaunchSite, DynamicPressureAtA1300MSiteIsTheIsaOfTheAltitudeAboveSeaLevel) {
  const auto& c = test::defaultConfig();
  const AirshipDynamics sea(c.model, nullptr), site(c.model, FlightEnvironment{nullptr, nullptr, 1300.0});
  // By hand: T = 288.15 - 0.0065 z and p = 101325 (T / 288.15)^(g / (R 0.0065)) up to 11 km, then
  // isothermal at 216.65 K with p = p11 exp(-g (z - 11000) / (R 216.65)); q = p / (R T) V^2 / 2.
  const double R = 287.05, g = 9.80665, V = 12.0, alpha = 0.05;
  auto rhoByHand = [&](double z) {
    const double n = g / (R * 0.0065);
    if (z <= 11000.0) {
      const double T = 288.15 - 0.0065 * z;
      return 101325.0 * std::pow(T / 288.15, n) / (R * T);
    }
    const double p11 = 101325.0 * std::pow(216.65 / 288.15, n);
    return p11 * std::exp(-g * (z - 11000.0) / (R * 216.65)) / (R * 216.65);
  };
  for (double h : {0.0, 6000.0, 15000.0}) {
    const double q_site = dynamicPressure(site, h, V, alpha), q_sea = dynamicPressure(sea, h, V, alpha);
    EXPECT_NEAR(q_site, 0.5 * rhoByHand(h + 1300.0) * V * V, 1e-9 * q_site) << h;
    EXPECT_NEAR(q_sea, 0.5 * rhoByHand(h) * V * V, 1e-9 * q_sea) << h;
    EXPECT_LT(q_site / q_sea, 0.89);  // 12 % (ground) to 19 % (stratosphere) thinner
    EXPECT_GT(q_site / q_sea, 0.80);
  }
}

TEST(LaunchSite, AtmosphereWindAndThrustAreReadAtTheAltitudeAboveSeaLevel) {
  const auto& c = test::defaultConfig();
  const WindModelPtr jet = makeWind(c.wind, "jet_stream");
  const AirshipDynamics sea(c.model, jet), site = sea.withEnvironment(FlightEnvironment{jet, nullptr, 1300.0});
  EXPECT_EQ(site.siteElevation(), 1300.0);
  for (double h : {0.0, 3000.0, 11500.0, 20000.0}) {
    EXPECT_EQ(site.atmosphere().at(h).density_kgpm3, sea.atmosphere().at(h + 1300.0).density_kgpm3);
    EXPECT_EQ(site.wind().at(h).east_mps, jet->at(h + 1300.0).east_mps);
    EXPECT_EQ(site.thrust().maxThrust(h, 0.05).thrust_n, sea.thrust().maxThrust(h + 1300.0, 0.05).thrust_n);
    State x;
    x << 10.0, 0.05, 2.0, 0.0, 0.0, h;
    const FlightQuantities q = site.quantities(x, Control(0.7, 0.04, 0.01));
    EXPECT_EQ(q.wind.north_mps, jet->at(h + 1300.0).north_mps);
    EXPECT_EQ(q.atmosphere.temperature_k, StandardAtmosphere().at(h + 1300.0).temperature_k);
  }
  // A profile given above the site stays above the site: raised by the elevation, looked up at h + elevation.
  const AirshipDynamics table(c.model,
                              FlightEnvironment{makeWind(c.wind, "profile:paper_fall_2km", 1300.0), nullptr, 1300.0});
  const WindModelPtr plain = makeWind(c.wind, "profile:paper_fall_2km");
  for (double h : {0.0, 7000.0, 12000.0}) EXPECT_NEAR(table.wind().at(h).east_mps, plain->at(h).east_mps, 1e-9);
  EXPECT_THROW(AirshipDynamics(c.model, FlightEnvironment{nullptr, nullptr, 1e300}), std::invalid_argument);
  EXPECT_THROW(AirshipDynamics(c.model, FlightEnvironment{nullptr, nullptr, NAN}), std::invalid_argument);
}

TEST(LaunchSite, JacobiansInASoundingAtmosphereAtASiteMatchFiniteDifferences) {
  const auto& c = test::defaultConfig();
  FlightEnvironment env{makeWind(c.wind, "profile:paper_fall_2km", 1300.0),
                        std::make_shared<SoundingAtmosphere>("warm", warmSounding()), 1300.0};
  const AirshipDynamics m(c.model, env);
  std::mt19937 rng(11);
  for (int trial = 0; trial < 200; ++trial) {
    State x;
    Control u;
    test::randomStateControl(rng, x, u);
    if (x(kAltitude) > 22000.0) x(kAltitude) -= 3000.0;  // below the thrust table's top (26 km) above sea level
    StateMatrix A;
    ControlMatrix B;
    const State f = m.rates(x, u, A, B);
    EXPECT_LT((f - m.rates(x, u)).norm(), 1e-12 * (1.0 + f.norm()));
    auto fx = [&](const Eigen::VectorXd& xx) -> Eigen::VectorXd { return m.rates(State(xx), u); };
    EXPECT_LT(compareJacobian(A, fx, x, 1e-6).max_rel_error, 2e-4) << "trial " << trial << " h " << x(kAltitude);
  }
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
