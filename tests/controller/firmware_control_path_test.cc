// The firmware's control period as plain C++ on the host
// (firmware_template/src/control_path.hpp, the code the ADC interrupt
// runs): ADC counts scaled by the board's parameters into the very
// controller the host verifies, E_W turned into TIM1's compare value, the
// duty cap, and the overcurrent trip.

#include "control_path.hpp"

#include <cstdint>
#include <cstring>

#include <gtest/gtest.h>

#include "power_stage.hpp"
#include "golden/gain_table-fixture-paper-5pct.hpp"

namespace gmaw::fw {
namespace {

constexpr BoardConfig kBoard = {
    .i_w_A_per_count = 0.15f,
    .i_w_offset_counts = 20.0f,
    .u_arc_V_per_count = 0.02f,
    .u_arc_offset_counts = 5.0f,
    .overcurrent_trip_A = 550.0f,
    .full_duty_e_w_V = 200.0f,
};
constexpr std::uint32_t kArr = PwmHalfPeriodCounts(100'000);

bool SameBits(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; }

ControlPath MakePath(float duty_max = 0.5f) {
  ControlPath path;
  path.Init(gain_table::kControllerConfig, kBoard, kArr, duty_max);
  return path;
}

TEST(PwmTiming, GivesOneCentreAlignedPeriodPerControlPeriodOfTheTimer) {
  EXPECT_EQ(kArr * 2 * 100'000u, kTim1ClockFrequency_Hz);
  EXPECT_TRUE(PwmRateIsTimed(100'000));
  EXPECT_FALSE(PwmRateIsTimed(1'000));  // ARR beyond 16 bits
  EXPECT_FALSE(PwmRateIsTimed(0));
}

TEST(PwmTiming, TimesARateThatIsNoWholeNumberOfClocksByTheNearestHalfPeriod) {
  EXPECT_EQ(PwmHalfPeriodCounts(45'000), 1867u);  // 1866.67 clocks: not 1866
  EXPECT_EQ(PwmHalfPeriodCounts(99'999), 840u);
  EXPECT_TRUE(PwmRateIsTimed(45'000));
  // Beyond machine.json's 0.5 %: 168 MHz / (2 x 168) = 500 kHz; 1.3 MHz
  // needs 64.6 clocks, ARR 65, 0.6 % off.
  EXPECT_TRUE(PwmRateIsTimed(500'000));
  EXPECT_FALSE(PwmRateIsTimed(1'300'000));
  // The same ARR as the host's machine description writes into the header.
  EXPECT_EQ(PwmHalfPeriodCounts(gain_table::kPwmRate_Hz), gain_table::kPwmHalfPeriodCounts);
}

TEST(PwmTiming, UpdatesOncePerControlStepOfAnyNumberOfPwmPeriods) {
  // Centre-aligned, TIM1 counts one underflow and one overflow per period;
  // an update (the ADC's trigger) comes after RCR + 1 of them.
  for (std::uint32_t periods = 1; periods <= 16; ++periods) {
    EXPECT_EQ((RepetitionCount(periods) + 1) / 2, periods);
    EXPECT_EQ(RepetitionCount(periods) % 2, 1u) << "an update at the same end of the period";
  }
}

TEST(ControlPath, FeedsTheControllerTheBoardsAmperesAndVolts) {
  ControlPath path = MakePath();
  controller::SwitchedCurrentController reference;
  reference.Init(gain_table::kControllerConfig);
  const std::uint32_t samples[][2] = {{1000, 1500}, {1010, 1495}, {1100, 60}, {1200, 70}};
  for (const auto& [i_counts, u_counts] : samples) {
    path.Step(i_counts, u_counts);
    const float e_w_V = reference.Step((static_cast<float>(i_counts) - 20.0f) * 0.15f,
                                       (static_cast<float>(u_counts) - 5.0f) * 0.02f);
    EXPECT_TRUE(SameBits(path.controller().e_w_V(), e_w_V));
  }
  EXPECT_EQ(path.controller().phase(), reference.phase());
}

TEST(ControlPath, SetsTheCompareValueToTheNearestDutyStepOfE_W) {
  ControlPath path = MakePath();
  for (std::uint32_t i_counts = 700; i_counts < 1000; i_counts += 7) {
    const std::uint32_t compare = path.Step(i_counts, 1500);
    const double duty = path.controller().e_w_V() / 200.0;
    // Half a timer count of rounding, plus the float product's rounding.
    constexpr double kRoundingCounts = 0.5 + 1e-4;
    EXPECT_NEAR(compare, duty * kArr, kRoundingCounts);
  }
}

TEST(ControlPath, NeverCommandsMoreThanItsDutyCap) {
  ControlPath path = MakePath(0.25f);
  // No current at all, 130 A asked for: the arc's PID drives E_W towards
  // its 100 V limit, far above the cap's 50 V.
  std::uint32_t compare = 0;
  for (int k = 0; k < 200; ++k) compare = path.Step(20, 500);
  EXPECT_GT(path.controller().e_w_V(), 0.25f * 200.0f);
  EXPECT_EQ(compare, kArr / 4);
}

TEST(ControlPath, TripsAboveTheOvercurrentLimitAndCommandsZeroDuty) {
  ControlPath path = MakePath();
  path.Reset(controller::ControlPhase::kArc, 147.0f, 27.0f);  // an arc at rest
  EXPECT_GT(path.Step(1000, 1500), 0u);
  EXPECT_FALSE(path.tripped());
  const std::uint32_t above_trip = 20 + static_cast<std::uint32_t>(550.0f / 0.15f) + 1;
  EXPECT_EQ(path.Step(above_trip, 1500), 0u);
  EXPECT_TRUE(path.tripped());
}

TEST(ControlPath, TripsWhenTheControllerTripsOnAnOverlongShortCircuit) {
  ControlPath path = MakePath();
  path.Reset(controller::ControlPhase::kShortCircuit, 200.0f, 20.0f);
  // 200 A at 2 V, held: a wire stuck in the pool. The board's trip
  // (550 A) never fires; the controller's N_sc does.
  const std::uint32_t i_counts = 20 + static_cast<std::uint32_t>(200.0f / 0.15f);
  const std::uint32_t u_counts = 5 + static_cast<std::uint32_t>(2.0f / 0.02f);
  const std::uint32_t limit =
      gain_table::kControllerConfig.detector.max_short_circuit_samples;
  ASSERT_GT(limit, 0u);
  for (std::uint32_t k = 0; k < limit; ++k) {
    path.Step(i_counts, u_counts);
    ASSERT_FALSE(path.tripped()) << "at sample " << k;
  }
  EXPECT_EQ(path.Step(i_counts, u_counts), 0u);
  EXPECT_TRUE(path.tripped());
}

}  // namespace
}  // namespace gmaw::fw
