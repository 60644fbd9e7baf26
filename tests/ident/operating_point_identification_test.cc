// Identification across a welding procedure: logs simulated at three
// set-points from a known family (the short circuit the same at every
// point, the arc's R_arc and E_ac rising with the wire feed), each point
// recovered alone, the shared-parameters tests, the family's prediction
// at a set-point between the logged ones, the set-points' refusals, and
// model.json's "operating_points" read back.

#include "gmaw/ident/operating_point_identification.h"

#include <cmath>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "gmaw/core/chi_square.h"
#include "gmaw/core/errors.h"
#include "gmaw/core/file_io.h"
#include "gmaw/core/json_file.h"
#include "gmaw/core/output_files.h"
#include "gmaw/ident/model_file.h"
#include "gmaw/model/circuit_model.h"
#include "testing/ident_simulated_logs.h"
#include "testing/scratch_dir.h"

namespace gmaw {
namespace {

using ::testing::HasSubstr;

// identification_accuracy_test's figure for the arc's parameters, which a
// constant-E_W log determines well: within 2 % of the truth.
constexpr double kOpPointAccuracy = 0.02;
// The short circuit's: on 0.5 s logs (about 40 short circuits) R1's own
// standard error is 3 to 5 %, so the 2 % of identification_accuracy_test's
// 2-s logs would be luck; each parameter lies within three of its
// standard errors of the truth (a miss one time in 370 per parameter).
// identification_accuracy_test asks R2 and C well determined on this
// circuit (relative standard error under 25 %).
constexpr double kOpPointStdErrors = 3.0;
// The family's prediction between the logged set-points: the brief's 2 %
// on E_ac and R_arc.
constexpr double kOpHeldOutAccuracy = 0.02;

// The procedure: wire feed 4, 7 and 10 m/min, held out at 5.5 m/min.
constexpr double kOpSetPoints[] = {4.0, 7.0, 10.0};
constexpr double kOpHeldOut_m_per_min = 5.5;

// The short circuit of testing::FastCapacitorCircuit (every parameter
// shows), the same at every set-point; the arc's R_arc and E_ac linear in
// the wire feed about 7 m/min.
CircuitModel OpTruthAt(double set_point) {
  CircuitModel model = testing::FastCapacitorCircuit();
  model.arc.R_arc_ohm = 0.050 + 0.002 * (set_point - 7.0);
  model.arc.E_ac_V = 14.0 + 0.4 * (set_point - 7.0);
  return model;
}

std::vector<WeldLog> OpSimulatedLogs() {
  std::vector<WeldLog> logs;
  // One fixed seed, as identification_accuracy_test's. Under shared
  // parameters LR ~ chi^2(6), and the shared rule's AIC_shared <=
  // AIC_separate (LR <= 2 dof) misses a shared phase one time in 16
  // (P(chi^2_6 > 12) = 0.062): over eight seeds the short circuit's LR was
  // 2.0 to 9.6, and 12.6 on two others.
  std::uint64_t seed = 301;
  for (const double s : kOpSetPoints) {
    ProcessSimulation simulation =
        testing::SimulateLog(OpTruthAt(s), {.duration_s = 0.5, .rate_Hz = 50e3, .seed = seed++});
    simulation.log.path = "wfs-" + FormatSetPoint({SetPointVariable::kWireFeedSpeed, s}) + ".csv";
    simulation.log.metadata.emplace_back(
        "set_point", FormatSetPoint({SetPointVariable::kWireFeedSpeed, s}));
    logs.push_back(std::move(simulation.log));
  }
  return logs;
}

class OperatingPointsIdent : public testing::ScratchDirTest {
 protected:
  OperatingPointsIdent() : ScratchDirTest("gmaw-operating-points") {}

  static void SetUpTestSuite() {
    logs_ = new std::vector<WeldLog>(OpSimulatedLogs());
    std::vector<SetPoint> set_points;
    for (const double s : kOpSetPoints) set_points.push_back({SetPointVariable::kWireFeedSpeed, s});
    result_ = new OperatingPointsIdentification(
        IdentifyOperatingPoints(*logs_, set_points, testing::FastCapacitorCircuit().known, {}));
  }
  static void TearDownTestSuite() {
    delete result_;
    delete logs_;
  }

