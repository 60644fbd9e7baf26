// gmaw-sim --design: the closed loop from the command line, with the
// controller table read from design.json's $.controller.

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iomanip>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "gmaw/design/controller_config.h"
#include "gmaw/core/file_io.h"
#include "gmaw/core/output_files.h"
#include "gmaw/core/json_file.h"
#include "gmaw/log/weld_log.h"
#include "testing/parse_tool_options.h"
#include "testing/scratch_dir.h"
#include "gmaw_sim_cli.h"
#include "testing/data_dir.h"

namespace gmaw {
namespace {

using ::testing::HasSubstr;

using testing::kData;
const std::string kClosedLoopModel = kData + "model-paper.json";

SimToolOptions ParseClosedLoopSim(std::vector<std::string> args) {
  return testing::ParseToolOptions<SimToolOptions>("gmaw-sim", AddSimOptions, std::move(args));
}

int RunClosedLoopSim(const std::string& arguments) {
  return testing::RunShell("'" + testing::BinDir() + "/gmaw-sim' " + arguments +
                           " > /dev/null 2>&1");
}

class ClosedLoopSimTool : public testing::ScratchDirTest {
 protected:
  ClosedLoopSimTool() : ScratchDirTest("gmaw-sim-design") {}

  void SetUp() override {
    ScratchDirTest::SetUp();
    // The part of a design.json that gmaw-sim reads: the paper's 10 %
    // gains under the paper's spec.
    table_ = MakeControllerConfig(ReadGainsFile(kData + "gains-paper-10pct.json"),
                                  ReadControlSpec(kData + "spec-paper.json"));
    nlohmann::ordered_json design;
    design["schema"] = "gmaw-design/1";
    design["controller"] = ControllerConfigToJson(table_);
    WriteFileAtomically(Path("design.json"), DumpJson(design));
  }

