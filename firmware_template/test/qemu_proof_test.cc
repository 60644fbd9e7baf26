// The proof that the firmware computes what the host verified: the test
// image (qemu_main.cc) runs the control path with the generated gain
// table in closed loop on QEMU's emulated Cortex-M4F (netduinoplus2, an
// STM32F405), the host program (host_main.cc) runs the same code on
// x86-64, and their E_W sequences must agree to the bit. The image's
// SysTick counts give the cost of a control step in instructions (under
// -icount shift=0, not cycles); the size report gives gmaw_fw.elf's flash
// and RAM.
//
// Paths come from cmake/GmawFirmware.cmake; this test carries the ctest
// label "firmware".

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include "closed_loop.hpp"
#include "gmaw/codegen/gain_table.h"
#include "gmaw/sim/excitation.h"
#include "prbs_case.hpp"
#include "record_format.hpp"
#include "schedule_case.hpp"

namespace gmaw::fw::test {
namespace {

// The firmware's budget: a control step well inside the 1680 cycles of a
// 100 kHz period at 168 MHz, and a small part of the F407's memories.
constexpr double kMaxInstructionsPerStep = 200;
constexpr long kMaxFlashBytes = 32 * 1024;
constexpr long kMaxRamBytes = 8 * 1024;
// One SysTick read can fall anywhere within a tick: a single step's count
// is uncertain by one tick either way (about 6 instructions at 168 MHz).
constexpr double kTickUncertainty = 1;
// QEMU takes under a second for the image; this only stops a hung one.
constexpr int kEmulatorTimeout_s = 120;

struct ProgramOutput {
  int exit_status = -1;
  std::vector<std::string> records;      // the per-period lines
  std::vector<std::string> schedule_records;  // the schedule case's ("S " lines)
  std::map<std::string, double> values;  // the "key value" lines
};

std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// "ssss eeeeeeee cccc": record_format.hpp's line without its newline.
bool IsRecord(const std::string& line) {
  if (line.size() + 1 != static_cast<std::size_t>(kRecordLineLength)) return false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const bool separator = i == 4 || i == 13;
    const char c = line[i];
    if (separator ? c != ' ' : !((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'))) return false;
  }
  return true;
}

ProgramOutput Parse(const std::string& text, int exit_status) {
  ProgramOutput output;
  output.exit_status = exit_status;
  std::istringstream lines(text);
  std::string line;
  while (std::getline(lines, line)) {
    if (IsRecord(line)) {
      output.records.push_back(line);
      continue;
    }
    if (line.size() > 2 && line.compare(0, 2, "S ") == 0 && IsRecord(line.substr(2))) {
      output.schedule_records.push_back(line.substr(2));
      continue;
    }
    std::istringstream fields(line);
    std::string key;
    double value;
    if (fields >> key >> value) output.values[key] = value;
  }
  return output;
}

// Runs `command` with its stdout and stderr into one file.
ProgramOutput RunProgram(const std::string& command, const std::string& name) {
  // ctest runs the cases as parallel processes: one log each.
  const std::string log =
      ::testing::TempDir() + "gmaw_fw_" + name + "_" + std::to_string(::getpid()) + ".log";
  const int status = std::system((command + " </dev/null >" + log + " 2>&1").c_str());
  const int exit_status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return Parse(ReadText(log), exit_status);
}

class FirmwareOnEmulatedCortexM4F : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    target_ = new ProgramOutput(RunProgram("timeout " + std::to_string(kEmulatorTimeout_s) + " " GMAW_QEMU
                                    " -M netduinoplus2 -nographic"
                                    " -semihosting-config enable=on,target=native"
                                    " -icount shift=0 -kernel " GMAW_FW_QEMU_IMAGE,
                                    "qemu"));
    host_ = new ProgramOutput(RunProgram(GMAW_FW_HOST_PROGRAM, "host"));
  }
  static void TearDownTestSuite() {
    delete target_;
    delete host_;
  }
  static double Value(const ProgramOutput& output, const std::string& key) {
    const auto found = output.values.find(key);
    EXPECT_NE(found, output.values.end()) << "no '" << key << "' line";
    return found == output.values.end() ? 0 : found->second;
  }

  static ProgramOutput* target_;
  static ProgramOutput* host_;
};

ProgramOutput* FirmwareOnEmulatedCortexM4F::target_ = nullptr;
ProgramOutput* FirmwareOnEmulatedCortexM4F::host_ = nullptr;

TEST_F(FirmwareOnEmulatedCortexM4F, RunsTheWholeClosedLoopAndExitsCleanly) {
  EXPECT_EQ(target_->exit_status, 0);
  EXPECT_EQ(host_->exit_status, 0);
  EXPECT_EQ(target_->records.size(), kSamples);
}

TEST_F(FirmwareOnEmulatedCortexM4F, ComputesTheSameE_WSequenceAsTheHostBitForBit) {
  ASSERT_EQ(target_->records.size(), host_->records.size());
  for (std::size_t k = 0; k < target_->records.size(); ++k) {
    ASSERT_EQ(target_->records[k], host_->records[k])
        << "first difference at control period " << k << " (sample, E_W bits, CCR1)";
  }
}

TEST_F(FirmwareOnEmulatedCortexM4F, FollowsThePlantThroughEveryPhaseChange) {
  EXPECT_EQ(Value(*target_, "phase_changes"), kPlantPhaseChanges);
  EXPECT_EQ(Value(*host_, "phase_changes"), kPlantPhaseChanges);
}

TEST_F(FirmwareOnEmulatedCortexM4F, SeesAMaskedOnsetAndReIgnitionFromTheVoltageAndTripsOnAStuckShortCircuit) {
  const controller::PhaseDetectorConfig& detector = gain_table::kControllerConfig.detector;
  ASSERT_GT(detector.short_circuit_voltage_samples, 0u);
  ASSERT_GT(detector.reignition_voltage_samples, 0u);
  ASSERT_GT(detector.max_short_circuit_samples, 0u);
  for (const ProgramOutput* output : {target_, host_}) {
    // The N_S-th sample under the threshold, the current still flat.
    EXPECT_EQ(Value(*output, "guard_masked_onset_sample"),
              kGuardArcEnd + detector.short_circuit_voltage_samples - 1);
    // The N_U-th sample at arc voltage, the current still rising.
    EXPECT_EQ(Value(*output, "guard_reignition_sample"),
              kGuardMaskedReignition + detector.reignition_voltage_samples - 1);
    const double onset = Value(*output, "guard_stuck_onset_sample");
    EXPECT_GE(onset, kGuardStuckOnset);
    // N_sc samples after the detected onset are allowed; the next trips.
    EXPECT_EQ(Value(*output, "guard_trip_sample"),
              onset + detector.max_short_circuit_samples + 1);
    EXPECT_EQ(Value(*output, "guard_compare_after_trip"), 0);
  }
}

TEST_F(FirmwareOnEmulatedCortexM4F, TakesAtMost200InstructionsPerControlStep) {
  const double ticks_per_instruction =
      Value(*target_, "calibration_ticks") / Value(*target_, "calibration_instructions");
  const double steps = Value(*target_, "steps");
  ASSERT_GT(ticks_per_instruction, 0);
  ASSERT_GT(steps, 0);
  const double mean = Value(*target_, "step_ticks_total") / steps / ticks_per_instruction;
  const double call = Value(*target_, "call_ticks_total") / steps / ticks_per_instruction;
  const double worst =
      (Value(*target_, "step_ticks_max") + kTickUncertainty) / ticks_per_instruction;
  std::printf(
      "control step on the emulated Cortex-M4F (instructions, -icount shift=0, not cycles):\n"
      "  mean %.1f per step including the call (%.1f of it the call itself), worst at most %.0f\n",
      mean, call, worst);
  RecordProperty("instructions_per_step_mean", std::to_string(mean));
  RecordProperty("instructions_per_step_worst_bound", std::to_string(worst));
  EXPECT_LE(worst, kMaxInstructionsPerStep);
  EXPECT_LE(mean, worst);
}

// The gain schedule's case (schedule_case.hpp): the same closed loop along
// a ramp of the set-point across a three-point grid, the set-point input
// filtered and the gains interpolated and handed over between the steps
// as the firmware's main loop does.
TEST_F(FirmwareOnEmulatedCortexM4F, RunsTheScheduleAlongASetPointRampBitForBitAsTheHost) {
  ASSERT_EQ(target_->schedule_records.size(), kSamples);
  ASSERT_EQ(host_->schedule_records.size(), kSamples);
  for (std::size_t k = 0; k < kSamples; ++k) {
    ASSERT_EQ(target_->schedule_records[k], host_->schedule_records[k])
        << "first difference at control period " << k << " of the schedule's case";
  }
  EXPECT_EQ(Value(*target_, "schedule_phase_changes"), kPlantPhaseChanges);
  EXPECT_EQ(Value(*host_, "schedule_phase_changes"), kPlantPhaseChanges);
  // The ramp crosses the whole grid (4 to 10 m/min), from below to above.
  for (const ProgramOutput* output : {target_, host_}) {
    EXPECT_LT(Value(*output, "schedule_first_set_point_milli"), 4000);
    EXPECT_GT(Value(*output, "schedule_last_set_point_milli"), 10000);
  }
  // The gains changed often, and the same number of times on both.
  const double changes = Value(*target_, "schedule_gain_changes");
  EXPECT_GT(changes, 100);
  EXPECT_EQ(changes, Value(*host_, "schedule_gain_changes"));
  EXPECT_EQ(Value(*target_, "schedule_after_change_steps"), changes);
  // And they mattered: E_W is not that of the unscheduled loop.
  std::size_t differing = 0;
  for (std::size_t k = 0; k < kSamples; ++k) {
    differing += target_->schedule_records[k] != target_->records[k] ? 1 : 0;
  }
  EXPECT_GT(differing, kSamples / 2);
}

TEST_F(FirmwareOnEmulatedCortexM4F, TakesAtMost200InstructionsPerStepAlongTheScheduleAndRightAfterAGainChange) {
  const double ticks_per_instruction =
      Value(*target_, "calibration_ticks") / Value(*target_, "calibration_instructions");
  ASSERT_GT(ticks_per_instruction, 0);
  const double worst =
      (Value(*target_, "schedule_step_ticks_max") + kTickUncertainty) / ticks_per_instruction;
  const double worst_after_change =
      (Value(*target_, "schedule_after_change_ticks_max") + kTickUncertainty) /
      ticks_per_instruction;
  const double changes = Value(*target_, "schedule_after_change_steps");
  ASSERT_GT(changes, 0);
  const double mean_after_change =
      Value(*target_, "schedule_after_change_ticks_total") / changes / ticks_per_instruction;
  // The main loop's work between two steps (a reading, the filter, and on
  // a change the interpolation and SetGains): not in the control step,
  // reported for the budget of the main loop.
  const double between =
      (Value(*target_, "schedule_between_ticks_max") + kTickUncertainty) / ticks_per_instruction;
  std::printf(
      "control step along the schedule (instructions): worst at most %.0f; right after a gain "
      "change mean %.1f, worst at most %.0f; the main loop's reading, interpolation and "
      "SetGains at most %.0f\n",
      worst, mean_after_change, worst_after_change, between);
  RecordProperty("schedule_instructions_per_step_worst_bound", std::to_string(worst));
  RecordProperty("schedule_instructions_after_change_worst_bound",
                 std::to_string(worst_after_change));
  RecordProperty("schedule_instructions_between_worst_bound", std::to_string(between));
  EXPECT_LE(worst, kMaxInstructionsPerStep);
  EXPECT_LE(worst_after_change, kMaxInstructionsPerStep);
  EXPECT_LE(mean_after_change, worst_after_change);
}

// The excitation build (prbs_case.hpp): its image on the emulated
// Cortex-M4F against gmaw-sim's own PRBS and the host build of the same
// control path.
class ExcitationOnEmulatedCortexM4F : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    target_ = new ProgramOutput(RunProgram("timeout " + std::to_string(kEmulatorTimeout_s) +
                                               " " GMAW_QEMU
                                               " -M netduinoplus2 -nographic"
                                               " -semihosting-config enable=on,target=native"
                                               " -icount shift=0 -kernel " GMAW_FW_QEMU_PRBS_IMAGE,
                                           "qemu_prbs"));
  }
  static void TearDownTestSuite() { delete target_; }
  static ExcitationOptions CaseOptions() {
    ExcitationOptions o;
    o.kind = ExcitationKind::kPrbs;
    o.e_w_V = kPrbsCaseE0_V;
    o.amplitude_V = kPrbsCaseAmplitude_V;
    o.band_low_Hz = kPrbsCaseBandLow_Hz;
    o.band_high_Hz = kPrbsCaseBandHigh_Hz;
    return o;
  }
  static ProgramOutput* target_;
};

