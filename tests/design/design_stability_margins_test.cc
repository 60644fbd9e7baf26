// Gain and phase margins and Ms against loops whose margins are known in
// closed form.

#include "gmaw/design/stability_margins.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace gmaw {
namespace {

// Crossovers are refined by bisection to 1e-12 of a decade.
constexpr double kMarginCrossoverTolerance = 1e-8;
// Ms is refined by golden section around the grid's peak.
constexpr double kPeakTolerance = 1e-6;

TEST(StabilityMargins, GiveTheTextbookGainMarginOfThreePoles) {
  // L = K / (s (s + 1)(s + 2)): phase -180 deg at w = sqrt(2), where
  // |L| = K / 6.
  const double K = 2;
  const TransferFunction L{Polynomial::Constant(K), Polynomial({1, 3, 2, 0}), 0};
  const StabilityMargins m = ComputeStabilityMargins(L);
  EXPECT_NEAR(m.phase_crossover_rad_per_s, std::sqrt(2.0), kMarginCrossoverTolerance);
  EXPECT_NEAR(m.gain_margin, 6 / K, kMarginCrossoverTolerance);
  EXPECT_NEAR(m.gain_margin_dB, 20 * std::log10(6 / K), kMarginCrossoverTolerance);
}

TEST(StabilityMargins, GiveNinetyDegreesAndNoGainMarginForAnIntegrator) {
  const double wc = 3e4;
  const TransferFunction L{Polynomial::Constant(wc), Polynomial({1, 0}), 0};
  const StabilityMargins m = ComputeStabilityMargins(L, {1, 1e7, 100});
  EXPECT_NEAR(m.gain_crossover_rad_per_s, wc, wc * kMarginCrossoverTolerance);
  EXPECT_NEAR(m.phase_margin_deg, 90, kMarginCrossoverTolerance);
  EXPECT_TRUE(std::isinf(m.gain_margin));
  // |S| = w / |jw + wc| < 1 everywhere, tending to 1.
  EXPECT_DOUBLE_EQ(m.peak_sensitivity, 1.0);
}

TEST(StabilityMargins, FindTheDelayedIntegratorsCrossoverAtASixthOfTheSampleRate) {
  // L(z) = k / (z (z - 1)): arg L = -(3 theta/2 + 90 deg) = -180 deg at
  // theta = w T = pi/3, where |z (z - 1)| = 2 sin(pi/6) = 1.
  const double T = 1e-5, k = 0.25;
  const TransferFunction L{Polynomial::Constant(k), Polynomial({1, -1, 0}), T};
  const StabilityMargins m = ComputeStabilityMargins(L);
  EXPECT_NEAR(m.phase_crossover_rad_per_s * T, std::numbers::pi / 3, kMarginCrossoverTolerance);
  EXPECT_NEAR(m.gain_margin, 1 / k, kMarginCrossoverTolerance);
}

TEST(StabilityMargins, TakeMsAsOneOverTheNyquistCurvesLeastDistanceToMinusOne) {
  const double T = 1e-5, k = 0.25;
  const TransferFunction L{Polynomial::Constant(k), Polynomial({1, -1, 0}), T};
  double least = 1e300;
  for (int i = 1; i <= 200000; ++i) {  // a dense independent sweep
    const double w = std::numbers::pi / T * i / 200000;
    least = std::min(least, std::abs(1.0 + L.FrequencyResponse(w)));
  }
  EXPECT_NEAR(ComputeStabilityMargins(L).peak_sensitivity, 1 / least, kPeakTolerance);
}

TEST(StabilityMargins, RefuseAGridThatIsEmpty) {
  const TransferFunction L{Polynomial::Constant(1), Polynomial({1, 0}), 0};
  EXPECT_THROW(ComputeStabilityMargins(L, {10, 1, 100}), std::invalid_argument);
}

}  // namespace
}  // namespace gmaw
