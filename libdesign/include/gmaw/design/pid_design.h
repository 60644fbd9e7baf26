#pragma once
// The design of one phase's PID by root locus and a derivative-free
// search (NLopt's Sbplx) over the PID's two zeros, N and Kp.
//
// The PID in zero form: with Tf = Td/N,
//
//   C(s) = Kp [ Ti (Td + Tf) s^2 + (Ti + Tf) s + 1 ] / [ Ti s (1 + Tf s) ]
//        = Kp (1 + s/w_a)(1 + s/w_b) / [ Ti s (1 + Tf s) ]
//
// so the zeros -w_a, -w_b fix a_2 = Ti (Td + Tf) = 1/(w_a w_b) and
// a_1 = Ti + Tf = 1/w_a + 1/w_b. For a given N these give Td as a root of
//
//   Td^2 - a_1 N Td + a_2 N^2 / (1 + N) = 0
//
// (real for real zeros); the smaller root is taken, which puts the
// derivative filter's pole -N/Td beyond the zeros, and Ti = a_1 - Td/N.
//
// Search variables: ln w_a, ln w_b, ln N, ln Kp within their bounds.
// Objective: the controller's high-frequency gain Kp (1 + N), which
// multiplies the measurement noise of the current (the paper's warning),
// subject to, with t_d = (1 - settling_margin) t_s and the band narrowed
// to b_d = settling_band_fraction b:
//   - the dominant closed-loop poles in the region for t_d: Re s <
//     -ln(1/b_d)/t_d, or |z| < exp(-ln(1/b_d) T/t_d) (settling_region.h;
//     poles nearly cancelled by a zero set apart),
//   - the simulated response settled by t_d (which is what lets a
//     cancelled slow pole through only if it really is harmless), and the
//     current's slope settled by t_d after a phase change
//     (loop_analysis.h: the E_W offset of phase_onset.h, which does excite
//     a cancelled plant pole),
//   - the predicted dI/dt over the phase's ramp within
//     max_ramp_rate_error of alpha (loop_analysis.h),
//   - the steady ramp lag |alpha| / Kv at most the ramp's rise over
//     max_ramp_lag_settling_times settling times (Kv >= 1/t_s by default):
//     the integrator the paper asks for must act within the transient,
//     not be a slow zero that leaves the error "finite" at a kiloampere,
//   - Ms <= max_peak_sensitivity,
// each violation added to the objective with a heavy weight.
//
// Starts: for a few zero pairs spread around the region's decay rate
// sigma_s, the root locus over Kp gives the least gain whose dominant
// poles lie in the region (or, if none does, the gain with the fastest
// dominant poles); the best starts are refined by the search.
//
// The same search runs in either domain: continuous (the paper's design
// model, L = C P) or discrete, the loop the firmware runs (L = C z^-d P at
// the control rate): the re-tune in the z-plane when sampling and delay
// break a continuous design.

#include <string>

#include "gmaw/design/control_spec.h"
#include "gmaw/design/loop_analysis.h"
#include "gmaw/design/pid_gains.h"
#include "gmaw/model/circuit_model.h"

namespace gmaw {

enum class DesignDomain { kContinuous, kDiscrete };
// "continuous" / "discrete".
const char* DesignDomainName(DesignDomain domain);

struct PidDesignOptions {
  // Design for settling within (1 - settling_margin) t_s, into
  // settling_band_fraction of the spec's band: a margin in amplitude as in
  // time, so that a slow tail just inside the band (a nearly cancelled
  // pole, which the model's errors uncover) is not taken for settled.
  double settling_margin = 0.2;
  double settling_band_fraction = 0.5;
  // Ms = 2 keeps a gain margin of at least 6 dB and a phase margin of at
  // least 29 deg.
  double max_peak_sensitivity = 2.0;
  // Half the 2 % the switched closed loop is held to: the rest is for
  // the noise, the detector's delay and the E_W limits.
  double max_ramp_rate_error = 0.01;
  double max_ramp_lag_settling_times = 1.0;
  double N_min = 1.0;
  double N_max = 20.0;
  double zero_min_rad_per_s = 1.0;
  double zero_max_rad_per_s = 1e7;
  double Kp_min_V_per_A = 1e-3;
  double Kp_max_V_per_A = 1e3;
  // Root-locus starts refined by the search, and its budget per start.
  int refined_starts = 4;
  int max_evaluations_per_start = 600;
  // The analysis inside the search: a coarser frequency grid than the
  // final verification's and Ms alone (to within about 1 %), and discrete
  // settling times interpolated between samples so that the search sees a
  // slope rather than steps of a sample.
  LoopAnalysisOptions analysis{
      .points_per_decade = 50, .interpolate_settling = true, .peak_sensitivity_only = true};

  // Throws std::invalid_argument naming the values unless 0 <= margin <
  // 1, 0 < band fraction <= 1, Ms_max > 1, 0 < ramp rate error < 1, a
  // ramp lag > 0, 0 < N_min <= N_max, 0 < zero_min < zero_max, 0 <
  // Kp_min < Kp_max, starts >= 1, evaluations >= 10, all finite.
  void Validate() const;
};

// The standard-form gains of a PID with zeros -w_a, -w_b (rad/s, > 0), N
// and Kp (see above). Throws std::invalid_argument on values that are not
// finite and positive.
PidGains GainsFromZeros(double w_a_rad_per_s, double w_b_rad_per_s, double N,
                        double Kp);
// The (real parts of the) PID's zeros' magnitudes back, w_a <= w_b; for
// complex zeros both are their modulus.
void ZerosOfGains(const PidGains& gains, double* w_a_rad_per_s,
                  double* w_b_rad_per_s);

struct PidDesignResult {
  DesignDomain domain = DesignDomain::kContinuous;
  PidGains gains;
  LoopAnalysis analysis;  // in `domain`, with the search's options
  double high_frequency_gain_V_per_A = 0;  // Kp (1 + N)
  // Every constraint above met (with the settling margin).
  bool feasible = false;
  int evaluations = 0;
  std::string message;
};

// The least-noise PID of `phase` that meets the constraints in `domain`.
// `start`, if given, is tried as one more start (the continuous design,
// when re-tuning in z). Never throws for a spec that cannot be met: the
// result then has feasible = false and the best compromise found.
PidDesignResult DesignPhasePid(const CircuitModel& model, Phase phase,
                               const ControlSpec& spec, DesignDomain domain,
                               const PidDesignOptions& options = {},
                               const PidGains* start = nullptr);

// The PID whose simulated response settles fastest in `domain` with Ms
// within the bound: what a control rate allows at best.
PidDesignResult FastestPhasePid(const CircuitModel& model, Phase phase,
                                const ControlSpec& spec, DesignDomain domain,
                                const PidDesignOptions& options = {},
                                const PidGains* start = nullptr);

}  // namespace gmaw
