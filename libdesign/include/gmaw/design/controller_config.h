#pragma once
// The firmware's run-time table (controller::ControllerConfig,
// gmaw/controller/controller_config.h) made from the gains and the spec,
// and its exact JSON form: design.json's $.controller, which gmaw-codegen
// turns into the firmware's generated/gain_table.hpp.
//
// JSON ($.controller), every number a float of the table, written as the
// double that equals it exactly (so reading it back and rounding to float
// gives the same bits; ExactFloatLiteral gives the C++ literal):
//
//   { "discretisation": "backward difference",
//     "control_rate_Hz": 100000,            (an integer)
//     "sample_time_s": T,
//     "computation_delay_samples": 1,
//     "e_w_limits_V": [E_min, E_max],
//     "short_circuit": { "Kp": , "b_i": , "a_d": , "b_d": ,
//                        "ramp_A_per_sample": },
//     "arc":           { "Kp": , "b_i": , "a_d": , "b_d": ,
//                        "ramp_A_per_sample": , "floor_current_A": },
//     "detector": { "u_arc_threshold_V": , "gradient_a": ,
//                   "gradient_b_per_s": ,
//                   "short_circuit_gradient_A_per_s": ,
//                   "arc_gradient_A_per_s": ,
//                   "reignition_voltage_samples": N_U,   (integers;
//                   "short_circuit_voltage_samples": N_S, absent: the
//                   "max_short_circuit_samples": N_sc,    detector's
//                   "trip_current_A": } }                 defaults)
//
// The meaning of each coefficient: discrete_pid.h (P, I, D difference
// equations), ramp_reference.h, phase_detector.h.

#include <string>

#include <nlohmann/json.hpp>

#include "gmaw/controller/controller_config.h"
#include "gmaw/design/control_spec.h"
#include "gmaw/design/pid_gains.h"
#include "gmaw/core/json_file.h"

namespace gmaw {

using controller::ControllerConfig;

// The table for `gains` under `spec`: each phase's PID coefficients by
// controller::MakePidCoefficients at T = spec.sample_time_s(), the ramp
// increments alpha T, the E_W limits, the arc floor, the detector's
// threshold, gradient filter (tau, T) and gradient thresholds. Throws
// std::invalid_argument (with the values) if the gains or the spec are not
// valid, or if the table is not (ControllerConfigIsValid: e.g. a
// coefficient that overflows a float).
ControllerConfig MakeControllerConfig(const SwitchedPidGains& gains,
                                      const ControlSpec& spec);

// The JSON form above.
nlohmann::ordered_json ControllerConfigToJson(const ControllerConfig& config);

// Reads the JSON form back. Throws InputError with the JSON path of a
// missing or unknown key, a discretisation other than "backward difference", a
// number that is not exactly a float (the table would not be the one that
// was verified), or a table that fails ControllerConfigIsValid.
ControllerConfig ControllerConfigFromJson(const JsonNode& node);

// The first key of the JSON form above (in its order) where `given` and
// `made` differ, as "short_circuit.Kp = 42.5 where 4.25 is made"; empty
// when every number is the same (float for float, so the same bits).
std::string FirstControllerConfigDifference(const ControllerConfig& given,
                                            const ControllerConfig& made);

// A C++ hexadecimal float literal that is exactly `value`, such as
// "0x1.99999ap-4f" ("0x0p+0f" for zero, "-0x1p+0f" for -1). Throws
// std::invalid_argument for NaN and infinities.
std::string ExactFloatLiteral(float value);

}  // namespace gmaw
