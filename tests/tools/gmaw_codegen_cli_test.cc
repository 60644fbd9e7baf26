// gmaw-codegen as the user runs it: its parser without a process, then the
// tool itself on a scratch firmware tree: the header written, left alone
// when up to date, refused for a design that missed its spec (previous
// header untouched), --allow-miss, --check, and the exit statuses.

#include "gmaw_codegen_cli.h"

#include <unistd.h>

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "gmaw/codegen/version.h"
#include "gmaw/core/file_io.h"
#include "gmaw/core/output_files.h"
#include "gmaw/core/json_file.h"
#include "gmaw/core/output_manifest.h"
#include "testing/parse_tool_options.h"
#include "testing/scratch_dir.h"

namespace gmaw {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

const std::string kGolden = std::string(GMAW_SOURCE_DIR) + "/tests/golden/";
const std::string kDesign = kGolden + "design-fixture-paper-5pct.json";
const std::string kOtherDesign = kGolden + "design-fixture-paper-10pct.json";

CodegenOptions ParseCodegen(std::vector<std::string> args) {
  return testing::ParseToolOptions<CodegenOptions>("gmaw-codegen", AddCodegenOptions, std::move(args));
}

TEST(GmawCodegenParser, NeedsADesign) {
  EXPECT_THROW(ParseCodegen({}), CLI::RequiredError);
}

TEST(GmawCodegenParser, WritesIntoThisTreesFirmwareTemplateUnlessToldOtherwise) {
  const CodegenOptions options = ParseCodegen({"--design", kDesign});
  EXPECT_EQ(fs::path(options.firmware_dir), fs::path(GMAW_SOURCE_DIR) / "firmware_template");
  EXPECT_FALSE(options.allow_miss);
  EXPECT_FALSE(options.check);
}

TEST(GmawCodegenParser, ReadsTheFirmwareDirectoryAndTheFlags) {
  const CodegenOptions options =
      ParseCodegen({"--design", kDesign, "--firmware", GMAW_SOURCE_DIR, "--allow-miss", "--check"});
  EXPECT_EQ(options.firmware_dir, GMAW_SOURCE_DIR);
  EXPECT_TRUE(options.allow_miss);
  EXPECT_TRUE(options.check);
}

struct ToolRun {
  int status = -1;
  std::string output;  // stdout and stderr
};

ToolRun RunCodegenTool(const std::string& arguments) {
  // ctest runs the cases as parallel processes: one log each.
  const std::string log =
      ::testing::TempDir() + "gmaw_codegen_cli_" + std::to_string(::getpid()) + ".log";
  const int status =
      testing::RunShell(testing::BinDir() + "/gmaw-codegen " + arguments + " >" + log + " 2>&1");
  return {status, ReadFile(log)};
}

// A firmware tree with the real template and no header yet.
class GmawCodegenTool : public testing::ScratchDirTest {
 protected:
  GmawCodegenTool() : ScratchDirTest("gmaw-codegen-tool"), firmware_(Path("firmware")) {}

  void SetUp() override {
    ScratchDirTest::SetUp();
    fs::create_directories(firmware_ + "/templates");
    WriteFileAtomically(firmware_ + "/templates/gain_table.hpp.in",
                        ReadFile(DefaultFirmwareDir() + "/templates/gain_table.hpp.in"));
  }
  std::string Header() const { return GainTableHeaderPath(firmware_); }
  ToolRun Codegen(const std::string& design, const std::string& flags = "") const {
    return RunCodegenTool("--design " + design + " --firmware " + firmware_ + " " + flags);
  }
  // The 5 % fixture with one change, in a scratch file.
  std::string DesignWith(const std::string& key, const nlohmann::ordered_json& value) const {
    nlohmann::ordered_json design = nlohmann::ordered_json::parse(ReadFile(kDesign));
    design[key] = value;
    const std::string path = firmware_ + "/design-" + key + ".json";
    WriteFileAtomically(path, DumpJson(design));
    return path;
  }

