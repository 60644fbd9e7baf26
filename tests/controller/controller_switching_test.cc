// The switched current controller of the firmware's core: the ramp
// reference restarted at each phase change from the measured current and
// held at the arc floor, the continuity of E_W across a phase change, and
// the table it runs from.

#include "gmaw/controller/switched_current_controller.h"

#include <cmath>

#include <gtest/gtest.h>

#include "gmaw/controller/ramp_reference.h"

namespace gmaw::controller {
namespace {

constexpr double kSwitchingSampleTime_s = 1e-5;
constexpr double kShortCircuitRamp_A_per_s = 60000;
constexpr double kArcRamp_A_per_s = -20000;
constexpr float kFloor_A = 130.0f;

// A float reference near 300 A: a few ulps of 300 A.
constexpr double kCurrentTolerance_A = 1e-4;
// An error computed in float from currents near 200 A (ulp 1.5e-5 A),
// amplified by the PID's high-frequency gain Kp (1 + N) of about 47 V/A.
constexpr double kVoltageTolerance_V = 2e-3;

ControllerConfig PaperTable() {
  ControllerConfig c;
  c.sample_time_s = static_cast<float>(kSwitchingSampleTime_s);
  c.short_circuit.pid = MakePidCoefficients(4.25, 6.296e-3, 1.176e-3, 10, kSwitchingSampleTime_s);
  c.arc.pid = MakePidCoefficients(1.55, 1.107e-3, 1.613e-3, 10, kSwitchingSampleTime_s);
  c.short_circuit.ramp_A_per_sample =
      static_cast<float>(kShortCircuitRamp_A_per_s * kSwitchingSampleTime_s);
  c.arc.ramp_A_per_sample = static_cast<float>(kArcRamp_A_per_s * kSwitchingSampleTime_s);
  c.arc_floor_current_A = kFloor_A;
  c.detector.u_arc_threshold_V = 14.4f;
  SetGradientFilter(c.detector, 20e-6, kSwitchingSampleTime_s);
  c.detector.short_circuit_gradient_A_per_s = 30000.0f;
  c.detector.arc_gradient_A_per_s = 0.0f;
  return c;
}

TEST(RampReference, IsTheStartCurrentPlusAlphaTimesTheTimeSinceRestart) {
  RampReference reference;
  const float increment = static_cast<float>(kShortCircuitRamp_A_per_s * kSwitchingSampleTime_s);
  reference.Restart(137.0f, increment, kNoFloor_A);
  for (int k = 0; k < 400; ++k) {  // a 4 ms short circuit
    const double expected = 137.0 + kShortCircuitRamp_A_per_s * k * kSwitchingSampleTime_s;
    ASSERT_NEAR(reference.Step(), expected, kCurrentTolerance_A) << "sample " << k;
  }
}

TEST(RampReference, ArcReferenceIsHeldAtTheFloorOnceItGetsThere) {
  RampReference reference;
  reference.Restart(275.0f, static_cast<float>(kArcRamp_A_per_s * kSwitchingSampleTime_s), kFloor_A);
  // 275 A falling at 20 A/ms reaches 130 A after 7.25 ms; a 12.6 ms arc
  // (the paper's table 7) spends the rest of it at the floor.
  for (int k = 0; k < 1260; ++k) {
    const double ramp = 275.0 + kArcRamp_A_per_s * k * kSwitchingSampleTime_s;
    ASSERT_NEAR(reference.Step(), std::max<double>(ramp, kFloor_A), kCurrentTolerance_A)
        << "sample " << k;
  }
}

TEST(RampReference, ARestartBelowTheFloorStartsAtTheFloor) {
  RampReference reference;
  reference.Restart(90.0f, -0.2f, kFloor_A);
  EXPECT_EQ(reference.Step(), kFloor_A);
  EXPECT_EQ(reference.Step(), kFloor_A);
}

TEST(SwitchedCurrentController, PaperTableIsValid) {
  EXPECT_TRUE(ControllerConfigIsValid(PaperTable()));
  ControllerConfig swapped = PaperTable();
  swapped.e_w_min_V = 100.0f;
  swapped.e_w_max_V = 0.0f;
  EXPECT_FALSE(ControllerConfigIsValid(swapped));
  ControllerConfig falling_short_circuit = PaperTable();
  falling_short_circuit.short_circuit.ramp_A_per_sample = -0.6f;
  EXPECT_FALSE(ControllerConfigIsValid(falling_short_circuit));
}

TEST(SwitchedCurrentController, ATripHoldsE_WAtItsLowerLimitUntilReset) {
  SwitchedCurrentController controller;
  const ControllerConfig table = PaperTable();
  controller.Init(table);
  controller.Reset(ControlPhase::kArc, 200.0f, 60.0f);
  EXPECT_GT(controller.Step(200.0f, 28.0f), table.e_w_min_V);
  // A current past I_trip: the safe action, duty 0, whatever the error.
  EXPECT_EQ(controller.Step(table.detector.trip_current_A + 1.0f, 28.0f), table.e_w_min_V);
  EXPECT_TRUE(controller.tripped());
  for (int k = 0; k < 10; ++k) {
    EXPECT_EQ(controller.Step(100.0f, 28.0f), table.e_w_min_V);
  }
  controller.Reset(ControlPhase::kArc, 200.0f, 60.0f);
  EXPECT_FALSE(controller.tripped());
  EXPECT_GT(controller.Step(200.0f, 28.0f), table.e_w_min_V);
}

TEST(SwitchedCurrentController, EWIsContinuousAtAPhaseChange) {
  SwitchedCurrentController controller;
  const ControllerConfig table = PaperTable();
  controller.Init(table);
  controller.Reset(ControlPhase::kArc, 200.0f, 60.0f);
  // An arc whose current follows its reference, then a short circuit:
  // voltage collapses, the current rises at 62 A/ms. (E_W is kept clear
  // of its limits, which would hide a jump.)
  double current = 200;
  float e_w = 0;
  for (int k = 0; k < 100; ++k) {
    current += kArcRamp_A_per_s * kSwitchingSampleTime_s;
    e_w = controller.Step(static_cast<float>(current), 28.0f);
  }
  ASSERT_EQ(controller.phase(), ControlPhase::kArc);
  int k = 0;
  float before = e_w;
  for (; k < 10 && controller.phase() == ControlPhase::kArc; ++k) {
    before = e_w;
    current += 62000 * kSwitchingSampleTime_s;
    e_w = controller.Step(static_cast<float>(current), 2.0f);
  }
  ASSERT_EQ(controller.phase(), ControlPhase::kShortCircuit);
  // At the detecting sample: E_W exactly as before, the reference
  // restarted at the measured current.
  EXPECT_EQ(e_w, before);
  EXPECT_EQ(controller.reference_A(), static_cast<float>(current));
  // The next sample moves E_W only by the short-circuit PID's response to
  // the change of error since the restart (where e = 0):
  // Kp de + b_i e + b_d de, with de = e - 0.
  const double at_switch = e_w;
  const double restart_current = current;
  current += 62000 * kSwitchingSampleTime_s;
  const double e_next = restart_current + kShortCircuitRamp_A_per_s * kSwitchingSampleTime_s - current;
  const PidCoefficients& c = table.short_circuit.pid;
  const double expected = at_switch + (c.Kp + c.b_i + c.b_d) * e_next;
  ASSERT_GT(expected, table.e_w_min_V);
  EXPECT_NEAR(controller.Step(static_cast<float>(current), 2.0f), expected,
              kVoltageTolerance_V);
}

TEST(SwitchedCurrentController, ReferenceRestartsAtEachDetectedPhase) {
  SwitchedCurrentController controller;
  controller.Init(PaperTable());
  controller.Reset(ControlPhase::kShortCircuit, 150.0f, 15.0f);
  double current = 150;
  for (int k = 0; k < 200; ++k) {
    current += kShortCircuitRamp_A_per_s * kSwitchingSampleTime_s;
    controller.Step(static_cast<float>(current), 3.0f);
  }
  // Re-ignition: the reference restarts from the current measured at the
  // detecting sample, then falls at 20 A/ms.
  float restart = 0;
  for (int k = 0; k < 5 && controller.phase() == ControlPhase::kShortCircuit; ++k) {
    current -= 120000 * kSwitchingSampleTime_s;
    controller.Step(static_cast<float>(current), 36.0f);
    restart = static_cast<float>(current);
  }
  ASSERT_EQ(controller.phase(), ControlPhase::kArc);
  EXPECT_EQ(controller.reference_A(), restart);
  controller.Step(restart, 36.0f);
  EXPECT_NEAR(controller.reference_A(), restart + kArcRamp_A_per_s * kSwitchingSampleTime_s,
              kCurrentTolerance_A);
  EXPECT_EQ(controller.phase_changes(), 1u);
}

}  // namespace
}  // namespace gmaw::controller
