// The test image for QEMU's netduinoplus2 (STM32F405, Cortex-M4F): the
// firmware's control path in closed loop with the plant recurrence
// (closed_loop.hpp), each control step timed with SysTick.
//
// Under -icount shift=0 QEMU advances its virtual clock by exactly 1 ns
// per instruction and SysTick counts that clock at the CPU's 168 MHz, so
// SysTick counts instructions (0.168 ticks each), not cycles: nothing
// here models wait states or pipeline stalls. The image measures the
// ratio itself with a loop of known length and prints raw counts; the
// host test turns them into instructions.
//
// Output on the semihosting console: one line per control period
// (record_format.hpp), then the gain schedule's case (schedule_case.hpp),
// one line per period marked "S ", then "key value" lines; the exit
// status is 0, or 1 if the overcurrent trip fired, 2 on a fault.

#include <cstdint>

#include "closed_loop.hpp"
#include "console.hpp"
#include "control_step.hpp"
#include "record_format.hpp"
#include "schedule_case.hpp"
#include "semihosting.hpp"
#include "stm32f407_registers.hpp"

namespace gmaw::fw::test {
namespace {

constexpr std::uint32_t kCalibrationLoops = 100000;
// subs + bne per loop, plus the mov that loads the count.
constexpr std::uint32_t kCalibrationInstructions = 2 * kCalibrationLoops + 1;

Console console;

void StartSysTick() {
  SysTick().RVR = systick::kMaxReload;
  SysTick().CVR = 0;
  SysTick().CSR = systick::kCsrEnable | systick::kCsrProcessorClock;
}

// Ticks elapsed on the 24-bit down-counter between two reads.
std::uint32_t Elapsed(std::uint32_t start, std::uint32_t end) {
  return (start - end) & systick::kMaxReload;
}

std::uint32_t CalibrationTicks() {
  const std::uint32_t start = SysTick().CVR;
  asm volatile(
      "mov r2, %0\n"
      "1: subs r2, r2, #1\n"
      "bne 1b\n" ::"r"(kCalibrationLoops)
      : "r2", "cc");
  return Elapsed(start, SysTick().CVR);
}

struct Timing {
  std::uint32_t total_ticks = 0;
  std::uint32_t max_ticks = 0;
};

template <class Function>
std::uint32_t Timed(Timing& timing, Function&& function) {
  asm volatile("" ::: "memory");
  const std::uint32_t start = SysTick().CVR;
  const std::uint32_t result = function();
  const std::uint32_t ticks = Elapsed(start, SysTick().CVR);
  asm volatile("" ::: "memory");
  timing.total_ticks += ticks;
  if (ticks > timing.max_ticks) timing.max_ticks = ticks;
  return result;
}

}  // namespace
}  // namespace gmaw::fw::test

extern "C" void gmaw_control_interrupt() { gmaw::fw::test::Exit(2); }
extern "C" void gmaw_fault_handler() { gmaw::fw::test::Exit(2); }

extern "C" void gmaw_main() {
  using namespace gmaw::fw::test;
  StartSysTick();
  // A first read after enabling can still see the counter's reset value.
  (void)CalibrationTicks();
  const std::uint32_t calibration_ticks = CalibrationTicks();

  Timing step_timing;
  const std::uint32_t phase_changes = RunClosedLoop(
      [&](gmaw::fw::ControlPath& path, std::uint32_t i_counts, std::uint32_t u_counts) {
        return Timed(step_timing, [&] { return ControlStep(path, i_counts, u_counts); });
      },
      [](const StepRecord& record) {
        char line[kRecordLineLength];
        console.Write(line, FormatRecord(line, record));
      });

  Timing call_timing;
  gmaw::fw::ControlPath idle;
  for (std::uint32_t k = 0; k < kSamples; ++k) {
    Timed(call_timing, [&] { return EmptyStep(idle, k, k); });
  }

  const GuardOutcome guard = RunGuardScenario(ControlStep);

  Timing schedule_timing, after_change_timing, between_timing;
  std::uint32_t after_change_steps = 0;
  const ScheduleCaseOutcome schedule = RunScheduleCase(
      [&](gmaw::fw::ControlPath& path, std::uint32_t i_counts, std::uint32_t u_counts,
          bool after_change) {
        Timing& timing = after_change ? after_change_timing : schedule_timing;
        after_change_steps += after_change ? 1 : 0;
        return Timed(timing, [&] { return ControlStep(path, i_counts, u_counts); });
      },
      [](const StepRecord& record) {
        char line[2 + kRecordLineLength];
        line[0] = 'S';
        line[1] = ' ';
        console.Write(line, FormatRecord(line + 2, record));
      },
      [&](auto&& work) { Timed(between_timing, work); });

  console.Line("phase_changes", phase_changes);
  console.Line("guard_masked_onset_sample", guard.masked_onset_sample);
  console.Line("guard_reignition_sample", guard.reignition_sample);
  console.Line("guard_stuck_onset_sample", guard.stuck_onset_sample);
  console.Line("guard_trip_sample", guard.trip_sample);
  console.Line("guard_compare_after_trip", guard.compare_after_trip);
  console.Line("steps", kSamples);
  console.Line("step_ticks_total", step_timing.total_ticks);
  console.Line("step_ticks_max", step_timing.max_ticks);
  console.Line("call_ticks_total", call_timing.total_ticks);
  console.Line("calibration_instructions", kCalibrationInstructions);
  console.Line("calibration_ticks", calibration_ticks);
  console.Line("schedule_phase_changes", schedule.phase_changes);
  console.Line("schedule_gain_changes", schedule.gain_changes);
  console.Line("schedule_after_change_steps", after_change_steps);
  console.Line("schedule_step_ticks_max", schedule_timing.max_ticks);
  console.Line("schedule_after_change_ticks_max", after_change_timing.max_ticks);
  console.Line("schedule_after_change_ticks_total", after_change_timing.total_ticks);
  console.Line("schedule_between_ticks_max", between_timing.max_ticks);
  console.Line("schedule_first_set_point_milli",
               static_cast<std::uint32_t>(schedule.first_set_point * 1000.0f + 0.5f));
  console.Line("schedule_last_set_point_milli",
               static_cast<std::uint32_t>(schedule.last_set_point * 1000.0f + 0.5f));
  console.Flush();
  Exit(phase_changes == 0 || schedule.phase_changes == 0 ? 1 : 0);
}
