#pragma once
// What a phase change does to the current loop. At the switch the
// controller carries E_W over unchanged (bumpless transfer) and restarts
// the reference ramp at the measured current i_sw, while the plant is now
// the new phase's. Relative to the new phase's equilibrium at i_sw (the
// E_W that would hold the current constant there), the carried-over E_W is
// off by
//
//   d = E_W,carried - E_eq,new(i_sw),
//
// a step disturbance at the plant's input, which the transient at the
// start of each phase (the paper's figure "timeplot") must reject while
// the loop takes up the new ramp. The previous phase is taken on its ramp
// in steady state, so it carried
//
//   arc, held at its floor:  E_W = E_ac + (R_L + R_arc) i
//   short circuit:           E_W = (R_L + R_1) i + v_c + L alpha_sc
//
// and the new phase's equilibrium is
//
//   arc:            E_eq = E_ac + (R_L + R_arc) i
//   short circuit:  E_eq = (R_L + R_1) i          (v_c = 0 at the onset)
//
// Short-circuit onset: the arc ends held at its floor current I_floor
// (spec.json). Arc onset: the short circuit, begun at I_floor, ends after
// t_sc at i_sw = I_floor + alpha_sc t_sc with
//
//   v_c(t_sc) = R_2 (I_floor - alpha_sc tau)(1 - e^{-t_sc/tau}) + R_2 alpha_sc t_sc,
//   tau = R_2 C
//
// (C dv_c/dt = i - v_c/R_2 along the ramp, from v_c = 0). t_sc is the
// paper's mean short circuit, 2.5 ms, the duration its 125 us settling
// time is 5 % of. For the paper's model and spec, d is about +21 V at a
// short-circuit onset (the current at once rises at about twice the ramp)
// and -22 V at a re-ignition (it falls at about six times the ramp).

#include "gmaw/design/control_spec.h"
#include "gmaw/model/circuit_model.h"

namespace gmaw {

struct PhaseOnset {
  double current_A = 0;        // i_sw
  double e_w_offset_V = 0;     // d
  double floor_current_A = 0;  // where the arc's ramp ends (spec.json)
};

// Throws std::invalid_argument on an invalid model or spec, or
// short_circuit_duration_s not finite and > 0.
PhaseOnset PhaseOnsetOf(const CircuitModel& model, const ControlSpec& spec,
                        Phase phase, double short_circuit_duration_s = 2.5e-3);

}  // namespace gmaw
