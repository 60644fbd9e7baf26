// The built gmaw-ident as a user runs it: its outputs, its exit statuses
// (INTERFACES.md: 2 bad input, 3 a result not to be used) with messages a
// welding engineer can act on, and outputs left untouched on failure.

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "gmaw/model/circuit_model.h"
#include "gmaw/core/file_io.h"
#include "gmaw/core/output_files.h"
#include "gmaw/core/json_file.h"
#include "gmaw/log/phase_segmentation.h"
#include "gmaw/sim/process_simulator.h"
#include "gmaw/log/weld_log.h"
#include "gmaw/model/operating_points.h"
#include "testing/ident_simulated_logs.h"
#include "testing/scratch_dir.h"

namespace gmaw {
namespace {

using ::testing::HasSubstr;

const std::string kIdentToolLog = std::string(GMAW_SOURCE_DIR) + "/data/openloop-paper.csv";
const std::string kKnown = "--known L_H=1.8e-4,RL_ohm=0.016";

struct Outcome {
  int status = -1;
  std::string output;  // stdout and stderr
};

class GmawIdentTool : public testing::ScratchDirTest {
 protected:
  GmawIdentTool() : ScratchDirTest("gmaw-ident-tool") {}

  Outcome Run(const std::string& arguments) const {
    const std::string captured = Path("output.txt");
    Outcome outcome;
    outcome.status = testing::RunShell("'" + testing::BinDir() + "/gmaw-ident' " + arguments +
                                       " > '" + captured + "' 2>&1");
    outcome.output = ReadFile(captured);
    return outcome;
  }

