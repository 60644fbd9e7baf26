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
//   "short_circuit_voltage_samples"   N_S: u_arc below the threshold for this
//                                     many samples begins a short circuit
//                                     without the gradient (0: off), default 3
//   "reignition_voltage_samples"      N_U: u_arc above the threshold for this
//                                     many samples ends a short circuit
//                                     without the gradient (0: off), default 3
//   "max_short_circuit_s"             a short circuit longer than this trips
//                                     the controller (0: off), default 20e-3
//   "trip_current_A"                  a current above this trips it (0: off),
//                                     default 800
//
// Keys not named here (and "description") are refused, with the nearest
// known key (json_keys.h): a mistyped key would otherwise leave its value
// at the default.
//
// The ranges a file may ask for (kSpecRanges; INTERFACES.md), outside of
// which ReadControlSpec refuses the value with its JSON path and range:
//   control_rate_Hz              whole hertz in [10e3, 200e3]: at least ten
//                                samples in a 1 ms short circuit, and at most
//                                what the STM32F407's control step allows
//                                (840 cycles per period at 168 MHz)
//   computation_delay_samples    [0, 16]
//   e_w_limits_V                 each in [-1000, 1000] V, max - min >= 1 V
//   settling_time_s              [1e-6, 10e-3] s in the short circuit,
//                                [1e-6, 50e-3] s in the arc: a settling time
//                                longer than the phase (short circuits of a
//                                few ms, arcs of some ten ms) cannot be seen
//   settling_band                [0.001, 0.5]
//   ramp_A_per_s                 [1e3, 1e6] A/s in the short circuit (1 to
//                                1000 A/ms), [-1e6, 0] A/s in the arc
//   floor_current_A              [0, 1000] A
//   u_arc_threshold_V            [1, 100] V (E_W's 100 V at half duty)
//   gradient_filter_time_s       [0, 1e-3] s
//   short_circuit_gradient_A_per_s  [1, 1e7] A/s
//   arc_gradient_A_per_s         [-1e7, 0] A/s
//   reignition_voltage_samples   an integer in [0, 64]
//   short_circuit_voltage_samples  an integer in [0, 64]
//   max_short_circuit_s          [0, 1] s
//   trip_current_A               [0, 10000] A
//   scenarios.extra_delay_samples   an integer in [0, 16] (0: none)
//   scenarios.converter_lag_s, .sensor_lag_s  up to 8 lags, each in (0, 1e-3] s
//   scenarios.cable_L_H             [0, 1e-3] H (0: none)
//   scenarios.cable_L_fraction      [0, 1] (0: none)
//   scenarios.combined              true or false
//   scenarios.parameter_intervals   true or false
//   scenarios.undetermined_points   an integer in [0, 16] (0: none)
//   scenarios.peak_sensitivity_max  [1.1, 100]
//   scenarios.settling_time_factor_max  [1, 100]
//   scenarios.ramp_rate_error_max   (0, 1]

#include <cstddef>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "gmaw/model/circuit_model.h"
#include "gmaw/core/json_file.h"

