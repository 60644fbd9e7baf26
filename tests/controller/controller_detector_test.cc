// The controller core's online phase detector on signals shaped like the
// weld's: a falling arc current at arc voltage, a short circuit's low
// joint voltage with a rising current, re-ignition.

#include "gmaw/controller/phase_detector.h"

#include <cmath>
#include <cstdint>

#include <gtest/gtest.h>

namespace gmaw::controller {
namespace {

constexpr double kDetectorSampleTime_s = 1e-5;      // 100 kHz
constexpr double kFilterTime_s = 20e-6;     // tau
constexpr double kShortCircuitGradient_A_per_s = 30000;
constexpr double kArcVoltage_V = 28.0;      // E_ac + R_arc i at about 190 A
constexpr double kShortCircuitVoltage_V = 2.0;

// `short_circuit_voltage_samples` N_S: the voltage rule's (phase_detector.h)
// default, or 0 for the paper's gradient rule alone.
PhaseDetector MakeDetector(std::uint32_t short_circuit_voltage_samples = 3) {
  PhaseDetectorConfig config;
  config.short_circuit_voltage_samples = short_circuit_voltage_samples;
  config.u_arc_threshold_V = 14.4f;
  SetGradientFilter(config, kFilterTime_s, kDetectorSampleTime_s);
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
    *current_A += slope_A_per_s * kDetectorSampleTime_s;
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
  const int expected = static_cast<int>(std::ceil(crossing_s / kDetectorSampleTime_s));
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

TEST(PhaseDetector, AVoltageDipInTheArcWithoutARisingCurrentIsNoShortCircuitByThePapersRule) {
  PhaseDetector detector = MakeDetector(0);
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
  PhaseDetector detector = MakeDetector(0);
  double current = 200;
  detector.Reset(ControlPhase::kArc, static_cast<float>(current));
  EXPECT_EQ(Feed(detector, &current, kShortCircuitGradient_A_per_s / 3,
                 kShortCircuitVoltage_V, 50),
            -1);
}

// The guards (phase_detector.h): re-ignition seen from the voltage alone,
// the trip on an overlong short circuit and on an overcurrent.

// Into a short circuit from the arc: a falling arc current, then the low
// voltage with a rising current up to the sample the detector follows.
void EnterShortCircuit(PhaseDetector& detector, double* current_A) {
  Feed(detector, current_A, -20000, kArcVoltage_V, 20);
  for (int k = 0; k < 20 && detector.phase() == ControlPhase::kArc; ++k) {
    Feed(detector, current_A, 60000, kShortCircuitVoltage_V, 1);
  }
  ASSERT_EQ(detector.phase(), ControlPhase::kShortCircuit);
}

TEST(PhaseDetectorGuards, SeesReIgnitionFromTheVoltageWhenTheCurrentKeepsRising) {
  // A fast short-circuit loop holds the current's rise through the
  // re-ignition: the gradient never turns negative, the voltage is back.
  PhaseDetector detector = MakeDetector();
  double current = 150;
  EnterShortCircuit(detector, &current);
  EXPECT_EQ(Feed(detector, &current, 60000, kArcVoltage_V, 10), 2)
      << "the third consecutive sample above U_th (N_U = 3) ends the short circuit";
  EXPECT_EQ(detector.phase(), ControlPhase::kArc);
}

TEST(PhaseDetectorGuards, SeesAShortCircuitFromTheVoltageWhenTheArcLoopHoldsTheCurrentFlat) {
  // A fast arc loop (or a lagging converter) holds the current at the
  // bridge's onset: the gradient stays below G_sc, the voltage is down.
  PhaseDetector detector = MakeDetector();
  double current = 150;
  detector.Reset(ControlPhase::kArc, static_cast<float>(current));
  ASSERT_EQ(Feed(detector, &current, -20000, kArcVoltage_V, 20), -1);
  EXPECT_EQ(Feed(detector, &current, 0, kShortCircuitVoltage_V, 10), 2)
      << "the third consecutive sample below U_th (N_S = 3) begins the short circuit";
  EXPECT_EQ(detector.phase(), ControlPhase::kShortCircuit);
}

TEST(PhaseDetectorGuards, WithoutTheVoltageRuleAFlatCurrentHidesTheShortCircuit) {
  PhaseDetector detector = MakeDetector(0);
  double current = 150;
  detector.Reset(ControlPhase::kArc, static_cast<float>(current));
  EXPECT_EQ(Feed(detector, &current, 0, kShortCircuitVoltage_V, 100), -1);
  EXPECT_EQ(detector.phase(), ControlPhase::kArc);
}

TEST(PhaseDetectorGuards, AVoltageDipShorterThanNSamplesDoesNotBeginAShortCircuit) {
  PhaseDetector detector = MakeDetector();
  double current = 200;
  detector.Reset(ControlPhase::kArc, static_cast<float>(current));
  for (int dip = 0; dip < 5; ++dip) {
    EXPECT_EQ(Feed(detector, &current, -20000, 10.0, 2), -1);
    EXPECT_EQ(Feed(detector, &current, -20000, kArcVoltage_V, 3), -1);
  }
  EXPECT_EQ(detector.phase(), ControlPhase::kArc);
}

TEST(PhaseDetectorGuards, WithoutTheVoltageRuleARisingCurrentHidesTheReIgnition) {
  PhaseDetectorConfig config;
  config.u_arc_threshold_V = 14.4f;
  SetGradientFilter(config, kFilterTime_s, kDetectorSampleTime_s);
  config.short_circuit_gradient_A_per_s = static_cast<float>(kShortCircuitGradient_A_per_s);
  config.reignition_voltage_samples = 0;
  PhaseDetector detector;
  detector.Init(config);
  double current = 150;
  EnterShortCircuit(detector, &current);
  EXPECT_EQ(Feed(detector, &current, 60000, kArcVoltage_V, 100), -1);
  EXPECT_EQ(detector.phase(), ControlPhase::kShortCircuit);
}

TEST(PhaseDetectorGuards, ASpikeOfArcVoltageShorterThanNSamplesDoesNotEndAShortCircuit) {
  PhaseDetector detector = MakeDetector();
  double current = 150;
  EnterShortCircuit(detector, &current);
  for (int spike = 0; spike < 5; ++spike) {
    EXPECT_EQ(Feed(detector, &current, 60000, kArcVoltage_V, 2), -1);
    EXPECT_EQ(Feed(detector, &current, 60000, kShortCircuitVoltage_V, 3), -1);
  }
  EXPECT_EQ(detector.phase(), ControlPhase::kShortCircuit);
}

TEST(PhaseDetectorGuards, AShortCircuitLongerThanItsLimitTripsAndTheTripIsLatched) {
  PhaseDetector detector = MakeDetector();
  detector.Init([] {
    PhaseDetectorConfig config;
    config.u_arc_threshold_V = 14.4f;
    SetGradientFilter(config, kFilterTime_s, kDetectorSampleTime_s);
    config.short_circuit_gradient_A_per_s = static_cast<float>(kShortCircuitGradient_A_per_s);
    config.max_short_circuit_samples = 50;
    return config;
  }());
  double current = 150;
  EnterShortCircuit(detector, &current);
  // N_sc = 50 samples of short circuit after the detecting one are allowed,
  // the 51st trips.
  Feed(detector, &current, 0, kShortCircuitVoltage_V, 50);
  EXPECT_FALSE(detector.tripped());
  Feed(detector, &current, 0, kShortCircuitVoltage_V, 1);
  EXPECT_TRUE(detector.tripped());
  // Latched: the arc coming back does not clear it, a Reset does.
  Feed(detector, &current, -20000, kArcVoltage_V, 10);
  EXPECT_TRUE(detector.tripped());
  detector.Reset(ControlPhase::kArc, 150.0f);
  EXPECT_FALSE(detector.tripped());
}

TEST(PhaseDetectorGuards, ACurrentAboveTheTripLevelTripsAtThatSample) {
  PhaseDetector detector = MakeDetector();  // I_trip = 800 A (the default)
  EXPECT_FALSE(detector.Step(799.0f, kArcVoltage_V));
  EXPECT_FALSE(detector.tripped());
  detector.Step(801.0f, kArcVoltage_V);
  EXPECT_TRUE(detector.tripped());
}

TEST(PhaseDetectorGuards, ZeroTurnsEachGuardOff) {
  PhaseDetectorConfig config;
  config.u_arc_threshold_V = 14.4f;
  SetGradientFilter(config, kFilterTime_s, kDetectorSampleTime_s);
  config.short_circuit_gradient_A_per_s = static_cast<float>(kShortCircuitGradient_A_per_s);
  config.max_short_circuit_samples = 0;
  config.trip_current_A = 0;
  PhaseDetector detector;
  detector.Init(config);
  double current = 150;
  EnterShortCircuit(detector, &current);
  Feed(detector, &current, 0, kShortCircuitVoltage_V, 5000);
  detector.Step(5000.0f, kShortCircuitVoltage_V);
  EXPECT_FALSE(detector.tripped());
}

}  // namespace
}  // namespace gmaw::controller
