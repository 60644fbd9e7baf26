#pragma once
// The welding machine a controller is designed for and built into: the
// source and its cable (the L and R_L the logs cannot tell), the converter
// (E_W as a duty of its full-duty voltage), the control and PWM rates, the
// board's ADC scaling and its trip limit. One file, machine.json
// (`"schema": "gmaw-machine/1"`, docs/INTERFACES.md), read by the pipeline,
// gmaw-design and gmaw-codegen and checked against the spec before any
// step runs:
//
//   E_W     = full_duty_e_w_V d,   d in [duty_min, duty_max]
//   i_W     = (counts_I - offset_counts) A_per_count      (12-bit ADC)
//   U_arc   = (counts_U - offset_counts) V_per_count
//   T       = 1 / control_rate_Hz, one control step per
//             pwm_rate_Hz / control_rate_Hz PWM periods (TIM1's RCR)
//
// so the spec's e_w_limits_V must lie inside [duty_min, duty_max]
// full_duty_e_w_V, its control rate must be the machine's, and the ADC's
// full scale must reach past the overcurrent trip (a trip the ADC cannot
// measure never fires).

#include <cmath>
#include <cstdint>
#include <string>

#include "gmaw/model/circuit_model.h"

namespace gmaw {

class JsonNode;

// One ADC channel: physical value = (counts - offset_counts) x per_count.
struct AdcScaling {
  double per_count = 0;       // A or V per count
  double offset_counts = 0;   // counts at zero
};

// The operator's set-point input (machine.json's optional
// "set_point_input"): a potentiometer on one of ADC1's regular channels,
// converted by software start in the firmware's main loop every
// control_rate_Hz / sample_rate_Hz control periods,
//
//   set_point = (counts - offset_counts) x per_count      (12-bit ADC)
//
// in the gain schedule's unit (m/min or V), then filtered by the first-order
// lag of time_constant_s and followed only beyond the deadband
// (gmaw/controller/gain_schedule.h's SetPointFilter). adc_channel 2 to 15
// (0 and 1 are I_W's and U_arc's), on its pin of ADC123 (IN2..IN7 on
// PA2..PA7, IN8, IN9 on PB0, PB1, IN10..IN15 on PC0..PC5), named in
// "pin" so that the wiring is stated where it is set.
struct SetPointInput {
  int adc_channel = 3;
  std::string pin = "PA3";
  double per_count = 0.0036630037;  // 15 m/min over 4095 counts
  double offset_counts = 0;
  double sample_rate_Hz = 1000;
  double time_constant_s = 0.02;
  double deadband = 0.02;  // in the set-point's unit

  // The firmware's reading period in control periods (a whole number).
  std::uint32_t control_periods_per_reading(double control_rate_Hz) const {
    return static_cast<std::uint32_t>(std::llround(control_rate_Hz / sample_rate_Hz));
  }
  // The filter's a = T_s / (tau + T_s), T_s the reading period.
  double filter_a(double control_rate_Hz) const {
    const double T_s = control_periods_per_reading(control_rate_Hz) / control_rate_Hz;
    return T_s / (time_constant_s + T_s);
  }
};

// The ADC1 pin of a regular channel 0..15 ("PA3"); empty beyond.
std::string AdcChannelPin(int channel);

struct MachineDescription {
  std::string name;
  SourceParameters source;                 // L_H, RL_ohm of the source and its cable
  double full_duty_e_w_V = 200.0;          // E_W at 100 % duty
  double duty_min = 0.0;
  double duty_max = 0.5;
  double control_rate_Hz = 100e3;
  double pwm_rate_Hz = 100e3;              // a whole multiple of the control rate
  // TIM1's clock, set by the firmware template's clock tree (not a
  // machine.json key: another clock is another firmware).
  std::uint32_t pwm_timer_clock_Hz = 168'000'000;
  AdcScaling i_w{0.15, 0};                 // A per count
  AdcScaling u_arc{0.02, 0};               // V per count
  double overcurrent_trip_A = 550.0;       // measured |i_W| that forces the safe state
  // The set-point input: the default above unless machine.json has
  // "set_point_input" (set_point_input_given: written back only then).
  SetPointInput set_point_input;
  bool set_point_input_given = false;

