#include "gmaw/pipeline/pipeline.h"

#include <algorithm>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <csignal>
#include <cstdlib>
#include <sys/wait.h>
#include <unistd.h>
#include <sstream>

#include "gmaw/codegen/gain_table_codegen.h"
#include "gmaw/model/circuit_model.h"
#include "gmaw/core/errors.h"
#include "gmaw/core/file_io.h"
#include "gmaw/core/json_file.h"

namespace gmaw {
namespace {
namespace fs = std::filesystem;

const fs::path kSourceDir = GMAW_SOURCE_DIR;

// A scratch folder per test, removed afterwards.
class ScratchDir {
 public:
  ScratchDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = fs::temp_directory_path() /
            ("gmaw-pipeline-" + std::string(info->name()) + "-" + std::to_string(::getpid()));
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~ScratchDir() { fs::remove_all(path_); }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

void WriteText(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream(path) << text;
}

bool HasStagingLeft(const fs::path& output_dir) {
  for (const auto& entry : fs::directory_iterator(output_dir)) {
    if (entry.path().filename().string().rfind(".staging", 0) == 0) return true;
  }
  return false;
}

// An output folder holding a model.json from an earlier run, and a firmware
// tree holding an earlier gain table: a failed run must leave both.
struct EarlierRun {
  explicit EarlierRun(const fs::path& root) : output(root / "out"), firmware(root / "firmware") {
    WriteText(output / "model.json", "earlier model\n");
    fs::copy(kSourceDir / "firmware_template", firmware, fs::copy_options::recursive);
    WriteText(GainTableHeaderPath(firmware.string()), "// earlier gain table\n");
  }
  void ExpectUntouched() const {
    EXPECT_EQ(ReadFile((output / "model.json").string()), "earlier model\n");
    EXPECT_EQ(ReadFile(GainTableHeaderPath(firmware.string())), "// earlier gain table\n");
    EXPECT_FALSE(HasStagingLeft(output));
  }
  PipelineOptions Options(const std::string& log) const {
    PipelineOptions options;
    options.log_paths = {log};
    options.known = SourceParameters{.L_H = 1.8e-4, .RL_ohm = 0.016};
    options.output_dir = output.string();
    options.firmware_dir = firmware.string();
    options.quiet = true;
    return options;
  }
  fs::path output;
  fs::path firmware;
};

TEST(PipelineFailures, AMalformedLogStopsAtTheFirstStepWithExit2AndChangesNothing) {
  ScratchDir scratch;
  const EarlierRun earlier(scratch.path());
  const fs::path log = scratch.path() / "broken.csv";
  WriteText(log, "t_s,e_w_V,i_w_A,u_arc_V\n0,21.1,100,20\n1e-5,21.1,oops,20\n");
  std::ostringstream progress;
  const PipelineSummary summary = RunPipeline(earlier.Options(log.string()), progress);
  EXPECT_EQ(summary.exit_status, kExitBadInput);
  ASSERT_FALSE(summary.steps.empty());
  EXPECT_EQ(summary.steps.back().name, "measure");
  // The reader's message names the file and the line.
  EXPECT_NE(summary.steps.back().message.find("broken.csv:3"), std::string::npos)
      << summary.steps.back().message;
  earlier.ExpectUntouched();
}

TEST(PipelineFailures, ALogWithoutESubWIsMeasuredAndStopsAtIdentificationSayingSo) {
  ScratchDir scratch;
  const EarlierRun earlier(scratch.path());
  // A welding monitor's export: time, current and voltage, no E_W.
  const fs::path log = scratch.path() / "monitor.csv";
  std::istringstream sample(ReadFile((kSourceDir / "data" / "openloop-paper.csv").string()));
  std::string text = "t_s,i_w_A,u_arc_V\n", line;
  while (std::getline(sample, line)) {
    if (line.empty() || line[0] == '#' || line[0] == 't') continue;
    const std::size_t first = line.find(','), second = line.find(',', first + 1);
    text += line.substr(0, first) + line.substr(second) + "\n";
  }
  WriteText(log, text);
  std::ostringstream progress;
  const PipelineSummary summary = RunPipeline(earlier.Options(log.string()), progress);
  EXPECT_EQ(summary.exit_status, kExitBadInput);
  ASSERT_GE(summary.steps.size(), 2u);
  EXPECT_EQ(summary.steps[0].name, "measure");
  EXPECT_EQ(summary.steps[0].exit_status, 0) << summary.steps[0].message;
  EXPECT_EQ(summary.steps.back().name, "identify");
  earlier.ExpectUntouched();
}

TEST(PipelineFailures, AnUnusableFitStopsAtIdentificationWithExit3SayingWhyAndChangesNothing) {
  ScratchDir scratch;
  const EarlierRun earlier(scratch.path());
  PipelineOptions options =
      earlier.Options((kSourceDir / "data" / "openloop-paper.csv").string());
  options.known->L_H = 0.18;  // 0.18 mH typed as H
  std::ostringstream progress;
  const PipelineSummary summary = RunPipeline(options, progress);
  EXPECT_EQ(summary.exit_status, kExitUnusableResult);
  ASSERT_FALSE(summary.steps.empty());
  EXPECT_EQ(summary.steps.back().name, "identify");
  EXPECT_NE(summary.steps.back().message.find("mH typed as H"), std::string::npos)
      << summary.steps.back().message;
  earlier.ExpectUntouched();
}

TEST(PipelineFailures, ALogWithoutShortCircuitsStopsAtIdentificationWithExit2) {
  ScratchDir scratch;
  const EarlierRun earlier(scratch.path());
  const fs::path log = scratch.path() / "arc-only.csv";
  std::string text = "t_s,e_w_V,i_w_A,u_arc_V\n";
  for (int k = 0; k < 5000; ++k) {
    text += std::to_string(k * 2e-5) + ",21.1," + std::to_string(100 + (k % 7)) + ",20.5\n";
  }
  WriteText(log, text);
  std::ostringstream progress;
  const PipelineSummary summary = RunPipeline(earlier.Options(log.string()), progress);
  EXPECT_EQ(summary.exit_status, kExitBadInput);
  ASSERT_FALSE(summary.steps.empty());
  EXPECT_EQ(summary.steps.back().name, "identify");
  earlier.ExpectUntouched();
}

TEST(PipelineFailures, ASpecNoGainCanMeetStopsAtTheDesignWithExit3AndChangesNothing) {
  ScratchDir scratch;
  const EarlierRun earlier(scratch.path());
  // 2 us of settling at a 100 kHz control rate: less than one sample.
  const fs::path spec = scratch.path() / "spec-impossible.json";
  std::string text = ReadFile((kSourceDir / "data" / "spec-paper.json").string());
  const std::string sc = "\"settling_time_s\": 125e-6";
  ASSERT_NE(text.find(sc), std::string::npos);
  text.replace(text.find(sc), sc.size(), "\"settling_time_s\": 2e-6");
  WriteText(spec, text);
  PipelineOptions options = earlier.Options((kSourceDir / "data" / "openloop-paper.csv").string());
  options.spec_path = spec.string();
  std::ostringstream progress;
  const PipelineSummary summary = RunPipeline(options, progress);
  EXPECT_EQ(summary.exit_status, kExitUnusableResult);
  ASSERT_FALSE(summary.steps.empty());
  EXPECT_EQ(summary.steps.back().name, "design");
  earlier.ExpectUntouched();
}

TEST(PipelineFailures, AnOutputFolderThatIsAFileIsBadInputBeforeAnyWork) {
  ScratchDir scratch;
  const EarlierRun earlier(scratch.path());
  WriteText(scratch.path() / "not-a-folder", "a file\n");
  PipelineOptions options = earlier.Options((kSourceDir / "data" / "openloop-paper.csv").string());
  options.output_dir = (scratch.path() / "not-a-folder").string();
  std::ostringstream progress;
  EXPECT_THROW(RunPipeline(options, progress), InputError);
  EXPECT_EQ(ReadFile((scratch.path() / "not-a-folder").string()), "a file\n");
  earlier.ExpectUntouched();
}

// A machine file with one value changed.
fs::path MachineWith(const fs::path& dir, const std::string& pointer, const nlohmann::json& value) {
  nlohmann::json machine =
      nlohmann::json::parse(ReadFile((kSourceDir / "data" / "machine-paper.json").string()));
  machine[nlohmann::json::json_pointer(pointer)] = value;
  const fs::path path = dir / "machine.json";
  WriteText(path, machine.dump(2));
  return path;
}

TEST(PipelineMachine, ASpecTheConverterCannotGiveIsBadInputBeforeAnyStep) {
  ScratchDir scratch;
  const EarlierRun earlier(scratch.path());
  nlohmann::json spec =
      nlohmann::json::parse(ReadFile((kSourceDir / "data" / "spec-paper.json").string()));
  spec["e_w_limits_V"] = {0, 150};
  WriteText(scratch.path() / "spec.json", spec.dump());
  PipelineOptions options = earlier.Options((kSourceDir / "data" / "openloop-paper.csv").string());
  options.spec_path = (scratch.path() / "spec.json").string();
  options.machine_path = (kSourceDir / "data" / "machine-paper.json").string();
  std::ostringstream progress;
  try {
    RunPipeline(options, progress);
    ADD_FAILURE() << "a spec needing 75 % duty of a half-duty converter was accepted";
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), ::testing::HasSubstr("[0, 150] V"));
    EXPECT_THAT(error.what(), ::testing::HasSubstr("machine-paper.json"));
  }
  EXPECT_EQ(progress.str(), "") << "no step ran";
  earlier.ExpectUntouched();
}

TEST(PipelineMachine, KnownValuesThatContradictTheMachineAreBadInputBeforeAnyStep) {
  ScratchDir scratch;
  const EarlierRun earlier(scratch.path());
  PipelineOptions options = earlier.Options((kSourceDir / "data" / "openloop-paper.csv").string());
  options.machine_path = MachineWith(scratch.path(), "/source/L_H", 1.2e-4).string();
  std::ostringstream progress;
  EXPECT_THROW(RunPipeline(options, progress), InputError);
  EXPECT_EQ(progress.str(), "");
  earlier.ExpectUntouched();
}

// 168 MHz / (2 x 90 kHz) = 933.3 timer clocks: TIM1 runs the nearest
// whole half period, and the firmware built for it says so; the closed-loop
// log follows the control rate (50 kHz does not divide 90 kHz).
TEST(PipelineMachine, BuildsTheFirmwareForAPwmRateThatIsNoWholeNumberOfTimerClocks) {
  ScratchDir scratch;
  const EarlierRun earlier(scratch.path());
  nlohmann::json machine =
      nlohmann::json::parse(ReadFile((kSourceDir / "data" / "machine-paper.json").string()));
  machine["control_rate_Hz"] = 90000;
  machine["converter"]["pwm_rate_Hz"] = 90000;
  WriteText(scratch.path() / "machine.json", machine.dump(2));
  nlohmann::json spec =
      nlohmann::json::parse(ReadFile((kSourceDir / "data" / "spec-paper.json").string()));
  spec["control_rate_Hz"] = 90000;
  WriteText(scratch.path() / "spec.json", spec.dump(2));
  PipelineOptions options = earlier.Options((kSourceDir / "data" / "openloop-paper.csv").string());
  options.machine_path = (scratch.path() / "machine.json").string();
  options.spec_path = (scratch.path() / "spec.json").string();
  std::ostringstream progress;
  const PipelineSummary summary = RunPipeline(options, progress);
  ASSERT_TRUE(summary.ok()) << progress.str();
  const std::string header = ReadFile(GainTableHeaderPath(earlier.firmware.string()));
  EXPECT_THAT(header, ::testing::HasSubstr("kPwmHalfPeriodCounts = 933;"));
  EXPECT_THAT(header, ::testing::HasSubstr("TIM1 ARR 933: PWM at 90032.1"));
  const WeldLog closed_loop = ReadWeldLog((earlier.output / "closedloop-sim.csv").string());
  EXPECT_NEAR(closed_loop.rate_Hz, 90000, 1e-6 * 90000);
}

TEST(PipelineMachine, GivesTheSourcesLAndRLWhenNoKnownValuesAre) {
  ScratchDir scratch;
  PipelineOptions options;
  options.log_paths = {(kSourceDir / "data" / "openloop-paper.csv").string()};
  options.machine_path = MachineWith(scratch.path(), "/source/RL_ohm", 0.02).string();
  options.output_dir = (scratch.path() / "out").string();
  options.ApplyDefaults();
  ASSERT_TRUE(options.known.has_value());
  EXPECT_EQ(options.known->RL_ohm, 0.02);
  EXPECT_EQ(options.known->L_H, 1.8e-4);
}

TEST(PipelineFailures, ALogNamedLikeOneOfItsOutputsIsRefusedBeforeAnyWork) {
  ScratchDir scratch;
  const EarlierRun earlier(scratch.path());
  const std::string log = (earlier.output / "openloop-sim.csv").string();
  const std::string sample = ReadFile((kSourceDir / "data" / "openloop-paper.csv").string());
  WriteText(log, sample);
  std::ostringstream progress;
  try {
    RunPipeline(earlier.Options(log), progress);
    ADD_FAILURE() << "the pipeline would have replaced its input log";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("also an input"), std::string::npos) << error.what();
  }
  EXPECT_EQ(ReadFile(log), sample);
  earlier.ExpectUntouched();
}

