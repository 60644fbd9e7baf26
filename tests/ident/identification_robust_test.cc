// The identification's choices beyond the paper's criterion: a robust
// loss for current spikes, the measured initial current, the global
// search, the joint current+voltage fit, samples at ADC full scale, logs
// at several operating points, and the options' own checks.

#include <cmath>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "gmaw/ident/model_identification.h"
#include "gmaw/core/random.h"
#include "testing/ident_simulated_logs.h"

namespace gmaw {
namespace {

using ::testing::HasSubstr;

// The accuracy figure for R_arc, E_ac and R1.
constexpr double kRobustAccuracy = 0.02;

ModelIdentification IdentifyLogs(const std::vector<WeldLog>& logs,
                             const IdentificationOptions& options = {}) {
  return IdentifyModel(logs, SourceParameters{}, options);
}

double RelativeError(const ParameterEstimate& e, double truth) {
  return std::abs(e.value / truth - 1.0);
}

// Current spikes of +150 A on 2 % of the samples: the arc of a spatter
// ball or a transducer's glitch, which least squares chases.
WeldLog WithSpikes(WeldLog log) {
  Random random(77);
  log.i_w_A.Apply([&](double i) { return random.Uniform() < 0.02 ? i + 150.0 : i; });
  return log;
}

TEST(IdentificationRobust, HubersLossKeepsTheArcWithinTwoPercentWhereLeastSquaresIsPulledAway) {
  const CircuitModel truth = testing::PaperCircuit();
  const std::vector<WeldLog> logs = {
      WithSpikes(testing::SimulateLog(truth, {.duration_s = 1.0, .seed = 31}).log)};
  IdentificationOptions huber;
  huber.loss = ResidualLoss::kHuber;
  const ModelIdentification squared = IdentifyLogs(logs);
  const ModelIdentification robust = IdentifyLogs(logs, huber);
  ASSERT_TRUE(squared.IsUsable() && robust.IsUsable()) << robust.UnusableReason();
  EXPECT_GT(RelativeError(squared.arc.parameters[1], truth.arc.E_ac_V), kRobustAccuracy)
      << "the spikes must matter, or this test shows nothing";
  EXPECT_LT(RelativeError(robust.arc.parameters[0], truth.arc.R_arc_ohm), kRobustAccuracy);
  EXPECT_LT(RelativeError(robust.arc.parameters[1], truth.arc.E_ac_V), kRobustAccuracy);
  EXPECT_LT(RelativeError(robust.short_circuit.parameters[0], truth.short_circuit.R1_ohm),
            2 * kRobustAccuracy);
}

TEST(IdentificationRobust, TheMeasuredInitialCurrentIsHeldAndStillFitsTheArc) {
  const CircuitModel truth = testing::PaperCircuit();
  const std::vector<WeldLog> logs = {testing::SimulateLog(truth, {.duration_s = 1.0, .seed = 32}).log};
  IdentificationOptions measured;
  measured.initial_current = InitialCurrent::kMeasured;
  const ModelIdentification id = IdentifyLogs(logs, measured);
  ASSERT_TRUE(id.IsUsable()) << id.UnusableReason();
  // Each segment starts from its first logged sample, noise and all.
  const auto& segments = id.segments.front();
  std::size_t k = 0;
  for (const PhaseSegment& segment : segments) {
    if (segment.phase != Phase::kArc || k >= id.arc.initial_currents_A.size()) continue;
    EXPECT_EQ(id.arc.initial_currents_A[k], logs.front().i_w_A[segment.begin]);
    ++k;
  }
  EXPECT_LT(RelativeError(id.arc.parameters[0], truth.arc.R_arc_ohm), kRobustAccuracy);
  EXPECT_LT(RelativeError(id.arc.parameters[1], truth.arc.E_ac_V), kRobustAccuracy);
}

TEST(IdentificationRobust, TheGlobalSearchEndsAtTheSameOptimumAsTheLocalFit) {
  const std::vector<WeldLog> logs = {
      testing::SimulateLog(testing::FastCapacitorCircuit(), {.duration_s = 0.5, .seed = 33}).log};
  IdentificationOptions global;
  global.global_search = true;
  // A tenth of the default budget: the local refinement that follows ends
  // at the optimum from anywhere in its basin, and the sanitizer build
  // runs this ten times slower.
  global.global_max_evaluations = 300;
  const ModelIdentification local = IdentifyLogs(logs);
  const ModelIdentification searched = IdentifyLogs(logs, global);
  ASSERT_TRUE(local.IsUsable() && searched.IsUsable());
  EXPECT_TRUE(searched.short_circuit.summary.global_search);
  for (const Phase phase : {Phase::kShortCircuit, Phase::kArc}) {
    // Both refinements stop within 0.03 standard errors of the optimum.
    const auto& a = local.phase(phase).parameters;
    const auto& b = searched.phase(phase).parameters;
    for (std::size_t j = 0; j < a.size(); ++j) {
      EXPECT_NEAR(a[j].value, b[j].value, 0.1 * a[j].std_error) << a[j].name;
    }
  }
}

TEST(IdentificationRobust, SamplesAtAdcFullScaleAreLeftOutCountedAndDoNotBiasTheFit) {
  const CircuitModel truth = testing::PaperCircuit();
  // A 300-A transducer range: the short circuits' peaks (up to 400 A) clip.
  const ProcessSimulation simulation =
      testing::SimulateLog(truth, {.duration_s = 1.0, .seed = 34, .current_full_scale_A = 300});
  ASSERT_GT(simulation.truth.current_saturated, 0u);
  // The reader flags the flat tops at full scale (weld_log.h), as it does
  // for an acquisition system's export.
  const std::vector<WeldLog> logs = {ParseWeldLog(FormatWeldLog(simulation.log), "clipped.csv")};
  ASSERT_FALSE(logs.front().current_saturated.empty());
  const ModelIdentification id = IdentifyLogs(logs);
  ASSERT_TRUE(id.IsUsable()) << id.UnusableReason();
  const std::size_t counted = id.short_circuit.exclusions.samples_current_full_scale +
                              id.arc.exclusions.samples_current_full_scale;
  EXPECT_GT(counted, 0u);
  EXPECT_LE(counted, logs.front().current_saturated.size());
  EXPECT_THAT(id.short_circuit.warnings, ::testing::Contains(HasSubstr("full scale")));
  EXPECT_LT(RelativeError(id.arc.parameters[0], truth.arc.R_arc_ohm), kRobustAccuracy);
  EXPECT_LT(RelativeError(id.arc.parameters[1], truth.arc.E_ac_V), kRobustAccuracy);
}

TEST(IdentificationRobust, LogsAtTwoOperatingPointsTogetherSeparateTheArcsResistanceFromItsVoltage) {
  const CircuitModel truth = testing::PaperCircuit();
  ProcessSimulationOptions low, high;
  low.duration_s = high.duration_s = 0.5;
  low.seed = 35;
  high.seed = 36;
  high.excitation.e_w_V = 26.0;  // the arc's current settles 50 A higher
  const std::vector<WeldLog> one = {SimulateProcess(truth, low).log};
  const std::vector<WeldLog> both = {one.front(), SimulateProcess(truth, high).log};
  const ModelIdentification single = IdentifyLogs(one);
  const ModelIdentification multi = IdentifyLogs(both);
  ASSERT_TRUE(single.IsUsable() && multi.IsUsable());
  EXPECT_EQ(multi.sources.size(), 2u);
  EXPECT_GT(multi.arc.fit.segments, single.arc.fit.segments);
  EXPECT_LT(std::abs(multi.arc.correlation(0, 1)), std::abs(single.arc.correlation(0, 1)));
  EXPECT_LT(multi.arc.parameters[0].relative_std_error, single.arc.parameters[0].relative_std_error);
}

TEST(IdentificationRobust, ValidationScoresALogItWasNotFittedOnAtTheNoiseLevel) {
  const CircuitModel truth = testing::PaperCircuit();
  const std::vector<WeldLog> fit = {testing::SimulateLog(truth, {.duration_s = 0.5, .seed = 37}).log};
  const ProcessSimulation other = testing::SimulateLog(truth, {.duration_s = 0.5, .seed = 38});
  const ModelIdentification id = IdentifyLogs(fit);
  ASSERT_TRUE(id.IsUsable());
  const ModelValidation validation = ValidateModel(id.model, other.log, {});
  const double variance = testing::CurrentNoiseVariance_A2(other.truth.options);
  // The model's own error adds to the noise on a fresh log, a few percent.
  EXPECT_NEAR(validation.mse_current_A2 / variance, 1.0, 0.1);
  EXPECT_GT(validation.short_circuit.segments, 0u);
  EXPECT_GT(validation.arc.samples, 0u);
}

TEST(IdentificationOptionsCheck, RefusesEachNonsensicalSettingWithItsName) {
  const auto why = [](auto change) {
    IdentificationOptions options;
    change(options);
    std::string reason;
    EXPECT_FALSE(options.IsValid(&reason));
    return reason;
  };
  EXPECT_TRUE(IdentificationOptions{}.IsValid(nullptr));
  EXPECT_THAT(why([](auto& o) { o.exclude_after_switch_s = -1; }), HasSubstr("exclude_after_switch_s"));
  EXPECT_THAT(why([](auto& o) { o.exclude_before_switch_s = NAN; }), HasSubstr("exclude_before_switch_s"));
  EXPECT_THAT(why([](auto& o) { o.min_segments = 0; }), HasSubstr("min_segments"));
  EXPECT_THAT(why([](auto& o) { o.max_iterations = 0; }), HasSubstr("max_iterations"));
  EXPECT_THAT(why([](auto& o) { o.converged_cost_change = 0; }), HasSubstr("converged_cost_change"));
  EXPECT_THAT(why([](auto& o) { o.max_lag = 0; }), HasSubstr("max_lag"));
  EXPECT_THAT(why([](auto& o) { o.max_abs_correlation = 1.5; }), HasSubstr("max_abs_correlation"));
  EXPECT_THAT(why([](auto& o) { o.segmentation.threshold_V = 0; }), HasSubstr("threshold_V"));
  EXPECT_THROW(IdentifyModel({testing::SimulateLog(testing::PaperCircuit(), {}).log},
                             SourceParameters{}, [] {
                               IdentificationOptions o;
                               o.max_lag = 0;
                               return o;
                             }()),
               std::invalid_argument);
}

}  // namespace
}  // namespace gmaw
