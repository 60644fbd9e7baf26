// The discrete PID of the firmware's controller core against the
// continuous PID it discretises and against its own documented z-domain
// form, its anti-windup and its bumpless reset.

#include "gmaw/controller/discrete_pid.h"

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

namespace gmaw::controller {
namespace {

// The paper's short-circuit PID (table "gains") with N = 10.
constexpr double kKp = 4.25;
constexpr double kTi_s = 6.296e-3;
constexpr double kTd_s = 1.176e-3;
constexpr double kN = 10;
constexpr double kPidSampleTime_s = 1e-5;

// Limits far away, for the tests of the linear part.
constexpr float kNoLimitLow_V = -1e9f;
constexpr float kNoLimitHigh_V = 1e9f;

// Float arithmetic of values up to Kp (1 + N) ~ 50 V, accumulated over a
// few thousand samples: a few ulps of 50 V each.
constexpr double kFloatTolerance_V = 2e-4;

DiscretePid MakePid(double sample_time_s, float low_V = kNoLimitLow_V,
                    float high_V = kNoLimitHigh_V) {
  DiscretePid pid;
  pid.Init(MakePidCoefficients(kKp, kTi_s, kTd_s, kN, sample_time_s), low_V,
           high_V);
  pid.Reset(0.0f, 0.0f);
  return pid;
}

// The continuous PID's response to a unit step of error at t = 0:
// Kp [1 + t/Ti + N exp(-N t / Td)].
double ContinuousStepResponse(double t_s) {
  return kKp * (1.0 + t_s / kTi_s + kN * std::exp(-kN * t_s / kTd_s));
}

double MaxStepResponseError(double sample_time_s, double horizon_s) {
  DiscretePid pid = MakePid(sample_time_s);
  double worst = 0;
  const int samples = static_cast<int>(horizon_s / sample_time_s);
  for (int k = 0; k < samples; ++k) {
    const double output = pid.Step(1.0f);
    worst = std::max(worst, std::abs(output - ContinuousStepResponse(k * sample_time_s)));
  }
  return worst;
}

TEST(DiscretePid, StepResponseFollowsTheContinuousPidToFirstOrderInTheSampleTime) {
  // Over 2 ms, the time the derivative's exponential takes to die out 17
  // times over. The backward difference is first-order accurate: ten
  // times smaller a sample time gives about ten times smaller an error.
  const double horizon_s = 2e-3;
  const double coarse = MaxStepResponseError(kPidSampleTime_s, horizon_s);
  const double fine = MaxStepResponseError(kPidSampleTime_s / 10, horizon_s);
  // First order: the ratio is 10 up to the next term of the expansion.
  constexpr double kMinConvergenceRatio = 8;
  EXPECT_GT(coarse / fine, kMinConvergenceRatio);
  // The leading error terms: the derivative filter's pole a_d against
  // exp(-N T / Td), about Kp N (N T / Td) / e, and one sample of integral.
  const double bound = kKp * kN * (kN * kPidSampleTime_s / kTd_s) + kKp * kPidSampleTime_s / kTi_s;
  EXPECT_LT(coarse, bound);
}

TEST(DiscretePid, ImpulseResponseIsThatOfTheDocumentedTransferFunction) {
  // C(z) = Kp + b_i z/(z-1) + b_d (z-1)/(z-a_d) expands, in powers of
  // z^-1, to h_0 = Kp + b_i + b_d and h_k = b_i + b_d (a_d^k - a_d^(k-1)).
  const double Kp = kKp;
  const double b_i = kKp * kPidSampleTime_s / kTi_s;
  const double a_d = kTd_s / (kTd_s + kN * kPidSampleTime_s);
  const double b_d = kKp * kN * a_d;
  DiscretePid pid = MakePid(kPidSampleTime_s);
  EXPECT_NEAR(pid.Step(1.0f), Kp + b_i + b_d, kFloatTolerance_V);
  for (int k = 1; k < 500; ++k) {
    const double expected = b_i + b_d * (std::pow(a_d, k) - std::pow(a_d, k - 1));
    ASSERT_NEAR(pid.Step(0.0f), expected, kFloatTolerance_V) << "sample " << k;
  }
}

TEST(DiscretePid, DerivativeFilterIsStableAndDoesNotRingForAnyN) {
  // From a gentle N up to one where N T is a thousand times Td: the pole
  // stays in [0, 1), and the response to an error impulse decays
  // monotonically (Tustin's pole would be near -1 there and ring).
  for (const double N : {1.0, 10.0, 100.0, 1e4, 1e6}) {
    const PidCoefficients c = MakePidCoefficients(kKp, kTi_s, kTd_s, N, kPidSampleTime_s);
    EXPECT_GE(c.a_d, 0.0f) << "N = " << N;
    EXPECT_LT(c.a_d, 1.0f) << "N = " << N;
    DiscretePid pid;
    pid.Init(c, kNoLimitLow_V, kNoLimitHigh_V);
    pid.Reset(0.0f, 0.0f);
    pid.Step(1.0f);
    double previous = std::abs(pid.derivative_V());
    for (int k = 0; k < 200; ++k) {
      pid.Step(0.0f);
      ASSERT_LE(std::abs(pid.derivative_V()), previous) << "N = " << N;
      ASSERT_LE(pid.derivative_V(), 0.0f) << "N = " << N << ": changed sign";
      previous = std::abs(pid.derivative_V());
    }
  }
}

TEST(DiscretePid, WithoutDerivativeTimeItIsAPi) {
  const PidCoefficients c = MakePidCoefficients(kKp, kTi_s, 0.0, kN, kPidSampleTime_s);
  EXPECT_EQ(c.a_d, 0.0f);
  EXPECT_EQ(c.b_d, 0.0f);
  EXPECT_TRUE(PidCoefficientsAreValid(c));
}

TEST(DiscretePid, OutputStaysWithinTheLimits) {
  DiscretePid pid = MakePid(kPidSampleTime_s, 0.0f, 100.0f);
  for (int k = 0; k < 2000; ++k) {
    const float error = (k / 100) % 2 == 0 ? 80.0f : -80.0f;
    const float e_w = pid.Step(error);
    ASSERT_GE(e_w, 0.0f);
    ASSERT_LE(e_w, 100.0f);
  }
}

TEST(DiscretePid, IntegralDoesNotWindUpWhileTheOutputIsAtItsLimit) {
  constexpr float kHigh_V = 100.0f;
  DiscretePid pid = MakePid(kPidSampleTime_s, 0.0f, kHigh_V);
  pid.Reset(50.0f, 0.0f);
  // 10 ms of an error that alone drives the output over the limit.
  const float integral_before = pid.integral_V();
  for (int k = 0; k < 1000; ++k) ASSERT_EQ(pid.Step(40.0f), kHigh_V);
  EXPECT_EQ(pid.integral_V(), integral_before);
  // A PID that had integrated would hold E_W at the limit for about the
  // time it integrated; this one leaves the limit as soon as the error
  // turns (P and D alone take it down).
  EXPECT_LT(pid.Step(-5.0f), kHigh_V);
}

TEST(DiscretePid, IntegralStillUnwindsWhenTheErrorPointsBackInside) {
  constexpr float kHigh_V = 100.0f;
  DiscretePid pid = MakePid(kPidSampleTime_s, 0.0f, kHigh_V);
  // An integral far beyond the limit (as after a change of limits), and a
  // small negative error: the output stays clamped, the integral falls.
  pid.Reset(300.0f, 0.0f);
  const float before = pid.integral_V();
  EXPECT_EQ(pid.Step(-1.0f), kHigh_V);
  EXPECT_LT(pid.integral_V(), before);
}

TEST(DiscretePid, ResetContinuesFromTheGivenOutputWithoutAKick) {
  DiscretePid pid = MakePid(kPidSampleTime_s, 0.0f, 100.0f);
  for (int k = 0; k < 100; ++k) pid.Step(3.0f);
  // Take over at 42 V with an error of 7 A held: the first step moves
  // only by the integral's increment b_i e (no proportional jump, no
  // derivative kick).
  pid.Reset(42.0f, 7.0f);
  const double b_i = kKp * kPidSampleTime_s / kTi_s;
  EXPECT_NEAR(pid.Step(7.0f), 42.0 + b_i * 7.0, kFloatTolerance_V);
}

TEST(DiscretePid, NanInputGivesTheLowLimit) {
  DiscretePid pid = MakePid(kPidSampleTime_s, 0.0f, 100.0f);
  EXPECT_EQ(pid.Step(std::nanf("")), 0.0f);
}

TEST(PidCoefficients, AreComputedAtCompileTimeForTheFirmwareTable) {
  constexpr PidCoefficients c =
      MakePidCoefficients(kKp, kTi_s, kTd_s, kN, kPidSampleTime_s);
  static_assert(PidCoefficientsAreValid(c));
  // The same numbers computed at run time (the host's path) have the same
  // bits: one rounding from the same double expression.
  const PidCoefficients r = MakePidCoefficients(kKp, kTi_s, kTd_s, kN, kPidSampleTime_s);
  EXPECT_EQ(c.Kp, r.Kp);
  EXPECT_EQ(c.b_i, r.b_i);
  EXPECT_EQ(c.a_d, r.a_d);
  EXPECT_EQ(c.b_d, r.b_d);
}

TEST(PidCoefficients, InvalidOnesAreRecognised) {
  PidCoefficients c = MakePidCoefficients(kKp, kTi_s, kTd_s, kN, kPidSampleTime_s);
  c.a_d = 1.0f;  // a pole on the unit circle
  EXPECT_FALSE(PidCoefficientsAreValid(c));
  c = MakePidCoefficients(kKp, kTi_s, kTd_s, kN, kPidSampleTime_s);
  c.b_i = std::nanf("");
  EXPECT_FALSE(PidCoefficientsAreValid(c));
  c = MakePidCoefficients(kKp, 0.0, kTd_s, kN, kPidSampleTime_s);  // Ti = 0
  EXPECT_FALSE(PidCoefficientsAreValid(c));
}

}  // namespace
}  // namespace gmaw::controller
