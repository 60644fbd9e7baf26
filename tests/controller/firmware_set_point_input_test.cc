// The firmware's set-point input as its main loop runs it
// (firmware_template/src/set_point_input.hpp): ADC counts to the
// set-point, the filter and deadband, the schedule's gains interpolated
// on a change, and their hand-over to the control path
// (ControlPath::SetGains).

#include "set_point_input.hpp"

#include <cstdint>
#include <cstring>

#include <gtest/gtest.h>

#include "control_path.hpp"
#include "power_stage.hpp"
#include "golden/gain_table-fixture-paper-5pct.hpp"

namespace gmaw::fw {
namespace {

bool SetPointSameBits(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; }

controller::ScheduledGains SetPointTestPoint(float set_point, float scale) {
  const controller::ControllerConfig& c = gain_table::kControllerConfig;
  controller::ScheduledGains g;
  g.set_point = set_point;
  g.short_circuit = c.short_circuit;
  g.arc = c.arc;
  g.short_circuit.pid.Kp *= scale;
  g.arc.pid.Kp *= scale;
  g.arc_floor_current_A = c.arc_floor_current_A * scale;
  return g;
}

const controller::ScheduledGains kSetPointTestGrid[] = {SetPointTestPoint(4.0f, 0.8f),
                                                        SetPointTestPoint(10.0f, 1.2f)};

// 10 m/min over 1000 counts from an offset of 100, a = 1/2, deadband
// 0.05 m/min (5 counts).
constexpr SetPointInputConfig kSetPointTestInput = {
    .per_count = 0.01f, .offset_counts = 100.0f, .filter = {.a = 0.5f, .deadband = 0.05f}};

TEST(SetPointSchedule, StartsWithTheGainsAtTheFirstReading) {
  SetPointSchedule schedule;
  schedule.Init(kSetPointTestGrid, 2, kSetPointTestInput, 800);  // 7 m/min
  EXPECT_FLOAT_EQ(schedule.set_point_in_use(), 7.0f);
  const controller::ScheduledGains expected = controller::InterpolateGains(kSetPointTestGrid, 2, 7.0f);
  EXPECT_TRUE(SetPointSameBits(schedule.gains().arc.pid.Kp, expected.arc.pid.Kp));
  // Halfway: Kp halfway between 0.8 and 1.2 of the table's.
  EXPECT_FLOAT_EQ(schedule.gains().arc.pid.Kp, gain_table::kControllerConfig.arc.pid.Kp);
}

TEST(SetPointSchedule, RecomputesTheGainsOnlyWhenTheSetPointMovesBeyondTheDeadband) {
  SetPointSchedule schedule;
  schedule.Init(kSetPointTestGrid, 2, kSetPointTestInput, 800);
  const float kp = schedule.gains().short_circuit.pid.Kp;
  // +-6 counts of noise: the filter's output stays within 0.05 m/min.
  for (int k = 0; k < 200; ++k) {
    EXPECT_FALSE(schedule.Reading(k % 2 == 0 ? 806u : 794u)) << k;
  }
  EXPECT_TRUE(SetPointSameBits(schedule.gains().short_circuit.pid.Kp, kp));
  // A turn of the knob to 9 m/min: followed, and the gains go up.
  bool changed = false;
  for (int k = 0; k < 40; ++k) changed = schedule.Reading(1000u) || changed;
  EXPECT_TRUE(changed);
  EXPECT_NEAR(schedule.set_point_in_use(), 9.0, 0.05);
  EXPECT_GT(schedule.gains().short_circuit.pid.Kp, kp);
  const controller::ScheduledGains expected =
      controller::InterpolateGains(kSetPointTestGrid, 2, schedule.set_point_in_use());
  EXPECT_TRUE(SetPointSameBits(schedule.gains().short_circuit.pid.Kp, expected.short_circuit.pid.Kp));
}

TEST(ControlPathSetGains, HandsTheGainsToTheController) {
  ControlPath path;
  path.Init(gain_table::kControllerConfig,
            {.i_w_A_per_count = 0.15f, .i_w_offset_counts = 0.0f, .u_arc_V_per_count = 0.02f,
             .u_arc_offset_counts = 0.0f, .overcurrent_trip_A = 550.0f, .full_duty_e_w_V = 200.0f},
            PwmHalfPeriodCounts(100'000), 0.5f);
  path.SetGains(kSetPointTestGrid[1]);
  EXPECT_TRUE(SetPointSameBits(path.controller().pid(controller::ControlPhase::kArc).coefficients().Kp,
                               kSetPointTestGrid[1].arc.pid.Kp));
  EXPECT_TRUE(SetPointSameBits(path.controller().config().arc_floor_current_A,
                               kSetPointTestGrid[1].arc_floor_current_A));
}

}  // namespace
}  // namespace gmaw::fw
