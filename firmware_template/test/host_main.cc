// The host build of the closed loop (closed_loop.hpp): the same control
// path, gain table and plant recurrence as the test image, compiled for
// x86-64 with -ffp-contract=off; prints the same lines, which the proof
// compares with the emulator's, the gain schedule's case among them
// (schedule_case.hpp).

#include <cstdio>

#include "closed_loop.hpp"
#include "control_step.hpp"
#include "record_format.hpp"
#include "schedule_case.hpp"

int main() {
  using namespace gmaw::fw::test;
  const std::uint32_t phase_changes = RunClosedLoop(ControlStep, [](const StepRecord& record) {
    char line[kRecordLineLength + 1];
    *FormatRecord(line, record) = '\0';
    std::fputs(line, stdout);
  });
  std::printf("phase_changes %u\n", static_cast<unsigned>(phase_changes));
  const GuardOutcome guard = RunGuardScenario(ControlStep);
  std::printf("guard_masked_onset_sample %u\n", static_cast<unsigned>(guard.masked_onset_sample));
  std::printf("guard_reignition_sample %u\n", static_cast<unsigned>(guard.reignition_sample));
  std::printf("guard_stuck_onset_sample %u\n", static_cast<unsigned>(guard.stuck_onset_sample));
  std::printf("guard_trip_sample %u\n", static_cast<unsigned>(guard.trip_sample));
  std::printf("guard_compare_after_trip %u\n", static_cast<unsigned>(guard.compare_after_trip));
  const ScheduleCaseOutcome schedule = RunScheduleCase(
      [](gmaw::fw::ControlPath& path, std::uint32_t i_counts, std::uint32_t u_counts, bool) {
        return ControlStep(path, i_counts, u_counts);
      },
      [](const StepRecord& record) {
        char line[kRecordLineLength + 1];
        *FormatRecord(line, record) = '\0';
        std::printf("S %s", line);
      },
      [](auto&& work) { work(); });
  std::printf("schedule_phase_changes %u\n", static_cast<unsigned>(schedule.phase_changes));
  std::printf("schedule_gain_changes %u\n", static_cast<unsigned>(schedule.gain_changes));
  // The set-points in use at the start and the end, in thousandths.
  std::printf("schedule_first_set_point_milli %u\n",
              static_cast<unsigned>(schedule.first_set_point * 1000.0f + 0.5f));
  std::printf("schedule_last_set_point_milli %u\n",
              static_cast<unsigned>(schedule.last_set_point * 1000.0f + 0.5f));
  return 0;
}
