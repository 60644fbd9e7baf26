#pragma once
// The samples of a weld log that one phase's fit uses, and the model's
// prediction of them (the paper's predictor: the model simulated from E_W).
//
// A segment is one short circuit or one arc (phase_segmentation.h). The
// switch happened somewhere in the step before its first sample; the
// simulation starts at the middle of that step, the switch's expected
// instant, with x = [i_0, 0] (i_0 the current at the switch, the capacitor
// discharged at each short-circuit onset), takes the half step to the
// first sample with the E_W then held, and follows
//
//   x[n+1] = Phi(h_n) x[n] + Gamma(h_n) [E_W[n], 1]^T      (E_W held over h_n)
//   i_hat[n] = x_1[n]
//   u_hat[n] = R_1 x_1[n] + x_2[n]          (short circuit)
//            = E_ac + R_arc x_1[n]           (arc)
//
// with h_n = t[n+1] - t[n]. Samples left out of the criterion (right after
// the switch, just before the next one, at ADC full scale) are still
// simulated through: E_W is known there, only the measurement is not used.

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "gmaw/model/circuit_model.h"
#include "gmaw/ident/identification_options.h"
#include "gmaw/ident/identification_sensitivity.h"
#include "gmaw/log/phase_segmentation.h"
#include "gmaw/log/weld_log.h"

namespace gmaw {

// Flags of IdentificationSegment::use.
inline constexpr std::uint8_t kUseCurrent = 1;
inline constexpr std::uint8_t kUseVoltage = 2;

// The samples are views into the log's columns: the logs must outlive the
// segments (and the IdentificationData that holds them).
struct IdentificationSegment {
  std::size_t log_index = 0;  // which of the logs
  std::size_t begin = 0;      // index of the first sample in that log
  double start_s = 0;
  std::span<const float> e_w_V, i_w_A, u_arc_V;  // the segment's samples (float32, as the log keeps them)
  // Step n (sample n to n+1) is steps_s[StepIndex(n)] of the phase's
  // IdentificationData: step_index[n], or uniform_step_index when the
  // segment is sampled evenly (step_index then empty).
  std::vector<std::uint16_t> step_index;
  std::uint16_t uniform_step_index = 0;
  std::uint16_t StepIndex(std::size_t n) const {
    return step_index.empty() ? uniform_step_index : step_index[n];
  }
  // The half step from the switch to the first sample, and its E_W.
  std::uint16_t pre_step_index = 0;
  double pre_e_w_V = 0;
  // Per sample, kUseCurrent | kUseVoltage where that measurement enters
  // the criterion.
  std::vector<std::uint8_t> use;
  std::size_t size() const { return i_w_A.size(); }
};

// What was left out, and why, so the report can say it.
struct IdentificationExclusions {
  std::size_t samples_after_switch = 0;
  std::size_t samples_before_switch = 0;
  std::size_t samples_current_full_scale = 0;
  std::size_t samples_voltage_full_scale = 0;
  std::size_t segments_with_gap = 0;    // a sampling gap inside: dropped
  std::size_t segments_too_short = 0;   // nothing left after the exclusions
};

// All of one phase's segments from all logs (the multi-experiment fit).
struct IdentificationData {
  Phase phase = Phase::kArc;
  std::vector<double> steps_s;  // the distinct sample steps
  std::vector<IdentificationSegment> segments;
  IdentificationExclusions exclusions;
  std::size_t current_samples() const;  // samples with kUseCurrent
  std::size_t voltage_samples() const;  // samples with kUseVoltage
};

// Gathers `phase`'s segments of `logs` (segments[k] are the phases found in
// logs[k]). Steps that differ by less than 1e-4 of the log's median step
// are taken as one (timestamps printed with finite digits); a segment with
// a sampling gap is dropped. Each log needs E_W, current and joint voltage;
// throws std::invalid_argument otherwise (ReadWeldLog checks the columns).
IdentificationData PrepareIdentificationData(
    std::span<const WeldLog> logs,
    std::span<const std::vector<PhaseSegment>> segments, Phase phase,
    const IdentificationOptions& options);

// The exact discretisation (with derivatives) of `phase` for each of
// data.steps_s, at the parameters of `model`.
std::vector<DiscretePhaseSensitivity> DiscretiseSteps(
    const CircuitModel& model, Phase phase, const std::vector<double>& steps_s);

// The model's current and joint voltage over a segment, and optionally
// their derivatives with respect to ln(theta_j) (row-major, size() x p)
// and to the initial current.
struct SegmentPrediction {
  std::vector<double> current_A, voltage_V;
  std::vector<double> current_d_theta, voltage_d_theta;
  std::vector<double> current_d_i0, voltage_d_i0;
};

void PredictSegment(const CircuitModel& model, Phase phase,
                    const std::vector<DiscretePhaseSensitivity>& steps,
                    const IdentificationSegment& segment, double i0_A,
                    bool with_derivatives, SegmentPrediction* prediction);

}  // namespace gmaw
