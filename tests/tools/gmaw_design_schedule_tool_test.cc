// gmaw-design on a model over the set-point (model.json's
// "operating_points"), run as a process: the gain schedule's design.json,
// and --grid's refusals with exit status 2 before anything is designed.

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "gmaw/core/file_io.h"
#include "gmaw/core/json_file.h"
#include "gmaw/core/output_files.h"
#include "testing/data_dir.h"
#include "testing/scratch_dir.h"

namespace gmaw {
namespace {

using testing::kData;

class GmawDesignScheduleTool : public testing::ScratchDirTest {
 protected:
  GmawDesignScheduleTool() : ScratchDirTest("gmaw-design-schedule-tool") {}

  int Run(const std::string& arguments) const {
    return testing::RunShell("'" + testing::BinDir() + "/gmaw-design' " + arguments + " > '" +
                             Path("stdout") + "' 2> '" + Path("stderr") + "'");
  }
  std::string Stderr() const { return ReadFile(Path("stderr")); }
};

// The sample procedure's family (4 to 10 m/min), without the Monte Carlo.
const std::string kScheduleFamily = "--model '" + kData + "procedure-family.json' --spec '" +
                                    kData + "spec-paper.json' --no-robustness";

TEST_F(GmawDesignScheduleTool, DesignsTheScheduleOnTheGridAsked) {
#if defined(GMAW_SANITIZER_BUILD)
  GTEST_SKIP() << "the schedule's design and verdict run under the sanitizers in "
                  "ScheduleOnThePaperFamily";
#endif
  ASSERT_EQ(Run(kScheduleFamily + " --grid 4,10 -o '" + Path("d.json") + "'"), 0) << Stderr();
  const JsonDocument doc = JsonDocument::Load(Path("d.json"));
  const nlohmann::json& j = doc.json();
  ASSERT_TRUE(j.contains("schedule"));
  const nlohmann::json& s = j.at("schedule");
  EXPECT_EQ(s.at("grid"), nlohmann::json::parse("[4.0, 10.0]"));
  EXPECT_EQ(s.at("unit"), "m/min");
  EXPECT_EQ(s.at("points").size(), 2u);
  EXPECT_EQ(s.at("between").size(), 3u);
  EXPECT_TRUE(s.at("ramp").at("meets_spec").get<bool>());
  EXPECT_TRUE(j.at("meets_spec").get<bool>());
  // 4 and 10 are as near the centre, 7: the top level is the first.
  EXPECT_EQ(j.at("controller"), s.at("points").at(0).at("controller"));
}

// The sample family with R_arc 0.5 ohm at 7 m/min and the paper's 0.088
// at both ends (a parabola): the grid 4, 10 interpolates the ends' gains
// over a middle they do not fit.
TEST_F(GmawDesignScheduleTool, ExitsThreeOnACheckBetweenThatMissesAndWritesItOnlyIfAllowed) {
#if defined(GMAW_SANITIZER_BUILD)
  GTEST_SKIP() << "the schedule's design and verdict run under the sanitizers in "
                  "ScheduleOnThePaperFamily";
#endif
  nlohmann::json family = nlohmann::json::parse(ReadFile(kData + "procedure-family.json"));
  auto& r_arc = family["operating_points"]["family"]["R_arc_ohm"];
  r_arc["coefficients"] = {0.5, 0.0, -0.412};
  family["operating_points"]["points"][1]["arc"]["parameters"]["R_arc_ohm"] = 0.5;
  family["operating_points"]["points"][1]["arc"]["ci95"]["R_arc_ohm"] = {0.5, 0.5};
  family["arc"]["parameters"]["R_arc_ohm"] = 0.5;
  const std::string path = Path("peaked-family.json");
  WriteFileAtomically(path, family.dump(2));
  const std::string run = "--model '" + path + "' --spec '" + kData +
                          "spec-paper.json' --no-robustness --grid 4,10 -o '" + Path("d.json") +
                          "'";
  EXPECT_EQ(Run(run), 3);
  EXPECT_NE(ReadFile(Path("stdout")).find("between 4 and 10 at 7: "), std::string::npos)
      << ReadFile(Path("stdout"));
  EXPECT_FALSE(std::filesystem::exists(Path("d.json")));
  EXPECT_EQ(Run(run + " --allow-miss"), 0) << Stderr();
  const JsonDocument doc = JsonDocument::Load(Path("d.json"));
  EXPECT_FALSE(doc.json().at("meets_spec").get<bool>());
  EXPECT_FALSE(doc.json().at("schedule").at("meets_spec").get<bool>());
  EXPECT_FALSE(doc.json().at("schedule").at("between").at(1).at("meets_spec").get<bool>());
}

TEST_F(GmawDesignScheduleTool, RefusesAGridOutsideTheFamilyOrNotAscendingWithExitTwo) {
  EXPECT_EQ(Run(kScheduleFamily + " --grid 3,7 -o '" + Path("d.json") + "'"), 2);
  EXPECT_NE(Stderr().find("--grid: set-point 3 m/min is outside the model family's range "
                          "[4, 10] m/min"),
            std::string::npos)
      << Stderr();
  EXPECT_EQ(Run(kScheduleFamily + " --grid 7,5 -o '" + Path("d.json") + "'"), 2);
  EXPECT_NE(Stderr().find("strictly ascending"), std::string::npos) << Stderr();
  EXPECT_EQ(Run(kScheduleFamily + " --grid 4,10.5 -o '" + Path("d.json") + "'"), 2);
  EXPECT_FALSE(std::filesystem::exists(Path("d.json")));
}

TEST_F(GmawDesignScheduleTool, RefusesAGridOnAModelAtOneSetPoint) {
  EXPECT_EQ(Run("--model '" + kData + "model-paper.json' --spec '" + kData +
                "spec-paper.json' --no-robustness --grid 4,7 -o '" + Path("d.json") + "'"),
            2);
  EXPECT_NE(Stderr().find("has no \"operating_points\""), std::string::npos) << Stderr();
  EXPECT_FALSE(std::filesystem::exists(Path("d.json")));
}

}  // namespace
}  // namespace gmaw
