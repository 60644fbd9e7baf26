// Phase segmentation on piecewise logs whose switching instants are known
// (tests/testing/synthetic_weld_log.h, fixed seeds): at least 99.5 % of the
// boundaries within one sample and no phase invented, at other rates and
// noise levels, through arc-voltage dips and creeping short circuits.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <stdexcept>

#include "gmaw/core/errors.h"
#include "gmaw/log/phase_segmentation.h"
#include "gmaw/sim/process_simulator.h"
#include "testing/synthetic_weld_log.h"

namespace gmaw {
namespace {

using testing::MakeSyntheticWeldLog;
using testing::ScoreBoundaries;
using testing::SyntheticWeldOptions;

// The requirement on boundaries found within one sample.
constexpr double kRequiredFoundFraction = 0.995;

struct Condition {
  const char* name;
  double rate_Hz;
  double current_noise_sd_A;
  double voltage_noise_sd_V;
};

// Rates from a slow scope export to a fast acquisition; noise from none to
// well above the acquisition model's 2 A and 0.25 V.
constexpr Condition kConditions[] = {
    {"10 kHz, no noise", 10e3, 0, 0},       {"10 kHz, 2 A / 0.25 V", 10e3, 2, 0.25},
    {"10 kHz, 6 A / 1 V", 10e3, 6, 1.0},    {"50 kHz, no noise", 50e3, 0, 0},
    {"50 kHz, 2 A / 0.25 V", 50e3, 2, 0.25}, {"50 kHz, 6 A / 1 V", 50e3, 6, 1.0},
    {"200 kHz, no noise", 200e3, 0, 0},     {"200 kHz, 2 A / 0.25 V", 200e3, 2, 0.25},
    {"200 kHz, 6 A / 1 V", 200e3, 6, 1.0},
};

SyntheticWeldOptions OptionsFor(const Condition& condition, std::uint64_t seed) {
  SyntheticWeldOptions options;
  options.seed = seed;
  options.rate_Hz = condition.rate_Hz;
  options.duration_s = 2.0;
  options.current_noise_sd_A = condition.current_noise_sd_A;
  options.voltage_noise_sd_V = condition.voltage_noise_sd_V;
  return options;
}

// Long short circuits; slopes that bring the current back to its floor in
// each arc, so that R1 i stays a few volts.
SyntheticWeldOptions CreepingOptions(const Condition& condition, std::uint64_t seed) {
  SyntheticWeldOptions options = OptionsFor(condition, seed);
  options.sc_mean_s = 8e-3;
  options.sc_sd_s = 1e-3;
  options.sc_slope_A_per_s = 30e3;
  options.arc_slope_A_per_s = -40e3;
  return options;
}

TEST(PhaseSegmentation, FindsEverySwitchOfANoiselessLogAtItsSample) {
  const auto truth = MakeSyntheticWeldLog(OptionsFor(kConditions[3], 11));
  const auto phases = SegmentPhases(truth.log);
  const auto score = ScoreBoundaries(truth, phases, /*tolerance_samples=*/0);
  EXPECT_GT(score.switches, 200u);
  EXPECT_EQ(score.found, score.switches);
  EXPECT_EQ(score.invented, 0u);
}

TEST(PhaseSegmentation, DropsThePartialPhasesAtTheLogsEndsAndAlternates) {
  const auto truth = MakeSyntheticWeldLog(OptionsFor(kConditions[4], 12));
  const auto phases = SegmentPhases(truth.log);
  ASSERT_FALSE(phases.empty());
  EXPECT_EQ(phases.front().begin, truth.switch_samples.front());
  EXPECT_EQ(phases.back().end, truth.switch_samples.back());
  EXPECT_EQ(phases.front().phase, Phase::kShortCircuit);  // the log begins in an arc
  for (std::size_t p = 0; p < phases.size(); ++p) {
    EXPECT_LT(phases[p].begin, phases[p].end);
    EXPECT_EQ(phases[p].start_s, truth.log.time_s[phases[p].begin]);
    EXPECT_EQ(phases[p].end_s, truth.log.time_s[phases[p].end]);
    if (p > 0) {
      EXPECT_EQ(phases[p].begin, phases[p - 1].end);
      EXPECT_NE(phases[p].phase, phases[p - 1].phase);
    }
  }
}

TEST(PhaseSegmentation, FindsBoundariesWithinOneSampleAtOtherRatesAndNoiseLevels) {
  std::size_t switches = 0, found = 0, invented = 0;
  for (const Condition& condition : kConditions) {
    for (std::uint64_t seed = 100; seed < 103; ++seed) {
      const auto truth = MakeSyntheticWeldLog(OptionsFor(condition, seed));
      const auto score = ScoreBoundaries(truth, SegmentPhases(truth.log));
      EXPECT_GE(score.found_fraction(), kRequiredFoundFraction) << condition.name;
      EXPECT_EQ(score.invented, 0u) << condition.name << ", seed " << seed;
      switches += score.switches;
      found += score.found;
      invented += score.invented;
    }
  }
  std::printf("segmentation: %zu of %zu boundaries within one sample (%.3f %%), %zu invented\n",
              found, switches, 100.0 * static_cast<double>(found) / static_cast<double>(switches),
              invented);
  ::testing::Test::RecordProperty("boundaries", static_cast<int>(switches));
  ::testing::Test::RecordProperty("found_within_one_sample", static_cast<int>(found));
}

// The simulator's open-loop logs (the exact plant of the paper's model,
// switched anywhere between samples, through a quantising, saturating ADC
// with noise): the switching instants are in its truth.
struct SimulatedCondition {
  const char* name;
  void (*adjust)(ProcessSimulationOptions&);
};

constexpr SimulatedCondition kSimulatedConditions[] = {
    {"defaults (renewal, 21.1 V, 50 kHz, 2 A / 0.25 V, 12 bits)", [](ProcessSimulationOptions&) {}},
    {"coupled transfer", [](ProcessSimulationOptions& o) { o.transfer.model = TransferModel::kCoupled; }},
    {"PRBS excitation", [](ProcessSimulationOptions& o) { o.excitation.kind = ExcitationKind::kPrbs; }},
    {"multisine excitation",
     [](ProcessSimulationOptions& o) { o.excitation.kind = ExcitationKind::kMultisine; }},
    {"10 kHz", [](ProcessSimulationOptions& o) { o.acquisition.rate_Hz = 10e3; }},
    {"200 kHz", [](ProcessSimulationOptions& o) { o.acquisition.rate_Hz = 200e3; }},
    {"6 A / 1 V of noise",
     [](ProcessSimulationOptions& o) {
       o.acquisition.current_noise_sd_A = 6;
       o.acquisition.voltage_noise_sd_V = 1;
     }},
    {"ideal converter", [](ProcessSimulationOptions& o) { o.acquisition.adc_bits = 0; }},
};

TEST(PhaseSegmentation, FindsTheSimulatorsSwitchesWithinOneSample) {
  std::size_t switches = 0, found = 0, invented = 0;
  for (const SimulatedCondition& condition : kSimulatedConditions) {
    for (std::uint64_t seed = 1; seed <= 2; ++seed) {
      ProcessSimulationOptions options;
      options.seed = seed;
      condition.adjust(options);
      const ProcessSimulation simulation = SimulateProcess(CircuitModel{}, options);
      std::vector<std::size_t> samples;
      std::vector<Phase> to;
      for (const SwitchingInstant& instant : simulation.truth.switches) {
        const auto& t = simulation.log.time_s;
        samples.push_back(static_cast<std::size_t>(
            std::lower_bound(t.begin(), t.end(), instant.t_s) - t.begin()));
        to.push_back(instant.phase);
      }
      const auto score = ScoreBoundaries(samples, to, SegmentPhases(simulation.log));
      EXPECT_GE(score.found_fraction(), kRequiredFoundFraction) << condition.name;
      EXPECT_EQ(score.invented, 0u) << condition.name << ", seed " << seed;
      switches += score.switches;
      found += score.found;
      invented += score.invented;
    }
  }
  std::printf("segmentation of simulated logs: %zu of %zu boundaries within one sample "
              "(%.3f %%), %zu invented\n",
              found, switches, 100.0 * static_cast<double>(found) / static_cast<double>(switches),
              invented);
}

TEST(PhaseSegmentation, DoesNotTakeDipsOfTheArcVoltageForShortCircuits) {
  for (const double delay_s : {1e-3, 9e-3}) {  // on the current's ramp, then on its floor
    for (const double dip_s : {0.05e-3, 0.3e-3, 1.0e-3}) {
      SyntheticWeldOptions options = OptionsFor(kConditions[4], 21);
      options.dip_probability = 0.5;
      options.dip_delay_s = delay_s;
      options.dip_duration_s = dip_s;
      const auto truth = MakeSyntheticWeldLog(options);
      const auto score = ScoreBoundaries(truth, SegmentPhases(truth.log));
      EXPECT_GE(score.found_fraction(), kRequiredFoundFraction) << delay_s << " " << dip_s;
      EXPECT_EQ(score.invented, 0u) << delay_s << " " << dip_s;
    }
  }
}

TEST(PhaseSegmentation, KeepsALongShortCircuitWhoseVoltageCreepsUpInOnePiece) {
  // Bridges of 8 ms whose voltage creeps at 1.8 V/ms from R1 i: near the
  // end it passes threshold + hysteresis (16.4 V) before the re-ignition.
  for (const Condition& condition : {kConditions[3], kConditions[4], kConditions[5]}) {
    SyntheticWeldOptions options = CreepingOptions(condition, 31);
    options.creep_V_per_s = 1.8e3;
    const auto truth = MakeSyntheticWeldLog(options);
    const auto score = ScoreBoundaries(truth, SegmentPhases(truth.log));
    EXPECT_GE(score.found_fraction(), kRequiredFoundFraction) << condition.name;
    EXPECT_EQ(score.invented, 0u) << condition.name;
  }
}

TEST(PhaseSegmentation, HoldsAShortCircuitWhoseVoltageHoversAtTheThresholdWithNoise) {
  // Creeping to about 15.5 V: with 1 V of noise the voltage crosses both
  // the threshold and threshold + hysteresis again and again.
  SyntheticWeldOptions options = CreepingOptions(kConditions[5], 32);
  options.sc_sd_s = 0.5e-3;
  options.creep_V_per_s = 1.45e3;
  const auto truth = MakeSyntheticWeldLog(options);
  const auto score = ScoreBoundaries(truth, SegmentPhases(truth.log));
  EXPECT_GE(score.found_fraction(), kRequiredFoundFraction);
  EXPECT_EQ(score.invented, 0u);
}

TEST(PhaseSegmentation, UsesTheThresholdItIsGiven) {
  const auto truth = MakeSyntheticWeldLog(OptionsFor(kConditions[3], 41));
  SegmentationOptions options;
  options.threshold_V = 0.5;  // below every short-circuit voltage of the log
  EXPECT_TRUE(SegmentPhases(truth.log, options).empty());
}

TEST(PhaseSegmentation, RefusesALogWithoutVoltageOrCurrentAndBadOptions) {
  WeldLog log;
  log.path = "scope.csv";
  log.time_s = {0, 1};
  log.i_w_A = {1, 2};
  EXPECT_THROW(
      {
        try {
          SegmentPhases(log);
        } catch (const InputError& error) {
          EXPECT_THAT(error.what(), ::testing::StartsWith("scope.csv: phase segmentation needs"));
          throw;
        }
      },
      InputError);
  log.u_arc_V = {20, 20};
  SegmentationOptions negative;
  negative.min_arc_s = -1;
  EXPECT_THROW(SegmentPhases(log, negative), std::invalid_argument);
}

}  // namespace
}  // namespace gmaw
