// The open-loop process simulation: its logs follow the model between
// switches, switch where the truth says and not on the sample grid, are the
// same bytes for a seed, and read back by the weld metrics they give the
// phase durations that were asked for. Also the excitations it applies.

#include "testing/stored_sample.h"
#include "gmaw/sim/process_simulator.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <set>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "gmaw/sim/excitation.h"
#include "gmaw/core/json_file.h"
#include "gmaw/log/weld_log.h"
#include "gmaw/log/weld_metrics.h"

namespace gmaw {
namespace {

// A sample statistic is off by more than four standard errors once in
// 16 000 runs by chance.
constexpr double kSimulatorStandardErrors = 4.0;
// The output equation holds to rounding in a noise-free, ideal-ADC log.
// The log keeps u and i in float32: each is rounded by 2^-24 of itself,
// about 2e-6 V at 40 V and 3e-5 A at 500 A, which R_arc takes to 1e-6 V.
constexpr double kOutputEquationTolerance_V = 1e-5;

ProcessSimulationOptions NoiseFree(double duration_s = 0.5) {
  ProcessSimulationOptions options;
  options.duration_s = duration_s;
  options.acquisition.current_noise_sd_A = 0;
  options.acquisition.voltage_noise_sd_V = 0;
  options.acquisition.adc_bits = 0;
  return options;
}

// The phase the truth says sample k lies in.
Phase PhaseAt(const ProcessTruth& truth, double t_s) {
  Phase phase = Phase::kArc;
  for (const SwitchingInstant& s : truth.switches) {
    if (s.t_s > t_s) break;
    phase = s.phase;
  }
  return phase;
}

TEST(ProcessSimulator, ArcSamplesObeyTheArcsOutputEquationAndShortsStayUnderThreshold) {
  const CircuitModel model;
  const ProcessSimulation sim = SimulateProcess(model, NoiseFree());
  ASSERT_GT(sim.truth.switches.size(), 40u);
  for (std::size_t k = 0; k < sim.log.size(); ++k) {
    if (PhaseAt(sim.truth, sim.log.time_s[k]) == Phase::kArc) {
      ASSERT_NEAR(sim.log.u_arc_V[k], model.arc.E_ac_V + model.arc.R_arc_ohm * sim.log.i_w_A[k],
                  kOutputEquationTolerance_V)
          << "sample " << k;
    } else {
      ASSERT_LT(sim.log.u_arc_V[k], 14.4) << "sample " << k;  // the paper's threshold
    }
  }
}

TEST(ProcessSimulator, TheCurrentIsContinuousAcrossEverySwitch) {
  // No step between samples exceeds what the inductor allows:
  // |di/dt| <= max(E_W, (R_L + R_arc) i_max + E_ac - E_W) / L.
  const CircuitModel model;
  const ProcessSimulation sim = SimulateProcess(model, NoiseFree());
  const auto& i = sim.log.i_w_A;
  const double i_max = *std::max_element(i.begin(), i.end());
  const double e_w = sim.truth.options.excitation.e_w_V;
  const double bound =
      std::max(e_w, (model.known.RL_ohm + model.arc.R_arc_ohm) * i_max + model.arc.E_ac_V - e_w) /
      model.known.L_H * sim.truth.options.acquisition.sample_time_s();
  for (std::size_t k = 1; k < i.size(); ++k) {
    ASSERT_LE(std::abs(i[k] - i[k - 1]), bound) << "sample " << k;
  }
}

TEST(ProcessSimulator, SwitchingInstantsFallBetweenSamplesAndAlternate) {
  const ProcessSimulation sim = SimulateProcess(CircuitModel{}, NoiseFree(2.0));
  const double dt = sim.truth.options.acquisition.sample_time_s();
  Phase previous = Phase::kArc;
  int on_grid = 0;
  for (const SwitchingInstant& s : sim.truth.switches) {
    EXPECT_NE(s.phase, previous);
    previous = s.phase;
    on_grid += std::remainder(s.t_s, dt) == 0.0;
  }
  EXPECT_EQ(on_grid, 0);
}

TEST(ProcessSimulator, TheSameSeedGivesTheSameBytesAndAnotherSeedAnotherLog) {
  ProcessSimulationOptions options;
  options.duration_s = 0.2;
  const std::string a = FormatWeldLog(SimulateProcess(CircuitModel{}, options).log);
  const std::string b = FormatWeldLog(SimulateProcess(CircuitModel{}, options).log);
  options.seed = 2;
  const std::string c = FormatWeldLog(SimulateProcess(CircuitModel{}, options).log);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

TEST(ProcessSimulator, NoiseLeavesTheSwitchingInstantsAsTheyWere) {
  ProcessSimulationOptions noisy;
  noisy.duration_s = 0.5;
  ProcessSimulationOptions quiet = noisy;
  quiet.acquisition.current_noise_sd_A = 0;
  const auto a = SimulateProcess(CircuitModel{}, noisy).truth.switches;
  const auto b = SimulateProcess(CircuitModel{}, quiet).truth.switches;
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) EXPECT_EQ(a[k].t_s, b[k].t_s);
}

TEST(ProcessSimulator, ReusingAResultGivesTheSameLogAsAFreshOne) {
  ProcessSimulationOptions options;
  options.duration_s = 0.2;
  ProcessSimulation reused;
  options.seed = 9;
  SimulateProcess(CircuitModel{}, options, &reused);
  options.seed = 3;
  SimulateProcess(CircuitModel{}, options, &reused);
  const ProcessSimulation fresh = SimulateProcess(CircuitModel{}, options);
  EXPECT_EQ(FormatWeldLog(reused.log), FormatWeldLog(fresh.log));
  EXPECT_EQ(reused.truth.switches.size(), fresh.truth.switches.size());
}

TEST(ProcessSimulator, ReadBackByTheMetricsItsLogsHaveTheRequestedDurations) {
  // Over several seeds of the paper's 2 s experiment: each log's mean and
  // standard deviation of the phase durations, as gmaw-metrics measures
  // them from the CSV, lie within the sampling error of its number of
  // cycles of the renewal laws (table 9: 8.7 +/- 2.4 ms, 2.5 +/- 0.6 ms).
  // The segmentation measures on the 20 us grid: one sample of bias at
  // most per phase.
  const double dt_ms = 0.02;
  double arc_sum_ms = 0, sc_sum_ms = 0, arcs = 0, shorts = 0;
  for (const std::uint64_t seed : {11u, 12u, 13u, 14u, 15u}) {
    ProcessSimulationOptions options;
    options.seed = seed;
    const ProcessSimulation sim = SimulateProcess(CircuitModel{}, options);
    const WeldLog log = ParseWeldLog(FormatWeldLog(sim.log), "simulated.csv");
    const WeldMetrics metrics = ComputeWeldMetrics(log);
    ASSERT_GT(metrics.arcs, 150u) << "seed " << seed;
    const double n_arc = static_cast<double>(metrics.arcs);
    const double n_sc = static_cast<double>(metrics.short_circuits);
    EXPECT_NEAR(metrics.t_arc_mean_ms, 8.7, kSimulatorStandardErrors * 2.4 / std::sqrt(n_arc) + dt_ms)
        << "seed " << seed;
    EXPECT_NEAR(metrics.t_sc_mean_ms, 2.5, kSimulatorStandardErrors * 0.6 / std::sqrt(n_sc) + dt_ms)
        << "seed " << seed;
    // sd / sqrt(2 n), doubled for the log-normal's heavier tail.
    EXPECT_NEAR(metrics.t_arc_sd_ms, 2.4, kSimulatorStandardErrors * 2 * 2.4 / std::sqrt(2 * n_arc) + dt_ms)
        << "seed " << seed;
    EXPECT_NEAR(metrics.t_sc_sd_ms, 0.6, kSimulatorStandardErrors * 2 * 0.6 / std::sqrt(2 * n_sc) + dt_ms)
        << "seed " << seed;
    arc_sum_ms += metrics.t_arc_mean_ms * n_arc;
    sc_sum_ms += metrics.t_sc_mean_ms * n_sc;
    arcs += n_arc;
    shorts += n_sc;
  }
  // Pooled over the seeds, the sampling error is that of all their cycles.
  EXPECT_NEAR(arc_sum_ms / arcs, 8.7, kSimulatorStandardErrors * 2.4 / std::sqrt(arcs) + dt_ms);
  EXPECT_NEAR(sc_sum_ms / shorts, 2.5, kSimulatorStandardErrors * 0.6 / std::sqrt(shorts) + dt_ms);
}

TEST(ProcessSimulator, TheMetricsFindTheSwitchesTheTruthRecords) {
  // Phase by phase, the durations measured from the log and the true ones
  // differ by less than two samples (one at each end).
  const ProcessSimulation sim = SimulateProcess(CircuitModel{}, ProcessSimulationOptions{});
  const WeldLog log = ParseWeldLog(FormatWeldLog(sim.log), "simulated.csv");
  const auto phases = SegmentPhases(log);
  const auto true_arcs = sim.truth.PhaseDurations_s(Phase::kArc);
  const double dt = sim.truth.options.acquisition.sample_time_s();
  std::size_t matched = 0;
  for (const PhaseSegment& segment : phases) {
    if (segment.phase != Phase::kArc) continue;
    // The true arc that began within a sample before this segment.
    for (std::size_t j = 0; j < sim.truth.switches.size(); ++j) {
      const SwitchingInstant& s = sim.truth.switches[j];
      if (s.phase == Phase::kArc && std::abs(s.t_s - segment.start_s) < dt) {
        ASSERT_LT(j / 2 + 1, true_arcs.size());
        EXPECT_NEAR(segment.duration_s(), true_arcs[j / 2 + 1], 2 * dt);
        ++matched;
      }
    }
  }
  EXPECT_GE(matched + 2, true_arcs.size());  // all but the partial ones
}

TEST(ProcessSimulator, TheTruthRecordsParametersSeedAndEverySwitch) {
  ProcessSimulationOptions options = NoiseFree(0.3);
  options.seed = 77;
  const ProcessSimulation sim = SimulateProcess(CircuitModel{}, options);
  const nlohmann::ordered_json truth = ProcessTruthToJson(sim.truth);
  const JsonDocument document = JsonDocument::Parse(DumpJson(truth), "truth.json");
  const JsonNode root = document.root();
  EXPECT_NO_THROW(root.RequireSchema("gmaw-truth/1"));
  EXPECT_EQ(root.At("seed").Integer(), 77);
  EXPECT_EQ(root.At("model").At("arc").At("parameters").At("R_arc_ohm").Number(), 0.088);
  EXPECT_EQ(root.At("model").At("short_circuit").At("parameters").At("C_F").Number(), 2.0);
  const JsonNode switches = root.At("switches");
  ASSERT_EQ(switches.ArraySize(), sim.truth.switches.size());
  for (std::size_t k = 0; k < switches.ArraySize(); ++k) {
    EXPECT_EQ(switches.At(k).At("t_s").Number(), sim.truth.switches[k].t_s);
    EXPECT_EQ(switches.At(k).At("phase").String(), PhaseKey(sim.truth.switches[k].phase));
  }
}

TEST(ProcessSimulator, AnAdcFullScaleUnderThePeaksIsCountedAsSaturation) {
  ProcessSimulationOptions options;
  options.duration_s = 0.3;
  options.acquisition.current_full_scale_A = 256;  // peaks reach some 330 A
  const ProcessSimulation sim = SimulateProcess(CircuitModel{}, options);
  EXPECT_GT(sim.truth.current_saturated, 0u);
  EXPECT_EQ(sim.truth.voltage_saturated, 0u);
  EXPECT_LE(*std::max_element(sim.log.i_w_A.begin(), sim.log.i_w_A.end()), 256.0);
}

TEST(ProcessSimulator, RefusesAnExperimentOfLessThanTwoSamples) {
  ProcessSimulationOptions options;
  options.duration_s = 1e-6;
  EXPECT_THROW(SimulateProcess(CircuitModel{}, options), std::invalid_argument);
}

TEST(ProcessSimulator, AppliesAPrbsAroundTheOperatingPoint) {
  ProcessSimulationOptions options = NoiseFree(0.2);
  options.excitation.kind = ExcitationKind::kPrbs;
  const ProcessSimulation sim = SimulateProcess(CircuitModel{}, options);
  const std::set<double> levels(sim.log.e_w_V.begin(), sim.log.e_w_V.end());
  EXPECT_EQ(levels, (std::set<double>{testing::AsStored(21.1 - 2.0), testing::AsStored(21.1 + 2.0)}));
}

// ------------------------------------------------------------ excitation

TEST(Excitation, EveryRegisterOrderUpToTwentyGivesAMaximumLengthSequence) {
  for (int order = 2; order <= 20; ++order) {
    const std::uint32_t taps = MaximumLengthTaps(order);
    const std::uint32_t mask = (1u << order) - 1;
    std::uint32_t state = 1;
    std::uint64_t period = 0;
    do {
      const auto bit = static_cast<std::uint32_t>(std::popcount(state & taps) & 1);
      state = ((state << 1) | bit) & mask;
      ++period;
    } while (state != 1 && period <= mask);
    EXPECT_EQ(period, mask) << "order " << order;
  }
}

TEST(Excitation, PrbsBitsAndPeriodCoverTheRequestedBand) {
  ExcitationOptions options;
  options.kind = ExcitationKind::kPrbs;
  options.band_low_Hz = 20;
  options.band_high_Hz = 5000;
  const Excitation prbs(options, 50000, 1);
  // 3 dB at 0.443 / T_b >= 5 kHz, and a period of at least 1 / 20 Hz.
  EXPECT_GE(0.443 * 50000 / prbs.prbs_bit_samples(), 5000);
  EXPECT_GE((std::ldexp(1.0, prbs.prbs_order()) - 1) * prbs.prbs_bit_samples() / 50000, 1 / 20.0);
  EXPECT_LT((std::ldexp(1.0, prbs.prbs_order() - 1) - 1) * prbs.prbs_bit_samples() / 50000, 1 / 20.0);
}

TEST(Excitation, MultisinePeaksAtTheAmplitudeWithLinesInsideTheBand) {
  ExcitationOptions options;
  options.kind = ExcitationKind::kMultisine;
  options.amplitude_V = 1.5;
  Excitation multisine(options, 50000, 1);
  double peak = 0;
  for (int k = 0; k < 50000 / 20; ++k) peak = std::max(peak, std::abs(multisine.Next_V() - 21.1));
  EXPECT_NEAR(peak, 1.5, 1e-12);
  for (const int m : multisine.multisine_harmonics()) {
    EXPECT_GE(m * options.band_low_Hz, options.band_low_Hz);
    EXPECT_LE(m * options.band_low_Hz, options.band_high_Hz);
  }
  EXPECT_GT(multisine.multisine_harmonics().size(), 10u);
}

TEST(Excitation, RefusesToDriveTheSourceBelowZeroOrBeyondNyquist) {
  ExcitationOptions options;
  options.kind = ExcitationKind::kPrbs;
  options.amplitude_V = 30;
  EXPECT_THROW(options.Validate(), std::invalid_argument);
  options.amplitude_V = 2;
  options.band_high_Hz = 30000;
  EXPECT_THROW(Excitation(options, 50000, 1), std::invalid_argument);
}

}  // namespace
}  // namespace gmaw
