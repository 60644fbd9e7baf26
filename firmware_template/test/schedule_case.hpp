#pragma once
// The gain schedule's proof case: the closed loop of closed_loop.hpp run
// along a ramp of the operator's set-point across a grid of three points,
// the set-point input read, filtered and the gains interpolated between
// the control steps as the firmware's main loop does (set_point_input.hpp),
// and the gains handed to the control path (ControlPath::SetGains). The
// test image (qemu_main.cc) and the host (host_main.cc) print its records,
// which must agree bit for bit; the image also counts the instructions of
// each control step, those right after a gain change among them.
//
// The grid is the generated table's controller at 4, 7 and 10 m/min with
// its PIDs' gains, ramps and floor scaled by 0.8, 1 and 1.25 (the derivative
// pole a_d kept): a schedule of its own, so that the proof does not hang
// on whether the committed table is scheduled.

#include <cstdint>

#include "closed_loop.hpp"
#include "gmaw/controller/gain_schedule.h"
#include "set_point_input.hpp"

namespace gmaw::fw::test {

constexpr controller::PhaseControllerConfig ScheduleCasePhase(
    const controller::PhaseControllerConfig& phase, float scale) {
  controller::PhaseControllerConfig p = phase;
  p.pid.Kp = phase.pid.Kp * scale;
  p.pid.b_i = phase.pid.b_i * scale;
  p.pid.b_d = phase.pid.b_d * scale;
  p.ramp_A_per_sample = phase.ramp_A_per_sample * scale;
  return p;
}

constexpr controller::ScheduledGains ScheduleCasePoint(float set_point, float scale) {
  const controller::ControllerConfig& c = gain_table::kControllerConfig;
  controller::ScheduledGains g;
  g.set_point = set_point;
  g.short_circuit = ScheduleCasePhase(c.short_circuit, scale);
  g.arc = ScheduleCasePhase(c.arc, scale);
  g.arc_floor_current_A = c.arc_floor_current_A * scale;
  return g;
}

inline constexpr controller::ScheduledGains kScheduleCase[] = {
    ScheduleCasePoint(4.0f, 0.8f), ScheduleCasePoint(7.0f, 1.0f), ScheduleCasePoint(10.0f, 1.25f)};
inline constexpr std::uint32_t kScheduleCaseSize = 3;
static_assert(controller::ScheduleIsValid(kScheduleCase, kScheduleCaseSize));

// The input: 15 m/min over 4095 counts, read every 10 control periods
// (10 kHz), a fast filter (a = 1/4) and a deadband of 0.01 m/min, so that
// the gains change many times in the run.
inline constexpr SetPointInputConfig kScheduleCaseInput = {
    .per_count = 15.0f / 4095.0f,
    .offset_counts = 0.0f,
    .filter = {.a = 0.25f, .deadband = 0.01f},
};
static_assert(SetPointInputConfigIsValid(kScheduleCaseInput));
inline constexpr std::uint32_t kScheduleCaseReadingPeriods = 10;

// The potentiometer's counts at control period k: a ramp from 3 to 11
// m/min (819 to 3003 counts) over the run, below the grid to above it, in
// integer arithmetic (the same on both sides).
inline constexpr std::uint32_t kScheduleCaseFirstCounts = 819;
inline constexpr std::uint32_t kScheduleCaseLastCounts = 3003;
inline constexpr std::uint32_t ScheduleCaseCounts(std::uint32_t k) {
  return kScheduleCaseFirstCounts +
         (kScheduleCaseLastCounts - kScheduleCaseFirstCounts) * k / kSamples;
}

struct ScheduleCaseOutcome {
  std::uint32_t phase_changes = 0;
  std::uint32_t gain_changes = 0;
  float first_set_point = 0.0f;  // in use at the start and at the end
  float last_set_point = 0.0f;
};

// Runs the case. `step(path, i_counts, u_counts, after_change)` performs
// the control step, after_change true for the first step after SetGains;
// `record(r)` sees every sample; `between(work)` runs the main loop's work
// (a function returning 0), so that the image can time it.
template <class StepFunction, class RecordFunction, class BetweenFunction>
ScheduleCaseOutcome RunScheduleCase(StepFunction&& step, RecordFunction&& record,
                                    BetweenFunction&& between) {
  ControlPath path;
  path.Init(gain_table::kControllerConfig, kTestBoard, kHalfPeriodCounts, gain_table::kDutyMax);
  SetPointSchedule schedule;
  schedule.Init(kScheduleCase, kScheduleCaseSize, kScheduleCaseInput, ScheduleCaseCounts(0));
  path.SetGains(schedule.gains());
  ScheduleCaseOutcome outcome;
  outcome.first_set_point = schedule.set_point_in_use();
  bool after_change = false;
  outcome.phase_changes = RunClosedLoopOn(
      path,
      [&](ControlPath& p, std::uint32_t i_counts, std::uint32_t u_counts) {
        const std::uint32_t compare = step(p, i_counts, u_counts, after_change);
        after_change = false;
        return compare;
      },
      record,
      [&](ControlPath& p, std::uint32_t k) {
        // Every reading period, up to the last step (a step follows each).
        if ((k + 1) % kScheduleCaseReadingPeriods != 0 || k + 1 == kSamples) return;
        between([&]() -> std::uint32_t {
          if (schedule.Reading(ScheduleCaseCounts(k + 1))) {
            p.SetGains(schedule.gains());
            after_change = true;
            ++outcome.gain_changes;
          }
          return 0;
        });
      });
  outcome.last_set_point = schedule.set_point_in_use();
  return outcome;
}

}  // namespace gmaw::fw::test
