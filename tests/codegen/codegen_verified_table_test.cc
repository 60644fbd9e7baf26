// gmaw-codegen emits only what was verified: the controller table of a
// design.json is made again from its gains and spec and must be the same
// number for number, or the design is refused with the first differing
// key and the header left as it was; and nothing is read or written
// outside the firmware tree, symbolic links resolved.

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "gmaw/codegen/gain_table_codegen.h"
#include "gmaw/core/errors.h"
#include "gmaw/core/file_io.h"
#include "gmaw/core/output_files.h"
#include "gmaw/core/json_file.h"
#include "testing/scratch_dir.h"

namespace gmaw {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

const std::string kVerifiedFixture =
    std::string(GMAW_SOURCE_DIR) + "/tests/golden/design-fixture-paper-5pct.json";

class VerifiedTableTest : public testing::ScratchDirTest {
 protected:
  VerifiedTableTest() : ScratchDirTest("codegen_verified") {}

  void SetUp() override {
    ScratchDirTest::SetUp();
    fs::create_directories(Path("fw/templates"));
    fs::create_directories(Path("fw/generated"));
    WriteFileAtomically(Path("fw/templates/gain_table.hpp.in"),
                        ReadFile(DefaultFirmwareDir() + "/templates/gain_table.hpp.in"));
    WriteFileAtomically(Path("fw/generated/gain_table.hpp"), kPrevious);
  }

  // The fixture with one change.
  std::string DesignWith(const std::function<void(nlohmann::ordered_json&)>& change) {
    nlohmann::ordered_json design = nlohmann::ordered_json::parse(ReadFile(kVerifiedFixture));
    change(design);
    const std::string path = Path("design.json");
    WriteFileAtomically(path, DumpJson(design));
    return path;
  }

  CodegenSummary Generate(const std::string& design, const std::string& firmware) {
    CodegenOptions options;
    options.design_path = design;
    options.firmware_dir = firmware;
    return GenerateGainTable(options);
  }

  std::string Header() { return ReadFile(Path("fw/generated/gain_table.hpp")); }

  static constexpr char kPrevious[] = "// the previous header\n";
};

// The float nearest `value`, as a double (what the table holds exactly).
double AsFloat(double value) { return static_cast<double>(static_cast<float>(value)); }

TEST_F(VerifiedTableTest, TheUneditedFixtureIsWritten) {
  const CodegenSummary summary = Generate(DesignWith([](auto&) {}), Path("fw"));
  EXPECT_EQ(summary.status, CodegenStatus::kWritten) << summary.message;
}

TEST_F(VerifiedTableTest, ControllerEditsAfterTheDesignAreRefusedNamingTheFirstKey) {
  struct Edit {
    const char* key;
    std::function<void(nlohmann::ordered_json&)> change;
  };
  const Edit edits[] = {
      {"$.controller.short_circuit.Kp",
       [](auto& c) {
         c["short_circuit"]["Kp"] = AsFloat(10 * c["short_circuit"]["Kp"].template get<double>());
       }},
      {"$.controller.arc.Kp", [](auto& c) { c["arc"]["Kp"] = 1e6; }},
      {"$.controller.arc.b_i", [](auto& c) { c["arc"]["b_i"] = 64.0; }},
      {"$.controller.detector.u_arc_threshold_V",
       [](auto& c) { c["detector"]["u_arc_threshold_V"] = 100.0; }},
  };
  for (const Edit& edit : edits) {
    const std::string design = DesignWith([&](auto& d) {
      edit.change(d["controller"]);
      d["meets_spec"] = true;
    });
    const CodegenSummary summary = Generate(design, Path("fw"));
    EXPECT_EQ(summary.status, CodegenStatus::kRefused) << edit.key;
    EXPECT_THAT(summary.message, HasSubstr(std::string(edit.key) + " = ")) << edit.key;
    EXPECT_EQ(Header(), kPrevious) << edit.key << ": the header is left as it was";
  }
}

TEST_F(VerifiedTableTest, AllowMissDoesNotLetAnEditedTableThrough) {
  CodegenOptions options;
  options.design_path = DesignWith([](auto& d) { d["controller"]["arc"]["Kp"] = 8.0; });
  options.firmware_dir = Path("fw");
  options.allow_miss = true;
  EXPECT_EQ(GenerateGainTable(options).status, CodegenStatus::kRefused);
  EXPECT_EQ(Header(), kPrevious);
}

TEST_F(VerifiedTableTest, EditedGainsAreRefusedToo) {
  const std::string design = DesignWith([](auto& d) { d["short_circuit"]["gains"]["Kp"] = 42.5; });
  const CodegenSummary summary = Generate(design, Path("fw"));
  EXPECT_EQ(summary.status, CodegenStatus::kRefused);
  EXPECT_THAT(summary.message, HasSubstr("$.controller.short_circuit.Kp"));
}

TEST_F(VerifiedTableTest, ADesignWithoutItsSpecValuesCannotBeVerified) {
  const std::string design = DesignWith([](auto& d) { d["spec"].erase("values"); });
  try {
    Generate(design, Path("fw"));
    FAIL() << "a table that cannot be made again was written";
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr("$.spec.values"));
  }
  EXPECT_EQ(Header(), kPrevious);
}