ProgramOutput* ExcitationOnEmulatedCortexM4F::target_ = nullptr;

TEST_F(ExcitationOnEmulatedCortexM4F, TheCaseIsWhatCodegenWritesForItsOptions) {
  const controller::PrbsExcitationConfig made =
      MakePrbsExcitationConfig(CaseOptions(), kPrbsCaseRate_Hz, kPrbsCaseSeed,
                               kPrbsCaseDuration_s, 0.0, 100.0);
  EXPECT_EQ(made.order, kPrbsCase.order);
  EXPECT_EQ(made.taps, kPrbsCase.taps);
  EXPECT_EQ(made.initial_state, kPrbsCase.initial_state);
  EXPECT_EQ(made.bit_samples, kPrbsCase.bit_samples);
  EXPECT_EQ(made.length_samples, kPrbsCase.length_samples);
  EXPECT_EQ(made.e_w_high_V, kPrbsCase.e_w_high_V);
  EXPECT_EQ(made.e_w_low_V, kPrbsCase.e_w_low_V);
}

TEST_F(ExcitationOnEmulatedCortexM4F, AppliesGmawSimsPrbsBitForBitAndTheControlPathsDuty) {
  ASSERT_EQ(target_->exit_status, 0);
  // The host's records: E_W from gmaw-sim's excitation (rounded to float
  // once, as the firmware's levels are), CCR1 from the host build of the
  // same control path.
  Excitation simulated(CaseOptions(), kPrbsCaseRate_Hz, kPrbsCaseSeed);
  std::vector<std::string> host;
  std::vector<StepRecord> path_records;
  const PrbsCaseOutcome outcome =
      RunPrbsCase([&](const StepRecord& record) { path_records.push_back(record); });
  for (std::uint32_t k = 0; k < kPrbsCasePeriods; ++k) {
    StepRecord r = path_records[k];
    r.e_w_V = k < kPrbsCase.length_samples ? static_cast<float>(simulated.Next_V()) : 0.0f;
    char line[kRecordLineLength + 1];
    *FormatRecord(line, r) = '\0';
    std::string text(line);
    text.pop_back();  // the newline
    host.push_back(text);
  }
  ASSERT_EQ(target_->records.size(), host.size());
  for (std::size_t k = 0; k < host.size(); ++k) {
    ASSERT_EQ(target_->records[k], host[k])
        << "first difference at control period " << k << " (sample, E_W bits, CCR1)";
  }
  // The duty takes the two levels' values during the experiment, and 0
  // after it.
  std::map<std::uint32_t, int> duties;
  for (std::uint32_t k = 0; k < kPrbsCase.length_samples; ++k) ++duties[path_records[k].compare];
  EXPECT_EQ(duties.size(), 2u);
  EXPECT_EQ(path_records[kPrbsCasePeriods - 1].compare, 0u);
  EXPECT_TRUE(outcome.tripped);
  EXPECT_EQ(target_->values.at("prbs_tripped"), 1);
  EXPECT_EQ(target_->values.at("prbs_compare_after_trip"), 0);
}

