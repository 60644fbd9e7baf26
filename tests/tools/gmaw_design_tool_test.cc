// gmaw-design run as a process: the files it writes, the exit statuses of
// INTERFACES.md, and outputs left as they were when it fails.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "gmaw/core/file_io.h"
#include "gmaw/core/output_files.h"
#include "gmaw/core/json_file.h"
#include "testing/scratch_dir.h"
#include "testing/data_dir.h"

namespace gmaw {
namespace {

using testing::kData;

class GmawDesignTool : public testing::ScratchDirTest {
 protected:
  GmawDesignTool() : ScratchDirTest("gmaw-design-tool") {}

  // Runs gmaw-design with `arguments`; its stdout and stderr go to files.
  int Run(const std::string& arguments) const {
    return testing::RunShell("'" + testing::BinDir() + "/gmaw-design' " + arguments + " > '" +
                             Path("stdout") + "' 2> '" + Path("stderr") + "'");
  }
  std::string Stdout() const { return ReadFile(Path("stdout")); }
  std::string Stderr() const { return ReadFile(Path("stderr")); }

  // A copy of a data file with one text replaced.
  std::string Edited(const std::string& data_file, const std::string& from,
                     const std::string& to) const {
    std::string text = ReadFile(kData + data_file);
    const std::size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
    const std::string path = Path("edited-" + data_file);
    WriteFileAtomically(path, text);
    return path;
  }
};

const std::string kPaper = "--model '" + kData + "model-paper.json' --spec '" + kData +
                           "spec-paper.json' --no-robustness";

TEST_F(GmawDesignTool, DesignsThePapersControllerAndWritesTheSameBytesTwice) {
  ASSERT_EQ(Run(kPaper + " -o '" + Path("a.json") + "'"), 0) << Stderr();
  ASSERT_EQ(Run(kPaper + " -o '" + Path("b.json") + "'"), 0) << Stderr();
  const std::string a = ReadFile(Path("a.json"));
  EXPECT_EQ(a, ReadFile(Path("b.json")));
  const JsonDocument doc = JsonDocument::Parse(a, "a.json");
  EXPECT_EQ(doc.json().at("schema"), "gmaw-design/1");
  EXPECT_TRUE(doc.json().at("meets_spec").get<bool>());
  EXPECT_NE(Stdout().find("meets the spec"), std::string::npos) << Stdout();
}

TEST_F(GmawDesignTool, ExitsTwoNamingTheJsonPathAndLeavesThePreviousDesign) {
  WriteFileAtomically(Path("design.json"), "previous\n");
  const std::string model = Edited("model-paper.json", "\"C_F\": 2.0", "\"C_F\": \"2000 mF\"");
  EXPECT_EQ(Run("--model '" + model + "' --spec '" + kData + "spec-paper.json' -o '" +
                Path("design.json") + "'"),
            2);
  EXPECT_NE(Stderr().find("$.short_circuit.parameters.C_F"), std::string::npos) << Stderr();
  EXPECT_EQ(ReadFile(Path("design.json")), "previous\n");
}

TEST_F(GmawDesignTool, ExitsTwoOnASpecInOtherUnits) {
  const std::string spec = Edited("spec-paper.json", "\"ramp_A_per_s\":  60000",
                                  "\"ramp_A_per_ms\": 60");
  EXPECT_EQ(Run("--model '" + kData + "model-paper.json' --spec '" + spec + "' -o '" +
                Path("design.json") + "'"),
            2);
  EXPECT_NE(Stderr().find("$.short_circuit"), std::string::npos) << Stderr();
  EXPECT_FALSE(std::filesystem::exists(Path("design.json")));
}

TEST_F(GmawDesignTool, AMissedDesignExitsThreeWritingNothingUnlessAllowed) {
  // A microsecond: beyond any rate the search may name.
  const std::string spec =
      Edited("spec-paper.json", "\"settling_time_s\": 125e-6", "\"settling_time_s\": 1e-6");
  WriteFileAtomically(Path("design.json"), "previous\n");
  WriteFileAtomically(Path("report.html"), "previous report\n");
  const std::string design = "--model '" + kData + "model-paper.json' --spec '" + spec +
                             "' --no-robustness -o '" + Path("design.json") + "' --report '" +
                             Path("report.html") + "'";
  EXPECT_EQ(Run(design), 3);
  EXPECT_NE(Stderr().find("not usable"), std::string::npos) << Stderr();
  EXPECT_EQ(ReadFile(Path("design.json")), "previous\n");
  EXPECT_EQ(ReadFile(Path("report.html")), "previous report\n");

  EXPECT_EQ(Run(design + " --allow-miss"), 0) << Stderr();
  const JsonDocument doc = JsonDocument::Load(Path("design.json"));
  EXPECT_FALSE(doc.json().at("meets_spec").get<bool>());
  EXPECT_FALSE(doc.json().at("short_circuit").at("meets_spec").get<bool>());
  EXPECT_TRUE(doc.json().at("short_circuit").contains("fastest_settling_time_s"));
}

TEST_F(GmawDesignTool, AReportThatCannotBeWrittenLeavesTheDesignAsItWas) {
  WriteFileAtomically(Path("design.json"), "previous\n");
  EXPECT_EQ(Run(kPaper + " -o '" + Path("design.json") + "' --report '" +
                Path("missing-dir/r.html") + "'"),
            2);
  EXPECT_NE(Stderr().find("missing-dir"), std::string::npos) << Stderr();
  EXPECT_EQ(ReadFile(Path("design.json")), "previous\n");
}

TEST_F(GmawDesignTool, RefusesAnOutputThatIsItsModelBeforeAnyWork) {
  const std::string model = Path("model.json");
  WriteFileAtomically(model, ReadFile(kData + "model-paper.json"));
  EXPECT_EQ(Run("--model '" + model + "' --spec '" + kData + "spec-paper.json' -o '" + model +
                "'"),
            2);
  EXPECT_NE(Stderr().find("also an input"), std::string::npos) << Stderr();
  EXPECT_EQ(ReadFile(model), ReadFile(kData + "model-paper.json"));
}

TEST_F(GmawDesignTool, EvaluatesThePapersGainsAsJsonAndExitsThreeUnlessAMissIsAllowed) {
  const std::string evaluate = kPaper + " --evaluate '" + kData + "gains-paper-5pct.json' --json";
  EXPECT_EQ(Run(evaluate), 3);
  const JsonDocument doc = JsonDocument::Parse(Stdout(), "stdout");
  EXPECT_EQ(doc.json().at("schema"), "gmaw-evaluation/1");
  EXPECT_FALSE(doc.json().at("short_circuit").at("discrete").at("stable").get<bool>());
  EXPECT_EQ(Run(evaluate + " --allow-miss"), 0);
}

TEST_F(GmawDesignTool, AnswersHelpAndVersion) {
  EXPECT_EQ(Run("--help"), 0);
  EXPECT_NE(Stdout().find("--evaluate"), std::string::npos);
  EXPECT_EQ(Run("--version"), 0);
  EXPECT_NE(Stdout().find("gmaw-design"), std::string::npos);
}

}  // namespace
}  // namespace gmaw