TEST(PipelineFailures, SigintLeavesNoStagingFolderBehind) {
  ScratchDir scratch;
  const fs::path out = scratch.path() / "out";
  fs::create_directories(out);
  const std::string tool = std::string(std::getenv("GMAW_BIN_DIR") != nullptr
                                           ? std::getenv("GMAW_BIN_DIR")
                                           : GMAW_BINARY_DIR "/apps") +
                           "/gmaw-pipeline";
  fs::copy(kSourceDir / "firmware_template", scratch.path() / "firmware",
           fs::copy_options::recursive);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    const std::string firmware = (scratch.path() / "firmware").string();
    const std::string output = out.string();
    const std::string known = "L_H=1.8e-4,RL_ohm=0.016";
    ::execl(tool.c_str(), tool.c_str(), "--known", known.c_str(), "--firmware", firmware.c_str(),
            "-o", output.c_str(), "--quiet", static_cast<char*>(nullptr));
    ::_exit(127);
  }
  // Long enough for the staging folder and, on most machines, the firmware
  // build to have started; whatever the run had reached, nothing may stay.
  for (int waited_ms = 0; waited_ms < 3000 && !HasStagingLeft(out); waited_ms += 10) {
    ::usleep(10000);
  }
  ::usleep(500000);
  ::kill(child, SIGINT);
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  if (WIFSIGNALED(status)) {
    EXPECT_EQ(WTERMSIG(status), SIGINT);
  }
  EXPECT_FALSE(HasStagingLeft(out));
}