std::map<std::string, long> SizeReport() {
  std::map<std::string, long> sizes;
  std::istringstream lines(ReadText(GMAW_FW_SIZE_REPORT));
  std::string line;
  while (std::getline(lines, line)) {
    std::istringstream fields(line);
    std::string key;
    long value;
    if (fields >> key >> value) sizes[key] = value;
  }
  return sizes;
}

TEST(FirmwareImage, FitsIn32KBOfFlashAnd8KBOfRam) {
  const std::map<std::string, long> sizes = SizeReport();
  ASSERT_TRUE(sizes.count("flash_bytes") && sizes.count("ram_bytes"))
      << GMAW_FW_SIZE_REPORT << " has no flash_bytes or ram_bytes line";
  std::printf("gmaw_fw.elf: flash %ld bytes, RAM %ld bytes (%s)\n", sizes.at("flash_bytes"),
              sizes.at("ram_bytes"), GMAW_FW_SIZE_REPORT);
  RecordProperty("flash_bytes", std::to_string(sizes.at("flash_bytes")));
  RecordProperty("ram_bytes", std::to_string(sizes.at("ram_bytes")));
  EXPECT_GT(sizes.at("flash_bytes"), 0);
  EXPECT_LE(sizes.at("flash_bytes"), kMaxFlashBytes);
  EXPECT_LE(sizes.at("ram_bytes"), kMaxRamBytes);
}

}  // namespace
}  // namespace gmaw::fw::test
