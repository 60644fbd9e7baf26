// gmaw-metrics' command line: the parser without a process, the run on
// logs written in other dialects, then the built tool's exit statuses.

#include "gmaw_metrics_cli.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "gmaw/core/file_io.h"
#include "gmaw/core/output_files.h"
#include "gmaw/core/json_file.h"
#include "gmaw/log/weld_log.h"
#include "testing/parse_tool_options.h"
#include "testing/scratch_dir.h"
#include "testing/synthetic_weld_log.h"

namespace gmaw {
namespace {

using ::testing::HasSubstr;

MetricsToolOptions ParseMetrics(std::vector<std::string> args) {
  return testing::ParseToolOptions<MetricsToolOptions>("gmaw-metrics", AddMetricsOptions, std::move(args));
}

class GmawMetricsRun : public testing::ScratchDirTest {
 protected:
  GmawMetricsRun() : ScratchDirTest("gmaw-metrics-cli") {}

  // A synthetic weld in gmaw's own format.
  std::string WriteSyntheticLog(const char* name, std::uint64_t seed) const {
    testing::SyntheticWeldOptions options;
    options.seed = seed;
    options.duration_s = 0.5;
    options.current_noise_sd_A = 2;
    options.voltage_noise_sd_V = 0.25;
    WeldLog log = testing::MakeSyntheticWeldLog(options).log;
    const std::string path = Path(name);
    WriteWeldLog(path, log);
    return path;
  }
};

// The built tool's exit status; its stderr goes to `err` if given.
int RunBuiltTool(const std::string& arguments, std::string* err = nullptr) {
  const std::string err_path = std::filesystem::temp_directory_path() /
                               ("gmaw-metrics-err-" + std::to_string(::getpid()));
  const int status = testing::RunShell("'" + testing::BinDir() + "/gmaw-metrics' " + arguments +
                                       " > /dev/null 2> '" + err_path + "'");
  if (err != nullptr) *err = ReadFile(err_path);
  std::filesystem::remove(err_path);
  return status;
}

const std::string kSampleLog = std::string(GMAW_SOURCE_DIR) + "/data/openloop-paper.csv";

TEST(GmawMetricsCli, DefaultsToThePapersThresholdAndTheTable) {
  const MetricsToolOptions options = ParseMetrics({kSampleLog, kSampleLog});
  EXPECT_EQ(options.log_paths, (std::vector<std::string>{kSampleLog, kSampleLog}));
  EXPECT_FALSE(options.json);
  EXPECT_EQ(options.segmentation.threshold_V, 14.4);
}

TEST(GmawMetricsCli, TakesJsonThresholdColumnsAndUnits) {
  const MetricsToolOptions options =
      ParseMetrics({kSampleLog, "--json", "--threshold-V", "12.5", "--columns",
             "time=Time [s],uarc=Voltage [V],iw=Current [A]", "--units", "iw=kA"});
  EXPECT_TRUE(options.json);
  EXPECT_EQ(options.segmentation.threshold_V, 12.5);
  EXPECT_EQ(options.columns, "time=Time [s],uarc=Voltage [V],iw=Current [A]");
  EXPECT_EQ(options.units, "iw=kA");
}

TEST(GmawMetricsCli, RefusesANegativeThresholdAndNoLog) {
  EXPECT_THROW(ParseMetrics({kSampleLog, "--threshold-V", "-1"}), CLI::ValidationError);
  EXPECT_THROW(ParseMetrics({}), CLI::RequiredError);
  EXPECT_THROW(ParseMetrics({"absent.csv"}), CLI::ValidationError);
}

TEST(GmawMetricsCli, RefusesAThresholdThatIsNotAFiniteVoltageInItsRangeSayingTheRange) {
  for (const char* bad : {"nan", "NaN", "inf", "-inf", "0", "-14.4", "1e3", "14.4V"}) {
    try {
      ParseMetrics({kSampleLog, "--threshold-V", bad});
      ADD_FAILURE() << bad << " was taken";
    } catch (const CLI::ValidationError& error) {
      EXPECT_THAT(error.what(), HasSubstr("--threshold-V")) << bad;
      EXPECT_THAT(error.what(), HasSubstr("(0, 100] V")) << bad;
    }
  }
  EXPECT_EQ(ParseMetrics({kSampleLog, "--threshold-V", "100"}).segmentation.threshold_V, 100.0);
}

TEST_F(GmawMetricsRun, WarnsOfGapsOnStderrAndInTheJson) {
  WeldLog log = ReadWeldLog(WriteSyntheticLog("gapped.csv", 5));
  {
    std::vector<double> t = log.time_s.ToVector();
    for (std::size_t k = log.size() / 2; k < log.size(); ++k) t[k] += 3e-3;
    log.time_s = t;
  }
  MetricsToolOptions options;
  options.log_paths = {Path("gapped.csv")};
  WriteWeldLog(options.log_paths[0], log);
  options.json = true;
  std::ostringstream out, err;
  EXPECT_EQ(RunMetrics(options, out, err), kExitOk);
  EXPECT_THAT(err.str(), HasSubstr("gmaw-metrics: warning: " + options.log_paths[0] +
                                   ": 1 gap(s) in the time column"));
  const auto warnings = JsonDocument::Parse(out.str(), "stdout").json()["logs"][0]["warnings"];
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_EQ(warnings[0]["kind"], "sampling_gaps");
}

TEST_F(GmawMetricsRun, TheBuiltToolExitsTwoForAnInvertedCurrentAFifoAndANanThreshold) {
  WeldLog log = ReadWeldLog(WriteSyntheticLog("inverted.csv", 6));
  log.i_w_A.Apply([](double i) { return -i; });
  WriteWeldLog(Path("inverted.csv"), log);
  std::string err;
  EXPECT_EQ(RunBuiltTool("'" + Path("inverted.csv") + "'", &err), kExitBadInput);
  EXPECT_THAT(err, HasSubstr(Path("inverted.csv") + ": the current channel looks inverted"));

  const std::string fifo = Path("no-writer.csv");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_EQ(RunBuiltTool("'" + fifo + "'", &err), kExitBadInput);
  EXPECT_THAT(err, HasSubstr(fifo + ": a FIFO"));

  EXPECT_EQ(RunBuiltTool("--threshold-V nan '" + kSampleLog + "'", &err), kExitBadInput);
  EXPECT_THAT(err, HasSubstr("(0, 100] V"));
}

// A log too large for the memory the tool may take (an address-space limit
// stands in for a small machine, and the sample log reads within it): exit
// 1 naming the file and what its columns take, not a bare std::bad_alloc.
// The log is sparse: its first rows are a weld's, its 2 GB the size the
// reader sizes its columns for.
TEST_F(GmawMetricsRun, ALogBeyondTheMachinesMemoryExitsOneNamingTheFile) {
  constexpr const char* kAddressSpaceLimit_kB = "400000";
  std::string head = ReadFile(kSampleLog).substr(0, 65536);
  head.erase(head.rfind('\n') + 1);
  const std::string huge = Path("huge.csv");
  WriteFileAtomically(huge, head);
  std::filesystem::resize_file(huge, std::uintmax_t{2} << 30);
  const std::string err_path = Path("err.txt");
  const auto run = [&](const std::string& log) {
    return testing::RunShell(std::string("ulimit -v ") + kAddressSpaceLimit_kB + "; '" +
                             testing::BinDir() + "/gmaw-metrics' '" + log + "' > /dev/null 2> '" +
                             err_path + "'");
  };
  ASSERT_EQ(run(kSampleLog), kExitOk) << ReadFile(err_path);
  EXPECT_EQ(run(huge), kExitFailure);
  EXPECT_THAT(ReadFile(err_path), HasSubstr(huge + ": out of memory reading this 2.15 GB log"));
}

TEST_F(GmawMetricsRun, WritesOneJsonEntryPerLogInOrder) {
  MetricsToolOptions options;
  options.log_paths = {WriteSyntheticLog("first.csv", 1), WriteSyntheticLog("second.csv", 2)};
  options.json = true;
  std::ostringstream out, err;
  EXPECT_EQ(RunMetrics(options, out, err), kExitOk);
  const JsonDocument document = JsonDocument::Parse(out.str(), "stdout");
  document.root().RequireSchema("gmaw-metrics/1");
  ASSERT_EQ(document.json()["logs"].size(), 2u);
  EXPECT_EQ(document.json()["logs"][0]["path"], options.log_paths[0]);
  EXPECT_EQ(document.json()["logs"][1]["path"], options.log_paths[1]);
  EXPECT_GT(document.json()["logs"][1]["cycles"].get<int>(), 10);
  EXPECT_TRUE(err.str().empty());
}

TEST_F(GmawMetricsRun, MeasuresAnAcquisitionExportAsItMeasuresTheSameWeldInGmawsFormat) {
  const std::string own = WriteSyntheticLog("own.csv", 3);
  const WeldLog log = ReadWeldLog(own);
  // The same samples as a scope exports them: `;`, decimal commas, time in
  // ms, current in kA, names with spaces and brackets, an extra column.
  std::string scope = "\"Time [ms]\";Channel 3;\"Voltage [V]\";\"Current\"\n";
  char row[160];
  for (std::size_t k = 0; k < log.size(); ++k) {
    std::snprintf(row, sizeof row, "%.17g;0;%.17g;%.17g\n", log.time_s[k] * 1e3,
                  log.u_arc_V[k], log.i_w_A[k] * 1e-3);
    std::string text = row;
    std::replace(text.begin(), text.end(), '.', ',');
    scope += text;
  }
  const std::string exported = Path("scope.csv");
  WriteFileAtomically(exported, scope);
  MetricsToolOptions options;
  options.log_paths = {exported};
  options.columns = "time=Time [ms],uarc=Voltage [V],iw=Current";
  options.units = "iw=kA";
  std::ostringstream out, err;
  ASSERT_EQ(RunMetrics(options, out, err), kExitOk) << err.str();
  const auto expected = WeldMetricsToJson(MeasureWeldLogs({own}, {}, {}).front());
  options.json = true;
  std::ostringstream json;
  ASSERT_EQ(RunMetrics(options, json, err), kExitOk);
  const auto scope_logs = JsonDocument::Parse(json.str(), "scope").json()["logs"];
  // ms and kA convert with one rounding each: a relative 1e-15 per
  // sample, far below what the measures resolve.
  constexpr double kUnitRoundoff = 1e-9;
  for (const char* key : {"didt_sc_A_per_ms", "didt_arc_A_per_ms", "i_rms_A", "u_rms_V",
                          "t_arc_mean_ms", "t_sc_mean_ms", "ivcc"}) {
    const double value = expected[key].get<double>();
    EXPECT_NEAR(scope_logs[0][key].get<double>(), value, kUnitRoundoff * std::abs(value)) << key;
  }
  EXPECT_EQ(scope_logs[0]["cycles"].get<int>(), expected["cycles"].get<int>());
  EXPECT_THAT(out.str(), HasSubstr("scope.csv"));  // the table names the log
}

TEST_F(GmawMetricsRun, ExitsThreeNamingALogWithoutACompleteCycle) {
  const std::string path = Path("arc-only.csv");
  WriteFileAtomically(path, "t_s,i_w_A,u_arc_V\n0,150,24\n2e-05,150,24\n4e-05,151,24\n");
  MetricsToolOptions options;
  options.log_paths = {path};
  std::ostringstream out, err;
  EXPECT_EQ(RunMetrics(options, out, err), kExitUnusableResult);
  EXPECT_THAT(err.str(), HasSubstr(path + ": no complete cycle"));
}

TEST_F(GmawMetricsRun, TheBuiltToolExitsTwoNamingTheLineOfABadRow) {
  const std::string path = Path("bad.csv");
  WriteFileAtomically(path, "t_s,i_w_A,u_arc_V\n0,150,24\n2e-05,1x0,24\n");
  std::string err;
  EXPECT_EQ(RunBuiltTool("'" + path + "'", &err), kExitBadInput);
  EXPECT_THAT(err, HasSubstr(path + ":3:8:"));
  EXPECT_EQ(RunBuiltTool("'" + Path("absent.csv") + "'"), kExitBadInput);
  EXPECT_EQ(RunBuiltTool("--columns time '" + WriteSyntheticLog("ok.csv", 4) + "'"),
            kExitBadInput);
}

TEST_F(GmawMetricsRun, TheBuiltToolMeasuresTheSampleLogAndAnswersHelpAndVersion) {
  EXPECT_EQ(RunBuiltTool("'" + std::string(GMAW_SOURCE_DIR) + "/data/openloop-paper.csv'"),
            kExitOk);
  EXPECT_EQ(RunBuiltTool("--help"), kExitOk);
  EXPECT_EQ(RunBuiltTool("--version"), kExitOk);
}

}  // namespace
}  // namespace gmaw
