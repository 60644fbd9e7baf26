#pragma once
// The switched equivalent circuit of the GMAW process (Gohr), as in the
// paper's section 3 and ../INTERFACES.md. Source voltage E_W is the control
// input, weld current i the output, u_arc the joint voltage.
//
// Short circuit (paper eq. 29), state x = [i, v_c]:
//   L di/dt   = E_W - (R_L + R_1) i - v_c
//   C dv_c/dt = i - v_c / R_2                 v_c = 0 at each onset
//   u_arc     = R_1 i + v_c
//   I_sc(s)/E_W(s) = (C R_2 s + 1) /
//                    (C L R_2 s^2 + (L + C R_L R_2 + C R_1 R_2) s + R_1 + R_2 + R_L)
//
// Electric arc (paper eq. 32), R_arc = R_rea + R_reg:
//   L di/dt = E_W - (R_L + R_arc) i - E_ac
//   u_arc   = E_ac + R_arc i
//   I_ea(s)/(E_W(s) - E_ac(s)) = 1 / (L s + R_L + R_arc)
//
// L and R_L belong to the source and are known a priori; theta_sc =
// (R_1, R_2, C) and theta_ea = (R_arc, E_ac) are identified.

#include <string>

namespace gmaw {

enum class Phase { kShortCircuit, kArc };

// "short_circuit" / "arc", the JSON keys of a phase.
const char* PhaseKey(Phase phase);
// "short circuit" / "arc", for people.
const char* PhaseName(Phase phase);

struct SourceParameters {
  double L_H = 1.8e-4;     // source inductance
  double RL_ohm = 0.016;   // source resistance
};

struct ShortCircuitParameters {
  double R1_ohm = 0.010;   // series resistance of the bridge
  double R2_ohm = 0.010;   // resistance parallel to C
  double C_F = 2.0;        // capacitance (the paper's table: 2000 mF)
};

struct ArcParameters {
  double R_arc_ohm = 0.088;  // R_rea + R_reg
  double E_ac_V = 11.0;      // constant arc voltage
};

struct CircuitModel {
  SourceParameters known;
  ShortCircuitParameters short_circuit;
  ArcParameters arc;
};

// Throws std::invalid_argument naming the value unless every parameter is
// finite and positive (E_ac may be zero).
void ValidateCircuitModel(const CircuitModel& model);

// The values a model file may hold (INTERFACES.md): the box gmaw-ident's
// local search keeps every parameter in (so that every model it writes is
// read back), in which the exact plant's matrix exponential and the
// controller's loop stay finite:
//   L_H [1e-6, 1] H; RL_ohm, R1_ohm, R2_ohm, R_arc_ohm [1e-6, 10] ohm;
//   C_F [1e-7, 1e4] F; E_ac_V [0, 200] V.
struct CircuitModelRanges {
  double L_min_H = 1e-6;
  double L_max_H = 1.0;
  double resistance_min_ohm = 1e-6;
  double resistance_max_ohm = 10.0;
  double C_min_F = 1e-7;
  double C_max_F = 1e4;
  double E_ac_max_V = 200.0;
};
inline constexpr CircuitModelRanges kCircuitModelRanges{};

// Reads the "known" and "parameters" parts of a gmaw-model/1 file (a
// hand-written file with only those is a valid model). Throws InputError
// with the JSON path of a missing, non-numeric or out-of-range value
// (kCircuitModelRanges, with the range), or of a key that neither
// gmaw-ident writes nor a hand-written model has ("description"), with
// the nearest known key.
CircuitModel ReadCircuitModel(const std::string& path);

}  // namespace gmaw