#ifdef GMAW_PIPELINE_SAMPLE_DIR
// The fixture pipeline_sample_run (tests/run_pipeline_sample.sh) ran the main
// job on data/openloop-paper.csv into this folder.
const fs::path kSample = GMAW_PIPELINE_SAMPLE_DIR;
const fs::path kOut = kSample / "out";

// The sample log is simulated from the paper's model: the identified
// parameters that the data determine come back within this of it (the
// identification's own tests hold it to 2 % on purpose-made logs; this one
// only guards the pipeline's wiring).
constexpr double kWellDeterminedTolerance = 0.05;
// The figure for the switched closed loop: dI/dt within 2 % of the
// ramps of the spec.
constexpr double kDidtTolerance = 0.02;

TEST(PipelineOnTheSampleLog, WritesEveryOutputAndLeavesNoStagingBehind) {
  for (const char* name : {"model.json", "design.json", "gain_table.hpp", "gmaw_fw.elf",
                           "gmaw_fw.bin", "gmaw_fw.hex", "gmaw_fw.map", "gmaw_fw.size.txt",
                           "metrics.json", "openloop-sim.csv", "closedloop-sim.csv",
                           "report.html"}) {
    EXPECT_TRUE(fs::is_regular_file(kOut / name)) << name;
    EXPECT_GT(fs::file_size(kOut / name), 0u) << name;
  }
  EXPECT_FALSE(HasStagingLeft(kOut));
}

