// Steps 1 to 4 of controller_design.h: one phase's design and its
// verification in discrete time.

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "gmaw/design/controller_design.h"
#include "gmaw/core/number_text.h"

namespace gmaw {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Rates are searched to within this fraction.
constexpr double kRateResolution = 0.02;
// A discrete settling time is a sum of sample times: rounding.
constexpr double kRounding = 1e-9;

// The step response followed over this many settling times asked, for its
// overshoot and rise (as the report draws it).
constexpr double kStepWindow = 4.0;

// A bound not asked (NaN) is met; an overshoot that cannot be measured
// (NaN: no positive final value) meets none asked.
bool MeetsOvershoot(const StepCharacteristics& step, const PhaseSpec& spec) {
  return !std::isfinite(spec.overshoot_max) || step.overshoot <= spec.overshoot_max + kRounding;
}
bool MeetsRise(const StepCharacteristics& step, const PhaseSpec& spec) {
  return !std::isfinite(spec.rise_time_max_s) ||
         step.rise_time_s <= spec.rise_time_max_s + kRounding;
}

void Judge(PhaseDesign* d) {
  const PhaseSpec& spec = d->discrete_loop.spec;
  d->step = d->discrete_loop.stable
                ? CharacteristicsOf(StepResponse(ClosedLoop(d->discrete_loop.open_loop),
                                                 kStepWindow * spec.settling_time_s),
                                    spec.settling_band)
                : StepCharacteristics{std::numeric_limits<double>::infinity(), kNaN,
                                      std::numeric_limits<double>::infinity()};
  d->meets_step = MeetsOvershoot(d->step, spec) && MeetsRise(d->step, spec);
  d->meets_spec = d->discrete_loop.meets_settling && d->meets_step;
  d->settling_margin_s =
      spec.settling_time_s - std::max(d->discrete_loop.settling_time_from_response_s,
                                      d->discrete_loop.settling_time_after_switch_s);
}

// The scenarios of design_scenarios.h, their verdict in meets_spec.
void JudgeScenarios(PhaseDesign* d, const CircuitModel& model, const ControlSpec& spec,
                    const ControllerDesignOptions& options) {
  if (!options.assess_scenarios) return;
  d->scenarios = AssessScenarios(model, d->phase, d->gains, spec, options.uncertainty,
                                 options.robustness.analysis);
  d->meets_spec = d->meets_spec && d->scenarios.passes;
}

std::string Summary(const PhaseDesign& d) {
  const LoopAnalysis& z = d.discrete_loop;
  std::ostringstream out;
  out.precision(4);
  out << PhaseName(d.phase) << " (" << d.method << "): ";
  if (!z.stable) {
    out << "the discrete loop is unstable (gain margin " << z.margins.gain_margin_dB
        << " dB)";
  } else if (!std::isfinite(z.settling_time_from_response_s) ||
             !std::isfinite(z.settling_time_after_switch_s)) {
    out << "the discrete loop is stable but its response does not settle into the "
        << z.spec.settling_band * 100 << " % band (asked within "
        << FormatMicroseconds(z.spec.settling_time_s) << ")";
  } else {
    out << "the discrete loop settles in " << FormatMicroseconds(z.settling_time_from_response_s)
        << " (after a phase change: " << FormatMicroseconds(z.settling_time_after_switch_s)
        << ") against " << FormatMicroseconds(z.spec.settling_time_s) << " ("
        << (z.meets_settling ? "meets the spec with " : "misses the spec by ")
        << FormatMicroseconds(std::abs(d.settling_margin_s))
        << (z.meets_settling ? " to spare" : "") << "), Ms "
        << z.margins.peak_sensitivity << ", gain margin " << z.margins.gain_margin_dB
        << " dB, phase margin " << z.margins.phase_margin_deg << " deg";
  }
  if (std::isfinite(z.spec.overshoot_max)) {
    out << "; step overshoot " << 100 * d.step.overshoot << " % against at most "
        << 100 * z.spec.overshoot_max << " %"
        << (MeetsOvershoot(d.step, z.spec) ? "" : " (misses: a slower "
            "settling time asked, or a larger settling band, leaves the search room for "
            "less overshoot)");
  }
  if (std::isfinite(z.spec.rise_time_max_s)) {
    out << "; step rise (10-90 %) " << FormatMicroseconds(d.step.rise_time_s)
        << " against at most " << FormatMicroseconds(z.spec.rise_time_max_s)
        << (MeetsRise(d.step, z.spec) ? "" : " (misses: a "
            "shorter settling time asked makes the search choose a faster loop)");
  }
  if (!d.scenarios.results.empty()) {
    const ScenarioResult& worst = d.scenarios.results[d.scenarios.worst];
    out << "; scenarios: " << d.scenarios.results.size() - d.scenarios.failing << " of "
        << d.scenarios.results.size() << " pass, the worst " << DescribeScenario(worst);
    if (!d.scenarios.passes) {
      out << " (a scenario fails when its loop is unstable, Ms > "
          << d.scenarios.spec.peak_sensitivity_max << ", it settles later than "
          << d.scenarios.spec.settling_time_factor_max
          << " times the spec's time or its ramp error exceeds "
          << 100 * d.scenarios.spec.ramp_rate_error_max
          << " %; gmaw-design --robust chooses the gains by their worst case over the "
             "scenarios, a longer settling time asked leaves them room, or the spec's "
             "scenarios can be narrowed to what the machine has)";
    }
  }
  if (!d.meets_spec && std::isfinite(d.fastest_settling_time_s)) {
    out << "; the fastest settling at " << std::llround(1 / z.sample_time_s)
        << " Hz is " << FormatMicroseconds(d.fastest_settling_time_s);
    if (std::isfinite(d.control_rate_that_meets_Hz)) {
      out << ", a control rate of " << std::llround(d.control_rate_that_meets_Hz)
          << " Hz would meet the spec";
    } else {
      out << ", and no rate up to the search's limit meets the spec";
    }
  }
  return out.str();
}

// The later of the two simulated settling times, as the verification
// reads them.
double VerifiedSettling_s(const CircuitModel& model, Phase phase, const PidGains& gains,
                          const ControlSpec& spec, const ControllerDesignOptions& options) {
  const LoopAnalysis a = AnalyseDiscreteLoop(model, phase, gains, spec, options.verification);
  return std::max(a.settling_time_from_response_s, a.settling_time_after_switch_s);
}

// The fastest PID at `rate_Hz` and its verified settling time.
double FastestAt(const CircuitModel& model, Phase phase, ControlSpec spec,
                 double rate_Hz, const ControllerDesignOptions& options,
                 const PidGains& start, PidGains* fastest = nullptr) {
  spec.control_rate_Hz = std::round(rate_Hz);
  const PidGains gains =
      FastestPhasePid(model, phase, spec, DesignDomain::kDiscrete, options.pid, &start).gains;
  if (fastest != nullptr) *fastest = gains;
  return VerifiedSettling_s(model, phase, gains, spec, options);
}

// The lowest whole-hertz rate at which the fastest PID settles within the
// spec: doubling up to the limit, then bisection.
double RateThatMeets(const CircuitModel& model, Phase phase,
                     const ControlSpec& spec,
                     const ControllerDesignOptions& options, const PidGains& start) {
  const double t_s = spec.phase(phase).settling_time_s * (1 + kRounding);
  double low = spec.control_rate_Hz;
  double high = low;
  const double limit = spec.control_rate_Hz * options.max_rate_factor;
  while (true) {
    high = std::min(2 * high, limit);
    if (FastestAt(model, phase, spec, high, options, start) <= t_s) break;
    if (high >= limit) return kNaN;
    low = high;
  }
  while (high - low > kRateResolution * low) {
    const double middle = std::sqrt(low * high);
    if (FastestAt(model, phase, spec, middle, options, start) <= t_s) {
      high = middle;
    } else {
      low = middle;
    }
  }
  return std::ceil(high);
}

}  // namespace