  double e_w_min_V() const { return full_duty_e_w_V * duty_min; }
  double e_w_max_V() const { return full_duty_e_w_V * duty_max; }
  std::uint32_t pwm_periods_per_control_step() const {
    return static_cast<std::uint32_t>(pwm_rate_Hz / control_rate_Hz + 0.5);
  }
  // TIM1's ARR: the whole number of timer clocks nearest to half a PWM
  // period (centre-aligned: a period is 2 ARR clocks). 168 MHz is seldom a
  // whole number of periods (45 kHz: 1866.7 clocks, ARR 1867), so the
  // firmware runs at the rates it gives, within kMachineRanges'
  // pwm_rate_rounding_max of those asked; the gains are designed and
  // verified at control_rate_Hz, and the loop's times scale by the same
  // fraction (0.018 % at 45 kHz).
  std::uint32_t pwm_half_period_counts() const {
    return static_cast<std::uint32_t>(
        std::llround(static_cast<double>(pwm_timer_clock_Hz) / (2.0 * pwm_rate_Hz)));
  }
  double timed_pwm_rate_Hz() const {
    return static_cast<double>(pwm_timer_clock_Hz) / (2.0 * pwm_half_period_counts());
  }
  double timed_control_rate_Hz() const {
    return timed_pwm_rate_Hz() / pwm_periods_per_control_step();
  }
};

// The ranges machine.json accepts (INTERFACES.md):
//   full_duty_e_w_V [1, 1000] V; duty limits in [0, 1], min < max;
//   control_rate_Hz [10e3, 200e3] Hz; pwm_rate_Hz a whole multiple (1..16)
//   of it, in whole hertz, at most 500 kHz; the 168 MHz timer runs it at
//   the nearest whole number of clocks per half period (centre-aligned: 2
//   ARR clocks per period, 2 <= ARR < 2^16), within 0.5 % of the rate
//   asked (the rounding is at most 0.3 %, at 500 kHz);
//   A_per_count [1e-3, 10] A;
//   V_per_count [1e-4, 1] V; offsets [0, 4095] counts;
//   overcurrent_trip_A [1, 5000] A, within the current ADC's full scale;
//   set_point_input: adc_channel [2, 15] on its pin, per_count [1e-6, 1],
//   offset_counts [0, 4095], sample_rate_Hz [1, 10e3] Hz and the control
//   rate a whole multiple of it, time_constant_s [0, 10] s, deadband
//   [0, 1e3] and below the input's full scale.
struct MachineRanges {
  double full_duty_min_V = 1.0, full_duty_max_V = 1000.0;
  double control_rate_min_Hz = 10e3, control_rate_max_Hz = 200e3;
  double pwm_rate_max_Hz = 500e3;
  int pwm_periods_per_step_max = 16;
  double pwm_rate_rounding_max = 0.005;  // |timed / asked - 1| (TIM1's whole ARR)
  double current_per_count_min_A = 1e-3, current_per_count_max_A = 10.0;
  double voltage_per_count_min_V = 1e-4, voltage_per_count_max_V = 1.0;
  double offset_max_counts = 4095;
  double trip_min_A = 1.0, trip_max_A = 5000.0;
  int adc_full_scale_counts = 4095;  // 12 bits
  int set_point_channel_min = 2, set_point_channel_max = 15;
  double set_point_per_count_min = 1e-6, set_point_per_count_max = 1.0;
  double set_point_rate_min_Hz = 1.0, set_point_rate_max_Hz = 10e3;
  double set_point_time_constant_max_s = 10.0;
  double set_point_deadband_max = 1e3;
};
inline constexpr MachineRanges kMachineRanges{};

// Reads a gmaw-machine/1 document. Throws InputError with the file and
// JSON path of a missing, out-of-range or unknown key (with the nearest
// known one), and of facts that contradict each other (a PWM rate that is
// not a multiple of the control rate, a trip past the ADC's full scale).
MachineDescription ReadMachineDescription(const JsonNode& root);
MachineDescription ReadMachineDescription(const std::string& path);

// The machine the firmware template's board was written for (the paper's
// Intellimig 500, data/machine-paper.json), controlled and switched at
// `control_rate_Hz`: what gmaw-codegen builds for when neither the design
// nor the command line names a machine.
MachineDescription TemplateMachine(double control_rate_Hz = 100e3);

// What a spec asks of the machine that it cannot give, in words naming
// both files' keys; empty when it can. `spec_e_w_min_V` etc. are the
// spec's values (design/control_spec.h), passed as numbers so that the
// model part needs no design types.
std::string MachineContradiction(const MachineDescription& machine,
                                 double spec_control_rate_Hz, double spec_e_w_min_V,
                                 double spec_e_w_max_V);

// Whether `known` is the machine's source: L_H and RL_ohm equal to 1e-9
// relative (the same values, written in another number format).
bool IsMachineSource(const MachineDescription& machine, const SourceParameters& known);

// The document ReadMachineDescription reads back to `machine`, with
// `description` (omitted when empty) saying what the keys mean.
std::string MachineDescriptionJson(const MachineDescription& machine,
                                   const std::string& description = "");

// A machine.json to start from (--example-machine): the template's
// board, every key explained in its description.
std::string ExampleMachineJson();

}  // namespace gmaw
