// The metal-transfer models: the renewal laws, the coupled model's pinch
// and gap against their closed forms, its self-regulation, and its
// calibration at the paper's open-loop operating point.

#include "gmaw/sim/metal_transfer.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "gmaw/sim/process_simulator.h"

namespace gmaw {
namespace {

// A sample mean is off by more than four standard errors once in 16 000
// runs of a normal statistic; the fixed seeds make each test repeatable.
constexpr double kTransferStandardErrors = 4.0;
// The instants the coupled model solves for in closed form: rounding only.
constexpr double kInstantRelativeTolerance = 1e-12;
// The coupled model's laws are log-normal fits of the durations' images
// through the nominal cycle, and the current at each switch varies with the
// previous phase: the calibration is good to a few per cent, not exactly.
constexpr double kCalibrationRelativeTolerance = 0.03;
// The header's defaults are the calibration rounded to three significant
// figures.
constexpr double kThreeFigures = 5e-3;

struct Statistics {
  double mean = 0, sd = 0;
  std::size_t n = 0;
};

Statistics Of(const std::vector<double>& x) {
  Statistics s;
  s.n = x.size();
  s.mean = std::accumulate(x.begin(), x.end(), 0.0) / static_cast<double>(s.n);
  double m2 = 0;
  for (const double v : x) m2 += (v - s.mean) * (v - s.mean);
  s.sd = std::sqrt(m2 / static_cast<double>(s.n - 1));
  return s;
}

// Runs a transfer at constant current on a 20 us grid until each phase
// ends; returns the durations of `count` phases of `phase`, alternating.
std::vector<double> Durations(MetalTransfer& transfer, Phase phase, int count,
                              double current_A, double step_s = 20e-6) {
  std::vector<double> durations;
  double t = 0;
  Phase present = Phase::kArc;
  transfer.BeginPhase(present, t, current_A);
  while (static_cast<int>(durations.size()) < count) {
    t += step_s;
    if (const auto end = transfer.Advance(t, current_A)) {
      if (present == phase) durations.push_back(*end - transfer.phase_start_s());
      present = present == Phase::kArc ? Phase::kShortCircuit : Phase::kArc;
      transfer.BeginPhase(present, *end, current_A);
      t = *end;
    }
  }
  return durations;
}

TEST(RenewalTransfer, DurationsHaveThePapersOpenLoopMeansAndDeviations) {
  RenewalTransfer transfer(RenewalTransferOptions{}, 7);
  constexpr int kPhases = 20000;
  const Statistics arcs = Of(Durations(transfer, Phase::kArc, kPhases, 150));
  RenewalTransfer again(RenewalTransferOptions{}, 8);
  const Statistics shorts = Of(Durations(again, Phase::kShortCircuit, kPhases, 150));
  // Table 9, open loop: arc 8.7 +/- 2.4 ms, short circuit 2.5 +/- 0.6 ms.
  EXPECT_NEAR(arcs.mean, 8.7e-3, kTransferStandardErrors * 2.4e-3 / std::sqrt(kPhases));
  EXPECT_NEAR(shorts.mean, 2.5e-3, kTransferStandardErrors * 0.6e-3 / std::sqrt(kPhases));
  // The standard error of a standard deviation, sd / sqrt(2 n), doubled
  // for the log-normal's heavier tail.
  EXPECT_NEAR(arcs.sd, 2.4e-3, kTransferStandardErrors * 2 * 2.4e-3 / std::sqrt(2.0 * kPhases));
  EXPECT_NEAR(shorts.sd, 0.6e-3, kTransferStandardErrors * 2 * 0.6e-3 / std::sqrt(2.0 * kPhases));
}

TEST(RenewalTransfer, PhaseEndsAtItsDrawnInstantWhateverTheStepGrid) {
  RenewalTransfer coarse(RenewalTransferOptions{}, 3);
  RenewalTransfer fine(RenewalTransferOptions{}, 3);
  const auto a = Durations(coarse, Phase::kArc, 50, 100, 20e-6);
  const auto b = Durations(fine, Phase::kArc, 50, 100, 3.7e-6);
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_NEAR(a[k], b[k], kInstantRelativeTolerance * a[k]) << "phase " << k;
    // Not snapped to either grid.
    EXPECT_GT(std::abs(std::remainder(a[k], 20e-6)), 0.0);
  }
}

TEST(RenewalTransfer, DurationsStayWithinTheirClips) {
  RenewalTransferOptions options;
  options.arc = {8.7e-3, 8e-3, 5e-3, 12e-3};  // a wide law, tightly clipped
  RenewalTransfer transfer(options, 11);
  const auto arcs = Durations(transfer, Phase::kArc, 2000, 100);
  // Reached, not passed (a duration is a difference of absolute instants).
  EXPECT_NEAR(*std::min_element(arcs.begin(), arcs.end()), 5e-3,
              kInstantRelativeTolerance * 5e-3);
  EXPECT_NEAR(*std::max_element(arcs.begin(), arcs.end()), 12e-3,
              kInstantRelativeTolerance * 12e-3);
}

CoupledTransferOptions Deterministic(double pinch_A2_s, double gap_m) {
  CoupledTransferOptions options;
  options.pinch_threshold_A2_s = {pinch_A2_s, 0.0};
  options.gap_m = {gap_m, 0.0};
  return options;
}

TEST(CoupledTransfer, AShortCircuitEndsWhenThePinchIntegralReachesItsThreshold) {
  // Constant current: P(t) = I^2 t, so T = P* / I^2 exactly.
  CoupledTransfer transfer(Deterministic(120.0, 3e-4), 1);
  const auto shorts = Durations(transfer, Phase::kShortCircuit, 3, 220.0);
  for (const double t : shorts) {
    EXPECT_NEAR(t, 120.0 / (220.0 * 220.0), kInstantRelativeTolerance * t);
  }
}

TEST(CoupledTransfer, APinchAlongARisingCurrentEndsAtTheCubicsRoot) {
  // i = i0 + s t: P(T) = ((i0 + s T)^3 - i0^3) / (3 s).
  const double i0 = 120.0, s = 80e3, threshold = 90.0;
  const double expected = (std::cbrt(i0 * i0 * i0 + 3 * s * threshold) - i0) / s;
  CoupledTransfer transfer(Deterministic(threshold, 3e-4), 1);
  transfer.BeginPhase(Phase::kShortCircuit, 0.25, i0);
  std::optional<double> end;
  for (int k = 1; !end; ++k) {
    const double t = k * 20e-6;
    end = transfer.Advance(0.25 + t, i0 + s * t);
  }
  EXPECT_NEAR(*end - 0.25, expected, 1e-9 * expected);
}

TEST(CoupledTransfer, AnArcEndsWhenTheFedWireHasClosedTheGap) {
  // Constant current below balance: G(t) = (v_feed - k_melt I) t.
  const CoupledTransferOptions options = Deterministic(120.0, 3e-4);
  CoupledTransfer transfer(options, 1);
  const double closing_m_per_s =
      options.wire_feed_m_per_s - options.melting_m_per_A_s * 100.0;
  for (const double t : Durations(transfer, Phase::kArc, 3, 100.0)) {
    EXPECT_NEAR(t, 3e-4 / closing_m_per_s, kInstantRelativeTolerance * t);
  }
}

TEST(CoupledTransfer, MoreCurrentShortensTheShortCircuitAndLengthensTheArc) {
  CoupledTransfer low(CoupledTransferOptions{}, 5);
  CoupledTransfer high(CoupledTransferOptions{}, 5);
  const auto sc_low = Of(Durations(low, Phase::kShortCircuit, 200, 150.0)).mean;
  const auto sc_high = Of(Durations(high, Phase::kShortCircuit, 200, 200.0)).mean;
  EXPECT_LT(sc_high, sc_low);
  CoupledTransfer low_arc(CoupledTransferOptions{}, 5);
  CoupledTransfer high_arc(CoupledTransferOptions{}, 5);
  const auto arc_low = Of(Durations(low_arc, Phase::kArc, 200, 100.0)).mean;
  const auto arc_high = Of(Durations(high_arc, Phase::kArc, 200, 180.0)).mean;
  EXPECT_GT(arc_high, arc_low);
}

TEST(CoupledTransfer, AboveTheBalanceCurrentTheArcIsGlobularAndLastsItsMaximum) {
  const CoupledTransferOptions options;
  CoupledTransfer transfer(options, 2);
  const double above_balance_A =
      1.1 * options.wire_feed_m_per_s / options.melting_m_per_A_s;
  for (const double t : Durations(transfer, Phase::kArc, 5, above_balance_A)) {
    EXPECT_NEAR(t, options.max_arc_s, kInstantRelativeTolerance * t);
  }
}

TEST(CoupledTransfer, NoPhaseEndsBeforeItsMinimumDuration) {
  CoupledTransferOptions options = Deterministic(1e-3, 1e-9);  // met at once
  CoupledTransfer transfer(options, 2);
  for (const double t : Durations(transfer, Phase::kShortCircuit, 3, 200.0)) {
    EXPECT_NEAR(t, options.min_short_circuit_s, kInstantRelativeTolerance);
  }
  CoupledTransfer arc(options, 2);
  for (const double t : Durations(arc, Phase::kArc, 3, 50.0)) {
    EXPECT_NEAR(t, options.min_arc_s, kInstantRelativeTolerance);
  }
}

TEST(CoupledTransfer, RefusesToAdvanceWithoutAPhaseOrBackwards) {
  CoupledTransfer transfer(CoupledTransferOptions{}, 1);
  EXPECT_THROW(transfer.Advance(1e-3, 100), std::logic_error);
  transfer.BeginPhase(Phase::kArc, 1e-3, 100);
  EXPECT_THROW(transfer.Advance(0.5e-3, 100), std::logic_error);
}

TEST(CoupledTransfer, DefaultsAreTheCalibrationAtThePapersOperatingPoint) {
  const CoupledTransferOptions defaults;
  const CoupledTransferOptions calibrated = CalibrateCoupledTransfer(
      CircuitModel{}, 21.1, RenewalTransferOptions{}, defaults.wire_feed_m_per_s,
      defaults.melting_m_per_A_s);
  const auto near = [](double a, double b) { return std::abs(a - b) <= kThreeFigures * b; };
  EXPECT_TRUE(near(defaults.pinch_threshold_A2_s.mean, calibrated.pinch_threshold_A2_s.mean));
  EXPECT_TRUE(near(defaults.pinch_threshold_A2_s.sd, calibrated.pinch_threshold_A2_s.sd));
  EXPECT_TRUE(near(defaults.gap_m.mean, calibrated.gap_m.mean));
  EXPECT_TRUE(near(defaults.gap_m.sd, calibrated.gap_m.sd));
}

TEST(CoupledTransfer, AtTheOpenLoopOperatingPointDurationsMatchTheRenewalLaws) {
  ProcessSimulationOptions options;
  options.duration_s = 20;  // some 1800 cycles
  options.transfer.model = TransferModel::kCoupled;
  const ProcessSimulation simulation = SimulateProcess(CircuitModel{}, options);
  const Statistics arcs = Of(simulation.truth.PhaseDurations_s(Phase::kArc));
  const Statistics shorts = Of(simulation.truth.PhaseDurations_s(Phase::kShortCircuit));
  const auto tolerance = [](double value, double sd, std::size_t n) {
    return kCalibrationRelativeTolerance * value +
           kTransferStandardErrors * sd / std::sqrt(static_cast<double>(n));
  };
  EXPECT_NEAR(arcs.mean, 8.7e-3, tolerance(8.7e-3, 2.4e-3, arcs.n));
  EXPECT_NEAR(shorts.mean, 2.5e-3, tolerance(2.5e-3, 0.6e-3, shorts.n));
  EXPECT_NEAR(arcs.sd, 2.4e-3, tolerance(2.4e-3, 2 * 2.4e-3, 2 * arcs.n));
  EXPECT_NEAR(shorts.sd, 0.6e-3, tolerance(0.6e-3, 2 * 0.6e-3, 2 * shorts.n));
}

TEST(CoupledTransfer, AHigherSourceVoltageLengthensTheArcsAndShortensTheShorts) {
  // Constant-voltage self-regulation: more E_W, more current, more melting.
  ProcessSimulationOptions nominal;
  nominal.duration_s = 4;
  nominal.transfer.model = TransferModel::kCoupled;
  ProcessSimulationOptions higher = nominal;
  higher.excitation.e_w_V = 24.0;
  const auto at_nominal = SimulateProcess(CircuitModel{}, nominal).truth;
  const auto at_higher = SimulateProcess(CircuitModel{}, higher).truth;
  EXPECT_GT(Of(at_higher.PhaseDurations_s(Phase::kArc)).mean,
            Of(at_nominal.PhaseDurations_s(Phase::kArc)).mean);
  EXPECT_LT(Of(at_higher.PhaseDurations_s(Phase::kShortCircuit)).mean,
            Of(at_nominal.PhaseDurations_s(Phase::kShortCircuit)).mean);
}

TEST(CoupledTransfer, CalibrationRefusesAMeltingRateThatNeverClosesTheGap) {
  EXPECT_THROW(CalibrateCoupledTransfer(CircuitModel{}, 21.1, RenewalTransferOptions{},
                                        0.09, 0.09 / 100.0),
               std::invalid_argument);
}

TEST(MetalTransferOptions, RefuseLawsThatCannotBeDrawn) {
  RenewalTransferOptions renewal;
  renewal.short_circuit.min_s = 20e-3;  // above its maximum
  EXPECT_THROW(renewal.Validate(), std::invalid_argument);
  CoupledTransferOptions coupled;
  coupled.gap_m.mean = -1;
  EXPECT_THROW(coupled.Validate(), std::invalid_argument);
}

}  // namespace
}  // namespace gmaw
