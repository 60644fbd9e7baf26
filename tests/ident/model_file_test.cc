// model.json as INTERFACES.md has it: what every reader needs, read back
// by ReadCircuitModel, and what says how far to trust it.

#include "gmaw/ident/model_file.h"

#include <cmath>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "gmaw/model/circuit_model.h"
#include "gmaw/core/file_io.h"
#include "gmaw/core/json_file.h"
#include "testing/ident_simulated_logs.h"
#include "testing/scratch_dir.h"

namespace gmaw {
namespace {

class ModelFile : public testing::ScratchDirTest {
 protected:
  ModelFile() : ScratchDirTest("gmaw-model-file") {}

  static void SetUpTestSuite() {
    const ProcessSimulation simulation =
        testing::SimulateLog(testing::PaperCircuit(), {.duration_s = 0.5, .seed = 41});
    logs_ = new std::vector<WeldLog>{simulation.log};
    result_ = new ModelIdentification(IdentifyModel(*logs_, SourceParameters{}, {}));
  }
  static void TearDownTestSuite() {
    delete result_;
    delete logs_;
  }

  static std::vector<WeldLog>* logs_;
  static ModelIdentification* result_;
};

std::vector<WeldLog>* ModelFile::logs_ = nullptr;
ModelIdentification* ModelFile::result_ = nullptr;

TEST_F(ModelFile, HoldsEveryKeyOfTheInterfaceForBothPhases) {
  ASSERT_TRUE(result_->IsUsable());
  const nlohmann::ordered_json json = ModelFileJson(*result_, {}, {"abc"});
  EXPECT_EQ(json["schema"], "gmaw-model/1");
  EXPECT_EQ(json["known"]["L_H"], 1.8e-4);
  EXPECT_EQ(json["known"]["RL_ohm"], 0.016);
  for (const char* phase : {"short_circuit", "arc"}) {
    const auto& p = json[phase];
    for (const char* key : {"parameters", "std_error", "ci95", "fit", "warnings", "correlation",
                            "residuals", "excluded", "solver"}) {
      EXPECT_TRUE(p.contains(key)) << phase << "." << key;
    }
    for (const char* key : {"mse_current_A2", "mse_voltage_V2", "nrmse_current_pct", "segments",
                            "samples"}) {
      EXPECT_TRUE(p["fit"].contains(key)) << phase << ".fit." << key;
    }
  }
  EXPECT_EQ(json["short_circuit"]["parameters"].size(), 3u);
  EXPECT_EQ(json["arc"]["ci95"]["E_ac_V"].size(), 2u);
  EXPECT_EQ(json["arc"]["correlation"]["matrix"].size(), 2u);
  EXPECT_EQ(json["sources"][0]["sha256"], "abc");
  EXPECT_EQ(json["sources"][0]["samples"], logs_->front().size());
  EXPECT_EQ(json["arc"]["fit"]["segments"], result_->arc.fit.segments);
}

TEST_F(ModelFile, IsReadBackByTheModelReaderWithTheIdentifiedValues) {
  const std::string log_path = Path("log.csv");
  WriteWeldLog(log_path, logs_->front());
  ModelIdentification result = *result_;
  result.sources.front().path = log_path;
  const std::string path = Path("m.json");
  WriteModelFile(path, result, {});
  const CircuitModel model = ReadCircuitModel(path);
  EXPECT_EQ(model.short_circuit.R1_ohm, result.model.short_circuit.R1_ohm);
  EXPECT_EQ(model.short_circuit.R2_ohm, result.model.short_circuit.R2_ohm);
  EXPECT_EQ(model.short_circuit.C_F, result.model.short_circuit.C_F);
  EXPECT_EQ(model.arc.R_arc_ohm, result.model.arc.R_arc_ohm);
  EXPECT_EQ(model.arc.E_ac_V, result.model.arc.E_ac_V);
  const JsonDocument document = JsonDocument::Load(path);
  EXPECT_EQ(document.root().At("sources").At(std::size_t{0}).At("sha256").String(),
            Sha256OfFile(log_path));
}

TEST_F(ModelFile, AnUndeterminedValueIsNullNotANumber) {
  ModelIdentification result = *result_;
  result.short_circuit.parameters[1].std_error = std::numeric_limits<double>::quiet_NaN();
  result.short_circuit.correlation(0, 1) = std::numeric_limits<double>::quiet_NaN();
  const nlohmann::ordered_json json = ModelFileJson(result, {}, {""});
  EXPECT_TRUE(json["short_circuit"]["std_error"]["R2_ohm"].is_null());
  EXPECT_TRUE(json["short_circuit"]["correlation"]["matrix"][0][1].is_null());
}

TEST_F(ModelFile, TheSameIdentificationGivesTheSameBytesAndNoTimings) {
  const std::string a = DumpJson(ModelFileJson(*result_, {}, {"x"}));
  const std::string b = DumpJson(ModelFileJson(*result_, {}, {"x"}));
  EXPECT_EQ(a, b);
  EXPECT_EQ(a.find("time_s"), std::string::npos) << "a timing would break byte-identity";
}

TEST_F(ModelFile, RecordsTheIdentificationsChoicesAndTheValidation) {
  IdentificationOptions options;
  options.outputs = FitOutputs::kCurrentAndVoltage;
  options.loss = ResidualLoss::kHuber;
  ModelValidation validation;
  validation.source.path = "other.csv";
  validation.mse_current_A2 = 4.2;
  const nlohmann::ordered_json json = ModelFileJson(*result_, options, {""}, {validation}, {"d"});
  EXPECT_EQ(json["identification"]["criterion"], "current+voltage");
  EXPECT_EQ(json["identification"]["loss"], "huber");
  EXPECT_EQ(json["identification"]["threshold_V"], 14.4);
  EXPECT_EQ(json["validation"][0]["path"], "other.csv");
  EXPECT_EQ(json["validation"][0]["sha256"], "d");
  EXPECT_EQ(json["validation"][0]["mse_current_A2"], 4.2);
}

TEST_F(ModelFile, ADigestPerSourceIsAPrecondition) {
  EXPECT_THROW(ModelFileJson(*result_, {}, {}), std::invalid_argument);
}

}  // namespace
}  // namespace gmaw
