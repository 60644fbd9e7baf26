#pragma once
// The gain schedule over the welding procedure's set-point (wire feed in
// m/min, or the voltage set-point: docs/INTERFACES.md, "Set-points"): a
// grid of set-points s_0 < s_1 < ... < s_{n-1}, each with both phases' PID
// coefficients, ramps and the arc's floor, designed and verified by
// gmaw-design on the model family at that point; between grid points the
// firmware runs the linear interpolation of every number,
//
//   j: s_j <= s < s_{j+1}     (s <= s_0: point 0; s >= s_{n-1}: point n-1)
//   w = (s - s_j) / (s_{j+1} - s_j)
//   q(s) = q_j + w (q_{j+1} - q_j)     for q in Kp, b_i, a_d, b_d, alpha T, floor
//
// in float, each operation rounded once (-ffp-contract=off), so that the
// host's verification between the grid points runs the very coefficients
// the target computes. With w in [0, 1] each q(s) lies between q_j and
// q_{j+1} (to a rounding): the signs and ranges ControllerConfigIsValid
// asks of the grid points hold in between.
//
// The set-point input (the operator's potentiometer on an ADC channel:
// set_point = (counts - offset_counts) x per_count, a machine setting) is
// filtered by SetPointFilter, the backward-difference discretisation of
// 1 / (tau s + 1) at the input's sample time T_s,
//
//   s_f,k = s_f,k-1 + a (s_raw,k - s_f,k-1),   a = T_s / (tau + T_s)
//
// and the schedule follows s_f only when it has moved more than the
// deadband from the set-point in use (the ADC's noise never makes the
// coefficients chatter). The firmware recomputes the coefficients in its
// main loop, outside the control step, and hands them to the controller
// (SwitchedCurrentController::SetGains), which changes them bumplessly.
//
// Freestanding, as the rest of the controller core.

#include <cstdint>

#include "gmaw/controller/controller_config.h"

namespace gmaw::controller {

// One grid point of the schedule.
struct ScheduledGains {
  float set_point = 0.0f;              // in the schedule's unit (m/min or V)
  PhaseControllerConfig short_circuit;
  PhaseControllerConfig arc;
  float arc_floor_current_A = 0.0f;
};

constexpr float Lerp(float a, float b, float w) { return a + w * (b - a); }

constexpr PidCoefficients LerpPid(const PidCoefficients& a, const PidCoefficients& b, float w) {
  PidCoefficients c;
  c.Kp = Lerp(a.Kp, b.Kp, w);
  c.b_i = Lerp(a.b_i, b.b_i, w);
  c.a_d = Lerp(a.a_d, b.a_d, w);
  c.b_d = Lerp(a.b_d, b.b_d, w);
  return c;
}

// The gains at `set_point` on the grid `points[0 .. size)` (size >= 1,
// set-points ascending), as above; a NaN set-point gives point 0.
constexpr ScheduledGains InterpolateGains(const ScheduledGains* points, std::uint32_t size,
                                          float set_point) {
  if (size == 1 || !(set_point > points[0].set_point)) return points[0];
  if (set_point >= points[size - 1].set_point) return points[size - 1];
  std::uint32_t j = 0;
  while (set_point >= points[j + 1].set_point) ++j;
  const ScheduledGains& a = points[j];
  const ScheduledGains& b = points[j + 1];
  const float w = (set_point - a.set_point) / (b.set_point - a.set_point);
  ScheduledGains g;
  g.set_point = set_point;
  g.short_circuit.pid = LerpPid(a.short_circuit.pid, b.short_circuit.pid, w);
  g.short_circuit.ramp_A_per_sample =
      Lerp(a.short_circuit.ramp_A_per_sample, b.short_circuit.ramp_A_per_sample, w);
  g.arc.pid = LerpPid(a.arc.pid, b.arc.pid, w);
  g.arc.ramp_A_per_sample = Lerp(a.arc.ramp_A_per_sample, b.arc.ramp_A_per_sample, w);
  g.arc_floor_current_A = Lerp(a.arc_floor_current_A, b.arc_floor_current_A, w);
  return g;
}

// A grid the firmware can run: 1 to kMaxSchedulePoints points, set-points
// finite and strictly ascending, every point's phases valid as in
// ControllerConfigIsValid (valid PIDs, a rising short-circuit ramp, a
// non-rising arc ramp, a finite floor).
inline constexpr std::uint32_t kMaxSchedulePoints = 16;
constexpr bool ScheduleIsValid(const ScheduledGains* points, std::uint32_t size) {
  if (size < 1 || size > kMaxSchedulePoints) return false;
  for (std::uint32_t j = 0; j < size; ++j) {
    const ScheduledGains& p = points[j];
    if (!IsFinite(p.set_point) || (j > 0 && !(p.set_point > points[j - 1].set_point))) return false;
    if (!PidCoefficientsAreValid(p.short_circuit.pid) || !PidCoefficientsAreValid(p.arc.pid)) {
      return false;
    }
    if (!IsFinite(p.short_circuit.ramp_A_per_sample) || !(p.short_circuit.ramp_A_per_sample > 0.0f) ||
        !IsFinite(p.arc.ramp_A_per_sample) || !(p.arc.ramp_A_per_sample <= 0.0f) ||
        !IsFinite(p.arc_floor_current_A)) {
      return false;
    }
  }
  return true;
}

// The set-point input's filter and deadband (see above).
struct SetPointFilterConfig {
  float a = 1.0f;          // T_s / (tau + T_s), in (0, 1]
  float deadband = 0.0f;   // in the set-point's unit, >= 0
};

constexpr bool SetPointFilterConfigIsValid(const SetPointFilterConfig& c) {
  return IsFinite(c.a) && c.a > 0.0f && c.a <= 1.0f && IsFinite(c.deadband) && c.deadband >= 0.0f;
}

class SetPointFilter {
 public:
  // Starts settled at `set_point` (the first reading of the input).
  void Init(const SetPointFilterConfig& config, float set_point) {
    config_ = config;
    filtered_ = set_point;
    in_use_ = set_point;
  }

  // One reading of the input; true when the set-point in use has changed
  // (the schedule's gains are then to be recomputed at in_use()).
  bool Step(float raw_set_point) {
    if (!(raw_set_point == raw_set_point)) return false;  // a NaN reading is ignored
    filtered_ = filtered_ + config_.a * (raw_set_point - filtered_);
    const float moved = filtered_ - in_use_;
    if (moved > config_.deadband || -moved > config_.deadband) {
      in_use_ = filtered_;
      return true;
    }
    return false;
  }

  float filtered() const { return filtered_; }
  float in_use() const { return in_use_; }

 private:
  SetPointFilterConfig config_;
  float filtered_ = 0.0f;
  float in_use_ = 0.0f;
};

}  // namespace gmaw::controller
