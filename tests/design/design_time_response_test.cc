// Step and ramp responses simulated exactly, and the settling time read
// from them, against responses known in closed form.

#include "gmaw/design/time_response.h"

#include <gtest/gtest.h>

#include <cmath>

namespace gmaw {
namespace {

// The responses are exact discretisations: rounding only.
constexpr double kResponseExactTolerance = 1e-9;
// Continuous settling is interpolated linearly between grid points every
// t_s / 400; the exponential's curvature over one step is below 1e-5 of it.
constexpr double kInterpolationTolerance = 1e-4;
// Beyond the window the strides grow to about 1/32 of the time elapsed;
// interpolating a slow exponential across one is good to well under 1 %.
constexpr double kStrideTolerance = 0.01;

TransferFunction FirstOrder(double a) {  // a / (s + a)
  return {Polynomial::Constant(a), Polynomial({1, a}), 0};
}

SettlingOptions Options(double t_s, double band, double horizon_s) {
  SettlingOptions o;
  o.band = band;
  o.window_s = 4 * t_s;
  o.resolution_s = t_s / 400;
  o.horizon_s = horizon_s;
  return o;
}

TEST(StepResponse, IsTheFirstOrderExponential) {
  const double a = 2e4;
  const TimeResponse r = StepResponse(FirstOrder(a), 5 / a, 200);
  ASSERT_EQ(r.time_s.size(), 201u);
  for (std::size_t k = 0; k < r.time_s.size(); ++k) {
    EXPECT_NEAR(r.output[k], 1 - std::exp(-a * r.time_s[k]), kResponseExactTolerance);
    EXPECT_EQ(r.reference[k], 1.0);
  }
}

TEST(RampResponse, LagsTheRampByItsSlopeOverTheVelocityConstant) {
  // a/(s + a) on r = alpha t: y = alpha (t - (1 - e^{-a t}) / a).
  const double a = 2e4, alpha = 6e4;
  const TimeResponse r = RampResponse(FirstOrder(a), alpha, 10 / a, 200);
  for (std::size_t k = 0; k < r.time_s.size(); ++k) {
    const double t = r.time_s[k];
    EXPECT_NEAR(r.output[k], alpha * (t - (1 - std::exp(-a * t)) / a),
                kResponseExactTolerance * alpha / a);
    EXPECT_DOUBLE_EQ(r.reference[k], alpha * t);
  }
}

TEST(RampResponse, StepsADiscreteLoopAtItsSamples) {
  // y_k = p y_{k-1} + (1 - p) r_{k-1}: a first-order sampled loop.
  const double T = 1e-5, p = 0.8, alpha = 1e4;
  const TransferFunction G{Polynomial::Constant(1 - p), Polynomial({1, -p}), T};
  const TimeResponse r = RampResponse(G, alpha, 50 * T);
  double y = 0;
  for (std::size_t k = 0; k < r.time_s.size(); ++k) {
    EXPECT_NEAR(r.output[k], y, kResponseExactTolerance * alpha * T) << "sample " << k;
    y = p * y + (1 - p) * alpha * T * static_cast<double>(k);
  }
}

TEST(SettlingTime, IsLnOneOverBandOverTheDecayRateForAFirstOrderLoop) {
  const double a = 2e4;
  for (double band : {0.02, 0.05, 0.10}) {
    const double expected = std::log(1 / band) / a;
    EXPECT_NEAR(SettlingTime_s(FirstOrder(a), Options(expected, band, 1e-2)), expected,
                kInterpolationTolerance * expected)
        << "band " << band;
  }
}

TEST(SettlingTime, CountsWholeSamplesInDiscreteTime) {
  // y_k = 1 - p^k: inside 5 % from the first k with p^k <= 0.05.
  const double T = 1e-5, p = 0.8;
  const TransferFunction G{Polynomial::Constant(1 - p), Polynomial({1, -p}), T};
  const int k = static_cast<int>(std::ceil(std::log(0.05) / std::log(p)));
  EXPECT_NEAR(SettlingTime_s(G, Options(k * T, 0.05, 1e-2)), k * T,
              kResponseExactTolerance * T);
}

TEST(SettlingTime, SeesASlowTailLeaveTheBandLongAfterTheWindow) {
  // A fast loop times a lead-lag whose slow pole is not quite cancelled:
  //   G = a/(s + a) (s + z) p / ((s + p) z),  step response tail
  //   (1 - p/z) e^{-p t} = 8 % at t = 0, 5 % after ln(8/5)/p.
  const double a = 2e4, p = 10, z = p / 0.92;
  const TransferFunction G{Polynomial({a * p / z, a * p}), Polynomial({1, a + p, a * p}), 0};
  const double expected = std::log(0.08 / 0.05) / p;  // 47 ms, far beyond 4 t_s
  EXPECT_NEAR(SettlingTime_s(G, Options(125e-6, 0.05, 1.0)), expected, kStrideTolerance * expected);
}

TEST(SettlingTime, IsInfiniteForAnUnstableLoopOrOneStillOutsideAtTheHorizon) {
  const TransferFunction unstable{Polynomial::Constant(1), Polynomial({1, -1}), 0};
  EXPECT_TRUE(std::isinf(SettlingTime_s(unstable, Options(1e-3, 0.05, 1))));
  EXPECT_TRUE(std::isinf(SettlingTime_s(FirstOrder(10), Options(1e-3, 0.05, 0.1))));
}

TEST(SettlingTime, RefusesOptionsThatDoNotMakeSense) {
  SettlingOptions o = Options(1e-3, 0.05, 1);
  o.band = 1.5;
  EXPECT_THROW(SettlingTime_s(FirstOrder(1e3), o), std::invalid_argument);
  o = Options(1e-3, 0.05, 1e-4);  // horizon before the window ends
  EXPECT_THROW(SettlingTime_s(FirstOrder(1e3), o), std::invalid_argument);
}

}  // namespace
}  // namespace gmaw