TEST(PipelineOnTheSampleLog, TheManifestSaysTheRunIsCompleteAndHoldsEveryOutputsHash) {
  const JsonDocument manifest = JsonDocument::Load((kOut / "manifest.json").string());
  EXPECT_EQ(manifest.root().At("schema").String(), "gmaw-manifest/1");
  EXPECT_EQ(manifest.root().At("state").String(), "complete");
  std::size_t listed = 0;
  for (const auto& [name, sha256] : manifest.root().json().at("files").items()) {
    EXPECT_EQ(sha256.get<std::string>(), Sha256OfFile((kOut / name).string())) << name;
    ++listed;
  }
  EXPECT_EQ(listed, 12u);
}

TEST(PipelineOnTheSampleLog, IdentifiesTheModelTheSampleWasSimulatedFrom) {
  const CircuitModel model = ReadCircuitModel((kOut / "model.json").string());
  const CircuitModel paper = ReadCircuitModel((kSourceDir / "data" / "model-paper.json").string());
  EXPECT_NEAR(model.arc.R_arc_ohm, paper.arc.R_arc_ohm,
              kWellDeterminedTolerance * paper.arc.R_arc_ohm);
  EXPECT_NEAR(model.arc.E_ac_V, paper.arc.E_ac_V, kWellDeterminedTolerance * paper.arc.E_ac_V);
  EXPECT_NEAR(model.short_circuit.R1_ohm, paper.short_circuit.R1_ohm,
              kWellDeterminedTolerance * paper.short_circuit.R1_ohm);
}

