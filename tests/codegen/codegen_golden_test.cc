// The gain table gmaw-codegen renders for a fixed design, byte for byte:
// tests/golden/gain_table-fixture-paper-5pct.hpp from
// tests/golden/design-fixture-paper-5pct.json, both written by the
// generator below (tests/golden/README.md says how to rerun it), which
// also writes the 10 % fixture the other codegen tests use as a second,
// different design.

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "gmaw/codegen/gain_table_codegen.h"
#include "gmaw/codegen/version.h"
#include "gmaw/core/file_io.h"
#include "gmaw/core/output_files.h"
#include "gmaw/core/json_file.h"
#include "testing/data_dir.h"

namespace gmaw {
namespace {

using testing::kData;
const std::string kGolden = std::string(GMAW_SOURCE_DIR) + "/tests/golden/";
const std::string kFixtureDesign = kGolden + "design-fixture-paper-5pct.json";
const std::string kSecondFixtureDesign = kGolden + "design-fixture-paper-10pct.json";
const std::string kGoldenHeader = kGolden + "gain_table-fixture-paper-5pct.hpp";

// The fixtures' generator: one of the paper's gain tables made into the
// controller table for the paper's spec, wrapped as a gmaw-design/1
// document. Its meets_spec is set, not verified: it is a codegen fixture,
// not a design.
std::string FixtureDesignText(const std::string& gains_file) {
  const SwitchedPidGains gains = ReadGainsFile(kData + gains_file);
  const ControlSpec spec = ReadControlSpec(kData + "spec-paper.json");
  nlohmann::ordered_json design;
  design["schema"] = "gmaw-design/1";
  design["description"] = "gmaw-codegen's test fixture: the paper's gains (data/" + gains_file +
                          ") as the controller table for data/spec-paper.json; meets_spec is "
                          "set, not verified by gmaw-design";
  design["model"] = {{"path", "data/model-paper.json"},
                     {"sha256", Sha256OfFile(kData + "model-paper.json")}};
  design["spec"] = {{"path", "data/spec-paper.json"},
                    {"sha256", Sha256OfFile(kData + "spec-paper.json")},
                    {"values", ControlSpecToJson(spec)}};
  design["short_circuit"]["gains"] = PidGainsToJson(gains.short_circuit);
  design["arc"]["gains"] = PidGainsToJson(gains.arc);
  design["controller"] = ControllerConfigToJson(MakeControllerConfig(gains, spec));
  design["meets_spec"] = true;
  return DumpJson(design);
}

// The header for the fixture, rendered from the firmware tree's template
// into a scratch firmware directory.
std::string RenderedFixtureHeader() {
  const std::string dir =
      ::testing::TempDir() + "codegen_golden_firmware_" + std::to_string(::getpid());
  std::filesystem::create_directories(dir + "/templates");
  WriteFileAtomically(dir + "/templates/gain_table.hpp.in",
                      ReadFile(DefaultFirmwareDir() + "/templates/gain_table.hpp.in"));
  CodegenOptions options;
  options.design_path = kFixtureDesign;
  options.firmware_dir = dir;
  const CodegenSummary summary = GenerateGainTable(options);
  EXPECT_TRUE(summary.ok()) << summary.message;
  return ReadFile(summary.header_path);
}

bool UpdatingGoldenFiles() { return std::getenv("GMAW_UPDATE_GOLDEN") != nullptr; }

TEST(CodegenGolden, TheFixtureDesignsAreWhatTheirGeneratorWrites) {
  const std::string first = FixtureDesignText("gains-paper-5pct.json");
  const std::string second = FixtureDesignText("gains-paper-10pct.json");
  if (UpdatingGoldenFiles()) {
    WriteFileAtomically(kFixtureDesign, first);
    WriteFileAtomically(kSecondFixtureDesign, second);
  }
  EXPECT_EQ(ReadFile(kFixtureDesign), first)
      << "regenerate: GMAW_UPDATE_GOLDEN=1 gmaw_codegen_tests (tests/golden/README.md)";
  EXPECT_EQ(ReadFile(kSecondFixtureDesign), second)
      << "regenerate: GMAW_UPDATE_GOLDEN=1 gmaw_codegen_tests (tests/golden/README.md)";
}

TEST(CodegenGolden, TheFixtureDesignRendersTheGoldenHeader) {
  const std::string header = RenderedFixtureHeader();
  if (UpdatingGoldenFiles()) WriteFileAtomically(kGoldenHeader, header);
  EXPECT_EQ(ReadFile(kGoldenHeader), header)
      << "regenerate: GMAW_UPDATE_GOLDEN=1 gmaw_codegen_tests (tests/golden/README.md)";
}

TEST(CodegenGolden, TheSameDesignGivesTheSameBytes) {
  EXPECT_EQ(RenderedFixtureHeader(), RenderedFixtureHeader());
}

TEST(CodegenGolden, TheHeaderRecordsTheToolAndTheDesignsHash) {
  const std::string header = RenderedFixtureHeader();
  EXPECT_NE(header.find(std::string("\"gmaw-codegen ") + ToolchainVersion() + "\""),
            std::string::npos);
  EXPECT_NE(header.find("\"" + Sha256OfFile(kFixtureDesign) + "\""), std::string::npos);
}

}  // namespace
}  // namespace gmaw
