// The gain schedule of the firmware's controller core (gain_schedule.h):
// the interpolation between the grid points and its clamping at the ends,
// the grid's validity check, the set-point input's filter and deadband,
// and the bumpless change of coefficients in the PID and in the switched
// controller (discrete_pid.h, switched_current_controller.h).

#include "gmaw/controller/gain_schedule.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include <gtest/gtest.h>

#include "gmaw/controller/discrete_pid.h"
#include "gmaw/controller/switched_current_controller.h"

namespace gmaw::controller {
namespace {

constexpr double kScheduleSampleTime_s = 1e-5;

// Three grid points over the wire feed, 4 to 10 m/min: the paper's gains
// scaled by 0.8, 1 and 1.3 in Kp and with other Ti, Td, ramps and floors,
// so that every interpolated number moves.
ScheduledGains ScheduleTestPoint(float set_point, double scale) {
  ScheduledGains p;
  p.set_point = set_point;
  p.short_circuit.pid = MakePidCoefficients(4.25 * scale, 6.296e-3 / scale, 1.176e-3 * scale, 10,
                                            kScheduleSampleTime_s);
  p.arc.pid = MakePidCoefficients(1.55 * scale, 1.107e-3, 1.613e-3 / scale, 10,
                                  kScheduleSampleTime_s);
  p.short_circuit.ramp_A_per_sample = static_cast<float>(0.6 * scale);
  p.arc.ramp_A_per_sample = static_cast<float>(-0.2 * scale);
  p.arc_floor_current_A = static_cast<float>(130.0 * scale);
  return p;
}

struct ScheduleTestGrid {
  ScheduledGains points[3] = {ScheduleTestPoint(4.0f, 0.8), ScheduleTestPoint(7.0f, 1.0),
                              ScheduleTestPoint(10.0f, 1.3)};
  static constexpr std::uint32_t kSize = 3;
};

bool ScheduleSameBits(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; }

bool ScheduleSameGains(const ScheduledGains& a, const ScheduledGains& b) {
  const auto same_phase = [](const PhaseControllerConfig& x, const PhaseControllerConfig& y) {
    return ScheduleSameBits(x.pid.Kp, y.pid.Kp) && ScheduleSameBits(x.pid.b_i, y.pid.b_i) &&
           ScheduleSameBits(x.pid.a_d, y.pid.a_d) && ScheduleSameBits(x.pid.b_d, y.pid.b_d) &&
           ScheduleSameBits(x.ramp_A_per_sample, y.ramp_A_per_sample);
  };
  return same_phase(a.short_circuit, b.short_circuit) && same_phase(a.arc, b.arc) &&
         ScheduleSameBits(a.arc_floor_current_A, b.arc_floor_current_A);
}

// Every number of `g` within [min(a, b), max(a, b)] of the two points
// (an interpolation of one rounding each: w (b - a) and a + that, so at
// most two ulps beyond; none is seen, and two ulps of it are allowed).
bool ScheduleBetween(float q, float a, float b) {
  const float lo = std::fmin(a, b), hi = std::fmax(a, b);
  const float slack = 2.0f * std::numeric_limits<float>::epsilon() * std::fmax(std::fabs(lo), std::fabs(hi));
  return q >= lo - slack && q <= hi + slack;
}

bool ScheduleGainsBetween(const ScheduledGains& g, const ScheduledGains& a,
                          const ScheduledGains& b) {
  const auto phase = [](const PhaseControllerConfig& x, const PhaseControllerConfig& p,
                        const PhaseControllerConfig& q) {
    return ScheduleBetween(x.pid.Kp, p.pid.Kp, q.pid.Kp) &&
           ScheduleBetween(x.pid.b_i, p.pid.b_i, q.pid.b_i) &&
           ScheduleBetween(x.pid.a_d, p.pid.a_d, q.pid.a_d) &&
           ScheduleBetween(x.pid.b_d, p.pid.b_d, q.pid.b_d) &&
           ScheduleBetween(x.ramp_A_per_sample, p.ramp_A_per_sample, q.ramp_A_per_sample);
  };
  return phase(g.short_circuit, a.short_circuit, b.short_circuit) && phase(g.arc, a.arc, b.arc) &&
         ScheduleBetween(g.arc_floor_current_A, a.arc_floor_current_A, b.arc_floor_current_A);
}

TEST(InterpolateGains, ClampsToTheEndPointsOutsideTheGridAndOnANan) {
  const ScheduleTestGrid grid;
  for (const float s : {-5.0f, 0.0f, 3.999f, 4.0f}) {
    EXPECT_TRUE(ScheduleSameGains(InterpolateGains(grid.points, grid.kSize, s), grid.points[0]))
        << s;
  }
  for (const float s : {10.0f, 10.001f, 25.0f, std::numeric_limits<float>::infinity()}) {
    EXPECT_TRUE(ScheduleSameGains(InterpolateGains(grid.points, grid.kSize, s), grid.points[2]))
        << s;
  }
  EXPECT_TRUE(ScheduleSameGains(
      InterpolateGains(grid.points, grid.kSize, std::numeric_limits<float>::quiet_NaN()),
      grid.points[0]));
}

TEST(InterpolateGains, IsExactlyTheGridPointAtEachGridPoint) {
  const ScheduleTestGrid grid;
  for (const ScheduledGains& p : grid.points) {
    EXPECT_TRUE(ScheduleSameGains(InterpolateGains(grid.points, grid.kSize, p.set_point), p))
        << p.set_point;
  }
}

TEST(InterpolateGains, OneGridPointIsUsedEverywhere) {
  const ScheduleTestGrid grid;
  for (const float s : {0.0f, 7.0f, 100.0f}) {
    EXPECT_TRUE(ScheduleSameGains(InterpolateGains(grid.points + 1, 1, s), grid.points[1]));
  }
}

TEST(InterpolateGains, BetweenGridPointsEveryNumberLiesBetweenItsNeighboursAndIsLinear) {
  const ScheduleTestGrid grid;
  // Linear in the set-point: at a quarter of the way, a quarter of the
  // change, to the rounding of w and of the two operations.
  constexpr double kLinearTolerance = 1e-6;  // relative, a few float ulps
  int checked = 0;
  for (std::uint32_t j = 0; j + 1 < grid.kSize; ++j) {
    const ScheduledGains& a = grid.points[j];
    const ScheduledGains& b = grid.points[j + 1];
    for (int step = 1; step < 100; ++step) {
      const float s = a.set_point + (b.set_point - a.set_point) * static_cast<float>(step) / 100.0f;
      if (!(s > a.set_point && s < b.set_point)) continue;
      const ScheduledGains g = InterpolateGains(grid.points, grid.kSize, s);
      EXPECT_EQ(g.set_point, s);
      EXPECT_TRUE(ScheduleGainsBetween(g, a, b)) << "at " << s;
      const double w = (static_cast<double>(s) - a.set_point) / (b.set_point - a.set_point);
      const double kp = a.short_circuit.pid.Kp + w * (b.short_circuit.pid.Kp - a.short_circuit.pid.Kp);
      EXPECT_NEAR(g.short_circuit.pid.Kp, kp, kLinearTolerance * kp) << "at " << s;
      const double floor = a.arc_floor_current_A + w * (b.arc_floor_current_A - a.arc_floor_current_A);
      EXPECT_NEAR(g.arc_floor_current_A, floor, kLinearTolerance * floor) << "at " << s;
      ++checked;
    }
  }
  EXPECT_GT(checked, 150);
}

ControllerConfig ScheduleTestConfig(const ScheduledGains& g) {
  ControllerConfig c;
  c.sample_time_s = static_cast<float>(kScheduleSampleTime_s);
  c.short_circuit = g.short_circuit;
  c.arc = g.arc;
  c.arc_floor_current_A = g.arc_floor_current_A;
  c.detector.u_arc_threshold_V = 14.4f;
  SetGradientFilter(c.detector, 20e-6, kScheduleSampleTime_s);
  c.detector.short_circuit_gradient_A_per_s = 30000.0f;
  return c;
}

TEST(InterpolateGains, HoldsTheRangesTheControllerAsksBetweenGridPoints) {
  const ScheduleTestGrid grid;
  for (int step = 0; step <= 600; ++step) {
    const float s = 4.0f + 0.01f * static_cast<float>(step);
    const ScheduledGains g = InterpolateGains(grid.points, grid.kSize, s);
    ASSERT_TRUE(ScheduleIsValid(&g, 1)) << "at " << s;
    ASSERT_TRUE(ControllerConfigIsValid(ScheduleTestConfig(g))) << "at " << s;
  }
}

TEST(ScheduleIsValid, AcceptsAnAscendingGridOfValidPoints) {
  const ScheduleTestGrid grid;
  EXPECT_TRUE(ScheduleIsValid(grid.points, grid.kSize));
  EXPECT_TRUE(ScheduleIsValid(grid.points, 1));
}

TEST(ScheduleIsValid, RefusesAnEmptyOrOversizedGridAndSetPointsOutOfOrder) {
  ScheduleTestGrid grid;
  EXPECT_FALSE(ScheduleIsValid(grid.points, 0));
  EXPECT_FALSE(ScheduleIsValid(grid.points, kMaxSchedulePoints + 1));
  grid.points[1].set_point = grid.points[0].set_point;  // not strictly ascending
  EXPECT_FALSE(ScheduleIsValid(grid.points, grid.kSize));
  grid.points[1].set_point = 2.0f;  // descending
  EXPECT_FALSE(ScheduleIsValid(grid.points, grid.kSize));
  grid.points[1].set_point = std::numeric_limits<float>::quiet_NaN();
  EXPECT_FALSE(ScheduleIsValid(grid.points, grid.kSize));
}

TEST(ScheduleIsValid, RefusesAPointTheControllerCouldNotRun) {
  const auto refused = [](void (*spoil)(ScheduledGains&)) {
    ScheduleTestGrid grid;
    spoil(grid.points[2]);
    return !ScheduleIsValid(grid.points, grid.kSize);
  };
  EXPECT_TRUE(refused([](ScheduledGains& p) { p.short_circuit.pid.Kp = 0.0f; }));
  EXPECT_TRUE(refused([](ScheduledGains& p) { p.arc.pid.a_d = 1.0f; }));
  EXPECT_TRUE(refused([](ScheduledGains& p) { p.short_circuit.ramp_A_per_sample = 0.0f; }));
  EXPECT_TRUE(refused([](ScheduledGains& p) { p.arc.ramp_A_per_sample = 0.1f; }));
  EXPECT_TRUE(refused([](ScheduledGains& p) {
    p.arc_floor_current_A = std::numeric_limits<float>::infinity();
  }));
}

TEST(SetPointFilter, StepResponseIsTheBackwardDifferenceOfAFirstOrderLag) {
  // T_s = 1 ms, tau = 20 ms: a = 1/21. After k readings of a step from 0
  // to 1 the output is 1 - (1 - a)^k.
  constexpr double kFilterTs_s = 1e-3, kFilterTau_s = 0.02;
  const float a = static_cast<float>(kFilterTs_s / (kFilterTau_s + kFilterTs_s));
  SetPointFilter filter;
  filter.Init({.a = a, .deadband = 0.0f}, 0.0f);
  // Float recursion over 100 steps: a few ulps of 1 accumulated.
  constexpr double kFilterTolerance = 1e-5;
  for (int k = 1; k <= 100; ++k) {
    filter.Step(1.0f);
    EXPECT_NEAR(filter.filtered(), 1.0 - std::pow(1.0 - a, k), kFilterTolerance) << k;
  }
  // After tau, 1 - (20/21)^20 = 0.623 (a continuous lag: 1 - 1/e = 0.632).
  SetPointFilter tau;
  tau.Init({.a = a, .deadband = 0.0f}, 0.0f);
  for (int k = 0; k < 20; ++k) tau.Step(1.0f);
  EXPECT_NEAR(tau.filtered(), 1.0 - std::pow(20.0 / 21.0, 20), kFilterTolerance);
}

TEST(SetPointFilter, NoiseInsideTheDeadbandNeverChangesTheSetPointInUse) {
  SetPointFilter filter;
  filter.Init({.a = 1.0f / 21.0f, .deadband = 0.02f}, 7.0f);
  // +/- 0.05 m/min of alternating noise (2.5 deadbands, 14 counts at
  // 15 m/min over 12 bits): the filter brings it well inside the deadband.
  std::uint32_t changes = 0;
  for (int k = 0; k < 5000; ++k) changes += filter.Step(k % 2 == 0 ? 7.05f : 6.95f) ? 1 : 0;
  EXPECT_EQ(changes, 0u);
  EXPECT_EQ(filter.in_use(), 7.0f);
  EXPECT_NEAR(filter.filtered(), 7.0, 0.02);
}

TEST(SetPointFilter, FollowsAMoveBeyondTheDeadbandAndIgnoresANan) {
  SetPointFilter filter;
  filter.Init({.a = 0.5f, .deadband = 0.1f}, 4.0f);
  EXPECT_FALSE(filter.Step(std::numeric_limits<float>::quiet_NaN()));
  EXPECT_EQ(filter.filtered(), 4.0f);
  EXPECT_FALSE(filter.Step(4.1f));  // filtered 4.05: inside
  EXPECT_EQ(filter.in_use(), 4.0f);
  EXPECT_TRUE(filter.Step(4.5f));   // filtered 4.275: beyond
  EXPECT_EQ(filter.in_use(), filter.filtered());
  EXPECT_FALSE(filter.Step(filter.in_use()));
  EXPECT_TRUE(SetPointFilterConfigIsValid({.a = 1.0f, .deadband = 0.0f}));
  EXPECT_FALSE(SetPointFilterConfigIsValid({.a = 0.0f, .deadband = 0.0f}));
  EXPECT_FALSE(SetPointFilterConfigIsValid({.a = 0.5f, .deadband = -1.0f}));
}

// A PID with a history: some steps of a varying error, inside its limits.
DiscretePid ScheduleRunPid(const PidCoefficients& c, float error_A) {
  DiscretePid pid;
  pid.Init(c, -1e9f, 1e9f);
  pid.Reset(20.0f, 0.0f);
  for (int k = 0; k < 30; ++k) pid.Step(error_A * static_cast<float>(k % 7) / 6.0f);
  pid.Step(error_A);
  return pid;
}

TEST(DiscretePidSetCoefficients, TheNextOutputAtTheSameErrorMovesOnlyByTheIntegralGainsChange) {
  const ScheduleTestGrid grid;
  for (const float error_A : {3.0f, -2.0f, 0.5f}) {
    for (const auto& [from, to] : {std::pair{0, 2}, std::pair{2, 0}, std::pair{1, 2}}) {
      const PidCoefficients& old_c = grid.points[from].short_circuit.pid;
      const PidCoefficients& new_c = grid.points[to].short_circuit.pid;
      DiscretePid kept = ScheduleRunPid(old_c, error_A);
      DiscretePid changed = kept;
      changed.SetCoefficients(new_c);
      EXPECT_TRUE(ScheduleSameBits(changed.coefficients().Kp, new_c.Kp));
      const float v_old = kept.Step(error_A);
      const float v_new = changed.Step(error_A);
      const double expected = static_cast<double>(new_c.b_i - old_c.b_i) * error_A;
      // Sums of terms up to Kp e + I ~ 40 V, each rounded once: a few
      // ulps of 40 V.
      constexpr double kBumplessTolerance_V = 2e-5;
      EXPECT_NEAR(v_new - v_old, expected, kBumplessTolerance_V)
          << "error " << error_A << " A, point " << from << " to " << to;
    }
  }
}

TEST(DiscretePidSetCoefficients, WithoutTheTransferTheOutputWouldJump) {
  // The same change by Init (state lost) moves the output by volts: the
  // transfer above is what keeps it smooth.
  const ScheduleTestGrid grid;
  DiscretePid kept = ScheduleRunPid(grid.points[0].short_circuit.pid, 3.0f);
  DiscretePid naive = kept;
  naive.Init(grid.points[2].short_circuit.pid, -1e9f, 1e9f);
  naive.Reset(kept.integral_V(), 3.0f);
  EXPECT_GT(std::fabs(naive.Step(3.0f) - kept.Step(3.0f)), 0.5f);
}

TEST(SwitchedCurrentControllerSetGains, TheRampAndFloorTakeEffectAtTheNextPhaseChange) {
  const ScheduleTestGrid grid;
  SwitchedCurrentController controller;
  controller.Init(ScheduleTestConfig(grid.points[0]));
  controller.Reset(ControlPhase::kArc, 200.0f, 30.0f);
  for (int k = 0; k < 10; ++k) controller.Step(200.0f, 25.0f);
  const float before = controller.reference_A();
  controller.SetGains(grid.points[2]);
  // The running arc's ramp goes on with the old increment ...
  controller.Step(200.0f, 25.0f);
  EXPECT_EQ(controller.phase(), ControlPhase::kArc);
  EXPECT_NEAR(controller.reference_A() - before, grid.points[0].arc.ramp_A_per_sample, 1e-4);
  EXPECT_TRUE(ScheduleSameBits(controller.pid(ControlPhase::kArc).coefficients().Kp,
                               grid.points[2].arc.pid.Kp));
  EXPECT_TRUE(ScheduleSameBits(controller.pid(ControlPhase::kShortCircuit).coefficients().b_i,
                               grid.points[2].short_circuit.pid.b_i));
  // ... and the short circuit that follows rises at the new one.
  float i_A = 200.0f;
  std::uint32_t k = 0;
  while (controller.phase() == ControlPhase::kArc && k++ < 100) {
    i_A += 0.6f;
    controller.Step(i_A, 3.0f);
  }
  ASSERT_EQ(controller.phase(), ControlPhase::kShortCircuit);
  const float at_change = controller.reference_A();
  controller.Step(i_A, 3.0f);
  EXPECT_NEAR(controller.reference_A() - at_change, grid.points[2].short_circuit.ramp_A_per_sample,
              1e-4);
  EXPECT_TRUE(ScheduleSameBits(controller.config().arc_floor_current_A,
                               grid.points[2].arc_floor_current_A));
  // Back in the arc: its reference falls at the new increment to the new floor.
  while (controller.phase() == ControlPhase::kShortCircuit && k++ < 200) {
    controller.Step(i_A, 25.0f);
  }
  ASSERT_EQ(controller.phase(), ControlPhase::kArc);
  for (int n = 0; n < 2000; ++n) controller.Step(i_A, 25.0f);
  EXPECT_EQ(controller.reference_A(), grid.points[2].arc_floor_current_A);
}

TEST(SwitchedCurrentControllerSetGains, E_WMovesOnlyByTheIntegralGainsChangeAtTheSameError) {
  const ScheduleTestGrid grid;
  SwitchedCurrentController kept;
  kept.Init(ScheduleTestConfig(grid.points[0]));
  kept.Reset(ControlPhase::kArc, 200.0f, 30.0f);
  float i_A = 200.0f;
  for (int k = 0; k < 50; ++k) {
    i_A = 200.0f - 0.3f * static_cast<float>(k);
    kept.Step(i_A, 25.0f);
  }
  ASSERT_EQ(kept.phase(), ControlPhase::kArc);
  const float error_A = kept.reference_A() - i_A;
  SwitchedCurrentController changed = kept;
  changed.SetGains(grid.points[2]);
  // The next sample's current keeps the error where it was (the running
  // arc's ramp is the old one).
  const float next_i_A = kept.reference_A() + grid.points[0].arc.ramp_A_per_sample - error_A;
  const float old_e_w = kept.Step(next_i_A, 25.0f);
  const float new_e_w = changed.Step(next_i_A, 25.0f);
  ASSERT_EQ(changed.reference_A(), kept.reference_A());
  const double expected =
      static_cast<double>(grid.points[2].arc.pid.b_i - grid.points[0].arc.pid.b_i) * error_A;
  // The error is the same to the rounding of currents near 190 A (ulp
  // 1.5e-5 A), amplified by Kp + b_d of about 20 V/A, plus a few ulps
  // of E_W.
  constexpr double kSameErrorTolerance_V = 2e-3;
  EXPECT_NEAR(new_e_w - old_e_w, expected, kSameErrorTolerance_V);
  EXPECT_GT(std::fabs(expected), 10 * kSameErrorTolerance_V);  // the change is seen
}

}  // namespace
}  // namespace gmaw::controller
