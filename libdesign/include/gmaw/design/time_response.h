#pragma once
// Step and ramp responses of a closed loop and the settling time read from
// them, simulated exactly: the transfer function is realised in state
// space and advanced by its exact discretisation (a step or a ramp input
// is reproduced exactly by a zero-order hold of the step, for the ramp
// through an added integrator), so the samples carry no integration
// error; a discrete-time loop is advanced sample by sample.
//
// Settling time: the instant after which the output stays within
// band |y_inf| of its final value y_inf = G(0) (G(1) in z), or within
// band x scale when a scale is given. The ramp
// response y_r of r(t) = alpha t is alpha times the integral of the step
// response y_s, so its slope dy_r/dt = alpha y_s: the current rises at
// alpha, within the band, from exactly the step response's settling time
// on. That one number is therefore the settling time of the response the
// paper asks for (the transient at the start of each phase's ramp) and of
// the classic step response.
//
// Slow modes nearly cancelled by a zero decay long after the transient; to
// see whether they ever leave the band, the response is followed on a
// fine grid over `window_s` (but no more than 2^12 steps of it), then with
// strides that double every 32 steps up to `horizon_s`: the work is bounded
// whatever the settling time asked for.

#include <vector>

#include "gmaw/design/transfer_function.h"

namespace gmaw {

struct TimeResponse {
  std::vector<double> time_s;
  std::vector<double> reference;
  std::vector<double> output;
};

// The unit step response on [0, duration_s]: `points` + 1 equally spaced
// samples in continuous time, every sample in discrete time.
TimeResponse StepResponse(const TransferFunction& closed_loop,
                          double duration_s, int points = 400);
// The response to r(t) = slope t, on the same grid.
TimeResponse RampResponse(const TransferFunction& closed_loop, double slope,
                          double duration_s, int points = 400);

// The step response's characteristics, from the unit step response of a
// closed loop:
//   rise time     from 10 % to 90 % of the final value
//   overshoot     (max y - y_final) / y_final, 0 when y never passes it
//   settling      the last instant |y - y_final| > band y_final (0 if never)
// y_final is the loop's static gain (1 with integral action).
struct StepCharacteristics {
  double rise_time_s = 0;      // +infinity: never reaches 90 %
  double overshoot = 0;        // fraction
  double settling_time_s = 0;  // within the band; +infinity: not within the response
};
StepCharacteristics CharacteristicsOf(const TimeResponse& step, double band);

struct SettlingOptions {
  double band = 0.05;
  // The band is band x scale around the final value; 0 takes the final
  // value's magnitude |G(0)| (a step response). A response that returns
  // to zero (the slope error after a phase change) needs its own scale.
  double scale = 0;
  double window_s = 0;    // followed on the fine grid up to here
  double resolution_s = 0;  // the fine grid's step (continuous time only)
  double horizon_s = 0;   // given up (+infinity) if still outside by then
  // In discrete time, interpolate the band crossing between the last
  // sample outside and the first inside, as in continuous time, instead
  // of the first inside sample: a settling time that varies continuously
  // with the gains, for a search (not the instant a sample settles).
  bool interpolate_discrete = false;
};

// The step response's settling time (see above): +infinity for an
// unstable loop or one still outside the band at the horizon. In
// continuous time the instant is interpolated between grid points; in
// discrete time it is the first sample from which the output stays inside
// (unless interpolate_discrete).
// Throws std::invalid_argument on options that do not make sense
// (0 < band < 1, scale >= 0, 0 < resolution <= window <= horizon).
double SettlingTime_s(const TransferFunction& closed_loop,
                      const SettlingOptions& options);

}  // namespace gmaw
