// The switched closed loop: the firmware's controller core on the exact
// plant, switched by the metal transfer, through the acquisition. The
// tests check the machinery against what must hold whatever the gains: the
// switching instants, the delay and hold of E_W, the detector's account,
// the limits, determinism; and that a controller that tracks the ramps
// gives the ramps' slopes.

#include "testing/stored_sample.h"
#include "gmaw/design/closed_loop_simulation.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "gmaw/controller/switched_current_controller.h"
#include "gmaw/design/controller_config.h"
#include "gmaw/sim/process_simulator.h"
#include "testing/data_dir.h"

namespace gmaw {
namespace {

using testing::kData;

// A controller that tracks both ramps on the paper's model at 100 kHz: PIs
// tuned by hand for this test (short circuit Kp 5 V/A, Ti 5 ms; arc Kp
// 3 V/A, Ti 0.3 ms), kept far from the sampled loop's stability limit
// (Kp T / L = 0.28 and 0.17 against about 1).
SwitchedPidGains TrackingGains() {
  SwitchedPidGains gains;
  gains.short_circuit = {5.0, 5e-3, 0.0, 10.0};
  gains.arc = {3.0, 0.3e-3, 0.0, 10.0};
  return gains;
}

class ClosedLoopTest : public ::testing::Test {
 protected:
  const CircuitModel model_ = ReadCircuitModel(kData + "model-paper.json");
  const ControlSpec spec_ = ReadControlSpec(kData + "spec-paper.json");
  const ControllerConfig table_ = MakeControllerConfig(TrackingGains(), spec_);