  const std::string firmware_;
};

TEST_F(GmawCodegenTool, WritesTheGoldenHeaderForTheFixtureAndExitsZero) {
  const ToolRun run = Codegen(kDesign);
  EXPECT_EQ(run.status, kExitOk) << run.output;
  EXPECT_EQ(ReadFile(Header()), ReadFile(kGolden + "gain_table-fixture-paper-5pct.hpp"));
}

TEST_F(GmawCodegenTool, LeavesAHeaderThatAlreadyMatchesUntouched) {
  ASSERT_EQ(Codegen(kDesign).status, kExitOk);
  const auto written = fs::last_write_time(Header());
  const ToolRun again = Codegen(kDesign);
  EXPECT_EQ(again.status, kExitOk);
  EXPECT_THAT(again.output, HasSubstr("already matches"));
  EXPECT_EQ(fs::last_write_time(Header()), written);
}

TEST_F(GmawCodegenTool, RefusesADesignThatMissesItsSpecWithExit3AndKeepsThePreviousHeader) {
  ASSERT_EQ(Codegen(kDesign).status, kExitOk);
  const std::string previous = ReadFile(Header());
  const ToolRun run = Codegen(DesignWith("meets_spec", false));
  EXPECT_EQ(run.status, kExitUnusableResult);
  EXPECT_THAT(run.output, HasSubstr("misses its spec"));
  EXPECT_EQ(ReadFile(Header()), previous);
}

TEST_F(GmawCodegenTool, RefusesADesignFromAMixedOutputFolderAndKeepsThePreviousHeader) {
  // A pipeline output folder whose manifest lists another design.json: a
  // commit interrupted between its renames, or a design copied in later.
  const std::string out = Path("out");
  fs::create_directories(out);
  WriteFileAtomically(out + "/design.json", ReadFile(kDesign));
  WriteOutputManifest(out, {{"design.json", Sha256Hex("the design of another run")}},
                      /*complete=*/true);
  ASSERT_EQ(Codegen(kDesign).status, kExitOk);
  const std::string previous = ReadFile(Header());
  const ToolRun mixed = Codegen(out + "/design.json");
  EXPECT_EQ(mixed.status, kExitUnusableResult);
  EXPECT_THAT(mixed.output, HasSubstr("mixed set"));
  EXPECT_EQ(ReadFile(Header()), previous);

  WriteOutputManifest(out, {{"design.json", Sha256OfFile(out + "/design.json")}},
                      /*complete=*/false);
  EXPECT_EQ(Codegen(out + "/design.json").status, kExitUnusableResult)
      << "a commit that did not finish";
  WriteOutputManifest(out, {{"design.json", Sha256OfFile(out + "/design.json")}},
                      /*complete=*/true);
  EXPECT_EQ(Codegen(out + "/design.json").status, kExitOk);
}

TEST_F(GmawCodegenTool, WritesADesignThatMissesItsSpecWhenAllowedAndSaysSoInTheHeader) {
  const ToolRun run = Codegen(DesignWith("meets_spec", false), "--allow-miss");
  EXPECT_EQ(run.status, kExitOk) << run.output;
  EXPECT_THAT(ReadFile(Header()), HasSubstr("kDesignMeetsSpec = false;"));
}

TEST_F(GmawCodegenTool, ChecksTheHeaderAgainstTheDesignWithoutWritingIt) {
  EXPECT_EQ(Codegen(kDesign, "--check").status, kExitUnusableResult);  // no header yet
  EXPECT_FALSE(fs::exists(Header()));
  ASSERT_EQ(Codegen(kDesign).status, kExitOk);
  EXPECT_EQ(Codegen(kDesign, "--check").status, kExitOk);
  const std::string header = ReadFile(Header());
  const ToolRun stale = Codegen(kOtherDesign, "--check");
  EXPECT_EQ(stale.status, kExitUnusableResult);
  EXPECT_THAT(stale.output, HasSubstr("gain_table.hpp:"));
  EXPECT_EQ(ReadFile(Header()), header);
}

TEST_F(GmawCodegenTool, NamesTheJsonPathOfBadInputWithExit2) {
  const ToolRun run = Codegen(DesignWith("meets_spec", "yes"));
  EXPECT_EQ(run.status, kExitBadInput);
  EXPECT_THAT(run.output, HasSubstr("$.meets_spec"));
}

TEST_F(GmawCodegenTool, KeepsThePreviousHeaderWhenTheTemplateCannotBeFilled) {
  ASSERT_EQ(Codegen(kDesign).status, kExitOk);
  const std::string previous = ReadFile(Header());
  WriteFileAtomically(firmware_ + "/templates/gain_table.hpp.in", "x = {{no_such_value}};\n");
  const ToolRun run = Codegen(kOtherDesign);
  EXPECT_EQ(run.status, kExitBadInput);
  EXPECT_THAT(run.output, HasSubstr("gain_table.hpp.in:1:5"));
  EXPECT_EQ(ReadFile(Header()), previous);
}

TEST(GmawCodegenToolInfo, PrintsItsVersionAndHelp) {
  const ToolRun version = RunCodegenTool("--version");
  EXPECT_EQ(version.status, kExitOk);
  EXPECT_THAT(version.output, HasSubstr(std::string("gmaw-codegen ") + ToolchainVersion()));
  const ToolRun help = RunCodegenTool("--help");
  EXPECT_EQ(help.status, kExitOk);
  EXPECT_THAT(help.output, HasSubstr("--allow-miss"));
}

}  // namespace
}  // namespace gmaw