  static std::vector<WeldLog>* logs_;
  static OperatingPointsIdentification* result_;
};

std::vector<WeldLog>* OperatingPointsIdent::logs_ = nullptr;
OperatingPointsIdentification* OperatingPointsIdent::result_ = nullptr;

TEST_F(OperatingPointsIdent, RecoversEachPointAloneWithinTheSinglePointTolerances) {
  ASSERT_TRUE(result_->IsUsable()) << result_->UnusableReason();
  ASSERT_EQ(result_->points.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    const OperatingPointIdentification& point = result_->points[k];
    EXPECT_EQ(point.set_point, kOpSetPoints[k]);
    ASSERT_EQ(point.log_indices, std::vector<std::size_t>{k});
    EXPECT_TRUE(point.identification.verdict.usable) << point.identification.verdict.Text();
    const CircuitModel truth = OpTruthAt(point.set_point);
    for (const Phase phase : {Phase::kShortCircuit, Phase::kArc}) {
      const PhaseIdentification& id = point.identification.phase(phase);
      const auto theta = PhaseParameters(truth, phase);
      for (std::size_t j = 0; j < id.parameters.size(); ++j) {
        const ParameterEstimate& e = id.parameters[j];
        const bool well_determined = phase == Phase::kArc;
        if (well_determined) {
          EXPECT_NEAR(e.value / theta[j], 1.0, kOpPointAccuracy) << e.name << " at " << point.set_point;
        } else {
          EXPECT_NEAR(e.value, theta[j], kOpPointStdErrors * e.std_error)
              << e.name << " at " << point.set_point;
        }
      }
    }
  }
}

TEST_F(OperatingPointsIdent, TheSharedTestFindsTheShortCircuitSharedAndTheArcNot) {
  ASSERT_TRUE(result_->IsUsable()) << result_->UnusableReason();
  const SharedParametersTest& sc = result_->family.short_circuit_shared;
  const SharedParametersTest& arc = result_->family.arc_shared;
  EXPECT_TRUE(sc.shared) << "LR " << sc.lr_statistic << " p " << sc.p_value;
  EXPECT_EQ(sc.dof, 6);
  EXPECT_GE(sc.p_value, kSharedPValue);
  EXPECT_LE(sc.aic_shared, sc.aic_separate);
  EXPECT_FALSE(arc.shared) << "LR " << arc.lr_statistic << " p " << arc.p_value;
  EXPECT_EQ(arc.dof, 4);
  EXPECT_LT(arc.p_value, kSharedPValue);
  EXPECT_GT(arc.aic_shared, arc.aic_separate);
  // The N samples of both hypotheses are the same.
  std::size_t separate = 0;
  for (const OperatingPointIdentification& p : result_->points) {
    separate += p.identification.arc.fit.samples;
  }
  EXPECT_EQ(arc.samples, separate);
  // A shared phase's family is constant across the procedure.
  for (int index = 0; index < kFamilyParameterCount; ++index) {
    if (FamilyParameterPhase(index) == Phase::kShortCircuit) {
      EXPECT_EQ(result_->family.parameters[index].degree, 0) << FamilyParameterName(index);
    }
  }
}

TEST_F(OperatingPointsIdent, TheFamilyPredictsTheArcAtAHeldOutSetPoint) {
  ASSERT_TRUE(result_->IsUsable()) << result_->UnusableReason();
  const CircuitModel truth = OpTruthAt(kOpHeldOut_m_per_min);
  const CircuitModel predicted = result_->family.At(kOpHeldOut_m_per_min);
  EXPECT_NEAR(predicted.arc.R_arc_ohm / truth.arc.R_arc_ohm, 1.0, kOpHeldOutAccuracy);
  EXPECT_NEAR(predicted.arc.E_ac_V / truth.arc.E_ac_V, 1.0, kOpHeldOutAccuracy);
  const PointEstimate r1 = result_->family.Estimate(0, kOpHeldOut_m_per_min);
  EXPECT_NEAR(predicted.short_circuit.R1_ohm, truth.short_circuit.R1_ohm,
              kOpPointStdErrors * r1.std_error);
}

TEST_F(OperatingPointsIdent, TheTopLevelModelIsTheFamilyAtItsCentre) {
  ASSERT_TRUE(result_->IsUsable()) << result_->UnusableReason();
  const ModelIdentification top = TopLevelIdentification(*result_);
  const CircuitModel centre = result_->family.At(result_->family.centre());
  EXPECT_EQ(result_->family.centre(), 7.0);
  EXPECT_EQ(top.model.arc.E_ac_V, centre.arc.E_ac_V);
  EXPECT_EQ(top.model.short_circuit.R1_ohm, centre.short_circuit.R1_ohm);
  EXPECT_EQ(top.arc.parameters[1].value, centre.arc.E_ac_V);
  EXPECT_EQ(top.sources.size(), 3u);
  EXPECT_EQ(top.sources[2].path, (*logs_)[2].path);
  EXPECT_TRUE(top.verdict.usable);
  // Each point's logs agree within the point; logs at different set-points
  // are never compared.
  EXPECT_TRUE(top.agreement.empty());
}

TEST_F(OperatingPointsIdent, ModelJsonRoundTripsThroughReadModelFamily) {
  ASSERT_TRUE(result_->IsUsable()) << result_->UnusableReason();
  const ModelIdentification top = TopLevelIdentification(*result_);
  const std::string path = Path("model.json");
  WriteFileAtomically(path, DumpJson(ModelFileJson(top, {}, {"a", "b", "c"}, {}, {},
                                                   {std::nullopt, result_})));
  const std::optional<ModelFamily> family = ReadModelFamily(path);
  ASSERT_TRUE(family.has_value());
  ASSERT_EQ(family->points.size(), 3u);
  EXPECT_EQ(family->variable, SetPointVariable::kWireFeedSpeed);
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(family->points[k].set_point, kOpSetPoints[k]);
    EXPECT_EQ(family->points[k].logs, result_->family.points[k].logs);
    for (int index = 0; index < kFamilyParameterCount; ++index) {
      EXPECT_EQ(family->points[k].estimates[index].value,
                result_->family.points[k].estimates[index].value);
    }
  }
  for (const double s : {4.0, kOpHeldOut_m_per_min, 10.0}) {
    EXPECT_EQ(family->At(s).arc.R_arc_ohm, result_->family.At(s).arc.R_arc_ohm) << s;
  }
  EXPECT_EQ(family->arc_shared.shared, result_->family.arc_shared.shared);
  const nlohmann::json json = nlohmann::json::parse(ReadFile(path));
  EXPECT_EQ(json["set_point"]["value"], 7.0);
  EXPECT_EQ(json["set_point"]["unit"], "m/min");
  EXPECT_EQ(json["set_point"]["variable"], "wire_feed_speed");
  EXPECT_TRUE(json["statistics"].contains("top_level"));
}

TEST_F(OperatingPointsIdent, AReaderOfOneModelSeesTheFamilyAtItsCentre) {
  ASSERT_TRUE(result_->IsUsable()) << result_->UnusableReason();
  const std::string path = Path("model.json");
  WriteFileAtomically(path, DumpJson(ModelFileJson(TopLevelIdentification(*result_), {},
                                                   {"a", "b", "c"}, {}, {}, {std::nullopt, result_})));
  const CircuitModel one = ReadCircuitModel(path);
  EXPECT_EQ(one.arc.E_ac_V, result_->family.At(7.0).arc.E_ac_V);
  EXPECT_EQ(one.short_circuit.C_F, result_->family.At(7.0).short_circuit.C_F);
}

TEST_F(OperatingPointsIdent, ASingleSetPointModelJsonNamesItAndHasNoFamily) {
  const ModelIdentification& point = result_->points[0].identification;
  const nlohmann::ordered_json with = ModelFileJson(
      point, {}, {"a"}, {}, {}, {SetPoint{SetPointVariable::kWireFeedSpeed, 4.0}, nullptr});
  EXPECT_EQ(with["set_point"]["value"], 4.0);
  EXPECT_FALSE(with.contains("operating_points"));
  const nlohmann::ordered_json without = ModelFileJson(point, {}, {"a"});
  EXPECT_FALSE(without.contains("set_point"));
  EXPECT_FALSE(without["statistics"].contains("top_level"));
  // Without a set-point the bytes are those of before.
  nlohmann::ordered_json stripped = with;
  stripped.erase("set_point");
  EXPECT_EQ(DumpJson(stripped), DumpJson(without));
}

// The test's arithmetic on given sums of squares: the arc (p = 2) at three
// points, N = 1000 samples.
PhaseIdentification OpPhaseFit(double mse_A2, std::size_t samples) {
  PhaseIdentification phase;
  phase.phase = Phase::kArc;
  phase.fit.mse_current_A2 = mse_A2;
  phase.fit.samples = samples;
  phase.summary.termination = IdentificationTermination::kConverged;
  return phase;
}

TEST(OperatingPointSharedTest, IsTheLikelihoodRatioOfTheJointFitAgainstThePointsWithAicBothWays) {
  // Rounding of the few terms below: far under the values' own digits.
  constexpr double kArithmetic = 1e-9;
  const PhaseIdentification a = OpPhaseFit(4.0, 300), b = OpPhaseFit(4.0, 300),
                            c = OpPhaseFit(4.0, 400);
  // SSE_separate = 4000 A^2; the joint fit 0.3 % worse: LR = 1000 ln(1.003) = 2.996.
  const SharedParametersTest near = TestSharedParameters(OpPhaseFit(4.012, 1000), {&a, &b, &c});
  EXPECT_EQ(near.samples, 1000u);
  EXPECT_EQ(near.dof, 4);
  EXPECT_NEAR(near.sse_separate_A2, 4000.0, kArithmetic);
  EXPECT_NEAR(near.lr_statistic, 1000.0 * std::log(1.003), kArithmetic);
  EXPECT_NEAR(near.p_value, ChiSquareSurvival(near.lr_statistic, 4), kArithmetic);
  EXPECT_NEAR(near.aic_shared - near.aic_separate, near.lr_statistic - 2.0 * 4, kArithmetic);
  EXPECT_TRUE(near.shared);
  // 3 % worse: LR = 29.6, p ~ 6e-6: not shared.
  const SharedParametersTest far = TestSharedParameters(OpPhaseFit(4.12, 1000), {&a, &b, &c});
  EXPECT_LT(far.p_value, kSharedPValue);
  EXPECT_FALSE(far.shared);
  // A joint fit that did not converge says nothing is shared.
  PhaseIdentification stuck = OpPhaseFit(4.012, 1000);
  stuck.summary.termination = IdentificationTermination::kNoConvergence;
  EXPECT_FALSE(TestSharedParameters(stuck, {&a, &b, &c}).shared);
  EXPECT_THROW(TestSharedParameters(stuck, {&a}), std::invalid_argument);
}

// The set-points of the logs: refusals and precedence.
WeldLog OpLogNamed(const std::string& path, const std::string& line) {
  WeldLog log;
  log.path = path;
  if (!line.empty()) log.metadata.emplace_back("set_point", line);
  return log;
}

std::string OpInputErrorOf(const std::vector<WeldLog>& logs, const std::vector<std::string>& flags) {
  try {
    ResolveLogSetPoints(logs, ParseSetPointFlags(flags));
  } catch (const InputError& error) {
    return error.what();
  }
  return "";
}

TEST(OperatingPointSetPoints, TheLineWinsTheLogFlagNextAndTheDefaultLast) {
  const std::vector<WeldLog> logs = {OpLogNamed("a.csv", "4 m/min"), OpLogNamed("b.csv", ""),
                                     OpLogNamed("c.csv", "")};
  const auto set_points =
      ResolveLogSetPoints(logs, ParseSetPointFlags({"a.csv=4 m/min", "b.csv=7 m/min", "10 m/min"}));
  ASSERT_EQ(set_points.size(), 3u);
  EXPECT_EQ(set_points[0]->value, 4.0);
  EXPECT_EQ(set_points[1]->value, 7.0);
  EXPECT_EQ(set_points[2]->value, 10.0);
  EXPECT_FALSE(ResolveLogSetPoints({OpLogNamed("a.csv", "")}, {}).front().has_value());
}

TEST(OperatingPointSetPoints, AFlagThatDisagreesWithTheLogsLineIsRefusedNamingBoth) {
  const std::string message =
      OpInputErrorOf({OpLogNamed("a.csv", "4 m/min")}, {"a.csv=6.5 m/min"});
  EXPECT_THAT(message, HasSubstr("a.csv"));
  EXPECT_THAT(message, HasSubstr("4 m/min"));
  EXPECT_THAT(message, HasSubstr("6.5 m/min"));
}

TEST(OperatingPointSetPoints, LogsInTwoVariablesAreRefusedNamingBoth) {
  const std::string message = OpInputErrorOf(
      {OpLogNamed("wfs.csv", "4 m/min"), OpLogNamed("volts.csv", "21.5 V")}, {});
  EXPECT_THAT(message, HasSubstr("wfs.csv"));
  EXPECT_THAT(message, HasSubstr("volts.csv"));
}

TEST(OperatingPointSetPoints, MissingUnknownAndRepeatedSetPointsAreRefused) {
  EXPECT_THAT(OpInputErrorOf({OpLogNamed("a.csv", "4 m/min"), OpLogNamed("b.csv", "")}, {}),
              HasSubstr("b.csv has no set-point"));
  EXPECT_THAT(OpInputErrorOf({OpLogNamed("a.csv", "")}, {"z.csv=4 m/min"}),
              HasSubstr("z.csv is not one of the logs"));
  EXPECT_THAT(OpInputErrorOf({OpLogNamed("a.csv", "")}, {"4 m/min", "5 m/min"}),
              HasSubstr("twice"));
  EXPECT_THAT(OpInputErrorOf({OpLogNamed("a.csv", "")}, {"a.csv=4 m/min", "a.csv=4 m/min"}),
              HasSubstr("twice"));
  EXPECT_THAT(OpInputErrorOf({OpLogNamed("a.csv", "")}, {"a.csv="}), HasSubstr("no set-point"));
  EXPECT_NE(OpInputErrorOf({OpLogNamed("a.csv", "")}, {"6.5 furlongs"}), "");
  EXPECT_NE(OpInputErrorOf({OpLogNamed("a.csv", "6.5 knots")}, {}), "");
}

}  // namespace
}  // namespace gmaw
