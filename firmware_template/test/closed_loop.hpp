#pragma once
// The closed loop that proves the firmware's control path on the emulated
// Cortex-M4F: the control path (control_path.hpp, with the generated gain
// table) against a float recurrence of the switched plant, identical on
// the target and on the host, so that the two E_W sequences must agree
// bit for bit.
//
// The plant is the paper's model (data/model-paper.json: L = 0.18 mH,
// R_L = 16 mohm; short circuit R_1 = R_2 = 10 mohm, C = 2 F; arc R_arc =
// 88 mohm, E_ac = 11 V), discretised exactly for a zero-order hold over
// one control period T,
//
//   x_{k+1} = Phi x_k + Gamma E_W,k        (+ the arc's constant -E_ac term)
//
// with Phi and Gamma summed as power series in double at compile time
// (constexpr evaluation is IEEE on both compilers) and rounded once to
// float. The recurrence itself runs in float, in the order written, under
// -ffp-contract=off on both sides.
//
// Each period k: the plant's phase follows a fixed schedule (arc, then a
// short circuit, three times, then a last arc; v_c = 0 at each
// short-circuit onset); i and
// u_arc are quantised to 12-bit ADC counts; the control path computes the
// compare value; the plant is advanced with the E_W of the compare value
// computed one period earlier (the firmware's one-sample computation
// delay, E_W = E_full CCR1 / ARR).

#include <cstdint>

#include "control_path.hpp"
#include "generated/gain_table.hpp"
#include "power_stage.hpp"

namespace gmaw::fw::test {

// The ADC scaling of the test: 12 bits over 614 A and 82 V.
inline constexpr BoardConfig kTestBoard = {
    .i_w_A_per_count = 0.15f,
    .i_w_offset_counts = 0.0f,
    .u_arc_V_per_count = 0.02f,
    .u_arc_offset_counts = 0.0f,
    .overcurrent_trip_A = 550.0f,
    .full_duty_e_w_V = gain_table::kFullDutyE_W_V,
};

inline constexpr std::uint32_t kArcSamples = 800;           // 8 ms: reaches the floor
inline constexpr std::uint32_t kShortCircuitSamples = 250;  // 2.5 ms (paper table 7)
inline constexpr std::uint32_t kCycles = 3;
inline constexpr std::uint32_t kSamples = kCycles * (kArcSamples + kShortCircuitSamples) + kArcSamples;
// Each cycle has one short-circuit onset and one re-ignition.
inline constexpr std::uint32_t kPlantPhaseChanges = 2 * kCycles;

inline constexpr std::uint32_t kHalfPeriodCounts = PwmHalfPeriodCounts(gain_table::kPwmRate_Hz);

namespace plant {

constexpr double kL_H = 1.8e-4, kRL_ohm = 0.016;
constexpr double kR1_ohm = 0.010, kR2_ohm = 0.010, kC_F = 2.0;
constexpr double kRarc_ohm = 0.088, kEac_V = 11.0;
constexpr double kT_s = 1.0 / gain_table::kControlRate_Hz;
constexpr int kSeriesTerms = 24;  // ||A T|| < 0.06: the 24th term is far below a double's ulp

struct Matrix2 {
  double a[2][2];
};

constexpr Matrix2 Multiply(const Matrix2& x, const Matrix2& y) {
  Matrix2 r{};
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j) r.a[i][j] = x.a[i][0] * y.a[0][j] + x.a[i][1] * y.a[1][j];
  return r;
}

// Phi = sum (A T)^k / k!, Psi = sum (A T)^k / (k+1)!, Gamma = T Psi B.
struct Discretisation {
  Matrix2 phi{};
  Matrix2 psi{};
};

constexpr Discretisation Discretise(const Matrix2& A) {
  Discretisation d{};
  Matrix2 power{{{1, 0}, {0, 1}}};  // (A T)^k / k!
  const Matrix2 AT{{{A.a[0][0] * kT_s, A.a[0][1] * kT_s}, {A.a[1][0] * kT_s, A.a[1][1] * kT_s}}};
  for (int k = 0; k < kSeriesTerms; ++k) {
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j) {
        d.phi.a[i][j] += power.a[i][j];
        d.psi.a[i][j] += power.a[i][j] / (k + 1);
      }
    power = Multiply(power, AT);
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j) power.a[i][j] /= (k + 1);
  }
  return d;
}