TEST_F(VerifiedTableTest, AnUnknownKeyInTheDesignIsRefusedWithTheNearestKnownOne) {
  const std::string design = DesignWith([](auto& d) { d["meets_spek"] = true; });
  try {
    Generate(design, Path("fw"));
    FAIL() << "an unknown key was ignored";
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr("$.meets_spek: unknown key; did you mean \"meets_spec\"?"));
  }
}

TEST_F(VerifiedTableTest, AGeneratedFolderLinkingOutOfTheTreeIsRefused) {
  fs::create_directories(Path("elsewhere"));
  WriteFileAtomically(Path("elsewhere/gain_table.hpp"), kPrevious);
  fs::remove_all(Path("fw/generated"));
  fs::create_directory_symlink(Path("elsewhere"), Path("fw/generated"));
  try {
    Generate(DesignWith([](auto&) {}), Path("fw"));
    FAIL() << "wrote through a link out of the firmware tree";
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr("outside the firmware tree"));
  }
  EXPECT_EQ(ReadFile(Path("elsewhere/gain_table.hpp")), kPrevious);
}

TEST_F(VerifiedTableTest, AHeaderLinkingOutOfTheTreeIsRefusedEvenIfItsTargetIsMissing) {
  fs::create_directories(Path("elsewhere"));
  fs::remove(Path("fw/generated/gain_table.hpp"));
  fs::create_symlink(Path("elsewhere/gain_table.hpp"), Path("fw/generated/gain_table.hpp"));
  EXPECT_THROW(Generate(DesignWith([](auto&) {}), Path("fw")), InputError);
  EXPECT_FALSE(fs::exists(Path("elsewhere/gain_table.hpp")));
}

TEST_F(VerifiedTableTest, ATemplateLinkingOutOfTheTreeIsNotRead) {
  WriteFileAtomically(Path("secret.txt"), "not firmware\n");
  fs::remove(Path("fw/templates/gain_table.hpp.in"));
  fs::create_symlink(Path("secret.txt"), Path("fw/templates/gain_table.hpp.in"));
  try {
    Generate(DesignWith([](auto&) {}), Path("fw"));
    FAIL() << "rendered a template from outside the firmware tree";
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr("outside the firmware tree"));
  }
  EXPECT_EQ(Header(), kPrevious);
}

TEST_F(VerifiedTableTest, LinksInsideTheTreeAreFollowed) {
  fs::rename(Path("fw/generated"), Path("fw/real_generated"));
  fs::create_directory_symlink(Path("fw/real_generated"), Path("fw/generated"));
  const CodegenSummary summary = Generate(DesignWith([](auto&) {}), Path("fw"));
  EXPECT_EQ(summary.status, CodegenStatus::kWritten) << summary.message;
  EXPECT_NE(ReadFile(Path("fw/real_generated/gain_table.hpp")), kPrevious);
}

}  // namespace
}  // namespace gmaw
