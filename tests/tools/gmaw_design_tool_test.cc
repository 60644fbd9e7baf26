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