constexpr Matrix2 kShortCircuitA{{{-(kRL_ohm + kR1_ohm) / kL_H, -1.0 / kL_H},
                                  {1.0 / kC_F, -1.0 / (kR2_ohm * kC_F)}}};
constexpr Matrix2 kArcA{{{-(kRL_ohm + kRarc_ohm) / kL_H, 0.0}, {0.0, 0.0}}};
constexpr Discretisation kShortCircuit = Discretise(kShortCircuitA);
constexpr Discretisation kArc = Discretise(kArcA);

// State x = [i, v_c]; input E_W enters through B = [1/L, 0]^T, the arc's
// E_ac through -E_ac B.
constexpr float kScPhi00 = static_cast<float>(kShortCircuit.phi.a[0][0]);
constexpr float kScPhi01 = static_cast<float>(kShortCircuit.phi.a[0][1]);
constexpr float kScPhi10 = static_cast<float>(kShortCircuit.phi.a[1][0]);
constexpr float kScPhi11 = static_cast<float>(kShortCircuit.phi.a[1][1]);
constexpr float kScGamma0 = static_cast<float>(kT_s * kShortCircuit.psi.a[0][0] / kL_H);
constexpr float kScGamma1 = static_cast<float>(kT_s * kShortCircuit.psi.a[1][0] / kL_H);
constexpr float kArcPhi = static_cast<float>(kArc.phi.a[0][0]);
constexpr float kArcGamma = static_cast<float>(kT_s * kArc.psi.a[0][0] / kL_H);
constexpr float kEac = static_cast<float>(kEac_V);
constexpr float kR1 = static_cast<float>(kR1_ohm);
constexpr float kRarc = static_cast<float>(kRarc_ohm);

}  // namespace plant

struct StepRecord {
  std::uint32_t sample;
  float e_w_V;            // the controller's output at this sample
  std::uint32_t compare;  // TIM1 CCR1 for the next period
};

inline std::uint32_t AdcCounts(float value, float per_count) {
  const float counts = value / per_count + 0.5f;
  if (!(counts >= 0.0f)) return 0;
  if (counts >= 4095.0f) return 4095;
  return static_cast<std::uint32_t>(counts);
}

// Runs the loop on `path` (initialised by the caller). `step(path,
// i_counts, u_counts)` performs the control step (the target wraps it in
// its instruction count); `record(r)` sees every sample; `between(path,
// k)` runs after sample k's step, before the next one, where the
// firmware's main loop runs (the set-point input and the gain schedule:
// schedule_case.hpp). Returns the controller's detected phase changes.
template <class StepFunction, class RecordFunction, class BetweenFunction>
std::uint32_t RunClosedLoopOn(ControlPath& path, StepFunction&& step, RecordFunction&& record,
                              BetweenFunction&& between) {
  constexpr float kStartCurrent_A = 150.0f;
  path.Reset(controller::ControlPhase::kArc, kStartCurrent_A,
             plant::kEac + (static_cast<float>(plant::kRL_ohm) + plant::kRarc) * kStartCurrent_A);
  const float volts_per_count =
      gain_table::kFullDutyE_W_V / static_cast<float>(kHalfPeriodCounts);

  float i_A = kStartCurrent_A;
  float v_c_V = 0.0f;
  std::uint32_t applied_compare = static_cast<std::uint32_t>(
      path.controller().e_w_V() / volts_per_count + 0.5f);
  for (std::uint32_t k = 0; k < kSamples; ++k) {
    const std::uint32_t in_cycle = k % (kArcSamples + kShortCircuitSamples);
    const bool short_circuit = in_cycle >= kArcSamples;
    if (in_cycle == kArcSamples) v_c_V = 0.0f;  // onset: C discharged

    const float u_arc_V = short_circuit ? plant::kR1 * i_A + v_c_V : plant::kEac + plant::kRarc * i_A;
    const std::uint32_t compare = step(path, AdcCounts(i_A, kTestBoard.i_w_A_per_count),
                                       AdcCounts(u_arc_V, kTestBoard.u_arc_V_per_count));
    if (path.tripped()) return 0;
    record(StepRecord{k, path.controller().e_w_V(), compare});
    between(path, k);

    const float e_w_V = static_cast<float>(applied_compare) * volts_per_count;
    if (short_circuit) {
      const float next_i = plant::kScPhi00 * i_A + plant::kScPhi01 * v_c_V + plant::kScGamma0 * e_w_V;
      v_c_V = plant::kScPhi10 * i_A + plant::kScPhi11 * v_c_V + plant::kScGamma1 * e_w_V;
      i_A = next_i;
    } else {
      i_A = plant::kArcPhi * i_A + plant::kArcGamma * (e_w_V - plant::kEac);
    }
    applied_compare = compare;
  }
  return path.controller().phase_changes();
}