  // 0.3 s: about 27 cycles of the renewal transfer's 11.2 ms.
  static ClosedLoopOptions Options() {
    ClosedLoopOptions options;
    options.duration_s = 0.3;
    options.seed = 7;
    return options;
  }
  static ClosedLoopOptions NoiseFree() {
    ClosedLoopOptions options = Options();
    options.acquisition.current_noise_sd_A = 0;
    options.acquisition.voltage_noise_sd_V = 0;
    options.acquisition.adc_bits = 0;
    return options;
  }
};

TEST_F(ClosedLoopTest, RenewalTransferSwitchesAtTheOpenLoopsInstantsForTheSameSeed) {
  // The renewal durations do not depend on the current, and both loops
  // draw them from the same stream: closing the loop must not move a
  // single switching instant, which are placed exactly inside a step.
  const ClosedLoopSimulation closed = SimulateClosedLoop(model_, table_, Options());
  ProcessSimulationOptions open_options;
  open_options.duration_s = Options().duration_s;
  open_options.seed = Options().seed;
  const ProcessSimulation open = SimulateProcess(model_, open_options);
  ASSERT_GT(closed.switches.size(), 40u);
  ASSERT_EQ(closed.switches.size(), open.truth.switches.size());
  for (std::size_t k = 0; k < closed.switches.size(); ++k) {
    EXPECT_EQ(closed.switches[k].t_s, open.truth.switches[k].t_s) << "switch " << k;
    EXPECT_EQ(closed.switches[k].phase, open.truth.switches[k].phase) << "switch " << k;
  }
}

TEST_F(ClosedLoopTest, LoggedEWIsTheCoresOutputOnTheLoggedSamplesDelayed) {
  // Logging every control period, the log holds what the core read and the
  // E_W the source applied. Replaying the core on the logged samples must
  // give the logged E_W, bit for bit, `delay` samples later; before the
  // first command arrives the source holds the arc's steady voltage.
  for (const std::uint32_t delay : {0u, 1u, 3u}) {
    ControllerConfig table = table_;
    table.computation_delay_samples = delay;
    ClosedLoopOptions options = Options();
    options.duration_s = 0.05;
    options.log_rate_Hz = table.control_rate_Hz;
    const ClosedLoopSimulation simulation = SimulateClosedLoop(model_, table, options);
    const WeldLog& log = simulation.log;
    const float e_w_initial = static_cast<float>(
        model_.arc.E_ac_V + (model_.known.RL_ohm + model_.arc.R_arc_ohm) * options.initial_current_A);
    controller::SwitchedCurrentController core;
    core.Init(table);
    core.Reset(controller::ControlPhase::kArc, static_cast<float>(options.initial_current_A),
               e_w_initial);
    std::vector<float> commands;
    for (std::size_t k = 0; k < log.size(); ++k) {
      commands.push_back(core.Step(static_cast<float>(log.i_w_A[k]),
                                   static_cast<float>(log.u_arc_V[k])));
    }
    for (std::size_t k = 0; k < log.size(); ++k) {
      const float expected = k < delay ? e_w_initial : commands[k - delay];
      ASSERT_EQ(log.e_w_V[k], static_cast<double>(expected)) << "delay " << delay << ", sample " << k;
    }
  }
}

TEST_F(ClosedLoopTest, ALogSlowerThanTheLoopHoldsTheMeanEWOfEachInterval) {
  // The run does not depend on the log rate (the ADC samples at the
  // control rate): logging every 2nd and every 4th period must give the
  // full-rate log's i and u at those periods, and E_W averaged over the
  // periods each log interval spans (the last one over those the run has),
  // not the E_W of its first period.
  ClosedLoopOptions full_options = Options();
  full_options.duration_s = 0.05;
  full_options.log_rate_Hz = table_.control_rate_Hz;
  const WeldLog full = SimulateClosedLoop(model_, table_, full_options).log;
  for (const std::size_t decimation : {2u, 3u, 4u}) {
    ClosedLoopOptions options = full_options;
    options.log_rate_Hz = table_.control_rate_Hz / static_cast<double>(decimation);
    const WeldLog slow = SimulateClosedLoop(model_, table_, options).log;
    ASSERT_EQ(slow.size(), (full.size() + decimation - 1) / decimation);
    std::size_t differs_from_point_sample = 0;
    for (std::size_t j = 0; j < slow.size(); ++j) {
      const std::size_t first = j * decimation;
      const std::size_t end = std::min(first + decimation, full.size());
      double sum_V = 0;
      for (std::size_t k = first; k < end; ++k) sum_V += full.e_w_V[k];
      ASSERT_NEAR(slow.time_s[j], full.time_s[first],
                  TimeColumn::kTimeResolution * full.sample_time_s)
          << "sample " << j;
      ASSERT_EQ(slow.i_w_A[j], full.i_w_A[first]) << "sample " << j;
      ASSERT_EQ(slow.u_arc_V[j], full.u_arc_V[first]) << "sample " << j;
      // The mean of what the loop applied; each of the log's values is
      // rounded to float32, the mean once more.
      const double mean_V = sum_V / static_cast<double>(end - first);
      ASSERT_NEAR(slow.e_w_V[j], mean_V, 2 * testing::kStoredRelativeRounding * std::abs(mean_V))
          << "decimation " << decimation << ", sample " << j;
      differs_from_point_sample += slow.e_w_V[j] != full.e_w_V[first];
    }
    // The controller moves E_W every period: the mean is not the point sample.
    EXPECT_GT(differs_from_point_sample, slow.size() / 2) << "decimation " << decimation;
  }
}

TEST_F(ClosedLoopTest, ATrackingControllerGivesTheRampsSlopes) {
  // The goal for the switched loop: dI/dt within 2 % of +60 and
  // -20 A/ms, as gmaw-metrics measures the log and on the true current,
  // with and without the default noise and ADC.
  constexpr double kDidtTolerance = 0.02;
  for (const ClosedLoopOptions& options : {NoiseFree(), Options()}) {
    const ClosedLoopResults r = SimulateClosedLoop(model_, table_, options).results;
    for (const Phase p : {Phase::kShortCircuit, Phase::kArc}) {
      const ClosedLoopPhaseResult& phase = r.phase(p);
      EXPECT_GT(phase.phases, 20u) << PhaseName(p);
      // The table holds alpha T as a float: one rounding, 6e-8 relative.
      EXPECT_NEAR(phase.target_didt_A_per_s, spec_.phase(p).ramp_A_per_s,
                  1e-7 * std::abs(spec_.phase(p).ramp_A_per_s))
          << PhaseName(p);
      EXPECT_LT(std::abs(phase.didt_error), kDidtTolerance) << PhaseName(p);
      EXPECT_LT(std::abs(phase.true_didt_error), kDidtTolerance) << PhaseName(p);
    }
  }
}

TEST_F(ClosedLoopTest, NoiseFreeTheDetectorFollowsEverySwitchPromptly) {
  // The detector's gradient filter (tau = 20 us) passes its thresholds
  // within two samples of a switch (tests/controller/controller_detector_test.cc);
  // the switch falls anywhere in a period, so at most three periods.
  const ClosedLoopSimulation simulation = SimulateClosedLoop(model_, table_, NoiseFree());
  const ClosedLoopResults& r = simulation.results;
  const double max_delay_s = 3.0 / table_.control_rate_Hz;
  std::size_t detected = 0;
  for (const Phase p : {Phase::kShortCircuit, Phase::kArc}) {
    EXPECT_EQ(r.phase(p).missed, 0u) << PhaseName(p);
    EXPECT_EQ(r.phase(p).false_detections, 0u) << PhaseName(p);
    EXPECT_EQ(r.phase(p).late, 0u) << PhaseName(p);
    EXPECT_LE(r.phase(p).detection_delay_max_s, max_delay_s) << PhaseName(p);
    EXPECT_GT(r.phase(p).detection_delay_mean_s, 0.0) << PhaseName(p);
    detected += r.phase(p).detected;
  }
  // Every switch but, perhaps, one the run ended on.
  EXPECT_GE(detected + 1, simulation.switches.size());
}

TEST_F(ClosedLoopTest, ADetectorThatNeverSeesAShortCircuitMissesThemAll) {
  ControllerConfig blind = table_;
  blind.detector.short_circuit_gradient_A_per_s = 1e12f;
  blind.detector.short_circuit_voltage_samples = 0;  // nor from the voltage
  const ClosedLoopSimulation simulation = SimulateClosedLoop(model_, blind, Options());
  const std::size_t onsets = static_cast<std::size_t>(
      std::count_if(simulation.switches.begin(), simulation.switches.end(),
                    [](const SwitchingInstant& s) { return s.phase == Phase::kShortCircuit; }));
  const ClosedLoopResults& r = simulation.results;
  EXPECT_EQ(r.short_circuit.detected, 0u);
  EXPECT_GE(r.short_circuit.missed + 1, onsets);
  EXPECT_EQ(r.arc.detected + r.arc.false_detections, 0u);
  EXPECT_TRUE(std::isnan(r.short_circuit.detection_delay_mean_s));
  EXPECT_TRUE(ClosedLoopResultsToJson(r)["short_circuit"]["detection"]["delay_mean_s"].is_null());
}

TEST_F(ClosedLoopTest, ASlowerGradientFilterDetectsLater) {
  // Ten times the time constant: the short circuit's gradient, which the
  // arc's PID holds down once the current leaves its ramp, passes G_sc
  // later through the slower filter, or not at all.
  ControllerConfig slow = table_;
  controller::SetGradientFilter(slow.detector, 200e-6, 1.0 / table_.control_rate_Hz);
  const ClosedLoopResults fast = SimulateClosedLoop(model_, table_, NoiseFree()).results;
  const ClosedLoopResults late = SimulateClosedLoop(model_, slow, NoiseFree()).results;
  ASSERT_GT(fast.short_circuit.detected, 0u);
  if (late.short_circuit.detected > 0) {
    EXPECT_GT(late.short_circuit.detection_delay_mean_s,
              fast.short_circuit.detection_delay_mean_s);
  } else {
    EXPECT_GT(late.short_circuit.missed, 0u);
  }
}

TEST_F(ClosedLoopTest, NarrowLimitsHoldEWAtTheLimitAndTheLogShowsIt) {
  ControllerConfig narrow = table_;
  narrow.e_w_max_V = 25.0f;  // below what a 300 A arc needs (E_ac + R i = 37 V)
  const ClosedLoopSimulation simulation = SimulateClosedLoop(model_, narrow, NoiseFree());
  EXPECT_GT(simulation.results.time_at_e_w_max_s, 0.0);
  EXPECT_GT(simulation.results.fraction_at_limits, 0.0);
  const auto [low, high] =
      std::minmax_element(simulation.log.e_w_V.begin(), simulation.log.e_w_V.end());
  EXPECT_GE(*low, narrow.e_w_min_V);
  EXPECT_EQ(*high, narrow.e_w_max_V);
  // With room to spare, the tracking controller never touches a limit.
  EXPECT_EQ(SimulateClosedLoop(model_, table_, NoiseFree()).results.fraction_at_limits, 0.0);
}

TEST_F(ClosedLoopTest, PeakCurrentLiesWithinOnePeriodsRiseOfTheLoggedMaximum) {
  // The logged samples are the true current (no noise, ideal ADC); between
  // two of them the current cannot rise by more than E_max T / L.
  ClosedLoopOptions options = NoiseFree();
  options.log_rate_Hz = table_.control_rate_Hz;
  const ClosedLoopSimulation simulation = SimulateClosedLoop(model_, table_, options);
  const double logged = *std::max_element(simulation.log.i_w_A.begin(), simulation.log.i_w_A.end());
  const double max_rise_A = table_.e_w_max_V / model_.known.L_H / table_.control_rate_Hz;
  EXPECT_GE(simulation.results.peak_current_A, logged);
  EXPECT_LE(simulation.results.peak_current_A, logged + max_rise_A);
}

TEST_F(ClosedLoopTest, NoiseFreeAndUnsaturatedTheRampsSettle) {
  // Without noise, each phase's transient ends inside the phase, and the
  // mean response settles when the single phases do.
  const ClosedLoopResults r = SimulateClosedLoop(model_, table_, NoiseFree()).results;
  for (const Phase p : {Phase::kShortCircuit, Phase::kArc}) {
    const ClosedLoopPhaseResult& phase = r.phase(p);
    EXPECT_EQ(phase.settled, phase.phases) << PhaseName(p);
    EXPECT_GT(phase.settling_time_mean_s, 0.0) << PhaseName(p);
    EXPECT_LE(phase.settling_time_mean_s, phase.settling_time_max_s) << PhaseName(p);
    EXPECT_LE(phase.mean_response_settling_time_s, phase.settling_time_max_s) << PhaseName(p);
  }
}

TEST_F(ClosedLoopTest, SameSeedSameLogBytesAndAnotherSeedAnotherLog) {
  const std::string first = FormatWeldLog(SimulateClosedLoop(model_, table_, Options()).log);
  EXPECT_EQ(FormatWeldLog(SimulateClosedLoop(model_, table_, Options()).log), first);
  ClosedLoopOptions other = Options();
  other.seed = 8;
  EXPECT_NE(FormatWeldLog(SimulateClosedLoop(model_, table_, other).log), first);
}

TEST_F(ClosedLoopTest, ReusedStorageGivesTheSameRun) {
  ClosedLoopSimulation reused;
  ClosedLoopOptions longer = Options();
  longer.duration_s = 0.4;
  SimulateClosedLoop(model_, table_, longer, &reused);
  SimulateClosedLoop(model_, table_, Options(), &reused);
  const ClosedLoopSimulation fresh = SimulateClosedLoop(model_, table_, Options());
  EXPECT_EQ(FormatWeldLog(reused.log), FormatWeldLog(fresh.log));
  EXPECT_EQ(DumpJson(ClosedLoopResultsToJson(reused.results)),
            DumpJson(ClosedLoopResultsToJson(fresh.results)));
}

TEST_F(ClosedLoopTest, RefusesALogRateThatDoesNotDivideTheControlRate) {
  ClosedLoopOptions options = Options();
  options.log_rate_Hz = 30000;
  EXPECT_THROW(SimulateClosedLoop(model_, table_, options), std::invalid_argument);
  ControllerConfig broken = table_;
  broken.arc.pid.a_d = 1.5f;
  EXPECT_THROW(SimulateClosedLoop(model_, broken, Options()), std::invalid_argument);
}

}  // namespace
}  // namespace gmaw