namespace {

// Steps 1 to 4 and the scenarios, at options.pid's Ms bound; without
// `explain_miss`, a design that misses its settling time is returned as it
// is (a candidate at a lower Ms bound: the fastest PID and the rate that
// would meet are the first design's to say).
PhaseDesign DesignPhaseOnce(const CircuitModel& model, Phase phase, const ControlSpec& spec,
                            const ControllerDesignOptions& options, bool explain_miss = true) {
  PhaseDesign d;
  d.phase = phase;
  d.continuous_design =
      DesignPhasePid(model, phase, spec, DesignDomain::kContinuous, options.pid);
  d.gains = d.continuous_design->gains;
  d.method = "root locus (continuous)";
  d.discrete_loop = AnalyseDiscreteLoop(model, phase, d.gains, spec, options.verification);
  const bool sampled_ok =
      d.discrete_loop.meets_settling &&
      d.discrete_loop.margins.peak_sensitivity <= options.pid.max_peak_sensitivity;
  // The same search on the loop the firmware runs, from the continuous
  // design: a re-tune if sampling broke that design, and otherwise taken
  // only if it meets its constraints with less noise gain (the delay and
  // the hold can leave room the continuous model does not see).
  d.z_plane_design = DesignPhasePid(model, phase, spec, DesignDomain::kDiscrete,
                                    options.pid, &d.gains);
  const bool quieter = d.z_plane_design->feasible &&
                       d.z_plane_design->high_frequency_gain_V_per_A <
                           d.continuous_design->high_frequency_gain_V_per_A;
  if (!sampled_ok || quieter) {
    d.gains = d.z_plane_design->gains;
    d.method = sampled_ok ? "z-plane refinement (less noise gain)" : "z-plane re-tune";
    d.retuned_in_z_plane = true;
    d.discrete_loop =
        AnalyseDiscreteLoop(model, phase, d.gains, spec, options.verification);
  }
  d.continuous_loop =
      AnalyseContinuousLoop(model, phase, d.gains, spec, options.verification);
  Judge(&d);
  if (!d.discrete_loop.meets_settling && !explain_miss) {
    d.message = Summary(d);
    return d;
  }
  if (!d.discrete_loop.meets_settling) {
    // The least-noise search found nothing within its margins: the
    // fastest PID at this rate, if it settles sooner, is the closer miss
    // (or meets the spec without the margins).
    PidGains fastest;
    d.fastest_settling_time_s =
        FastestAt(model, phase, spec, spec.control_rate_Hz, options, d.gains, &fastest);
    if (d.fastest_settling_time_s < VerifiedSettling_s(model, phase, d.gains, spec, options)) {
      d.gains = fastest;
      d.method = "fastest at this rate";
      d.discrete_loop = AnalyseDiscreteLoop(model, phase, d.gains, spec, options.verification);
      d.continuous_loop =
          AnalyseContinuousLoop(model, phase, d.gains, spec, options.verification);
      Judge(&d);
    }
    if (!d.discrete_loop.meets_settling) {
      d.fastest_settling_time_s = VerifiedSettling_s(model, phase, d.gains, spec, options);
      d.control_rate_that_meets_Hz = RateThatMeets(model, phase, spec, options, d.gains);
    } else {
      d.fastest_settling_time_s = std::numeric_limits<double>::quiet_NaN();
    }
  }
  JudgeScenarios(&d, model, spec, options);
  d.message = Summary(d);
  return d;
}

}  // namespace

