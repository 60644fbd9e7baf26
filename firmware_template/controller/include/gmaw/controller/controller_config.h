#pragma once
// Everything the firmware's current controller needs at run time, in one
// plain struct: the firmware holds it as a constexpr table
// (generated/gain_table.hpp, written by gmaw-codegen from design.json's
// $.controller), the host builds it with gmaw::MakeControllerConfig
// (gmaw/design/controller_config.h). SI units; per-sample quantities say so.
//
// Discretisation: backward difference s = (1 - z^-1) / T at the sample time
// T = sample_time_s, for the PID (discrete_pid.h) and for the detector's
// gradient filter (phase_detector.h).

#include <cstdint>

#include "gmaw/controller/discrete_pid.h"
#include "gmaw/controller/phase_detector.h"

namespace gmaw::controller {

// The name of the discretisation the coefficients belong to, as written
// into design.json and the generated header.
inline constexpr char kDiscretisation[] = "backward difference";

struct PhaseControllerConfig {
  PidCoefficients pid;            // the phase's PID (discrete_pid.h)
  float ramp_A_per_sample = 0.0f; // alpha T: the reference's rise per sample
};

struct ControllerConfig {
  // The control rate: one step per period of the firmware's PWM timer.
  std::uint32_t control_rate_Hz = 100000;
  // T = 1 / control_rate_Hz rounded to float, for the record: the
  // coefficients below were computed from the exact T in double.
  float sample_time_s = 1e-5f;
  // Samples between the ADC conversion a step reads and the PWM period
  // whose duty its E_W sets: fixed by the firmware's timing, carried so
  // that the host simulates the same loop. The step itself does not use it.
  std::uint32_t computation_delay_samples = 1;
  float e_w_min_V = 0.0f;    // E_W limits: 200 V x duty, duty in [0, 50 %]
  float e_w_max_V = 100.0f;
  PhaseControllerConfig short_circuit;
  PhaseControllerConfig arc;
  float arc_floor_current_A = 0.0f;  // the arc reference is held here
  PhaseDetectorConfig detector;
};

// A table the controller can run with: a positive control rate, a finite
// positive sample time within 1e-6 of 1 / control_rate_Hz,
// e_w_min_V < e_w_max_V, valid PID coefficients, a rising short-circuit
// ramp and a non-rising arc ramp, a finite floor, a positive threshold,
// 0 <= a_g < 1, b_g > 0, G_sc > 0 >= G_arc, a finite
// I_trip >= 0. constexpr, so the firmware can
// static_assert it on its generated table.
constexpr bool ControllerConfigIsValid(const ControllerConfig& c) {
  const PhaseDetectorConfig& d = c.detector;
  const double rate_times_T =
      static_cast<double>(c.control_rate_Hz) * static_cast<double>(c.sample_time_s);
  return c.control_rate_Hz > 0 && IsFinite(c.sample_time_s) &&
         c.sample_time_s > 0.0f && rate_times_T > 1.0 - 1e-6 &&
         rate_times_T < 1.0 + 1e-6 &&
         IsFinite(c.e_w_min_V) && IsFinite(c.e_w_max_V) &&
         c.e_w_min_V < c.e_w_max_V &&
         PidCoefficientsAreValid(c.short_circuit.pid) &&
         PidCoefficientsAreValid(c.arc.pid) &&
         IsFinite(c.short_circuit.ramp_A_per_sample) &&
         c.short_circuit.ramp_A_per_sample > 0.0f &&
         IsFinite(c.arc.ramp_A_per_sample) &&
         c.arc.ramp_A_per_sample <= 0.0f && IsFinite(c.arc_floor_current_A) &&
         IsFinite(d.u_arc_threshold_V) && d.u_arc_threshold_V > 0.0f &&
         IsFinite(d.gradient_a) && d.gradient_a >= 0.0f &&
         d.gradient_a < 1.0f && IsFinite(d.gradient_b_per_s) &&
         d.gradient_b_per_s > 0.0f &&
         IsFinite(d.short_circuit_gradient_A_per_s) &&
         d.short_circuit_gradient_A_per_s > 0.0f &&
         IsFinite(d.arc_gradient_A_per_s) && d.arc_gradient_A_per_s <= 0.0f &&
         IsFinite(d.trip_current_A) && d.trip_current_A >= 0.0f;
}

}  // namespace gmaw::controller
