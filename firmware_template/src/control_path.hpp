#pragma once
// What the firmware does in one control period, between the ADC's
// conversion-complete interrupt and the write of the next duty: ADC counts
// to amperes and volts, the overcurrent trip (the board's and the
// controller's), the switched current
// controller (gmaw::controller, the code the host verified), and E_W to
// TIM1's compare value.
//
//   i_k = (n_I - n_I0) s_I          u_k = (n_U - n_U0) s_U       (board.hpp)
//   E_W,k = controller.Step(i_k, u_k)
//   CCR1_k = min(floor(E_W,k ARR / E_full + 1/2), floor(d_max ARR))
//
// In TIM1's centre-aligned PWM the duty is CCR1 / ARR, so E_W = E_full
// CCR1 / ARR: the compare value rounds E_W to the nearest step of E_full /
// ARR (0.24 V at 100 kHz), and d_max (at most 50 %) caps it whatever the
// controller says.
//
// Plain C++ with no register access, so the test image on the emulated
// Cortex-M4F and the host run exactly this code.

#include <cstdint>

#include "board.hpp"
#include "gmaw/controller/gain_schedule.h"
#include "gmaw/controller/prbs_excitation.h"
#include "gmaw/controller/switched_current_controller.h"

namespace gmaw::fw {

class ControlPath {
 public:
  // `half_period_counts` is TIM1's ARR; `duty_max` the highest duty the
  // compare value may reach (0 < duty_max <= 0.5).
  void Init(const controller::ControllerConfig& config, const BoardConfig& board,
            std::uint32_t half_period_counts, float duty_max) {
    board_ = board;
    controller_.Init(config);
    compare_per_volt_ =
        static_cast<float>(half_period_counts) / board.full_duty_e_w_V;
    max_compare_ = static_cast<std::uint32_t>(
        duty_max * static_cast<float>(half_period_counts));
    tripped_ = false;
    excitation_build_ = false;
  }

  // The excitation build (gain_table::kExcitationBuild): E_W from the PRBS
  // open loop, the controller off, the board's overcurrent trip and the
  // controller's trip current (when above 0) armed. Its log is the
  // identification experiment gmaw-design --from-logs reads.
  void InitExcitation(const controller::PrbsExcitationConfig& excitation,
                      const controller::ControllerConfig& config, const BoardConfig& board,
                      std::uint32_t half_period_counts, float duty_max) {
    Init(config, board, half_period_counts, duty_max);
    excitation_.Init(excitation);
    excitation_trip_A_ = config.detector.trip_current_A > 0.0f
                             ? config.detector.trip_current_A
                             : board.overcurrent_trip_A;
    excitation_build_ = true;
  }

  // Starts the controller in `phase` at the current i_w_A with E_W at
  // e_w_V, as SwitchedCurrentController::Reset.
  void Reset(controller::ControlPhase phase, float i_w_A, float e_w_V) {
    controller_.Reset(phase, i_w_A, e_w_V);
  }

  // One control period from the two conversions; the compare value for
  // TIM1's CCR1. On an overcurrent, or when the controller has tripped,
  // it returns 0 and tripped() is true: the caller must then enter the
  // safe state.
  std::uint32_t Step(std::uint32_t i_w_counts, std::uint32_t u_arc_counts) {
    const float i_w_A = (static_cast<float>(i_w_counts) - board_.i_w_offset_counts) *
                        board_.i_w_A_per_count;
    const float u_arc_V =
        (static_cast<float>(u_arc_counts) - board_.u_arc_offset_counts) *
        board_.u_arc_V_per_count;
    if (i_w_A > board_.overcurrent_trip_A) {
      tripped_ = true;
      return 0;
    }
    if (excitation_build_) return ExcitationCompare(i_w_A);
    // E_W is within the controller's limits, at least E_min >= 0, so the
    // conversion below never sees a negative value.
    const float e_w_V = controller_.Step(i_w_A, u_arc_V);
    // The controller's own trip (an overcurrent at its level, an overlong
    // short circuit: phase_detector.h) leads to the same safe state.
    if (controller_.tripped()) {
      tripped_ = true;
      return 0;
    }
    return ToCompare(e_w_V);
  }

  // A gain schedule's new gains (gain_schedule.h), between two control
  // steps: SwitchedCurrentController::SetGains (the PIDs at once and
  // bumplessly, the ramps and the floor at the next phase change). The
  // firmware calls it from the main loop with the control interrupt
  // masked, so that no step sees half the copy.
  void SetGains(const controller::ScheduledGains& gains) { controller_.SetGains(gains); }

  bool tripped() const { return tripped_; }
  bool excitation_build() const { return excitation_build_; }
  const controller::PrbsExcitation& excitation() const { return excitation_; }
  const controller::SwitchedCurrentController& controller() const { return controller_; }

 private:
  // The excitation build's step: the trip, then the PRBS's E_W.
  std::uint32_t ExcitationCompare(float i_w_A) {
    if (i_w_A > excitation_trip_A_) {
      tripped_ = true;
      return 0;
    }
    return ToCompare(excitation_.Next_V());
  }
  std::uint32_t ToCompare(float e_w_V) const {
    const auto compare = static_cast<std::uint32_t>(e_w_V * compare_per_volt_ + 0.5f);
    return compare > max_compare_ ? max_compare_ : compare;
  }

  BoardConfig board_;
  controller::SwitchedCurrentController controller_;
  controller::PrbsExcitation excitation_;
  float excitation_trip_A_ = 0.0f;
  bool excitation_build_ = false;
  float compare_per_volt_ = 0.0f;
  std::uint32_t max_compare_ = 0;
  bool tripped_ = false;
};

}  // namespace gmaw::fw