  std::string SimulatedLog(const std::string& name, double duration_s) const {
    const ProcessSimulation simulation =
        testing::SimulateLog(testing::PaperCircuit(), {.duration_s = duration_s, .seed = 5});
    WriteWeldLog(Path(name), simulation.log);
    return Path(name);
  }
};

TEST_F(GmawIdentTool, IdentifiesThePapersLogAndWritesAModelTheOtherToolsRead) {
  const Outcome outcome = Run("'" + kIdentToolLog + "' " + kKnown + " -o '" + Path("m.json") + "'");
  ASSERT_EQ(outcome.status, 0) << outcome.output;
  const CircuitModel model = ReadCircuitModel(Path("m.json"));
  // data/openloop-paper.csv was simulated from data/model-paper.json.
  EXPECT_NEAR(model.arc.R_arc_ohm / 0.088, 1.0, 0.02);
  EXPECT_NEAR(model.arc.E_ac_V / 11.0, 1.0, 0.02);
  EXPECT_NEAR(model.short_circuit.R1_ohm / 0.010, 1.0, 0.05);
  const JsonDocument document = JsonDocument::Load(Path("m.json"));
  const JsonNode root = document.root();
  EXPECT_EQ(root.At("sources").At(std::size_t{0}).At("sha256").String(), Sha256OfFile(kIdentToolLog));
  EXPECT_TRUE(root.At("short_circuit").Has("ci95"));
  EXPECT_TRUE(root.At("arc").At("fit").Has("mse_current_A2"));
  // The summary names the paper's MSE beside ours.
  EXPECT_THAT(outcome.output, HasSubstr("436.79"));
  EXPECT_THAT(outcome.output, HasSubstr("R_arc_ohm"));
}

TEST_F(GmawIdentTool, TheSameLogsGiveByteIdenticalModels) {
  const std::string log = SimulatedLog("log.csv", 0.5);
  ASSERT_EQ(Run("'" + log + "' " + kKnown + " -o '" + Path("a.json") + "' --quiet").status, 0);
  ASSERT_EQ(Run("'" + log + "' " + kKnown + " -o '" + Path("b.json") + "' --quiet").status, 0);
  EXPECT_EQ(ReadFile(Path("a.json")), ReadFile(Path("b.json")));
}

TEST_F(GmawIdentTool, QuietPrintsNothingOnSuccess) {
  const Outcome outcome = Run("'" + kIdentToolLog + "' " + kKnown + " -o '" + Path("m.json") + "' --quiet");
  EXPECT_EQ(outcome.status, 0);
  EXPECT_EQ(outcome.output, "");
}

TEST_F(GmawIdentTool, ValidationAndReportAreWrittenBesideTheModel) {
  const std::string other = SimulatedLog("other.csv", 0.5);
  const Outcome outcome = Run("'" + kIdentToolLog + "' " + kKnown + " -o '" + Path("m.json") +
                              "' --validate '" + other + "' --report '" + Path("r.html") + "'");
  ASSERT_EQ(outcome.status, 0) << outcome.output;
  const JsonDocument document = JsonDocument::Load(Path("m.json"));
  const JsonNode validation = document.root().At("validation").At(std::size_t{0});
  EXPECT_EQ(validation.At("path").String(), other);
  // A log from the same circuit: the model predicts it to the noise level
  // (2 A rms, so 4 A^2; 25 % above covers the ADC and sampling spread).
  EXPECT_LT(validation.At("mse_current_A2").Number(), 5.0);
  const std::string report = ReadFile(Path("r.html"));
  EXPECT_THAT(report, HasSubstr("data:image/svg+xml;base64,"));
  EXPECT_THAT(report, HasSubstr("R_arc_ohm"));
  // The whole log as envelopes with the fit on the figure, and beside the
  // middle cycles a zoom on those the model fits worst.
  EXPECT_THAT(report, HasSubstr("the envelopes of the measured"));
  EXPECT_THAT(report, HasSubstr("The cycles where the model fits worst"));
}

TEST_F(GmawIdentTool, ALogWithoutShortCircuitsIsBadInputNamingTheThresholdAndTheVoltagesSeen) {
  // Arcs of a second or more: 0.2 s of open arc (spray transfer, say),
  // its voltage always well above 14.4 V.
  ProcessSimulationOptions spray;
  spray.duration_s = 0.2;
  spray.transfer.renewal.arc = {1.0, 0.0, 0.9, 2.0};
  WriteWeldLog(Path("spray.csv"), SimulateProcess(testing::PaperCircuit(), spray).log);
  const Outcome outcome = Run("'" + Path("spray.csv") + "' " + kKnown + " -o '" + Path("m.json") + "'");
  EXPECT_EQ(outcome.status, 2) << outcome.output;
  EXPECT_THAT(outcome.output, HasSubstr("no complete short circuit"));
  EXPECT_THAT(outcome.output, HasSubstr("threshold of 14.4 V"));
  EXPECT_THAT(outcome.output, HasSubstr("the joint voltage ranges from"));
  EXPECT_FALSE(std::filesystem::exists(Path("m.json")));
}

TEST_F(GmawIdentTool, TooFewShortCircuitsIsAResultNotToBeUsed) {
  const std::string log = SimulatedLog("short.csv", 0.03);
  const std::vector<PhaseSegment> segments = SegmentPhases(ReadWeldLog(log));
  const auto short_circuits = std::count_if(segments.begin(), segments.end(), [](const PhaseSegment& s) {
    return s.phase == Phase::kShortCircuit;
  });
  ASSERT_GE(short_circuits, 1);
  ASSERT_LT(short_circuits, 3) << "the log must hold fewer short circuits than are needed";
  const Outcome outcome = Run("'" + log + "' " + kKnown + " -o '" + Path("m.json") + "'");
  EXPECT_EQ(outcome.status, 3) << outcome.output;
  EXPECT_THAT(outcome.output, HasSubstr("at least 3 are needed"));
}

TEST_F(GmawIdentTool, NoConvergenceIsAResultNotToBeUsedWithCeresOwnMessage) {
  const Outcome outcome =
      Run("'" + kIdentToolLog + "' " + kKnown + " -o '" + Path("m.json") + "' --max-iterations 1");
  EXPECT_EQ(outcome.status, 3) << outcome.output;
  EXPECT_THAT(outcome.output, HasSubstr("Maximum number of iterations reached"));
}

TEST_F(GmawIdentTool, NonPhysicalOrMissingKnownValuesAreBadInput) {
  for (const char* known : {"L_H=1.8e-4,RL_ohm=-0.016", "L_H=1.8e-4", "L_H=x,RL_ohm=0.016"}) {
    const Outcome outcome =
        Run("'" + kIdentToolLog + "' --known " + known + " -o '" + Path("m.json") + "'");
    EXPECT_EQ(outcome.status, 2) << known << ": " << outcome.output;
    EXPECT_THAT(outcome.output, HasSubstr("--known")) << known;
  }
}

TEST_F(GmawIdentTool, AFailedRunLeavesThePreviousModelAsItWas) {
  WriteFileAtomically(Path("m.json"), "previous model\n");
  WriteFileAtomically(Path("r.html"), "previous report\n");
  const Outcome outcome = Run("'" + kIdentToolLog + "' " + kKnown + " -o '" + Path("m.json") +
                              "' --report '" + Path("r.html") + "' --max-iterations 1");
  EXPECT_EQ(outcome.status, 3);
  EXPECT_EQ(ReadFile(Path("m.json")), "previous model\n");
  EXPECT_EQ(ReadFile(Path("r.html")), "previous report\n");
}

TEST_F(GmawIdentTool, RefusesAnOutputThatIsOneOfItsLogsUnderAnyName) {
  const std::string log = Path("log.csv");
  WriteFileAtomically(log, ReadFile(kIdentToolLog));
  std::filesystem::create_hard_link(log, Path("same-log.csv"));
  for (const std::string& output : {log, Path("same-log.csv")}) {
    for (const std::string& option : {"-o '" + output + "'",
                                      "-o '" + Path("m.json") + "' --report '" + output + "'"}) {
      const Outcome outcome = Run("'" + log + "' " + kKnown + " " + option);
      EXPECT_EQ(outcome.status, 2) << option;
      EXPECT_THAT(outcome.output, HasSubstr("also an input")) << outcome.output;
    }
  }
  EXPECT_EQ(ReadFile(log), ReadFile(kIdentToolLog));
  EXPECT_FALSE(std::filesystem::exists(Path("m.json")));
}

// An acquisition system's export: ';' between fields, decimal commas,
// milliseconds and kiloamperes, its own column names.
void WriteExport(const WeldLog& log, const std::string& path) {
  std::ostringstream out;
  out.precision(17);
  out << "Time [ms];Source [V];Current [kA];Voltage [V]\n";
  const auto comma = [](double value) {
    std::ostringstream s;
    s.precision(17);
    s << value;
    std::string text = s.str();
    std::replace(text.begin(), text.end(), '.', ',');
    return text;
  };
  for (std::size_t k = 0; k < log.size(); ++k) {
    out << comma(log.time_s[k] * 1e3) << ';' << comma(log.e_w_V[k]) << ';'
        << comma(log.i_w_A[k] * 1e-3) << ';' << comma(log.u_arc_V[k]) << '\n';
  }
  WriteFileAtomically(path, out.str());
}

TEST_F(GmawIdentTool, AnExportInAnotherDialectGivesTheSameModel) {
  const std::string log = SimulatedLog("log.csv", 0.5);
  WriteExport(ReadWeldLog(log), Path("export.csv"));
  ASSERT_EQ(Run("'" + log + "' " + kKnown + " -o '" + Path("a.json") + "' --quiet").status, 0);
  const Outcome outcome =
      Run("'" + Path("export.csv") + "' " + kKnown + " -o '" + Path("b.json") +
          "' --quiet --columns 'time=Time [ms],ew=Source [V],iw=Current [kA],uarc=Voltage [V]'"
          " --units time=ms,iw=kA");
  ASSERT_EQ(outcome.status, 0) << outcome.output;
  const CircuitModel a = ReadCircuitModel(Path("a.json"));
  const CircuitModel b = ReadCircuitModel(Path("b.json"));
  // The unit conversions round in the last digit of each sample.
  constexpr double kSame = 1e-9;
  EXPECT_NEAR(b.arc.R_arc_ohm / a.arc.R_arc_ohm, 1.0, kSame);
  EXPECT_NEAR(b.arc.E_ac_V / a.arc.E_ac_V, 1.0, kSame);
  EXPECT_NEAR(b.short_circuit.R1_ohm / a.short_circuit.R1_ohm, 1.0, kSame);
  EXPECT_NEAR(b.short_circuit.C_F / a.short_circuit.C_F, 1.0, kSame);
}

TEST_F(GmawIdentTool, LInMillihenriesTypedAsHenriesIsExit3WithoutAModelUnlessAccepted) {
  const std::string known = "--known L_H=0.18,RL_ohm=0.016";
  const Outcome refused = Run("'" + kIdentToolLog + "' " + known + " -o '" + Path("m.json") + "'");
  EXPECT_EQ(refused.status, 3) << refused.output;
  EXPECT_THAT(refused.output, HasSubstr("mH typed as H"));
  EXPECT_FALSE(std::filesystem::exists(Path("m.json")));
  const Outcome accepted =
      Run("'" + kIdentToolLog + "' " + known + " -o '" + Path("m.json") + "' --accept-poor-fit");
  ASSERT_EQ(accepted.status, 0) << accepted.output;
  const std::string model = ReadFile(Path("m.json"));
  EXPECT_THAT(model, HasSubstr("\"usable\": false"));
  EXPECT_THAT(model, HasSubstr("\"accepted\": true"));
}

// A welding monitor's export of the same weld: U and I only, time printed
// with three digits (it repeats at 50 kHz), its own names.
TEST_F(GmawIdentTool, AMonitorsExportWithTheRateAndTheSourceVoltageGivenGivesTheSameModel) {
  const std::string log = SimulatedLog("log.csv", 0.5);
  const WeldLog weld = ReadWeldLog(log);
  std::string text = "Device,Monitor\n\nTime [s],U [V],I [A]\n";
  char row[128];
  for (std::size_t k = 0; k < weld.size(); ++k) {
    std::snprintf(row, sizeof row, "%.2e,%.17g,%.17g\n", weld.time_s[k], weld.u_arc_V[k],
                  weld.i_w_A[k]);
    text += row;
  }
  WriteFileAtomically(Path("monitor.csv"), text);
  ASSERT_EQ(Run("'" + log + "' " + kKnown + " -o '" + Path("a.json") + "' --quiet").status, 0);
  const Outcome without_rate =
      Run("'" + Path("monitor.csv") + "' " + kKnown + " -o '" + Path("b.json") + "' --e-w-V 21.1");
  EXPECT_EQ(without_rate.status, 2);
  EXPECT_THAT(without_rate.output, HasSubstr("--rate-Hz"));
  const Outcome outcome = Run("'" + Path("monitor.csv") + "' " + kKnown + " -o '" +
                              Path("b.json") + "' --quiet --rate-Hz 50000 --e-w-V 21.1");
  ASSERT_EQ(outcome.status, 0) << outcome.output;
  const CircuitModel a = ReadCircuitModel(Path("a.json"));
  const CircuitModel b = ReadCircuitModel(Path("b.json"));
  // The rebuilt time is k / rate to the last bit of the simulator's.
  constexpr double kSame = 1e-9;
  EXPECT_NEAR(b.arc.E_ac_V / a.arc.E_ac_V, 1.0, kSame);
  EXPECT_NEAR(b.short_circuit.R1_ohm / a.short_circuit.R1_ohm, 1.0, kSame);
}

TEST_F(GmawIdentTool, UnitsThatContradictTheHeaderAreBadInput) {
  const Outcome outcome = Run("'" + kIdentToolLog + "' " + kKnown + " -o '" + Path("m.json") +
                              "' --units time=ms");
  EXPECT_EQ(outcome.status, 2);
  EXPECT_THAT(outcome.output, HasSubstr("'t_s' is in s by its name, but --units time=ms"));
}

// Three logs of a procedure: the short circuit of
// testing::FastCapacitorCircuit, the arc's E_ac rising with the wire feed;
// the set-point in each log's metadata unless `with_line` is false.
std::vector<std::string> IdentToolProcedureLogs(const std::filesystem::path& dir, bool with_line) {
  std::vector<std::string> paths;
  std::uint64_t seed = 81;
  for (const double s : {4.0, 7.0, 10.0}) {
    CircuitModel model = testing::FastCapacitorCircuit();
    model.arc.E_ac_V = 14.0 + 0.4 * (s - 7.0);
    ProcessSimulationOptions options;
    options.duration_s = 0.3;
    options.seed = seed++;
    options.acquisition.rate_Hz = 50e3;
    if (with_line) options.set_point = SetPoint{SetPointVariable::kWireFeedSpeed, s};
    const std::string path = (dir / (std::string(with_line ? "wfs-" : "bare-") + std::to_string(static_cast<int>(s)) + ".csv")).string();
    WriteWeldLog(path, SimulateProcess(model, options).log);
    paths.push_back(path);
  }
  return paths;
}

TEST_F(GmawIdentTool, LogsAtThreeSetPointsGiveAFamilyAndItsReport) {
  const std::vector<std::string> logs = IdentToolProcedureLogs(dir(), true);
  const Outcome outcome = Run("'" + logs[0] + "' '" + logs[1] + "' '" + logs[2] + "' " + kKnown +
                              " -o '" + Path("m.json") + "' --report '" + Path("r.html") + "'");
  ASSERT_EQ(outcome.status, 0) << outcome.output;
  EXPECT_THAT(outcome.output, HasSubstr("operating point 7 m/min"));
  EXPECT_THAT(outcome.output, HasSubstr("shared short-circuit parameters"));
  const std::optional<ModelFamily> family = ReadModelFamily(Path("m.json"));
  ASSERT_TRUE(family.has_value());
  EXPECT_EQ(family->points.size(), 3u);
  const nlohmann::json json = nlohmann::json::parse(ReadFile(Path("m.json")));
  EXPECT_EQ(json["set_point"]["value"], 7.0);
  EXPECT_EQ(json["sources"].size(), 3u);
  const std::string report = ReadFile(Path("r.html"));
  EXPECT_THAT(report, HasSubstr("Across the welding procedure"));
  EXPECT_THAT(report, HasSubstr("E_ac_V against the set-point"));
  EXPECT_THAT(report, HasSubstr("The shared-parameters tests"));
}

TEST_F(GmawIdentTool, ALogAtOneSetPointNamesItInTheModel) {
  const std::vector<std::string> logs = IdentToolProcedureLogs(dir(), false);
  const Outcome outcome = Run("'" + logs[0] + "' " + kKnown + " -o '" + Path("m.json") +
                              "' --quiet --set-point '4 m/min'");
  ASSERT_EQ(outcome.status, 0) << outcome.output;
  const nlohmann::json json = nlohmann::json::parse(ReadFile(Path("m.json")));
  EXPECT_EQ(json["set_point"]["value"], 4.0);
  EXPECT_EQ(json["set_point"]["unit"], "m/min");
  EXPECT_FALSE(json.contains("operating_points"));
}

TEST_F(GmawIdentTool, SetPointsThatDisagreeOrMixVariablesAreBadInputNamingTheLogs) {
  const std::vector<std::string> logs = IdentToolProcedureLogs(dir(), true);
  const Outcome disagrees = Run("'" + logs[0] + "' " + kKnown + " -o '" + Path("m.json") +
                                "' --set-point '" + logs[0] + "=6.5 m/min'");
  EXPECT_EQ(disagrees.status, 2) << disagrees.output;
  EXPECT_THAT(disagrees.output, HasSubstr(logs[0]));
  EXPECT_THAT(disagrees.output, HasSubstr("6.5 m/min"));
  const std::vector<std::string> bare = {IdentToolProcedureLogs(dir(), false)[1]};
  const Outcome mixed = Run("'" + logs[0] + "' '" + bare[0] + "' " + kKnown + " -o '" +
                            Path("m.json") + "' --set-point '21.5 V'");
  EXPECT_EQ(mixed.status, 2) << mixed.output;
  EXPECT_THAT(mixed.output, HasSubstr(logs[0]));
  EXPECT_THAT(mixed.output, HasSubstr(bare[0]));
  EXPECT_FALSE(std::filesystem::exists(Path("m.json")));
}

TEST_F(GmawIdentTool, AFamilysValidationLogIsScoredAtItsSetPointInsideTheRange) {
  const std::vector<std::string> logs = IdentToolProcedureLogs(dir(), true);
  const std::string fit = "'" + logs[0] + "' '" + logs[2] + "' " + kKnown + " -o '" + Path("m.json") + "'";
  const Outcome outside = Run(fit + " --validate '" + logs[1] + "' --set-point '" + logs[1] +
                              "=7 m/min' --validate '" + kIdentToolLog + "' --set-point '12 m/min'");
  EXPECT_EQ(outside.status, 2) << outside.output;
  EXPECT_THAT(outside.output, HasSubstr("outside the logs' range [4 m/min, 10 m/min]"));
  const Outcome inside = Run(fit + " --quiet --validate '" + logs[1] + "'");
  ASSERT_EQ(inside.status, 0) << inside.output;
  const nlohmann::json json = nlohmann::json::parse(ReadFile(Path("m.json")));
  ASSERT_EQ(json["validation"].size(), 1u);
  EXPECT_EQ(json["operating_points"]["range"], nlohmann::json::array({4.0, 10.0}));
}

}  // namespace
}  // namespace gmaw
