// gmaw-sim's command line: the parser without a process, then the built
// tool's exit statuses and its outputs as INTERFACES.md has them.

#include "gmaw_sim_cli.h"

#include <cstdlib>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "gmaw/core/file_io.h"
#include "gmaw/core/output_files.h"
#include "gmaw/core/json_file.h"
#include "gmaw/log/weld_log.h"
#include "testing/parse_tool_options.h"
#include "testing/scratch_dir.h"

namespace gmaw {
namespace {

const std::string kSimModel = std::string(GMAW_SOURCE_DIR) + "/data/model-paper.json";
const std::string kPhysical = std::string(GMAW_SOURCE_DIR) + "/data/physical-default.json";

// Parses `args` (after the program name) into fresh options.
SimToolOptions ParseSim(std::vector<std::string> args) {
  return testing::ParseToolOptions<SimToolOptions>("gmaw-sim", AddSimOptions, std::move(args));
}

class GmawSimRun : public testing::ScratchDirTest {
 protected:
  GmawSimRun() : ScratchDirTest("gmaw-sim-cli") {}
};

int RunSimTool(const std::string& arguments) {
  return testing::RunShell("'" + testing::BinDir() + "/gmaw-sim' " + arguments +
                           " > /dev/null 2>&1");
}

TEST(GmawSimCli, WithOnlyTheRequiredOptionsEverythingElseIsTheLibrarysDefault) {
  const SimToolOptions options = ParseSim({"--model", kSimModel, "--e-w-V", "21.1", "-o", "x.csv"});
  const ProcessSimulationOptions defaults;
  EXPECT_EQ(options.model_path, kSimModel);
  EXPECT_EQ(options.output_path, "x.csv");
  EXPECT_TRUE(options.truth_path.empty());
  EXPECT_EQ(options.simulation.duration_s, defaults.duration_s);
  EXPECT_EQ(options.simulation.seed, defaults.seed);
  EXPECT_EQ(options.simulation.acquisition.rate_Hz, defaults.acquisition.rate_Hz);
  EXPECT_EQ(options.simulation.acquisition.current_noise_sd_A,
            defaults.acquisition.current_noise_sd_A);
  EXPECT_EQ(options.simulation.transfer.model, TransferModel::kRenewal);
  EXPECT_EQ(options.simulation.excitation.kind, ExcitationKind::kConstant);
}

TEST(GmawSimCli, TheInterfacesCommandLineSetsEachOption) {
  const SimToolOptions options =
      ParseSim({"--model", kSimModel, "--e-w-V", "23.5", "--duration-s", "0.5", "--rate-Hz", "100000",
             "--seed", "18446744073709551615", "--truth", "t.json", "-o", "log.csv"});
  EXPECT_EQ(options.simulation.excitation.e_w_V, 23.5);
  EXPECT_EQ(options.simulation.duration_s, 0.5);
  EXPECT_EQ(options.simulation.acquisition.rate_Hz, 100000);
  EXPECT_EQ(options.simulation.seed, 18446744073709551615ull);
  EXPECT_EQ(options.truth_path, "t.json");
}

TEST(GmawSimCli, TransferNoiseAdcAndExcitationAreOptions) {
  const SimToolOptions options = ParseSim(
      {"--model", kSimModel, "--e-w-V", "21.1", "-o", "x.csv", "--transfer", "coupled",
       "--current-noise-A", "0", "--voltage-noise-V", "0.5", "--adc-bits", "16",
       "--current-full-scale-A", "512", "--excitation", "multisine", "--amplitude-V", "1.5",
       "--band-low-Hz", "50", "--band-high-Hz", "2000", "--lines", "12",
       "--calibrate-coupled-V", "21.1", "--arc-mean-s", "0.01"});
  const ProcessSimulationOptions& s = options.simulation;
  EXPECT_EQ(s.transfer.model, TransferModel::kCoupled);
  EXPECT_EQ(s.acquisition.current_noise_sd_A, 0);
  EXPECT_EQ(s.acquisition.voltage_noise_sd_V, 0.5);
  EXPECT_EQ(s.acquisition.adc_bits, 16);
  EXPECT_EQ(s.acquisition.current_full_scale_A, 512);
  EXPECT_EQ(s.excitation.kind, ExcitationKind::kMultisine);
  EXPECT_EQ(s.excitation.amplitude_V, 1.5);
  EXPECT_EQ(s.excitation.band_low_Hz, 50);
  EXPECT_EQ(s.excitation.band_high_Hz, 2000);
  EXPECT_EQ(s.excitation.multisine_lines, 12);
  EXPECT_EQ(s.coupled_calibration_e_w_V, 21.1);
  EXPECT_EQ(s.transfer.renewal.arc.mean_s, 0.01);
}

TEST(GmawSimCli, RefusesAMissingModelOrOutputAndUnknownNames) {
  EXPECT_THROW(ParseSim({"--e-w-V", "21.1", "-o", "x.csv"}), CLI::ParseError);
  EXPECT_THROW(ParseSim({"--model", kSimModel, "--e-w-V", "21.1"}), CLI::ParseError);
  EXPECT_THROW(ParseSim({"--model", kSimModel, "-o", "x.csv"}), CLI::ParseError);
  EXPECT_THROW(ParseSim({"--model", kSimModel, "--e-w-V", "21.1", "-o", "x", "--transfer", "spray"}),
               CLI::ParseError);
  EXPECT_THROW(ParseSim({"--model", kSimModel, "--e-w-V", "21.1", "-o", "x", "--excitation", "chirp"}),
               CLI::ParseError);
}

TEST(GmawSimCli, ThePhysicalProcessTakesItsOwnParametersAndNoModel) {
  const SimToolOptions options =
      ParseSim({"--process", "physical", "--physical", kPhysical, "--e-w-V", "21.1", "-o", "x.csv"});
  EXPECT_EQ(options.process, "physical");
  EXPECT_EQ(options.physical_path, kPhysical);
  EXPECT_NO_THROW(ParseSim({"--process", "physical", "--e-w-V", "21.1", "-o", "x.csv"}));
  EXPECT_THROW(ParseSim({"--process", "physical", "--model", kSimModel, "--e-w-V", "21.1", "-o", "x"}),
               CLI::ParseError);
  EXPECT_THROW(ParseSim({"--model", kSimModel, "--physical", kPhysical, "--e-w-V", "21.1", "-o", "x"}),
               CLI::ParseError);
  EXPECT_THROW(ParseSim({"--process", "arc", "--e-w-V", "21.1", "-o", "x"}), CLI::ParseError);
}

TEST_F(GmawSimRun, ThePhysicalProcessRunsInOpenLoopAndIsBadInputWhenItsFileIs) {
  EXPECT_EQ(RunSimTool("--process physical --physical '" + kPhysical +
                    "' --e-w-V 21.1 --duration-s 0.05 --truth '" + Path("t.json") + "' -o '" +
                    Path("log.csv") + "'"),
            kExitOk);
  const WeldLog log = ReadWeldLog(Path("log.csv"));
  EXPECT_EQ(log.size(), 2500u);
  EXPECT_NO_THROW(JsonDocument::Load(Path("t.json")).root().RequireSchema(
      "gmaw-physical-truth/1"));
  WriteFileAtomically(Path("bad.json"), R"({"schema": "gmaw-physical/1", "wire": {"ctwd_m": 1}})");
  EXPECT_EQ(RunSimTool("--process physical --physical '" + Path("bad.json") +
                    "' --e-w-V 21.1 -o '" + Path("other.csv") + "'"),
            kExitBadInput);
  EXPECT_FALSE(std::filesystem::exists(Path("other.csv")));
}

TEST_F(GmawSimRun, RunSimWritesTheLogAndTheTruth) {
  SimToolOptions options = ParseSim({"--model", kSimModel, "--e-w-V", "21.1", "--duration-s", "0.1",
                                  "--truth", Path("t.json"), "-o", Path("log.csv")});
  EXPECT_EQ(RunSim(options), kExitOk);
  const WeldLog log = ReadWeldLog(Path("log.csv"));
  EXPECT_EQ(log.size(), 5000u);
  const JsonDocument truth = JsonDocument::Load(Path("t.json"));
  EXPECT_NO_THROW(truth.root().RequireSchema("gmaw-truth/1"));
}

TEST_F(GmawSimRun, OptionsTheSimulatorCannotUseAreBadInput) {
  // An excitation that would drive E_W below zero.
  SimToolOptions options = ParseSim({"--model", kSimModel, "--e-w-V", "1", "--excitation", "prbs",
                                  "--amplitude-V", "3", "-o", Path("log.csv")});
  EXPECT_THROW(RunSim(options), InputError);
  EXPECT_FALSE(std::filesystem::exists(Path("log.csv")));
}

TEST_F(GmawSimRun, AFailingRunLeavesThePreviousOutputsAsTheyWere) {
  WriteFileAtomically(Path("log.csv"), "previous\n");
  SimToolOptions options = ParseSim({"--model", kSimModel, "--e-w-V", "21.1", "--duration-s", "0.1",
                                  "--truth", Path("missing/t.json"), "-o", Path("log.csv")});
  EXPECT_THROW(RunSim(options), InputError);
  EXPECT_EQ(ReadFile(Path("log.csv")), "previous\n");
}

TEST_F(GmawSimRun, TheToolsExitStatusesAreThoseOfInterfacesMd) {
  EXPECT_EQ(RunSimTool("--help"), kExitOk);
  EXPECT_EQ(RunSimTool("--version"), kExitOk);
  EXPECT_EQ(RunSimTool("--model '" + kSimModel + "' --e-w-V 21.1 --duration-s 0.05 -o '" +
                    Path("log.csv") + "'"),
            kExitOk);
  EXPECT_EQ(RunSimTool("--e-w-V 21.1 -o '" + Path("log.csv") + "'"), kExitBadInput);
  WriteFileAtomically(Path("bad-model.json"), R"({"schema": "gmaw-model/1", "known": {}})");
  EXPECT_EQ(RunSimTool("--model '" + Path("bad-model.json") + "' --e-w-V 21.1 -o '" +
                    Path("other.csv") + "'"),
            kExitBadInput);
  EXPECT_FALSE(std::filesystem::exists(Path("other.csv")));
}

TEST_F(GmawSimRun, ASetPointOfTheFamilySimulatesItsModelThereAndWritesTheLine) {
  const std::string family = std::string(GMAW_SOURCE_DIR) + "/data/procedure-family.json";
  SimToolOptions options = ParseSim({"--model", family, "--set-point", "5.5 m/min", "--e-w-V",
                                     "20", "--duration-s", "0.05", "-o", Path("log.csv")});
  RunSim(options);
  const WeldLog log = ReadWeldLog(Path("log.csv"));
  EXPECT_EQ(log.Metadata("set_point"), "5.5 m/min");
  // Outside the family's 4 to 10 m/min, in the other variable, or malformed:
  // bad input, and no log written.
  for (const char* bad : {"12 m/min", "21 V", "5,5 m/min", "5.5"}) {
    EXPECT_EQ(RunSimTool("--model '" + family + "' --set-point '" + bad +
                         "' --e-w-V 20 --duration-s 0.05 -o '" + Path("bad.csv") + "'"),
              kExitBadInput)
        << bad;
    EXPECT_FALSE(std::filesystem::exists(Path("bad.csv"))) << bad;
  }
}

}  // namespace
}  // namespace gmaw