namespace gmaw {

struct ControlSpecRanges {
  double control_rate_min_Hz = 10e3;
  double control_rate_max_Hz = 200e3;
  double e_w_limit_max_V = 1000;  // |E_min|, |E_max|
  double e_w_span_min_V = 1;
  double settling_time_min_s = 1e-6;
  double short_circuit_settling_time_max_s = 10e-3;
  double arc_settling_time_max_s = 50e-3;
  double settling_band_min = 0.001;
  double settling_band_max = 0.5;
  double overshoot_max_max = 10;    // 1000 %
  double rise_time_max_min_s = 1e-7;
  double rise_time_max_max_s = 0.05;
  double short_circuit_ramp_min_A_per_s = 1e3;
  double ramp_max_A_per_s = 1e6;  // |alpha|
  double floor_current_max_A = 1000;
  double u_arc_threshold_min_V = 1;
  double u_arc_threshold_max_V = 100;
  double gradient_filter_time_max_s = 1e-3;
  double gradient_threshold_min_A_per_s = 1;
  double gradient_threshold_max_A_per_s = 1e7;
  long long reignition_voltage_samples_max = 64;
  double max_short_circuit_max_s = 1;
  double trip_current_max_A = 10000;
  double ramp_error_spread_max_max = 1;
  double oscillation_rms_max_max_A = 1000;
  double detection_latency_max_min_s = 1e-6;
  double detection_latency_max_max_s = 0.1;
  long long extra_delay_samples_max = 16;
  double lag_max_s = 1e-3;
  std::size_t lags_max = 8;
  double cable_L_max_H = 1e-3;
  double cable_L_fraction_max = 1;
  long long undetermined_points_max = 16;
  double scenario_peak_sensitivity_min = 1.1;
  double scenario_peak_sensitivity_max = 100;
  double settling_time_factor_max_max = 100;
};
inline constexpr ControlSpecRanges kSpecRanges{};

struct PhaseSpec {
  double settling_time_s = 0;  // of the closed loop's step response
  double settling_band = 0.05; // relative band of that settling time
  double ramp_A_per_s = 0;     // alpha of the reference I_o + alpha t
  // Optional bounds on the same step response (NaN: not asked): its
  // overshoot (max y - y_final) / y_final and its 10-90 % rise time.
  double overshoot_max = std::numeric_limits<double>::quiet_NaN();
  double rise_time_max_s = std::numeric_limits<double>::quiet_NaN();
};

struct SwitchingSpec {
  double u_arc_threshold_V = 14.4;
  double gradient_filter_time_s = 20e-6;
  double short_circuit_gradient_A_per_s = 15000;
  double arc_gradient_A_per_s = 0;
  int reignition_voltage_samples = 3;  // N_U, 0: off (phase_detector.h)
  int short_circuit_voltage_samples = 3;  // N_S, 0: off
  double max_short_circuit_s = 20e-3;  // N_sc T, 0: off
  double trip_current_A = 800;         // I_trip, 0: off
};

// Loop health in the switched closed loop (closed_loop_simulation.h), each
// phase judged by each bound, meets_spec covering them all:
//   ramp_error_spread_max    the ramp error's spread over the phases (its sd,
//                            with the acquisition's noise): 5 %, the
//                            settling band, so that no phase's ramp is off
//                            by much more than the band while the mean is in;
//   oscillation_rms_max_A    the current's rms about its straight line over
//                            the second half of each ramp, noise-free: 1 A,
//                            under the 2 A rms of the current's measurement
//                            noise, so that an oscillation the welder's scope
//                            would show is a miss;
//   e_w_limit_fraction_max   the share of control steps with E_W at a limit:
//                            10 %, a loop that leans on the converter's
//                            limits no longer controls the current;
//   detection_latency_max_s  every phase change entered by the detector
//                            within: 100 us, 4 % of a mean short circuit.
struct LoopHealthSpec {
  double ramp_error_spread_max = 0.05;
  double oscillation_rms_max_A = 1.0;
  double e_w_limit_fraction_max = 0.10;
  double detection_latency_max_s = 100e-6;
};

// The unmodelled dynamics and model errors each phase's gains are verified
// against in the discrete loop (design_scenarios.h), beside the nominal
// model: a scenario passes when its loop is stable, Ms <=
// peak_sensitivity_max, it settles (the later of the step and the switch)
// within settling_time_factor_max times the spec's time, and its predicted
// ramp-rate error is within ramp_rate_error_max. The defaults:
//   extra_delay_samples   1: one more sample between the ADC and the duty
//                         (a slower conversion, a late PWM update);
//   converter_lag_s       10, 20, 30 us: the inverter's output as a first-
//                         order lag (its output filter and the transformer's
//                         leakage: the 15-30 us that made a design at
//                         Ms 2.3 oscillate at 6 kHz on a physical process);
//   sensor_lag_s          5, 20 us: the current sensor's first-order lag
//                         (a Hall-effect transducer's 20-100 kHz bandwidth);
//   cable_L_H, cable_L_fraction  20 uH, 0.5: L -/+ half the cable's
//                         inductance (its part of the known L moves with how
//                         the cable is laid out: a loop of 2 x 10 m of
//                         welding cable has about 1 uH per metre laid apart,
//                         a fraction of that coiled or bundled);
//   combined              false: also one scenario with all of them at once
//                         (the extra delay, the longest converter and sensor
//                         lags, the cable's L at its lowest): a machine has
//                         them together, and a slow converter's lag with a
//                         PWM delay and a slow sensor can make a loop ring
//                         that passes each alone;
//   parameter_intervals   true: each identified parameter at both ends of
//                         its 95 % interval (model.json's ci95), when known;
//   undetermined_points   5: a parameter the logs did not determine
//                         (std_error null, or an interval wider than a
//                         factor of 7 each way) swept log-spaced over the
//                         model file's whole range for it instead;
//   peak_sensitivity_max  3 (a gain margin of 3.5 dB and a phase margin of
//                         19.2 deg at least: a loop that rings under the
//                         scenario's dynamics but whose ringing decays; the
//                         paper's design reaches 2.64 in the arc with a
//                         30 us converter lag, and is clean on a physical
//                         process with that lag);
//   settling_time_factor_max 4: slower in a scenario, not lost: the
//                         transient over within a fifth of the paper's mean
//                         short circuit (500 us of 2.5 ms), 2 ms of a 10 ms
//                         arc (the paper's short circuit settles in 2.64
//                         times its 125 us behind a 30 us lag at 100 kHz,
//                         3.4 times at 50 kHz);
//   ramp_rate_error_max   0.03: the predicted dI/dt within 3 % of alpha.
struct ScenarioSpec {
  int extra_delay_samples = 1;
  std::vector<double> converter_lag_s = {10e-6, 20e-6, 30e-6};
  std::vector<double> sensor_lag_s = {5e-6, 20e-6};
  double cable_L_H = 20e-6;
  double cable_L_fraction = 0.5;
  bool combined = false;
  bool parameter_intervals = true;
  int undetermined_points = 5;
  double peak_sensitivity_max = 3.0;
  double settling_time_factor_max = 4.0;
  double ramp_rate_error_max = 0.03;
};

// The reference model of gmaw-design --from-logs (vrft.h), optional in
// spec.json and written back only when given:
//   "vrft": { "reference": "auto" | "integrator" | "slow pole",
//             "settling_fraction": 0.8,     T_d within this x t_s, (0.05, 1]
//             "max_delay_samples": 1,       E_W's delay the data may show, [1, 8]
//             "short_circuit_b0": 0.2,      the integrator reference's b0
//             "arc_b0": 0.05 }              per phase, (0, 1); absent: from t_s
struct VrftSpec {
  std::string reference = "auto";
  double settling_fraction = 0.8;
  int max_delay_samples = 1;
  double short_circuit_b0 = std::numeric_limits<double>::quiet_NaN();
  double arc_b0 = std::numeric_limits<double>::quiet_NaN();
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
  LoopHealthSpec loop_health;
  ScenarioSpec scenarios;
  std::optional<VrftSpec> vrft;  // "vrft": given or not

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
// Its "scenarios" part.
nlohmann::ordered_json ScenarioSpecToJson(const ScenarioSpec& scenarios);
// One phase's part of it (the optional bounds only when asked).
nlohmann::ordered_json PhaseSpecToJson(const PhaseSpec& phase);

// A spec.json to start from (--example-spec): the paper's targets, every
// key explained in its description.
std::string ExampleControlSpecJson();

}  // namespace gmaw