  ControllerConfig table_;
};

TEST_F(ClosedLoopSimTool, DesignAndEWAreTheTwoWaysToDriveTheSourceAndOnlyOneIsAllowed) {
  const std::string design = Path("design.json");
  EXPECT_EQ(ParseClosedLoopSim({"--model", kClosedLoopModel, "--design", design, "-o", "x.csv"}).design_path, design);
  EXPECT_THROW(ParseClosedLoopSim({"--model", kClosedLoopModel, "--design", design, "--e-w-V", "21.1", "-o", "x.csv"}),
               CLI::ParseError);
  EXPECT_THROW(ParseClosedLoopSim({"--model", kClosedLoopModel, "-o", "x.csv"}), CLI::ParseError);
  EXPECT_THROW(ParseClosedLoopSim({"--model", kClosedLoopModel, "--design", Path("none.json"), "-o", "x.csv"}),
               CLI::ParseError);
}

TEST_F(ClosedLoopSimTool, WritesTheClosedLoopLogAtTheRequestedRateWithItsRecord) {
  SimToolOptions options =
      ParseClosedLoopSim({"--model", kClosedLoopModel, "--design", Path("design.json"), "--duration-s", "0.1",
             "--rate-Hz", "50000", "--truth", Path("record.json"), "-o", Path("log.csv")});
  EXPECT_EQ(RunSim(options), kExitOk);
  const WeldLog log = ReadWeldLog(Path("log.csv"));
  EXPECT_EQ(log.size(), 5000u);
  EXPECT_EQ(log.Metadata("simulator"), "gmaw-sim (closed loop)");
  EXPECT_EQ(log.Metadata("design_sha256"), Sha256OfFile(Path("design.json")));
  const auto [low, high] = std::minmax_element(log.e_w_V.begin(), log.e_w_V.end());
  EXPECT_GE(*low, table_.e_w_min_V);
  EXPECT_LE(*high, table_.e_w_max_V);
  const JsonDocument record = JsonDocument::Load(Path("record.json"));
  EXPECT_NO_THROW(record.root().RequireSchema("gmaw-closed-loop/1"));
  const ControllerConfig recorded = ControllerConfigFromJson(record.root().At("controller"));
  EXPECT_EQ(std::memcmp(&recorded, &table_, sizeof recorded), 0);
}

TEST_F(ClosedLoopSimTool, ALogAtHalfTheControlRateIsIdentifiedWithWhiteResiduals) {
  // The 100 kHz loop logged at 50 kHz: the log's E_W is the mean over each
  // 20 us interval, what the circuit integrated, so the circuit's own model
  // explains the logged current to the noise (with E_W point-sampled, every
  // one of the 20 lags of both phases fell outside the band).
  ASSERT_EQ(RunClosedLoopSim("--model '" + kClosedLoopModel + "' --design '" + Path("design.json") +
                    "' --duration-s 0.5 --rate-Hz 50000 --seed 3 -o '" + Path("log.csv") + "'"),
            kExitOk);
  const nlohmann::ordered_json paper_known = JsonDocument::Load(kClosedLoopModel).json()["known"];
  std::ostringstream known;
  known << std::setprecision(17) << "L_H=" << paper_known["L_H"].get<double>()
        << ",RL_ohm=" << paper_known["RL_ohm"].get<double>();
  ASSERT_EQ(testing::RunShell("'" + testing::BinDir() + "/gmaw-ident' '" + Path("log.csv") +
                              "' --known " + known.str() + " -o '" + Path("model.json") +
                              "' > /dev/null 2>&1"),
            kExitOk);
  const JsonDocument model = JsonDocument::Load(Path("model.json"));
  for (const char* phase : {"short_circuit", "arc"}) {
    EXPECT_TRUE(model.json()[phase]["residuals"]["white"].get<bool>()) << phase;
  }
}

TEST_F(ClosedLoopSimTool, ADesignWithoutAUsableControllerIsBadInputNamingItsPath) {
  nlohmann::ordered_json design = JsonDocument::Load(Path("design.json")).json();
  design["controller"].erase("sample_time_s");
  WriteFileAtomically(Path("bad.json"), DumpJson(design));
  SimToolOptions options =
      ParseClosedLoopSim({"--model", kClosedLoopModel, "--design", Path("bad.json"), "-o", Path("log.csv")});
  try {
    RunSim(options);
    FAIL() << "a design without a sample time was accepted";
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr("$.controller.sample_time_s: missing"));
  }
  EXPECT_FALSE(std::filesystem::exists(Path("log.csv")));
  WriteFileAtomically(Path("gains.json"), ReadFile(kData + "gains-paper-5pct.json"));
  EXPECT_EQ(RunClosedLoopSim("--model '" + kClosedLoopModel + "' --design '" + Path("gains.json") + "' -o '" +
                    Path("log.csv") + "'"),
            kExitBadInput);
}

TEST_F(ClosedLoopSimTool, ALogRateThatDoesNotDivideTheControlRateIsBadUsage) {
  EXPECT_EQ(RunClosedLoopSim("--model '" + kClosedLoopModel + "' --design '" + Path("design.json") +
                    "' --duration-s 0.05 --rate-Hz 30000 -o '" + Path("log.csv") + "'"),
            kExitBadInput);
  EXPECT_EQ(RunClosedLoopSim("--model '" + kClosedLoopModel + "' --design '" + Path("design.json") +
                    "' --duration-s 0.05 -o '" + Path("log.csv") + "'"),
            kExitOk);
}

TEST_F(ClosedLoopSimTool, RunsTheDesignAroundThePhysicalProcessWithItsRecord) {
  ASSERT_EQ(RunClosedLoopSim("--process physical --design '" + Path("design.json") +
                    "' --duration-s 0.05 --truth '" + Path("record.json") + "' -o '" +
                    Path("log.csv") + "'"),
            kExitOk);
  const WeldLog log = ReadWeldLog(Path("log.csv"));
  EXPECT_EQ(log.size(), 2500u);
  const JsonDocument record = JsonDocument::Load(Path("record.json"));
  record.root().RequireSchema("gmaw-closed-loop/1");
  EXPECT_TRUE(record.root().Has("process"));
  EXPECT_FALSE(record.root().Has("model"));
}

}  // namespace
}  // namespace gmaw