TEST(PipelineOnTheSampleLog, DesignsGainsThatMeetTheSpec) {
  const JsonDocument design = JsonDocument::Load((kOut / "design.json").string());
  design.root().RequireSchema("gmaw-design/1");
  EXPECT_TRUE(design.root().At("meets_spec").Boolean());
}

TEST(PipelineOnTheSampleLog, PutsTheDesignsGainTableIntoTheFirmwareTree) {
  EXPECT_EQ(ReadFile(GainTableHeaderPath((kSample / "firmware").string())),
            ReadFile((kOut / "gain_table.hpp").string()));
  CodegenOptions check;
  check.design_path = (kOut / "design.json").string();
  check.firmware_dir = (kSample / "firmware").string();
  check.check = true;
  EXPECT_EQ(GenerateGainTable(check).status, CodegenStatus::kUpToDate);
}

TEST(PipelineOnTheSampleLog, BuildsAnArmImageWithinTheFlashAndRamBudget) {
  const std::string elf = ReadFile((kOut / "gmaw_fw.elf").string());
  ASSERT_GE(elf.size(), 20u);
  EXPECT_EQ(elf.substr(0, 4), "\x7f" "ELF");
  EXPECT_EQ(static_cast<unsigned char>(elf[18]), 40u);  // e_machine EM_ARM
  std::istringstream sizes(ReadFile((kOut / "gmaw_fw.size.txt").string()));
  std::map<std::string, long> values;
  std::string key;
  long value = 0;
  std::string line;
  while (std::getline(sizes, line)) {
    std::istringstream fields(line);
    if (fields >> key >> value) values[key] = value;
  }
  EXPECT_GT(values["flash_bytes"], 0);
  EXPECT_LE(values["flash_bytes"], 32 * 1024);
  EXPECT_LE(values["ram_bytes"], 8 * 1024);
}

