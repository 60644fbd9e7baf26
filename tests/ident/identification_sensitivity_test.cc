// The identification's derivatives are exact: Van Loan's block exponential
// against central differences of the plant itself, and the simulated
// segment's sensitivities against central differences of the simulation.

#include "gmaw/ident/identification_sensitivity.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "gmaw/ident/identification_segment.h"
#include "gmaw/model/switched_plant.h"
#include "testing/ident_simulated_logs.h"

namespace gmaw {
namespace {

// Central differences in ln(theta) with this step have a truncation error
// of about step^2 / 6 times the third derivative (1e-10 relative) and a
// rounding error of about 1e-16 / step (1e-11): agreement to 1e-7 of the
// derivative's scale leaves a wide margin for both.
constexpr double kLogStep = 1e-5;
constexpr double kRelativeAgreement = 1e-7;

CircuitModel WithLogShift(CircuitModel model, Phase phase, int j, double shift) {
  auto theta = PhaseParameters(model, phase);
  theta[j] *= std::exp(shift);
  SetPhaseParameters(phase, theta, &model);
  return model;
}

// The segments of `phase` in 50 ms of a simulated log of `model`, with
// the log their samples point into.
struct PhaseData {
  PhaseData(const CircuitModel& model, Phase phase)
      : logs{testing::SimulateLog(model, {.duration_s = 0.05}).log},
        segments{SegmentPhases(logs.front())},
        data(PrepareIdentificationData(logs, segments, phase, {})) {}
  const std::vector<WeldLog> logs;
  const std::vector<std::vector<PhaseSegment>> segments;
  const IdentificationData data;
};

class SensitivityTest : public ::testing::TestWithParam<Phase> {};

TEST_P(SensitivityTest, PlantDerivativesAgreeWithCentralDifferencesOfThePlant) {
  const Phase phase = GetParam();
  for (const CircuitModel& model : {testing::PaperCircuit(), testing::FastCapacitorCircuit()}) {
    for (const double step_s : {10e-6, 20e-6, 1e-3}) {
      const DiscretePhaseSensitivity s = DiscretisePhaseWithSensitivity(model, phase, step_s);
      const DiscretePhase plain = DiscretisePhase(model, phase, step_s);
      EXPECT_EQ(s.plant.Phi, plain.Phi) << "the plant is the shared one";
      EXPECT_EQ(s.plant.Gamma, plain.Gamma);
      for (int j = 0; j < PhaseParameterCount(phase); ++j) {
        const DiscretePhase up = DiscretisePhase(WithLogShift(model, phase, j, kLogStep), phase, step_s);
        const DiscretePhase down = DiscretisePhase(WithLogShift(model, phase, j, -kLogStep), phase, step_s);
        const Eigen::Matrix2d dPhi = (up.Phi - down.Phi) / (2 * kLogStep);
        const Eigen::Matrix2d dGamma = (up.Gamma - down.Gamma) / (2 * kLogStep);
        const double scale = std::max({s.dPhi[j].norm(), s.dGamma[j].norm(), 1e-300});
        EXPECT_LT((s.dPhi[j] - dPhi).norm(), kRelativeAgreement * scale)
            << PhaseParameterName(phase, j) << " at h = " << step_s;
        EXPECT_LT((s.dGamma[j] - dGamma).norm(), kRelativeAgreement * scale)
            << PhaseParameterName(phase, j) << " at h = " << step_s;
      }
    }
  }
}

// A segment of a simulated log, its prediction and the prediction's
// derivatives, against the simulation repeated at shifted parameters.
TEST_P(SensitivityTest, SegmentSensitivitiesAgreeWithCentralDifferencesOfTheSimulation) {
  const Phase phase = GetParam();
  const CircuitModel model = testing::FastCapacitorCircuit();
  const PhaseData phase_data(model, phase);
  const IdentificationData& data = phase_data.data;
  ASSERT_FALSE(data.segments.empty());
  const IdentificationSegment& segment = data.segments.front();
  const double i0 = segment.i_w_A[0];
  const int p = PhaseParameterCount(phase);

  SegmentPrediction at;
  PredictSegment(model, phase, DiscretiseSteps(model, phase, data.steps_s), segment, i0, true, &at);
  for (int j = 0; j < p; ++j) {
    SegmentPrediction up, down;
    const CircuitModel model_up = WithLogShift(model, phase, j, kLogStep);
    const CircuitModel model_down = WithLogShift(model, phase, j, -kLogStep);
    PredictSegment(model_up, phase, DiscretiseSteps(model_up, phase, data.steps_s), segment, i0, false, &up);
    PredictSegment(model_down, phase, DiscretiseSteps(model_down, phase, data.steps_s), segment, i0, false, &down);
    double current_scale = 0, voltage_scale = 0;
    for (std::size_t n = 0; n < segment.size(); ++n) {
      current_scale = std::max(current_scale, std::abs(at.current_d_theta[n * p + j]));
      voltage_scale = std::max(voltage_scale, std::abs(at.voltage_d_theta[n * p + j]));
    }
    for (std::size_t n = 0; n < segment.size(); ++n) {
      EXPECT_NEAR(at.current_d_theta[n * p + j], (up.current_A[n] - down.current_A[n]) / (2 * kLogStep),
                  kRelativeAgreement * current_scale)
          << PhaseParameterName(phase, j) << " sample " << n;
      EXPECT_NEAR(at.voltage_d_theta[n * p + j], (up.voltage_V[n] - down.voltage_V[n]) / (2 * kLogStep),
                  kRelativeAgreement * voltage_scale)
          << PhaseParameterName(phase, j) << " sample " << n;
    }
  }
  // The prediction is affine in the initial current: its derivative is the
  // difference of two simulations one ampere apart.
  SegmentPrediction plus_one;
  PredictSegment(model, phase, DiscretiseSteps(model, phase, data.steps_s), segment, i0 + 1.0, false, &plus_one);
  for (std::size_t n = 0; n < segment.size(); ++n) {
    EXPECT_NEAR(at.current_d_i0[n], plus_one.current_A[n] - at.current_A[n], 1e-9);
    EXPECT_NEAR(at.voltage_d_i0[n], plus_one.voltage_V[n] - at.voltage_V[n], 1e-9);
  }
}

TEST_P(SensitivityTest, ThePredictionIsTheSharedPlantRunFromTheSwitch) {
  // The segment's simulation must be the simulator's plant, not a second
  // one: run SwitchedPlant over the same steps and compare.
  const Phase phase = GetParam();
  const CircuitModel model = testing::PaperCircuit();
  const PhaseData phase_data(model, phase);
  const IdentificationData& data = phase_data.data;
  ASSERT_FALSE(data.segments.empty());
  const IdentificationSegment& segment = data.segments.front();
  const double i0 = 150.0;
  SegmentPrediction prediction;
  PredictSegment(model, phase, DiscretiseSteps(model, phase, data.steps_s), segment, i0, false, &prediction);

  SwitchedPlant plant(model, phase, i0);
  const WeldLog& log = phase_data.logs.front();
  const std::size_t b = segment.begin;
  plant.Advance(log.e_w_V[b - 1], 0.5 * (log.time_s[b] - log.time_s[b - 1]));
  // Rounding of the step table (1e-4 of a step) and of the exponential.
  constexpr double kAgreement_A = 1e-6;
  for (std::size_t n = 0; n < segment.size(); ++n) {
    EXPECT_NEAR(prediction.current_A[n], plant.current_A(), kAgreement_A) << "sample " << n;
    EXPECT_NEAR(prediction.voltage_V[n], plant.joint_voltage_V(), kAgreement_A) << "sample " << n;
    if (n + 1 < segment.size()) plant.Advance(log.e_w_V[b + n], log.time_s[b + n + 1] - log.time_s[b + n]);
  }
}

INSTANTIATE_TEST_SUITE_P(BothPhases, SensitivityTest,
                         ::testing::Values(Phase::kShortCircuit, Phase::kArc),
                         [](const auto& info) {
                           return std::string(info.param == Phase::kArc ? "Arc" : "ShortCircuit");
                         });

}  // namespace
}  // namespace gmaw
