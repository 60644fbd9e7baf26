#pragma once
// One phase's current loop judged against its specification: in continuous
// time (the paper's design model) and in discrete time as the firmware
// runs it.
//
//   continuous:  L(s) = C(s) P(s)
//   discrete:    L(z) = C(z) z^-d P(z)
//
// with P the plant of plant_transfer_function.h (sampled by the zero-order
// hold of the power stage at T = 1 / control_rate_Hz), C the PID of
// pid_transfer_function.h (in z: the controller core's own coefficients)
// and d the computation delay in samples: the E_W computed from the
// samples taken at t_k is applied from t_{k+d} on.
//
// Judged: the closed-loop poles and zeros and the settling time they
// imply (settling_region.h), the settling time of the simulated response
// (time_response.h: that of the step, equal to the time after which the
// ramp's current rises at alpha within the band), the settling after a
// phase change (below), the ramp tracking, the margins and Ms
// (stability_margins.h).
//
// Settling after a phase change: the reference ramp restarts at i_sw and
// the plant's input is off its equilibrium by d (phase_onset.h), so the
// current's slope leaves alpha by
//
//   (slope - alpha) / alpha  =  step response of  H = -S [ 1 - (d/alpha) D P ]
//
// with S = 1/(1 + L) and D the slope: s, or (z - 1)/T (the slope from one
// sample to the next). The settling time after the switch is the instant
// after which |slope - alpha| <= band |alpha|. With d = 0 it is the step
// response's; with d, the slow mode of a plant pole cancelled by the PID's
// zero (which the reference never excites) shows: the arc's pole at
// -(R_L + R_arc)/L = -578 rad/s, if cancelled, leaves a slope error that
// takes milliseconds to die out after each re-ignition.
//
// The dI/dt the weld would show: gmaw-metrics' least-squares slope of the
// current over the phase's ramp (INTERFACES.md), predicted from the same
// response: over the ramp's duration t_r (the short circuit's t_sc; the
// arc's ramp from i_sw down to the floor, (i_sw - I_floor)/|alpha|) the
// current is i_sw + alpha t + alpha int_0^t h, and
//
//   ramp rate error = (least-squares slope - alpha) / |alpha|,
//
// which a slow mode (an integrator too slow to finish within the phase)
// spoils even when the slope is inside the settling band.
//
// Ramp tracking: with the PID's integrator the loop is of type 1, so the
// ramp alpha t is tracked with the finite error
//
//   e_inf = alpha / Kv,    Kv = lim_{s->0} s L(s)  (= lim_{z->1} (z-1) L(z) / T)
//
// and the current's slope equals alpha: the paper's point.

#include <complex>
#include <vector>

#include "gmaw/design/control_spec.h"
#include "gmaw/design/phase_onset.h"
#include "gmaw/design/pid_gains.h"
#include "gmaw/design/settling_region.h"
#include "gmaw/design/stability_margins.h"
#include "gmaw/design/transfer_function.h"
#include "gmaw/model/circuit_model.h"

namespace gmaw {

struct LoopAnalysisOptions {
  // A closed-loop pole within this fraction of its own distance to the
  // origin from a zero counts as cancelled (settling_region.h).
  double cancellation_ratio = 0.1;
  // The response is followed sample by sample (in s: every t_s / 200)
  // over this many settling times, then with doubling strides.
  double settling_window = 4.0;
  // Frequency grid density for the margins and Ms.
  int points_per_decade = 200;
  // The short circuit before a re-ignition (phase_onset.h).
  double short_circuit_duration_s = 2.5e-3;
  // Discrete settling times interpolated between samples (for a search;
  // SettlingOptions::interpolate_discrete).
  bool interpolate_settling = false;
  // Only Ms of the margins, on the grid (for a search: the gain and phase
  // margins are then NaN).
  bool peak_sensitivity_only = false;

  // Throws std::invalid_argument unless ratio in [0, 1), window >= 1,
  // points >= 10, a duration > 0.
  void Validate() const;
};

// A phase's loop in two halves: the controller as the error sees it, with
// the computation delay in discrete time (C z^-d), and the plant.
struct PhaseLoop {
  TransferFunction controller;
  TransferFunction plant;
  TransferFunction OpenLoop() const { return Series(controller, plant); }
};

struct LoopAnalysis {
  double sample_time_s = 0;  // 0: continuous time
  int computation_delay_samples = 0;
  TransferFunction open_loop;
  std::vector<std::complex<double>> closed_loop_poles;
  std::vector<std::complex<double>> closed_loop_zeros;
  PoleSettling pole_settling;  // stable, dominant/cancelled, t_s from poles
  double settling_time_from_response_s = 0;  // +infinity: never settles
  PhaseOnset onset;
  double settling_time_after_switch_s = 0;   // +infinity: never settles
  double ramp_duration_s = 0;                // t_r
  double ramp_rate_error = 0;                // NaN when not stable
  double velocity_constant_per_s = 0;        // Kv
  double ramp_tracking_error_A = 0;          // alpha / Kv
  StabilityMargins margins;
  PhaseSpec spec;                            // what it was judged against
  bool stable = false;
  // stable, and both settling times within spec.settling_time_s.
  bool meets_settling = false;

  bool is_discrete() const { return sample_time_s > 0; }
};

PhaseLoop ContinuousPhaseLoop(const CircuitModel& model, Phase phase,
                              const PidGains& gains);
PhaseLoop DiscretePhaseLoop(const CircuitModel& model, Phase phase,
                            const PidGains& gains, double sample_time_s,
                            int computation_delay_samples);

// H above: its step response is (slope - alpha) / alpha after a phase
// change (the figures draw it).
TransferFunction SwitchResponse(const PhaseLoop& loop, const PhaseSpec& spec,
                                const PhaseOnset& onset);

// Judges any loop (s or z) against a phase's spec and onset.
LoopAnalysis AnalyseLoop(const PhaseLoop& loop, const PhaseSpec& spec,
                         const PhaseOnset& onset,
                         const LoopAnalysisOptions& options = {});

// The phase's loop in continuous time, and in discrete time at the spec's
// control rate with its computation delay; the onset from PhaseOnsetOf.
LoopAnalysis AnalyseContinuousLoop(const CircuitModel& model, Phase phase,
                                   const PidGains& gains,
                                   const ControlSpec& spec,
                                   const LoopAnalysisOptions& options = {});
LoopAnalysis AnalyseDiscreteLoop(const CircuitModel& model, Phase phase,
                                 const PidGains& gains, const ControlSpec& spec,
                                 const LoopAnalysisOptions& options = {});

}  // namespace gmaw