TEST(PipelineOnTheSampleLog, TracksTheSpecifiedRampsInTheSwitchedClosedLoop) {
  const JsonDocument metrics = JsonDocument::Load((kOut / "metrics.json").string());
  metrics.root().RequireSchema("gmaw-pipeline-metrics/1");
  const JsonNode closed = metrics.root().At("closed_loop_sim");
  EXPECT_NEAR(closed.At("didt_sc_A_per_ms").Number(), 60.0, kDidtTolerance * 60.0);
  EXPECT_NEAR(closed.At("didt_arc_A_per_ms").Number(), 20.0, kDidtTolerance * 20.0);
  EXPECT_GT(closed.At("cycles").Integer(), 10);
}

// The open- and closed-loop simulations switch by the coupled metal
// transfer, where the current sets the phases' lengths: the controller's
// effect on the transfer shows (with independent draws, both runs had the
// same phase times whatever the controller did). A 5 % difference in the
// mean arc time is several times its sampling spread over ~60 cycles.
TEST(PipelineOnTheSampleLog, ShowsTheControllersEffectOnTheMetalTransfer) {
  const JsonDocument metrics = JsonDocument::Load((kOut / "metrics.json").string());
  const JsonNode open = metrics.root().At("open_loop_sim");
  const JsonNode closed = metrics.root().At("closed_loop_sim");
  const double open_arc_ms = open.At("t_arc_mean_ms").Number();
  const double closed_arc_ms = closed.At("t_arc_mean_ms").Number();
  EXPECT_GT(std::fabs(closed_arc_ms - open_arc_ms), 0.05 * open_arc_ms)
      << "open loop " << open_arc_ms << " ms, closed loop " << closed_arc_ms << " ms";
  // The open loop, at the logs' E_W, keeps the logs' transfer (the
  // calibration's operating point): within 15 % of the measured arc time.
  const double measured_arc_ms = metrics.root().At("measured").At(std::size_t{0})
                                     .At("t_arc_mean_ms").Number();
  EXPECT_NEAR(open_arc_ms, measured_arc_ms, 0.15 * measured_arc_ms);
}

TEST(PipelineOnTheSampleLog, DesignsAndBuildsForTheSamplesMachine) {
  const JsonDocument design = JsonDocument::Load((kOut / "design.json").string());
  EXPECT_EQ(design.root().At("machine").At("sha256").String(),
            Sha256OfFile((kSourceDir / "data" / "machine-paper.json").string()));
  const std::string header = ReadFile((kOut / "gain_table.hpp").string());
  EXPECT_NE(header.find("kMachineName[] = \"Intellimig 500"), std::string::npos);
  EXPECT_NE(header.find("machine sha256 " + design.root().At("machine").At("sha256").String()),
            std::string::npos);
}

TEST(PipelineOnTheSampleLog, ReportsEveryStepWithItsFigures) {
  const std::string report = ReadFile((kOut / "report.html").string());
  std::size_t figures = 0;
  for (std::size_t at = report.find("<img class=\"plot\""); at != std::string::npos;
       at = report.find("<img class=\"plot\"", at + 1)) {
    ++figures;
  }
  // Measured vs model (2), residuals, root loci and responses per phase,
  // closed-loop traces, robustness: at least eight.
  EXPECT_GE(figures, 8u);
  for (const char* section : {"The machine", "The weld logs", "The identified model", "Id_results",
                              "The controller design", "Weld performance", "The firmware"}) {
    EXPECT_NE(report.find(section), std::string::npos) << section;
  }
}
#endif

}  // namespace
}  // namespace gmaw
