// Identification on simulated logs whose truth is known: the estimates,
// their intervals, the fitted noise level, and the identifiability
// findings a welding engineer is told.

#include "gmaw/ident/model_identification.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "testing/ident_simulated_logs.h"

namespace gmaw {
namespace {

using ::testing::HasSubstr;

// The accuracy figure for the parameters a constant-E_W log
// determines well (R_arc, E_ac, R1): within 2 % of the truth.
constexpr double kParameterAccuracy = 0.02;
// A 95 % interval misses the truth one time in twenty by design:
// identification_calibration_test checks that rate over 20 seeds. Each
// single-log test here uses one fixed seed and asserts the interval only
// for the parameters the issue names (R_arc, E_ac, R1).

// The fitted current MSE against the simulated noise variance: the issue
// asks for 5 %; with 40 000 samples or more the MSE's own sampling spread
// is about 0.7 % (sqrt(2/N)).
constexpr double kNoiseAgreement = 0.05;

struct Case {
  const char* name;
  CircuitModel model;
  testing::SimulatedLogOptions log;
};

ModelIdentification IdentifySimulation(const ProcessSimulation& simulation,
                             const IdentificationOptions& options = {}) {
  const std::vector<WeldLog> logs = {simulation.log};
  return IdentifyModel(logs, simulation.truth.model.known, options);
}

void ExpectWithinAccuracyAndInterval(const PhaseIdentification& phase,
                                     const CircuitModel& truth, int j) {
  const double value = PhaseParameters(truth, phase.phase)[static_cast<std::size_t>(j)];
  const ParameterEstimate& e = phase.parameters[static_cast<std::size_t>(j)];
  EXPECT_NEAR(e.value / value, 1.0, kParameterAccuracy) << e.name;
  EXPECT_LE(e.ci95_low, value) << e.name;
  EXPECT_GE(e.ci95_high, value) << e.name;
}

TEST(IdentificationAccuracy, ThePapersCircuitAt100kHzGivesRarcEacAndR1WithinTwoPercentAndTheirIntervals) {
  const CircuitModel truth = testing::PaperCircuit();
  const ProcessSimulation simulation =
      testing::SimulateLog(truth, {.duration_s = 2.0, .rate_Hz = 100e3, .seed = 11});
  const ModelIdentification id = IdentifySimulation(simulation);
  ASSERT_TRUE(id.IsUsable()) << id.UnusableReason();
  ExpectWithinAccuracyAndInterval(id.arc, truth, 0);
  ExpectWithinAccuracyAndInterval(id.arc, truth, 1);
  ExpectWithinAccuracyAndInterval(id.short_circuit, truth, 0);
}

TEST(IdentificationAccuracy, ACircuitThatIsNotThePapersGivesAllFiveParametersWellDetermined) {
  // R2 C = 1.2 ms: every short circuit shows the capacitor's charge.
  const CircuitModel truth = testing::FastCapacitorCircuit();
  const ProcessSimulation simulation =
      testing::SimulateLog(truth, {.duration_s = 2.0, .rate_Hz = 100e3, .seed = 23});
  const ModelIdentification id = IdentifySimulation(simulation);
  ASSERT_TRUE(id.IsUsable()) << id.UnusableReason();
  ExpectWithinAccuracyAndInterval(id.arc, truth, 0);
  ExpectWithinAccuracyAndInterval(id.arc, truth, 1);
  ExpectWithinAccuracyAndInterval(id.short_circuit, truth, 0);
  for (const ParameterEstimate& e : id.short_circuit.parameters) {
    EXPECT_LT(e.relative_std_error, 0.25) << e.name << " should be well determined";
  }
  EXPECT_THAT(id.short_circuit.warnings, ::testing::Not(::testing::Contains(HasSubstr("poorly"))));
}

TEST(IdentificationAccuracy, At20kHzTheIntervalsWidenToHoldTheTruth) {
  // At a fifth of the rate R1 is known to about 4 % only (the samples
  // right after the onset carry most of it): the intervals say so.
  const CircuitModel truth = testing::FastCapacitorCircuit();
  const ProcessSimulation simulation =
      testing::SimulateLog(truth, {.duration_s = 2.0, .rate_Hz = 20e3, .seed = 22});
  const ModelIdentification id = IdentifySimulation(simulation);
  ASSERT_TRUE(id.IsUsable()) << id.UnusableReason();
  ExpectWithinAccuracyAndInterval(id.arc, truth, 0);
  ExpectWithinAccuracyAndInterval(id.arc, truth, 1);
  const ParameterEstimate& R1 = id.short_circuit.parameters[0];
  EXPECT_LE(R1.ci95_low, truth.short_circuit.R1_ohm);
  EXPECT_GE(R1.ci95_high, truth.short_circuit.R1_ohm);
  EXPECT_GT(R1.relative_std_error, 0.02) << "the interval is wider than at 100 kHz";
}

TEST(IdentificationAccuracy, TheFittedCurrentMseIsTheSimulatedNoiseVariance) {
  const ProcessSimulation simulation =
      testing::SimulateLog(testing::PaperCircuit(), {.duration_s = 1.0, .rate_Hz = 100e3, .seed = 13});
  const double variance = testing::CurrentNoiseVariance_A2(simulation.truth.options);
  const ModelIdentification id = IdentifySimulation(simulation);
  ASSERT_TRUE(id.IsUsable()) << id.UnusableReason();
  for (const PhaseIdentification* phase : {&id.short_circuit, &id.arc}) {
    EXPECT_NEAR(phase->fit.mse_current_A2 / variance, 1.0, kNoiseAgreement) << PhaseName(phase->phase);
    EXPECT_NEAR(phase->fit.noise_variance_current_A2 / variance, 1.0, kNoiseAgreement)
        << PhaseName(phase->phase);
  }
  EXPECT_NEAR(id.mse_current_A2 / variance, 1.0, kNoiseAgreement);
}

TEST(IdentificationAccuracy, WhiteNoiseLeavesWhiteResidualsAndAConstantInputNoCrossCorrelation) {
  const ProcessSimulation simulation =
      testing::SimulateLog(testing::PaperCircuit(), {.duration_s = 1.0, .rate_Hz = 50e3, .seed = 14});
  const ModelIdentification id = IdentifySimulation(simulation);
  ASSERT_TRUE(id.IsUsable()) << id.UnusableReason();
  for (const PhaseIdentification* phase : {&id.short_circuit, &id.arc}) {
    EXPECT_TRUE(phase->residuals.white) << PhaseName(phase->phase);
    EXPECT_TRUE(phase->residuals.input_constant) << PhaseName(phase->phase);
    EXPECT_TRUE(phase->residuals.input_cross_correlation.empty());
  }
}

TEST(IdentificationAccuracy, APrbsLogIsCheckedForResidualInputCorrelationAndPasses) {
  const ProcessSimulation simulation = testing::SimulateLog(
      testing::PaperCircuit(),
      {.duration_s = 1.0, .rate_Hz = 50e3, .seed = 15, .excitation = ExcitationKind::kPrbs});
  const ModelIdentification id = IdentifySimulation(simulation);
  ASSERT_TRUE(id.IsUsable()) << id.UnusableReason();
  for (const PhaseIdentification* phase : {&id.short_circuit, &id.arc}) {
    EXPECT_FALSE(phase->residuals.input_constant) << PhaseName(phase->phase);
    EXPECT_EQ(phase->residuals.input_cross_correlation.size(), 21u);
    // The model explains E_W's effect: at most one lag of 21 outside the
    // 99 % band (two or more happen by chance 1.9 % of the time).
    EXPECT_LE(phase->residuals.input_cross_correlation_outside, 1) << PhaseName(phase->phase);
  }
}

TEST(IdentificationAccuracy, ThePapersTwoFaradCapacitorIsReportedAsPoorlyDeterminedWithTheExperimentThatWouldFixIt) {
  const ProcessSimulation simulation =
      testing::SimulateLog(testing::PaperCircuit(), {.duration_s = 1.0, .rate_Hz = 50e3, .seed = 16});
  const ModelIdentification id = IdentifySimulation(simulation);
  ASSERT_TRUE(id.IsUsable()) << id.UnusableReason();
  const auto& warnings = id.short_circuit.warnings;
  EXPECT_THAT(warnings, ::testing::Contains(HasSubstr("R2_ohm")));
  EXPECT_THAT(warnings, ::testing::Contains(HasSubstr("Longer short circuits")));
  const ParameterEstimate& R2 = id.short_circuit.parameters[1];
  EXPECT_TRUE(R2.relative_std_error > 0.25 || R2.at_bound);
}

TEST(IdentificationAccuracy, TheJointVoltageFitDeterminesR1FarBetterThanTheCurrentAlone) {
  const CircuitModel truth = testing::PaperCircuit();
  const ProcessSimulation simulation =
      testing::SimulateLog(truth, {.duration_s = 1.0, .rate_Hz = 50e3, .seed = 17});
  IdentificationOptions joint;
  joint.outputs = FitOutputs::kCurrentAndVoltage;
  const ModelIdentification current_only = IdentifySimulation(simulation);
  const ModelIdentification both = IdentifySimulation(simulation, joint);
  ASSERT_TRUE(current_only.IsUsable() && both.IsUsable());
  // The joint voltage u_arc = R1 i + v_c measures R1 almost directly.
  EXPECT_LT(both.short_circuit.parameters[0].relative_std_error,
            0.5 * current_only.short_circuit.parameters[0].relative_std_error);
  ExpectWithinAccuracyAndInterval(both.short_circuit, truth, 0);
  ExpectWithinAccuracyAndInterval(both.arc, truth, 0);
  ExpectWithinAccuracyAndInterval(both.arc, truth, 1);
}

}  // namespace
}  // namespace gmaw
