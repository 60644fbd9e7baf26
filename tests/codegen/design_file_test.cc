// design.json as written and read back, by gmaw-design's own reader and by
// the firmware generator's.

#include "gmaw/design/design_file.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "gmaw/codegen/gain_table.h"
#include "gmaw/design/controller_config.h"
#include "gmaw/core/errors.h"
#include "gmaw/core/file_io.h"
#include "gmaw/core/output_files.h"
#include "gmaw/core/json_file.h"
#include "testing/scratch_dir.h"
#include "testing/data_dir.h"

namespace gmaw {
namespace {

using testing::kData;

ControllerDesignOptions Quick() {
  ControllerDesignOptions options;
  options.assess_robustness = false;  // robustness_test.cc
  return options;
}

// Every number in a document finite (nlohmann would write a NaN or an
// infinity as null silently; the writer must decide it).
bool EveryNumberFinite(const nlohmann::ordered_json& j) {
  if (j.is_number_float()) return std::isfinite(j.get<double>());
  if (j.is_structured()) {
    for (const auto& item : j) {
      if (!EveryNumberFinite(item)) return false;
    }
  }
  return true;
}

DesignSources Sources() {
  DesignSources s;
  s.model_path = "data/model-paper.json";
  s.model_sha256 = Sha256OfFile(kData + "model-paper.json");
  s.spec_path = "data/spec-paper.json";
  s.spec_sha256 = Sha256OfFile(kData + "spec-paper.json");
  return s;
}

class DesignFileTest : public testing::ScratchDirTest {
 protected:
  DesignFileTest() : ScratchDirTest("gmaw-design-file") {}

  static void SetUpTestSuite() {
    design_ = new ControllerDesign(DesignController(
        ReadCircuitModel(kData + "model-paper.json"), ReadControlSpec(kData + "spec-paper.json"),
        Quick()));
  }
  static void TearDownTestSuite() {
    delete design_;
    design_ = nullptr;
  }

  static ControllerDesign* design_;
};
ControllerDesign* DesignFileTest::design_ = nullptr;

TEST_F(DesignFileTest, CarriesTheControllerTableExactlyAsTheFirmwareUsesIt) {
  const nlohmann::ordered_json j = DesignToJson(*design_, Sources());
  EXPECT_EQ(j.at("schema"), "gmaw-design/1");
  EXPECT_EQ(j.at("controller"), ControllerConfigToJson(MakeControllerConfig(
                                    design_->gains(), ReadControlSpec(kData + "spec-paper.json"))));
  EXPECT_EQ(j.at("meets_spec"), design_->meets_spec);
  EXPECT_EQ(j.at("spec").at("values"), ControlSpecToJson(design_->spec));
}

TEST_F(DesignFileTest, IsReadByTheFirmwareGeneratorWithItsHashesAndVerdict) {
  WriteDesignFile(Path("design.json"), *design_, Sources());
  const GainTableSource source = ReadGainTableSource(Path("design.json"));
  EXPECT_EQ(ControllerConfigToJson(source.controller), ControllerConfigToJson(design_->controller));
  EXPECT_EQ(source.meets_spec, design_->meets_spec);
  EXPECT_EQ(source.model_sha256, Sources().model_sha256);
  EXPECT_EQ(source.spec_sha256, Sources().spec_sha256);
  EXPECT_EQ(source.design_sha256, Sha256OfFile(Path("design.json")));
}

TEST_F(DesignFileTest, GivesBackTheGainsToTheLastBit) {
  WriteDesignFile(Path("design.json"), *design_, Sources());
  const DesignFile file = ReadDesignFile(Path("design.json"));
  for (Phase p : {Phase::kShortCircuit, Phase::kArc}) {
    const PidGains& written = design_->phase(p).gains;
    const PidGains& read = p == Phase::kShortCircuit ? file.gains.short_circuit : file.gains.arc;
    EXPECT_EQ(read.Kp, written.Kp);
    EXPECT_EQ(read.Ti_s, written.Ti_s);
    EXPECT_EQ(read.Td_s, written.Td_s);
    EXPECT_EQ(read.N, written.N);
  }
  EXPECT_EQ(file.meets_spec, design_->meets_spec);
}

TEST_F(DesignFileTest, IsTheSameBytesWhenTheSameInputsAreDesignedAgain) {
  const ControllerDesign again = DesignController(
      ReadCircuitModel(kData + "model-paper.json"), ReadControlSpec(kData + "spec-paper.json"),
      Quick());
  EXPECT_EQ(DumpJson(DesignToJson(again, Sources())), DumpJson(DesignToJson(*design_, Sources())));
}

TEST_F(DesignFileTest, WritesWhatCannotBeANumberAsNull) {
  const ControllerDesign paper = EvaluateController(
      ReadCircuitModel(kData + "model-paper.json"), ReadControlSpec(kData + "spec-paper.json"),
      ReadGainsFile(kData + "gains-paper-5pct.json"), Quick());
  const nlohmann::ordered_json j = EvaluationToJson(paper, Sources());
  EXPECT_EQ(j.at("schema"), "gmaw-evaluation/1");
  const auto& sc = j.at("short_circuit").at("discrete");
  EXPECT_FALSE(sc.at("stable").get<bool>());
  EXPECT_TRUE(sc.at("settling_time_from_response_s").is_null());
  EXPECT_FALSE(j.at("meets_spec").get<bool>());
  EXPECT_TRUE(EveryNumberFinite(j));
}

TEST_F(DesignFileTest, RefusesAnotherSchemaNamingIt) {
  nlohmann::ordered_json j = DesignToJson(*design_, Sources());
  j["schema"] = "gmaw-gains/1";
  WriteFileAtomically(Path("other.json"), DumpJson(j));
  try {
    ReadDesignFile(Path("other.json"));
    FAIL() << "read a gmaw-gains/1 file as a design";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("gmaw-gains/1"), std::string::npos) << error.what();
  }
}

}  // namespace
}  // namespace gmaw
