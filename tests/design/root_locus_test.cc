// The root locus and the settling region it is read against.

#include "gmaw/design/root_locus.h"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <vector>

#include "gmaw/design/settling_region.h"

namespace gmaw {
namespace {

using Complex = std::complex<double>;

// Quadratic roots by the companion matrix: rounding of the eigen-solver.
constexpr double kLocusRootTolerance = 1e-9;
// At K = 1e-6 a pole has moved by about K times its residue (< 1e-5), at
// K = 1e8 the closed-loop pole sits within 100 / K of the zero.
constexpr double kLocusEndTolerance = 1e-3;
// exp and log of doubles: a few ulps.
constexpr double kLocusRounding = 1e-12;

TEST(RootLocus, FollowsTheTextbookLocusOfAnIntegratorAndAPole) {
  // G = 1 / (s (s + a)): s^2 + a s + K = 0. Below K = a^2/4 both poles
  // are real in [-a, 0]; above, they are -a/2 +/- j sqrt(K - a^2/4).
  const double a = 100;
  const TransferFunction G{Polynomial::Constant(1), Polynomial({1, a, 0}), 0};
  const RootLocus locus = ComputeRootLocus(G, 1, 1e5, 200);
  ASSERT_EQ(locus.branches.size(), 2u);
  for (std::size_t k = 0; k < locus.gains.size(); ++k) {
    const double K = locus.gains[k];
    for (const auto& branch : locus.branches) {
      const Complex p = branch[k];
      EXPECT_LT(std::abs(p * p + a * p + K), kLocusRootTolerance * (a * a + K));
      if (K > a * a / 4 * 1.01) {
        EXPECT_NEAR(p.real(), -a / 2, kLocusRootTolerance * a);
      } else if (K < a * a / 4 * 0.99) {
        EXPECT_EQ(p.imag(), 0.0);
        EXPECT_GE(p.real(), -a);
        EXPECT_LE(p.real(), 0.0);
      }
    }
  }
}

TEST(RootLocus, KeepsEachBranchContinuousFromGainToGain) {
  const double a = 100;
  const TransferFunction G{Polynomial::Constant(1), Polynomial({1, a, 0}), 0};
  const RootLocus locus = ComputeRootLocus(G, 1, 1e5, 200);
  // The upper branch stays in the upper half-plane once it leaves the
  // real axis: matching never swaps the conjugates.
  for (const auto& branch : locus.branches) {
    double sign = 0;
    for (const Complex& p : branch) {
      if (p.imag() == 0) continue;
      if (sign == 0) sign = p.imag() > 0 ? 1 : -1;
      EXPECT_GT(p.imag() * sign, 0.0);
    }
  }
}

TEST(RootLocus, StartsAtTheOpenLoopPolesAndEndsAtItsZeros) {
  // G = (s + 10) / ((s + 1)(s + 100)): one branch ends at -10.
  const TransferFunction G{Polynomial({1, 10}), Polynomial({1, 101, 100}), 0};
  const RootLocus locus = ComputeRootLocus(G, 1e-6, 1e8, 100);
  std::vector<double> starts, ends;
  for (const auto& branch : locus.branches) {
    starts.push_back(branch.front().real());
    ends.push_back(branch.back().real());
  }
  EXPECT_NEAR(std::min(starts[0], starts[1]), -100, kLocusEndTolerance);
  EXPECT_NEAR(std::max(starts[0], starts[1]), -1, kLocusEndTolerance);
  EXPECT_NEAR(std::max(ends[0], ends[1]), -10, kLocusEndTolerance);
  EXPECT_LT(std::min(ends[0], ends[1]), -1e7);
}

TEST(RootLocus, RefusesAGainRangeThatIsNotOne) {
  const TransferFunction G{Polynomial::Constant(1), Polynomial({1, 1}), 0};
  EXPECT_THROW(ComputeRootLocus(G, 0, 1, 10), std::invalid_argument);
  EXPECT_THROW(ComputeRootLocus(G, 2, 1, 10), std::invalid_argument);
}

TEST(SettlingRegion, AsksTheDecayRateThatBringsAModeIntoTheBandInTime) {
  const SettlingRegion region{125e-6, 0.05};
  EXPECT_DOUBLE_EQ(region.decay_rate_per_s(), std::log(20.0) / 125e-6);
  // e^{-sigma t_s} = band: the region's edge is exactly the band.
  EXPECT_NEAR(std::exp(-region.decay_rate_per_s() * 125e-6), 0.05, kLocusRounding);
  // The z-plane image at 100 kHz: e^{-sigma T}.
  EXPECT_DOUBLE_EQ(region.z_radius(1e-5), std::exp(-std::log(20.0) * 1e-5 / 125e-6));
  EXPECT_THROW((SettlingRegion{0, 0.05}.decay_rate_per_s()), std::invalid_argument);
  EXPECT_THROW((SettlingRegion{1e-4, 1.0}.decay_rate_per_s()), std::invalid_argument);
}

TEST(SettlingFromPoles, SetsApartASlowPoleNearlyCancelledByAZero) {
  const std::vector<Complex> poles{{-49.9, 0}, {-3e4, 0}};
  const std::vector<Complex> zeros{{-50, 0}};
  const PoleSettling s = SettlingFromPoles(poles, zeros, 0.05, 0, 0.1);
  EXPECT_TRUE(s.stable);
  ASSERT_EQ(s.cancelled_poles.size(), 1u);
  EXPECT_EQ(s.cancelled_poles[0], poles[0]);
  EXPECT_DOUBLE_EQ(s.decay_rate_per_s, 3e4);
  EXPECT_DOUBLE_EQ(s.settling_time_s, std::log(20.0) / 3e4);
  // Without the cancellation rule, the slow pole dominates.
  EXPECT_DOUBLE_EQ(SettlingFromPoles(poles, zeros, 0.05, 0, 0).decay_rate_per_s, 49.9);
}

TEST(SettlingFromPoles, ReadsZPlanePolesThroughTheirSPlaneImage) {
  const double T = 1e-5;
  const std::vector<Complex> poles{{std::exp(-2e4 * T), 0}, {0, 0}};
  const PoleSettling s = SettlingFromPoles(poles, {}, 0.05, T, 0.1);
  EXPECT_TRUE(s.stable);
  EXPECT_NEAR(s.decay_rate_per_s, 2e4, 2e4 * kLocusRounding);
}

TEST(SettlingFromPoles, NeverCallsAnUnstableLoopSettledEvenIfItsPoleIsCancelled) {
  const std::vector<Complex> poles{{1.0001, 0}, {0.5, 0}};
  const std::vector<Complex> zeros{{1.0002, 0}};
  const PoleSettling s = SettlingFromPoles(poles, zeros, 0.05, 1e-5, 0.1);
  EXPECT_FALSE(s.stable);
  EXPECT_TRUE(std::isinf(s.settling_time_s));
}

}  // namespace
}  // namespace gmaw
