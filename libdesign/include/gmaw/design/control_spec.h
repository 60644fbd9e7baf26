#pragma once
// The control specification (spec.json, "gmaw-spec/1", INTERFACES.md): the
// paper's section 4 specification of the switched current controller,
// plus the facts of the machine it runs on.
//
//   { "schema": "gmaw-spec/1",
//     "control_rate_Hz": 100000,             default 100000, whole hertz
//     "computation_delay_samples": 1,        default 1
//     "e_w_limits_V": [0, 100],              default [0, 100]
//     "short_circuit": { "settling_time_s": 125e-6, "settling_band": 0.05,
//                        "ramp_A_per_s": 60000 },
//     "arc":           { "settling_time_s": 500e-6, "settling_band": 0.05,
//                        "ramp_A_per_s": -20000, "floor_current_A": 130 },
//     "switching":     { "u_arc_threshold_V": 14.4 } }
//
// settling_band defaults to 0.05 (the paper's 5 %; its retune used 0.10),
// floor_current_A to 0 (the arc reference never goes below zero),
// u_arc_threshold_V to 14.4 (the paper's). Keys this reader adds to
// "switching", for the online phase detector (phase_detector.h), all
// optional:
//   "gradient_filter_time_s"          tau of the gradient filter, default 20e-6
//   "short_circuit_gradient_A_per_s"  G_sc, "significantly positive",
//                                     default a quarter of the short
//                                     circuit's ramp (15 A/ms for 60 A/ms):
//                                     at half of it, a process whose arc
//                                     voltage is 30 % below the model's
//                                     lets the arc's PID cut E_W before
//                                     the filtered gradient reaches the
//                                     threshold, and the short circuit is
//                                     run on the arc's gains
//   "arc_gradient_A_per_s"            G_arc, "turns negative", default 0
//
// Keys not named here are ignored (a format is extended by adding keys).

#include <string>

#include <nlohmann/json.hpp>

#include "gmaw/model/circuit_model.h"
#include "gmaw/core/json_file.h"

namespace gmaw {

struct PhaseSpec {
  double settling_time_s = 0;  // of the closed loop's step response
  double settling_band = 0.05; // relative band of that settling time
  double ramp_A_per_s = 0;     // alpha of the reference I_o + alpha t
};

struct SwitchingSpec {
  double u_arc_threshold_V = 14.4;
  double gradient_filter_time_s = 20e-6;
  double short_circuit_gradient_A_per_s = 15000;
  double arc_gradient_A_per_s = 0;
};

struct ControlSpec {
  double control_rate_Hz = 100000;
  int computation_delay_samples = 1;
  double e_w_min_V = 0;
  double e_w_max_V = 100;
  PhaseSpec short_circuit{125e-6, 0.05, 60000};
  PhaseSpec arc{500e-6, 0.05, -20000};
  double floor_current_A = 0;  // arc reference floor
  SwitchingSpec switching;

  double sample_time_s() const { return 1.0 / control_rate_Hz; }
  const PhaseSpec& phase(Phase p) const {
    return p == Phase::kShortCircuit ? short_circuit : arc;
  }

  // Throws std::invalid_argument naming the offending values unless:
  // control_rate_Hz a whole number in (0, 1e7]; 0 <= computation_delay_samples <= 16;
  // e_w_min_V < e_w_max_V; settling times > 0; bands in (0, 1); the short
  // circuit's ramp > 0 and the arc's <= 0; floor_current_A >= 0;
  // u_arc_threshold_V > 0; gradient_filter_time_s >= 0;
  // short_circuit_gradient_A_per_s > 0 >= arc_gradient_A_per_s; all finite.
  void Validate() const;
};

// Reads a gmaw-spec/1 document. Throws InputError naming the file and the
// JSON path of an unknown schema, a missing key (and, when a key with the
// same name in another unit is there, says so: "ramp_A_per_ms: gmaw-spec/1
// takes ramp_A_per_s"), a value of the wrong type or out of its range.
ControlSpec ReadControlSpec(const JsonNode& root);
ControlSpec ReadControlSpec(const std::string& path);

// The spec as a gmaw-spec/1 document, every key written out (defaults
// included), so that design.json records exactly what was designed for.
nlohmann::ordered_json ControlSpecToJson(const ControlSpec& spec);

}  // namespace gmaw