namespace gmaw {
namespace {

// gmaw-design --from-logs on a PRBS log that gmaw-sim writes: 0.6 s at
// 100 kHz, E_W = 21.1 V +/- 3 V with a 3-sample clock, 3 A of noise.
class GmawDesignVrftTool : public testing::ScratchDirTest {
 protected:
  GmawDesignVrftTool() : ScratchDirTest("gmaw-design-vrft-tool") {}
  int Run(const std::string& tool, const std::string& arguments) const {
    return testing::RunShell("'" + testing::BinDir() + "/" + tool + "' " + arguments + " > '" +
                             Path("stdout") + "' 2> '" + Path("stderr") + "'");
  }
  std::string Stdout() const { return ReadFile(Path("stdout")); }
  std::string Stderr() const { return ReadFile(Path("stderr")); }
  std::string PrbsLog(int seed, double duration_s) const {
    const std::string path = Path("prbs" + std::to_string(seed) + ".csv");
    EXPECT_EQ(Run("gmaw-sim", "--model '" + testing::kData +
                                  "model-paper.json' --e-w-V 21.1 --excitation prbs "
                                  "--amplitude-V 3 --band-high-Hz 14000 --rate-Hz 100000 "
                                  "--current-noise-A 3 --duration-s " +
                                  std::to_string(duration_s) + " --seed " + std::to_string(seed) +
                                  " -o '" + path + "'"),
              0)
        << Stderr();
    return path;
  }
  const std::string spec = "--spec '" + testing::kData + "spec-paper.json'";
};

TEST_F(GmawDesignVrftTool, WritesAVrftFileWithoutAModelThatCodegenRefuses) {
  const std::string log = PrbsLog(1, 0.6);
  ASSERT_EQ(Run("gmaw-design", "--from-logs '" + log + "' " + spec + " -o '" + Path("v.json") +
                                   "' --allow-miss"),
            0)
      << Stderr();
  const JsonDocument doc = JsonDocument::Load(Path("v.json"));
  EXPECT_EQ(doc.json().at("schema"), "gmaw-vrft/1");
  EXPECT_EQ(doc.json().at("method"), "vrft");
  EXPECT_GT(doc.json().at("short_circuit").at("gains").at("Kp").get<double>(), 0);
  EXPECT_EQ(doc.json().at("vrft").at("arc").at("estimator"), "output-error");
  // Nothing verified these gains on a model of the machine.
  EXPECT_EQ(Run("gmaw-codegen", "--design '" + Path("v.json") + "' --firmware '" +
                                    Path("fw") + "'"),
            2);
}

TEST_F(GmawDesignVrftTool, WithAModelWritesAVerifiedDesignThatSaysMethodVrftWithTheModelBasedBeside) {
  const std::string log = PrbsLog(2, 0.6);
  ASSERT_EQ(Run("gmaw-design", "--from-logs '" + log + "' " + spec + " --model '" +
                                   testing::kData + "model-paper.json' --no-robustness -o '" +
                                   Path("d.json") + "' --allow-miss --report '" +
                                   Path("r.html") + "'"),
            0)
      << Stderr();
  const JsonDocument doc = JsonDocument::Load(Path("d.json"));
  EXPECT_EQ(doc.json().at("schema"), "gmaw-design/1");
  EXPECT_EQ(doc.json().at("method"), "vrft");
  EXPECT_EQ(doc.json().at("arc").at("method"), "vrft (output-error)");
  EXPECT_TRUE(doc.json().at("vrft").at("model_based").contains("arc"));
  const std::string report = ReadFile(Path("r.html"));
  EXPECT_NE(report.find("Data-driven design (VRFT)"), std::string::npos);
  EXPECT_NE(report.find("model-based"), std::string::npos);
}

TEST_F(GmawDesignVrftTool, RefusesTheLeastSquaresEstimateForItsBias) {
  const std::string log = PrbsLog(3, 0.6);
  EXPECT_EQ(Run("gmaw-design", "--from-logs '" + log + "' " + spec +
                                   " --estimator least-squares -o '" + Path("ls.json") + "'"),
            3);
  EXPECT_NE(Stdout().find("least squares is biased"), std::string::npos) << Stdout();
  EXPECT_FALSE(std::filesystem::exists(Path("ls.json")));
}

TEST_F(GmawDesignVrftTool, RefusesALogWithoutEwNamingIt) {
  const std::string log = PrbsLog(4, 0.2);
  std::string text = ReadFile(log);
  // Drop the e_w_V column (the second: t_s,e_w_V,i_w_A,u_arc_V) from
  // every line that is not a comment.
  std::string out;
  std::size_t at = 0;
  while (at < text.size()) {
    std::size_t end = text.find('\n', at);
    if (end == std::string::npos) end = text.size();
    std::string line = text.substr(at, end - at);
    if (!line.empty() && line[0] != '#') {
      const std::size_t first = line.find(',');
      const std::size_t second = line.find(',', first + 1);
      if (first != std::string::npos && second != std::string::npos)
        line.erase(first, second - first);
    }
    out += line + "\n";
    at = end + 1;
  }
  ASSERT_NE(out.find("\nt_s,i_w_A,u_arc_V\n"), std::string::npos);
  WriteFileAtomically(Path("no-ew.csv"), out);
  // The columns the reader finds decide: a log without E_W is refused with
  // its name, exit 2.
  const int status = Run("gmaw-design", "--from-logs '" + Path("no-ew.csv") + "' " + spec +
                                            " -o '" + Path("x.json") + "'");
  EXPECT_EQ(status, 2) << Stderr();
  EXPECT_NE(Stderr().find("no-ew.csv"), std::string::npos) << Stderr();
  EXPECT_FALSE(std::filesystem::exists(Path("x.json")));
}

TEST_F(GmawDesignVrftTool, PlansTheExperimentFromTheCovariance) {
  const std::string log = PrbsLog(5, 0.6);
  ASSERT_EQ(Run("gmaw-design", "--from-logs '" + log + "' " + spec +
                                   " --plan-experiment --precision 0.01"),
            0)
      << Stderr();
  EXPECT_NE(Stdout().find("1 % on Kp needs"), std::string::npos) << Stdout();
  EXPECT_NE(Stdout().find("a clock of 3 samples"), std::string::npos) << Stdout();
}

}  // namespace
}  // namespace gmaw
