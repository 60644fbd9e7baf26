// Simulating at a set-point of the welding procedure: the family's model
// at it (data/procedure-family.json), the set-point in the log's metadata
// and in the truth, and a set-point the family does not cover refused.

#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "gmaw/core/errors.h"
#include "gmaw/core/json_file.h"
#include "gmaw/log/log_set_point.h"
#include "gmaw/log/weld_log.h"
#include "gmaw/model/operating_points.h"
#include "gmaw/sim/process_simulator.h"
#include "testing/data_dir.h"
#include "testing/input_error.h"
#include "testing/scratch_dir.h"

namespace gmaw {
namespace {

using ::testing::HasSubstr;

const std::string kSpsFamilyPath = testing::kData + "procedure-family.json";
const std::string kSpsPaperPath = testing::kData + "model-paper.json";

class SetPointSimulation : public testing::ScratchDirTest {
 protected:
  SetPointSimulation() : ScratchDirTest("gmaw-set-point-sim") {}

  static ProcessSimulationOptions Options(const std::string& set_point) {
    ProcessSimulationOptions options;
    options.duration_s = 0.05;  // a few transfer cycles: the model, not the weld, is tested
    options.excitation.e_w_V = 19.3;
    if (!set_point.empty()) options.set_point = ParseSetPoint(set_point, "test");
    return options;
  }
};

TEST_F(SetPointSimulation, SimulatesTheFamilysModelAtTheSetPoint) {
  const std::optional<ModelFamily> family = ReadModelFamily(kSpsFamilyPath);
  ASSERT_TRUE(family.has_value());
  const ProcessSimulation simulation = SimulateProcessToFiles(
      kSpsFamilyPath, Options("5.5 m/min"), Path("weld.csv"), Path("truth.json"));
  const CircuitModel expected = family->At(5.5);
  EXPECT_EQ(simulation.truth.model.arc.E_ac_V, expected.arc.E_ac_V);
  EXPECT_EQ(simulation.truth.model.arc.R_arc_ohm, expected.arc.R_arc_ohm);
  EXPECT_EQ(simulation.truth.model.short_circuit.C_F, 2.0);
  // The family's quadratics of the file, at x = -0.5.
  constexpr double kHornerRounding = 1e-15;
  EXPECT_NEAR(expected.arc.E_ac_V, 11.0 - 0.75 + 0.15 / 4, kHornerRounding * 11);
  EXPECT_NEAR(expected.arc.R_arc_ohm, 0.088 - 0.0066 + 0.00264 / 4, kHornerRounding);

  const WeldLog log = ReadWeldLog(Path("weld.csv"));
  const std::optional<SetPoint> logged = LogSetPoint(log);
  ASSERT_TRUE(logged.has_value());
  EXPECT_EQ(logged->value, 5.5);
  EXPECT_EQ(log.Metadata("set_point"), "5.5 m/min");
  const JsonDocument truth = JsonDocument::Load(Path("truth.json"));
  EXPECT_EQ(truth.root().At("set_point").At("value").Number(), 5.5);
  EXPECT_EQ(truth.root().At("set_point").At("unit").String(), "m/min");
  EXPECT_EQ(truth.root().At("set_point").At("variable").String(), "wire_feed_speed");
  EXPECT_EQ(truth.root().At("model").At("arc").At("parameters").At("E_ac_V").Number(),
            expected.arc.E_ac_V);
}

TEST_F(SetPointSimulation, SimulatesAFamilysTopLevelModelWithoutASetPoint) {
  const ProcessSimulation simulation =
      SimulateProcessToFiles(kSpsFamilyPath, Options(""), Path("weld.csv"), "");
  EXPECT_EQ(simulation.truth.model.arc.E_ac_V, 11.0);
  EXPECT_EQ(simulation.truth.model.arc.R_arc_ohm, 0.088);
  EXPECT_EQ(ReadWeldLog(Path("weld.csv")).Metadata("set_point"), "");
}

TEST_F(SetPointSimulation, RefusesASetPointOutsideTheFamilyNamingTheRange) {
  const std::string error = testing::InputErrorOf([&] {
    SimulateProcessToFiles(kSpsFamilyPath, Options("12 m/min"), Path("weld.csv"), "");
  });
  EXPECT_THAT(error, HasSubstr("procedure-family.json: $.operating_points: set-point 12 m/min"));
  EXPECT_THAT(error, HasSubstr("[4, 10] m/min"));
  EXPECT_THAT(testing::InputErrorOf([&] {
                SimulateProcessToFiles(kSpsFamilyPath, Options("21 V"), Path("weld.csv"), "");
              }),
              HasSubstr("wire_feed_speed in m/min, not 21 V"));
  EXPECT_FALSE(std::filesystem::exists(Path("weld.csv")));
}

TEST_F(SetPointSimulation, WritesTheSetPointOfAModelWithoutAFamilyAndOnlyWhenGiven) {
  const ProcessSimulation with = SimulateProcessToFiles(kSpsPaperPath, Options("6.5 m/min"),
                                                        Path("with.csv"), Path("with.json"));
  EXPECT_EQ(with.truth.model.arc.E_ac_V, 11.0);
  EXPECT_EQ(ReadWeldLog(Path("with.csv")).Metadata("set_point"), "6.5 m/min");
  const ProcessSimulation without = SimulateProcess(CircuitModel{}, Options(""));
  EXPECT_EQ(without.log.Metadata("set_point"), "");
  EXPECT_FALSE(ProcessTruthToJson(without.truth).contains("set_point"));
  // The same draws either way: the line changes the metadata only.
  EXPECT_EQ(with.truth.switches.size(), without.truth.switches.size());
}

}  // namespace
}  // namespace gmaw
