// The controller core's online phase detector on signals shaped like the
// weld's: a falling arc current at arc voltage, a short circuit's low
// joint voltage with a rising current, re-ignition.

#include "gmaw/controller/phase_detector.h"

#include <cmath>

#include <gtest/gtest.h>

namespace gmaw::controller {
namespace {

constexpr double kSampleTime_s = 1e-5;      // 100 kHz
constexpr double kFilterTime_s = 20e-6;     // tau
constexpr double kShortCircuitGradient_A_per_s = 30000;
constexpr double kArcVoltage_V = 28.0;      // E_ac + R_arc i at about 190 A
constexpr double kShortCircuitVoltage_V = 2.0;

PhaseDetector MakeDetector() {
  PhaseDetectorConfig config;
  config.u_arc_threshold_V = 14.4f;
  SetGradientFilter(config, kFilterTime_s, kSampleTime_s);
  config.short_circuit_gradient_A_per_s =
      static_cast<float>(kShortCircuitGradient_A_per_s);
  config.arc_gradient_A_per_s = 0.0f;
  PhaseDetector detector;
  detector.Init(config);
  return detector;
}

// Feeds `samples` samples of a current with slope `slope_A_per_s` from
// `*current_A` at joint voltage `u_V`; returns the index of the first
// sample at which the phase changed, or -1.
int Feed(PhaseDetector& detector, double* current_A, double slope_A_per_s,
         double u_V, int samples) {
  int changed_at = -1;
  for (int k = 0; k < samples; ++k) {
    *current_A += slope_A_per_s * kSampleTime_s;
    if (detector.Step(static_cast<float>(*current_A), static_cast<float>(u_V)) &&
        changed_at < 0) {
      changed_at = k;
    }
  }
  return changed_at;
}

TEST(PhaseDetector, GradientOfARampSettlesAtTheRampsSlope) {
  PhaseDetector detector = MakeDetector();
  double current = 200;
  detector.Reset(ControlPhase::kArc, static_cast<float>(current));
  Feed(detector, &current, -20000, kArcVoltage_V, 50);  // 25 tau
  // Float differences of currents near 200 A: a few ulps of 200 A over
  // one sample of 10 us, i.e. about 2e-5 A / 1e-5 s.
  constexpr double kGradientTolerance_A_per_s = 10;
  EXPECT_NEAR(detector.gradient_A_per_s(), -20000, kGradientTolerance_A_per_s);
}

TEST(PhaseDetector, DetectsAShortCircuitOnsetWithinTheFilterDelay) {
  PhaseDetector detector = MakeDetector();
  double current = 200;
  detector.Reset(ControlPhase::kArc, static_cast<float>(current));
  ASSERT_EQ(Feed(detector, &current, -20000, kArcVoltage_V, 100), -1);
  // The short circuit: the voltage collapses and the current, under the
  // arc's E_W, rises at about 100 A/ms. The filtered gradient goes from
  // -20 to +100 A/ms as 1 - exp(-t/tau); it passes G_sc after
  // tau ln(120/70), 0.54 tau, so within the first two samples.
  const double crossing_s = kFilterTime_s * std::log(120.0 / 70.0);
  const int expected = static_cast<int>(std::ceil(crossing_s / kSampleTime_s));
  const int detected = Feed(detector, &current, 100000, kShortCircuitVoltage_V, 50);
  EXPECT_GE(detected, 0);
  EXPECT_LE(detected, expected);
  EXPECT_EQ(detector.phase(), ControlPhase::kShortCircuit);
}

TEST(PhaseDetector, DetectsReIgnitionWhenTheGradientTurnsNegative) {
  PhaseDetector detector = MakeDetector();
  double current = 150;
  detector.Reset(ControlPhase::kShortCircuit, static_cast<float>(current));
  ASSERT_EQ(Feed(detector, &current, 60000, kShortCircuitVoltage_V, 200), -1);
  // At re-ignition u_arc jumps to E_ac + R_arc i and the short circuit's
  // E_W no longer holds the current: it falls at about 120 A/ms. The
  // gradient crosses zero after tau ln(180/120), 0.41 tau: the first or
  // second sample.
  const int detected = Feed(detector, &current, -120000, 35.0, 20);
  EXPECT_GE(detected, 0);
  EXPECT_LE(detected, 1);
  EXPECT_EQ(detector.phase(), ControlPhase::kArc);
}

TEST(PhaseDetector, AVoltageDipInTheArcWithoutARisingCurrentIsNoShortCircuit) {
  PhaseDetector detector = MakeDetector();
  double current = 200;
  detector.Reset(ControlPhase::kArc, static_cast<float>(current));
  EXPECT_EQ(Feed(detector, &current, -20000, 10.0, 30), -1);
  EXPECT_EQ(detector.phase(), ControlPhase::kArc);
}

TEST(PhaseDetector, ARisingCurrentAtArcVoltageIsNoShortCircuit) {
  PhaseDetector detector = MakeDetector();
  double current = 130;
  detector.Reset(ControlPhase::kArc, static_cast<float>(current));
  EXPECT_EQ(Feed(detector, &current, 200000, kArcVoltage_V, 30), -1);
}

TEST(PhaseDetector, AFallingCurrentInsideAShortCircuitDoesNotEndIt) {
  // A dip of the current while the bridge still holds the voltage low
  // (noise, or the controller correcting an overshoot): still a short
  // circuit, because the voltage has not come back above the threshold.
  PhaseDetector detector = MakeDetector();
  double current = 250;
  detector.Reset(ControlPhase::kShortCircuit, static_cast<float>(current));
  EXPECT_EQ(Feed(detector, &current, -100000, kShortCircuitVoltage_V, 30), -1);
  EXPECT_EQ(detector.phase(), ControlPhase::kShortCircuit);
}

TEST(PhaseDetector, SlightlyPositiveGradientBelowThresholdIsNotSignificant) {
  // A current rising at a third of G_sc under a low voltage is not yet a
  // short circuit: the paper asks for a significantly positive gradient.
  PhaseDetector detector = MakeDetector();
  double current = 200;
  detector.Reset(ControlPhase::kArc, static_cast<float>(current));
  EXPECT_EQ(Feed(detector, &current, kShortCircuitGradient_A_per_s / 3,
                 kShortCircuitVoltage_V, 50),
            -1);
}

}  // namespace
}  // namespace gmaw::controller