PhaseDesign DesignPhase(const CircuitModel& model, Phase phase,
                        const ControlSpec& spec,
                        const ControllerDesignOptions& options) {
  options.Validate();
  PhaseDesign d = DesignPhaseOnce(model, phase, spec, options);
  if (d.scenarios.passes || !d.discrete_loop.meets_settling) return d;
  // Gains that meet the nominal spec but fail a scenario: less Ms, more
  // margin for the dynamics the model leaves out.
  for (double ms : options.scenario_peak_sensitivities) {
    if (!(ms < options.pid.max_peak_sensitivity)) continue;
    ControllerDesignOptions lower = options;
    lower.pid.max_peak_sensitivity = ms;
    PhaseDesign candidate = DesignPhaseOnce(model, phase, spec, lower, false);
    if (candidate.meets_spec) {
      candidate.method += ", Ms <= " + FormatDouble("%g", ms) + " for the scenarios";
      candidate.message = Summary(candidate);
      return candidate;
    }
  }
  return d;
}

PhaseDesign DesignPhaseForSettling(const CircuitModel& model, Phase phase,
                                   const ControlSpec& spec, double target_settling_time_s,
                                   const ControllerDesignOptions& options) {
  ControlSpec target = spec;
  (phase == Phase::kShortCircuit ? target.short_circuit : target.arc).settling_time_s =
      target_settling_time_s;
  const PhaseDesign searched = DesignPhase(model, phase, target, options);
  PhaseDesign d = EvaluatePhase(model, phase, spec, searched.gains, options);
  d.method = searched.method + ", for " + FormatMicroseconds(target_settling_time_s) +
             " (the switched loop's detection latency)";
  d.continuous_design = searched.continuous_design;
  d.z_plane_design = searched.z_plane_design;
  d.retuned_in_z_plane = searched.retuned_in_z_plane;
  d.message = Summary(d);
  return d;
}

PhaseDesign EvaluatePhase(const CircuitModel& model, Phase phase,
                          const ControlSpec& spec, const PidGains& gains,
                          const ControllerDesignOptions& options, const std::string& method) {
  options.Validate();
  PhaseDesign d;
  d.phase = phase;
  d.gains = gains;
  d.method = method;
  d.discrete_loop = AnalyseDiscreteLoop(model, phase, gains, spec, options.verification);
  d.continuous_loop = AnalyseContinuousLoop(model, phase, gains, spec, options.verification);
  Judge(&d);
  JudgeScenarios(&d, model, spec, options);
  d.message = Summary(d);
  return d;
}

}  // namespace gmaw
