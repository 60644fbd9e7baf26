// gmaw-design on a model over the set-point (model.json's
// "operating_points"), run as a process: the gain schedule's design.json,
// and --grid's refusals with exit status 2 before anything is designed.

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "gmaw/core/file_io.h"
#include "gmaw/core/json_file.h"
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
