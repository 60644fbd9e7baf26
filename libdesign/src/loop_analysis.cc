#include "gmaw/design/loop_analysis.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "gmaw/design/pid_transfer_function.h"
#include "gmaw/design/plant_transfer_function.h"
#include "gmaw/design/time_response.h"

namespace gmaw {
namespace {

// Kv from L = N / D with D's root at the origin (at z = 1): D = x D_1, so
// lim x N / D = N(0) / D'(0); in z, lim (z-1) N / (T D) = N(1) / (T D'(1)).
double VelocityConstant(const TransferFunction& L) {
  const double point = L.is_discrete() ? 1.0 : 0.0;
  // In z the coefficients of (z - 1)(...) sum to zero only up to rounding.
  double size = 0;
  for (double c : L.denominator.coefficients()) size += std::abs(c);
  if (std::abs(L.denominator(point)) > 1e-12 * size) return 0.0;  // type 0
  const double scale = L.is_discrete() ? L.sample_time_s : 1.0;
  return L.numerator(point) / (scale * L.denominator.Derivative()(point));
}

// t_r: the short circuit's duration, or the arc's ramp down to its floor.
// The longest arc ramp judged: an arc lasts some ten milliseconds (the
// paper's 12.6 ms; the spec's longest arc settling time), so a ramp that
// would take longer to reach its floor (a slow ramp from a high current) is
// judged over this much of it, and the step response's cost stays bounded.
constexpr double kMaxArcRampDuration_s = 50e-3;

double RampDuration(const PhaseSpec& spec, const PhaseOnset& onset,
                    const LoopAnalysisOptions& options) {
  if (spec.ramp_A_per_s < 0 && onset.floor_current_A < onset.current_A) {
    return std::min(kMaxArcRampDuration_s,
                    (onset.current_A - onset.floor_current_A) / -spec.ramp_A_per_s);
  }
  return options.short_circuit_duration_s;
}

// The least-squares slope of the current i_sw + alpha t + alpha int h over
// [0, t_r], less alpha, over |alpha|, from the switch response H.
double RampRateError(const TransferFunction& switch_response, double ramp_duration_s,
                     double alpha) {
  const TimeResponse h = StepResponse(switch_response, ramp_duration_s, 500);
  const std::size_t n = h.time_s.size();
  // dev_k = int_0^{t_k} h (the slope error per unit alpha): a sum over
  // samples in z (slope_k = (i_{k+1} - i_k)/T), the trapezoid rule in s.
  std::vector<double> dev(n, 0.0);
  for (std::size_t k = 1; k < n; ++k) {
    const double dt = h.time_s[k] - h.time_s[k - 1];
    dev[k] = dev[k - 1] + (switch_response.is_discrete()
                               ? h.output[k - 1] * dt
                               : 0.5 * (h.output[k - 1] + h.output[k]) * dt);
  }
  double t_mean = 0, dev_mean = 0;
  for (std::size_t k = 0; k < n; ++k) {
    t_mean += h.time_s[k];
    dev_mean += dev[k];
  }
  t_mean /= static_cast<double>(n);
  dev_mean /= static_cast<double>(n);
  double covariance = 0, variance = 0;
  for (std::size_t k = 0; k < n; ++k) {
    covariance += (h.time_s[k] - t_mean) * (dev[k] - dev_mean);
    variance += (h.time_s[k] - t_mean) * (h.time_s[k] - t_mean);
  }
  return (alpha >= 0 ? 1.0 : -1.0) * covariance / variance;
}

}  // namespace

void LoopAnalysisOptions::Validate() const {
  if (!(cancellation_ratio >= 0 && cancellation_ratio < 1) ||
      !(settling_window >= 1) || points_per_decade < 10 ||
      !(short_circuit_duration_s > 0) || !std::isfinite(short_circuit_duration_s)) {
    std::ostringstream message;
    message << "LoopAnalysisOptions: cancellation_ratio = " << cancellation_ratio
            << ", settling_window = " << settling_window
            << ", points_per_decade = " << points_per_decade
            << ", short_circuit_duration_s = " << short_circuit_duration_s
            << " (need a ratio in [0, 1), a window >= 1, >= 10 points, a "
               "duration > 0)";
    throw std::invalid_argument(message.str());
  }
}

PhaseLoop ContinuousPhaseLoop(const CircuitModel& model, Phase phase,
                              const PidGains& gains) {
  return {PidTransferFunction(gains), PlantTransferFunction(model, phase)};
}

PhaseLoop DiscretePhaseLoop(const CircuitModel& model, Phase phase,
                            const PidGains& gains, double sample_time_s,
                            int computation_delay_samples) {
  return {Series(DiscretePidTransferFunction(gains, sample_time_s),
                 SampleDelay(computation_delay_samples, sample_time_s)),
          SampledPlantTransferFunction(model, phase, sample_time_s)};
}

TransferFunction SwitchResponse(const PhaseLoop& loop, const PhaseSpec& spec,
                                const PhaseOnset& onset) {
  // H = -S [1 - (d / alpha) D P], S = D_C D_P / (D_C D_P + N_C N_P):
  // H = D_C [(d / alpha) D N_P - D_P] / (D_C D_P + N_C N_P).
  const double T = loop.controller.sample_time_s;
  const Polynomial slope = T > 0 ? Polynomial({1.0 / T, -1.0 / T}) : Polynomial({1.0, 0.0});
  const double ratio = spec.ramp_A_per_s != 0 ? onset.e_w_offset_V / spec.ramp_A_per_s : 0.0;
  const TransferFunction open_loop = loop.OpenLoop();
  return {loop.controller.denominator *
              (slope * loop.plant.numerator * ratio - loop.plant.denominator),
          open_loop.denominator + open_loop.numerator, T};
}

LoopAnalysis AnalyseLoop(const PhaseLoop& loop, const PhaseSpec& spec,
                         const PhaseOnset& onset,
                         const LoopAnalysisOptions& options) {
  options.Validate();
  const SettlingRegion region{spec.settling_time_s, spec.settling_band};
  region.Validate();
  const TransferFunction open_loop = loop.OpenLoop();
  const double T = open_loop.sample_time_s;
  LoopAnalysis a;
  a.sample_time_s = T;
  a.open_loop = open_loop;
  a.spec = spec;
  a.onset = onset;
  const TransferFunction closed_loop = ClosedLoop(open_loop);
  a.closed_loop_poles = closed_loop.Poles();
  a.closed_loop_zeros = closed_loop.Zeros();
  a.pole_settling = SettlingFromPoles(a.closed_loop_poles, a.closed_loop_zeros,
                                      spec.settling_band, T,
                                      options.cancellation_ratio);
  a.stable = a.pole_settling.stable;
  const double infinity = std::numeric_limits<double>::infinity();
  a.settling_time_from_response_s = infinity;
  a.settling_time_after_switch_s = infinity;
  a.ramp_rate_error = std::numeric_limits<double>::quiet_NaN();
  a.ramp_duration_s = RampDuration(spec, onset, options);
  if (a.stable) {
    // Followed long enough for the slowest mode, cancelled or not, to
    // have decayed tenfold in e-folds (but no longer than a second).
    double slowest = infinity;
    for (const auto& p : a.closed_loop_poles) {
      const double decay = -ToSPlane(p, T).real();
      if (std::isfinite(decay)) slowest = std::min(slowest, decay);
    }
    SettlingOptions settling;
    settling.band = spec.settling_band;
    settling.interpolate_discrete = options.interpolate_settling;
    settling.window_s = options.settling_window * spec.settling_time_s;
    settling.resolution_s = T > 0 ? T : spec.settling_time_s / 200;
    settling.window_s = std::max(settling.window_s, settling.resolution_s);
    settling.horizon_s =
        std::clamp(10.0 / slowest, settling.window_s, std::max(1.0, settling.window_s));
    a.settling_time_from_response_s = SettlingTime_s(closed_loop, settling);
    const TransferFunction switch_response = SwitchResponse(loop, spec, onset);
    settling.scale = 1.0;
    a.settling_time_after_switch_s = SettlingTime_s(switch_response, settling);
    a.ramp_rate_error = RampRateError(switch_response, a.ramp_duration_s, spec.ramp_A_per_s);
  }
  a.velocity_constant_per_s = VelocityConstant(open_loop);
  a.ramp_tracking_error_A = a.velocity_constant_per_s > 0
                                ? spec.ramp_A_per_s / a.velocity_constant_per_s
                                : infinity;
  FrequencyGrid grid = DefaultFrequencyGrid(open_loop);
  grid.points_per_decade = options.points_per_decade;
  if (options.peak_sensitivity_only) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    a.margins = {nan, nan, nan, nan, nan, PeakSensitivityOnGrid(open_loop, grid), nan};
  } else {
    a.margins = ComputeStabilityMargins(open_loop, grid);
  }
  // A discrete settling time is a whole number of samples, summed in
  // binary: 50 x 1e-5 s may exceed 500e-6 s by a rounding.
  constexpr double kRounding = 1e-9;
  const double limit = spec.settling_time_s * (1 + kRounding);
  a.meets_settling = a.stable && a.settling_time_from_response_s <= limit &&
                     a.settling_time_after_switch_s <= limit;
  return a;
}

LoopAnalysis AnalyseContinuousLoop(const CircuitModel& model, Phase phase,
                                   const PidGains& gains,
                                   const ControlSpec& spec,
                                   const LoopAnalysisOptions& options) {
  return AnalyseLoop(ContinuousPhaseLoop(model, phase, gains), spec.phase(phase),
                     PhaseOnsetOf(model, spec, phase, options.short_circuit_duration_s),
                     options);
}

LoopAnalysis AnalyseDiscreteLoop(const CircuitModel& model, Phase phase,
                                 const PidGains& gains, const ControlSpec& spec,
                                 const LoopAnalysisOptions& options) {
  spec.Validate();
  LoopAnalysis a = AnalyseLoop(
      DiscretePhaseLoop(model, phase, gains, spec.sample_time_s(),
                        spec.computation_delay_samples),
      spec.phase(phase),
      PhaseOnsetOf(model, spec, phase, options.short_circuit_duration_s), options);
  a.computation_delay_samples = spec.computation_delay_samples;
  return a;
}

}  // namespace gmaw
