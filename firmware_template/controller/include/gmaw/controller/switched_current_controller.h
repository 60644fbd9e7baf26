#pragma once
// The switched current controller of the paper: one PID per phase
// (discrete_pid.h), the ramp reference of the present phase
// (ramp_reference.h) and the online phase detector (phase_detector.h),
// driven by one ControllerConfig. This is the code the firmware runs in
// its ADC interrupt, and the very code the host simulates.
//
// Each sample k, from the measured current i_k and joint voltage u_k:
//   1. the detector updates its gradient and decides the phase;
//   2. on a phase change, the reference restarts at I_o = i_k with the new
//      phase's increment (and, in the arc, its floor), the new phase's PID
//      is reset bumplessly to the last E_W with the error e_k it now sees,
//      and E_W,k = E_W,k-1: the source voltage is continuous across the
//      change;
//   3. otherwise E_W,k = PID_phase(i_ref,k - i_k), clamped to the limits;
//   0. but once the detector has tripped (an overcurrent or an overlong
//      short circuit, phase_detector.h), E_W,k = E_min, the safe action
//      (duty 0), at every step until Reset; tripped() tells the firmware.
//
// The cost of one step is a few dozen float operations and two branches
// (the firmware's test bounds it at 200 Cortex-M4F instructions).

#include <cstdint>

#include "gmaw/controller/controller_config.h"
#include "gmaw/controller/discrete_pid.h"
#include "gmaw/controller/gain_schedule.h"
#include "gmaw/controller/phase_detector.h"
#include "gmaw/controller/ramp_reference.h"

namespace gmaw::controller {

class SwitchedCurrentController {
 public:
  // Takes a copy of `config` (which must satisfy ControllerConfigIsValid)
  // and resets to the arc at zero current with E_W at its low limit.
  void Init(const ControllerConfig& config) {
    config_ = config;
    pid_[kArcIndex].Init(config.arc.pid, config.e_w_min_V, config.e_w_max_V);
    pid_[kShortCircuitIndex].Init(config.short_circuit.pid, config.e_w_min_V,
                                  config.e_w_max_V);
    detector_.Init(config.detector);
    Reset(ControlPhase::kArc, 0.0f, config.e_w_min_V);
  }

  // Starts in `phase` as if it had just been detected at the current
  // i_w_A, with E_W at e_w_V (clamped to the limits).
  void Reset(ControlPhase phase, float i_w_A, float e_w_V) {
    if (e_w_V > config_.e_w_max_V) e_w_V = config_.e_w_max_V;
    if (!(e_w_V >= config_.e_w_min_V)) e_w_V = config_.e_w_min_V;
    detector_.Reset(phase, i_w_A);
    Restart(phase, i_w_A, e_w_V);
    phase_changes_ = 0;
  }

  // One control step: the measured weld current and joint voltage in, the
  // source voltage E_W out.
  float Step(float i_w_A, float u_arc_V) {
    const bool changed = detector_.Step(i_w_A, u_arc_V);
    if (detector_.tripped()) {
      e_w_V_ = config_.e_w_min_V;
      return e_w_V_;
    }
    if (changed) {
      Restart(detector_.phase(), i_w_A, e_w_V_);
      ++phase_changes_;
      return e_w_V_;
    }
    reference_A_ = reference_.Step();
    e_w_V_ = pid_[active_].Step(reference_A_ - i_w_A);
    return e_w_V_;
  }

  // A gain schedule's new gains (gain_schedule.h), between two steps: both
  // PIDs take their coefficients bumplessly (DiscretePid::SetCoefficients);
  // the ramps and the floor take effect at the next phase change, so the
  // running phase's reference goes on as it began. O(1): a few dozen
  // loads and stores, no search.
  void SetGains(const ScheduledGains& gains) {
    config_.short_circuit = gains.short_circuit;
    config_.arc = gains.arc;
    config_.arc_floor_current_A = gains.arc_floor_current_A;
    pid_[kShortCircuitIndex].SetCoefficients(gains.short_circuit.pid);
    pid_[kArcIndex].SetCoefficients(gains.arc.pid);
  }

  ControlPhase phase() const { return detector_.phase(); }
  // The safe action is latched (see Step).
  bool tripped() const { return detector_.tripped(); }
  float reference_A() const { return reference_A_; }  // i_ref of the last step
  float e_w_V() const { return e_w_V_; }              // E_W of the last step
  // Phase changes detected since the last Reset.
  std::uint32_t phase_changes() const { return phase_changes_; }
  const PhaseDetector& detector() const { return detector_; }
  const DiscretePid& pid(ControlPhase phase) const {
    return pid_[Index(phase)];
  }
  const ControllerConfig& config() const { return config_; }

 private:
  static constexpr int kArcIndex = 0;
  static constexpr int kShortCircuitIndex = 1;
  static constexpr int Index(ControlPhase phase) {
    return phase == ControlPhase::kArc ? kArcIndex : kShortCircuitIndex;
  }

  void Restart(ControlPhase phase, float i_w_A, float e_w_V) {
    active_ = Index(phase);
    if (phase == ControlPhase::kArc) {
      reference_.Restart(i_w_A, config_.arc.ramp_A_per_sample,
                         config_.arc_floor_current_A);
    } else {
      reference_.Restart(i_w_A, config_.short_circuit.ramp_A_per_sample,
                         kNoFloor_A);
    }
    reference_A_ = reference_.Step();
    pid_[active_].Reset(e_w_V, reference_A_ - i_w_A);
    e_w_V_ = e_w_V;
  }

  ControllerConfig config_;
  DiscretePid pid_[2];
  PhaseDetector detector_;
  RampReference reference_;
  int active_ = kArcIndex;
  float reference_A_ = 0.0f;
  float e_w_V_ = 0.0f;
  std::uint32_t phase_changes_ = 0;
};

}  // namespace gmaw::controller