// The loop with the generated table and nothing between the steps.
template <class StepFunction, class RecordFunction>
std::uint32_t RunClosedLoop(StepFunction&& step, RecordFunction&& record) {
  ControlPath path;
  path.Init(gain_table::kControllerConfig, kTestBoard, kHalfPeriodCounts, gain_table::kDutyMax);
  return RunClosedLoopOn(path, step, record, [](ControlPath&, std::uint32_t) {});
}

// The detector's guards on the target (phase_detector.h), driven by a
// scripted weld rather than the plant: an arc, a short circuit whose
// current stays flat at first (a fast arc loop or a lagging converter
// masks the rise the gradient rule waits for) and then rises at the ramp,
// a re-ignition at which it goes on rising (a fast short-circuit loop masks
// the fall), then a short circuit that never ends (a wire stuck in the
// pool). The control path must see the onset from the voltage at the
// N_S-th sample below the threshold, the re-ignition at the N_U-th sample
// above it, and trip after N_sc samples of the stuck short circuit,
// commanding duty 0.
inline constexpr std::uint32_t kGuardArcEnd = 100;
inline constexpr std::uint32_t kGuardFlatOnsetSamples = 20;
inline constexpr std::uint32_t kGuardMaskedReignition = 300;
inline constexpr std::uint32_t kGuardStuckOnset = 400;
inline constexpr std::uint32_t kGuardSamples = 4000;

struct GuardOutcome {
  std::uint32_t masked_onset_sample = 0; // in the short circuit the first time
  std::uint32_t reignition_sample = 0;   // the control path back in the arc
  std::uint32_t stuck_onset_sample = 0;  // in the short circuit again
  std::uint32_t trip_sample = 0;         // tripped, compare 0
  std::uint32_t compare_after_trip = 1;
};

template <class StepFunction>
GuardOutcome RunGuardScenario(StepFunction&& step) {
  ControlPath path;
  path.Init(gain_table::kControllerConfig, kTestBoard, kHalfPeriodCounts, gain_table::kDutyMax);
  path.Reset(controller::ControlPhase::kArc, 200.0f, 30.0f);
  GuardOutcome outcome;
  controller::ControlPhase phase = controller::ControlPhase::kArc;
  float i_A = 200.0f;
  for (std::uint32_t k = 0; k < kGuardSamples; ++k) {
    float u_V;
    if (k < kGuardArcEnd) {
      i_A -= 0.2f;  // -20 A/ms at 25 V
      u_V = 25.0f;
    } else if (k < kGuardMaskedReignition) {
      if (k >= kGuardArcEnd + kGuardFlatOnsetSamples) i_A += 0.6f;  // +60 A/ms at 3 V
      u_V = 3.0f;
    } else if (k < kGuardStuckOnset) {
      i_A += 0.6f;  // the arc is back, the current still rising
      u_V = 25.0f;
    } else {
      if (k < kGuardStuckOnset + 20) i_A += 0.6f;  // then held at 2 V
      u_V = 2.0f;
    }
    const std::uint32_t compare = step(path, AdcCounts(i_A, kTestBoard.i_w_A_per_count),
                                       AdcCounts(u_V, kTestBoard.u_arc_V_per_count));
    const controller::ControlPhase now = path.controller().phase();
    if (now != phase) {
      if (now == controller::ControlPhase::kShortCircuit && outcome.masked_onset_sample == 0) {
        outcome.masked_onset_sample = k;
      }
      if (now == controller::ControlPhase::kArc && outcome.reignition_sample == 0) {
        outcome.reignition_sample = k;
      }
      if (now == controller::ControlPhase::kShortCircuit && k >= kGuardStuckOnset) {
        outcome.stuck_onset_sample = k;
      }
      phase = now;
    }
    if (path.tripped()) {
      outcome.trip_sample = k;
      outcome.compare_after_trip = compare;
      break;
    }
  }
  return outcome;
}

}  // namespace gmaw::fw::test

