#include "gmaw/design/controller_design.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "gmaw/core/number_text.h"

namespace gmaw {
namespace {

// The closed loop's dI/dt of one phase is usable if measured and within
// tolerance of its target.
bool RampWithinTolerance(const ClosedLoopPhaseResult& phase, double tolerance) {
  return phase.phases > 0 && std::isfinite(phase.didt_error) &&
         std::abs(phase.didt_error) <= tolerance;
}

// Every phase of the run settled, the slowest within the spec's time.
bool SettlesAfterEverySwitch(const ClosedLoopPhaseResult& phase, const PhaseSpec& spec) {
  return phase.phases > 0 && phase.settled == phase.phases &&
         phase.settling_time_max_s <= spec.settling_time_s;
}

// The same run with an ideal converter and no noise: the transient after
// each switch as the loop makes it, which the noise fed back through Kp
// would otherwise bury (closed_loop_simulation.h).
ClosedLoopOptions NoiseFree(ClosedLoopOptions options) {
  options.acquisition.current_noise_sd_A = 0;
  options.acquisition.voltage_noise_sd_V = 0;
  options.acquisition.adc_bits = 0;
  return options;
}

// What to change when the phase detector misses onsets of `phase`: it
// enters the short circuit when u_arc < threshold and the filtered
// gradient g > G_sc, the arc when u_arc >= threshold and g < G_arc.
std::string DetectorAdvice(const ControlSpec& spec, Phase phase) {
  const SwitchingSpec& w = spec.switching;
  std::ostringstream advice;
  advice.precision(4);
  if (phase == Phase::kShortCircuit) {
    advice << "the filtered current gradient does not reach "
              "switching.short_circuit_gradient_A_per_s = "
           << w.short_circuit_gradient_A_per_s
           << " A/s before the arc's gains cut E_W; lower it (a quarter of the ramp, "
           << 0.25 * spec.short_circuit.ramp_A_per_s
           << " A/s, is the default), shorten switching.gradient_filter_time_s, or retune "
              "the arc's gains (a lower Kp)";
  } else {
    advice << "the filtered current gradient does not fall below "
              "switching.arc_gradient_A_per_s = "
           << w.arc_gradient_A_per_s
           << " A/s while u_arc >= switching.u_arc_threshold_V = " << w.u_arc_threshold_V
           << " V; check the threshold against the arc voltage, raise the arc gradient "
              "threshold towards 0, or retune the short circuit's gains";
  }
  return advice.str();
}

// One phase's loop health (spec.json's loop_health) in words, clearing
// *meets where a bound is missed: the ramp error's spread over phases
// (with noise), the residual oscillation (without), the detector's
// latency (the worse of the two runs).
std::string LoopHealth(const ControlSpec& spec, Phase p, const ClosedLoopPhaseResult& noisy,
                       const ClosedLoopPhaseResult& clean, bool* meets) {
  const LoopHealthSpec& h = spec.loop_health;
  std::ostringstream text;
  text.precision(4);
  const bool spread_ok = !(noisy.ramp_error_sd > h.ramp_error_spread_max);
  text << "ramp error spread " << noisy.ramp_error_sd * 100 << " % over "
       << noisy.phases << " phases (" << (spread_ok ? "at most " : "more than ")
       << h.ramp_error_spread_max * 100 << " %)";
  const bool oscillation_ok = !(clean.oscillation_rms_A > h.oscillation_rms_max_A);
  text << ", residual oscillation " << clean.oscillation_rms_A << " A rms";
  // (The frequency of a residual far below the bound is that of rounding.)
  if (clean.oscillation_rms_A >= 0.1 * h.oscillation_rms_max_A) {
    text << " at " << clean.oscillation_frequency_Hz << " Hz";
  }
  text << " without noise ("
       << (oscillation_ok ? "at most " : "more than ") << h.oscillation_rms_max_A << " A)";
  const double latency_max_s = std::max(noisy.detection_delay_max_s, clean.detection_delay_max_s);
  const bool latency_ok = !(latency_max_s > h.detection_latency_max_s);
  text << ", detector latency " << FormatMicroseconds(noisy.detection_delay_p95_s)
       << " (95 %), at most " << FormatMicroseconds(latency_max_s) << " ("
       << (latency_ok ? "within " : "beyond ") << FormatMicroseconds(h.detection_latency_max_s)
       << ")";
  if (!oscillation_ok) {
    text << ": the " << PhaseName(p)
         << " loop oscillates; a lower Kp or a longer settling time gives it margin";
  } else if (!spread_ok) {
    text << ": the ramps differ from phase to phase; a lower Kp feeds back less noise";
  } else if (!latency_ok) {
    text << ": the detector enters the " << PhaseName(p)
         << " late; a shorter switching.gradient_filter_time_s or a higher control rate";
  }
  *meets = *meets && spread_ok && oscillation_ok && latency_ok;
  return text.str();
}

void Finish(ControllerDesign* design, const ControllerDesignOptions& options) {
  const SwitchedPidGains gains = design->gains();
  design->controller = MakeControllerConfig(gains, design->spec);
  // The switched loop's settling is judged in the spec's band (the
  // tighter of the two phases', as the run takes one).
  ClosedLoopOptions run = options.closed_loop;
  run.settling_band =
      std::min(design->spec.short_circuit.settling_band, design->spec.arc.settling_band);
  run.log_rate_Hz = ClosedLoopLogRate_Hz(design->spec.control_rate_Hz, run.log_rate_Hz);
  design->closed_loop_options = run;
  design->didt_tolerance = options.didt_tolerance;
  if (options.simulate_closed_loop) {
    design->closed_loop.emplace();
    SimulateClosedLoop(design->model, design->controller, run, &*design->closed_loop);
    design->noise_free_closed_loop.emplace();
    SimulateClosedLoop(design->model, design->controller, NoiseFree(run),
                       &*design->noise_free_closed_loop);
  }
  if (options.assess_robustness) {
    design->robustness =
        AssessRobustness(design->model, design->spec, gains, options.robustness);
  }
  std::ostringstream message;
  message.precision(4);
  bool meets = design->short_circuit.meets_spec && design->arc.meets_spec;
  message << design->short_circuit.message << "\n" << design->arc.message;
  if (design->closed_loop) {
    for (Phase p : {Phase::kShortCircuit, Phase::kArc}) {
      const ClosedLoopPhaseResult& phase = design->closed_loop->results.phase(p);
      const ClosedLoopPhaseResult& clean = design->noise_free_closed_loop->results.phase(p);
      const bool ramp_ok = RampWithinTolerance(phase, options.didt_tolerance);
      const bool settles = SettlesAfterEverySwitch(clean, design->spec.phase(p));
      const bool detects = phase.missed == 0 && clean.missed == 0;
      meets = meets && ramp_ok && settles && detects;
      message << "\nswitched closed loop, " << PhaseName(p) << ": dI/dt "
              << phase.didt_A_per_s / 1e3 << " A/ms against "
              << phase.target_didt_A_per_s / 1e3 << " A/ms ("
              << phase.didt_error * 100 << " %, "
              << (ramp_ok ? "within " : "outside ") << options.didt_tolerance * 100
              << " %) over " << phase.phases << " phases; without noise "
              << clean.settled << " of " << clean.phases << " settle after the switch, at most "
              << FormatMicroseconds(clean.settling_time_max_s) << " ("
              << (settles ? "within " : "beyond ")
              << FormatMicroseconds(design->spec.phase(p).settling_time_s) << ")";
      if (!detects) {
        message << "; the detector missed " << std::max(phase.missed, clean.missed) << " "
                << PhaseName(p) << " onsets: " << DetectorAdvice(design->spec, p);
      }
      const std::string health = LoopHealth(design->spec, p, phase, clean, &meets);
      message << "\nloop health, " << PhaseName(p) << ": " << health;
    }
    const ClosedLoopResults& r = design->closed_loop->results;
    const double limit_max = design->spec.loop_health.e_w_limit_fraction_max;
    const bool within_limits = r.fraction_at_limits <= limit_max;
    meets = meets && within_limits;
    message << "\nloop health: E_W at its limits " << r.fraction_at_limits * 100
            << " % of the steps (" << (within_limits ? "at most " : "more than ")
            << limit_max * 100 << " %)"
            << (within_limits ? "" : ": the loop leans on the converter's limits; lower the "
                                     "gains or widen e_w_limits_V");
  }
  if (design->robustness) {
    const RobustnessResult& r = *design->robustness;
    message << "\nrobustness over " << r.samples.size() << " models (+/-"
            << r.options.perturbation * 100 << " %): "
            << (r.all_stable ? "all stable" : "some unstable");
    for (Phase p : {Phase::kShortCircuit, Phase::kArc}) {
      const RobustnessPhaseSummary& s = r.phase(p);
      message << "; " << PhaseName(p) << ": " << s.unstable << " unstable, "
              << s.meeting_settling << " settle in time, worst settling "
              << FormatMicroseconds(s.worst_settling_time_s) << ", worst dI/dt error "
              << s.worst_didt_error * 100 << " %";
      if (s.models_missing_detections > 0) {
        // A missed onset runs the phase on the other phase's gains: a miss.
        meets = false;
        message << " (" << s.models_missing_detections << " models miss " << PhaseName(p)
                << " onsets, a miss: " << DetectorAdvice(design->spec, p) << ")";
      }
    }
  }
  design->meets_spec = meets;
  design->message = message.str();
}


// How late the noise-free switched loop settles: the worse phase's time
// over its spec's, a phase where some switch never settles counting as
// +infinity (1 or less: in time).
double SwitchedLoopLateness(const ClosedLoopSimulation& clean, const ControlSpec& spec) {
  double worst = 0;
  for (Phase p : {Phase::kShortCircuit, Phase::kArc}) {
    const ClosedLoopPhaseResult& r = clean.results.phase(p);
    if (r.phases == 0 || r.settled != r.phases || !std::isfinite(r.settling_time_max_s)) {
      return std::numeric_limits<double>::infinity();
    }
    worst = std::max(worst, r.settling_time_max_s / spec.phase(p).settling_time_s);
  }
  return worst;
}

// The retunes missed too: `design`'s message gets the fastest switched-loop
// settling of the designs tried (`best`, its retunes included), which is
// what this control rate allows them.
void NoteFastestSwitchedLoop(const ControlSpec& spec, const ClosedLoopSimulation& best,
                             std::size_t designs, ControllerDesign* design) {
  if (SwitchedLoopLateness(best, spec) <= 1) return;  // late for another reason
  std::ostringstream note;
  note << "\nat " << spec.control_rate_Hz << " Hz the fastest switched-loop settling of "
       << designs << " design(s) (for the spec's time and shorter ones) is";
  const char* separator = "";
  for (Phase p : {Phase::kShortCircuit, Phase::kArc}) {
    const ClosedLoopPhaseResult& r = best.results.phase(p);
    if (SettlesAfterEverySwitch(r, spec.phase(p))) continue;
    note << separator << " " << FormatMicroseconds(r.settling_time_max_s) << " in the "
         << PhaseName(p) << " (" << r.settled << " of " << r.phases
         << " settle; the spec asks " << FormatMicroseconds(spec.phase(p).settling_time_s)
         << ")";
    separator = ",";
  }
  note << ": the switched loop settles later than the discrete loop's response to the onset "
          "(the detector's latency, the state the other phase leaves); a higher control rate, "
          "a shorter switching.gradient_filter_time_s or a longer settling time would meet it";
  design->message += note.str();
}

}  // namespace

ClosedLoopOptions DesignClosedLoopOptions() {
  ClosedLoopOptions options;
  options.duration_s = 0.5;
  return options;
}

void ControllerDesignOptions::Validate() const {
  pid.Validate();
  verification.Validate();
  closed_loop.Validate();
  robustness.Validate();
  for (double ms : scenario_peak_sensitivities) {
    if (!(ms > 1) || !std::isfinite(ms)) {
      throw std::invalid_argument("ControllerDesignOptions: scenario_peak_sensitivities holds " +
                                  std::to_string(ms) + " (need each Ms > 1)");
    }
  }
  if (!(max_rate_factor > 1) || !std::isfinite(max_rate_factor) ||
      !(didt_tolerance > 0 && didt_tolerance < 1)) {
    std::ostringstream message;
    message << "ControllerDesignOptions: max_rate_factor = " << max_rate_factor
            << ", didt_tolerance = " << didt_tolerance
            << " (need a factor > 1 and a tolerance in (0, 1))";
    throw std::invalid_argument(message.str());
  }
}

namespace {

ControllerDesign DesignNominal(const CircuitModel& model, const ControlSpec& spec,
                               const ControllerDesignOptions& options) {
  ControllerDesign design;
  design.model = model;
  design.spec = spec;
  design.short_circuit = DesignPhase(model, Phase::kShortCircuit, spec, options);
  design.arc = DesignPhase(model, Phase::kArc, spec, options);
  Finish(&design, options);
  if (design.meets_spec || !design.noise_free_closed_loop) return design;
  // The phases that meet the spec in the discrete loop but settle too late
  // in the switched loop, designed again for a shorter settling time.
  double target_s[2] = {spec.short_circuit.settling_time_s, spec.arc.settling_time_s};
  ControllerDesign last = design;
  ClosedLoopSimulation best = *design.noise_free_closed_loop;
  std::size_t designs = 1;
  for (int retune = 0; retune < kSwitchedLoopRetunes; ++retune) {
    ControllerDesign candidate = last;
    bool retuned = false;
    for (Phase p : {Phase::kShortCircuit, Phase::kArc}) {
      const ClosedLoopPhaseResult& clean = last.noise_free_closed_loop->results.phase(p);
      const PhaseSpec& asked = spec.phase(p);
      if (!last.phase(p).meets_spec || SettlesAfterEverySwitch(clean, asked) ||
          clean.phases == 0 || clean.settled != clean.phases ||
          !std::isfinite(clean.settling_time_max_s)) {
        continue;
      }
      double& target = target_s[p == Phase::kShortCircuit ? 0 : 1];
      target -= clean.settling_time_max_s - asked.settling_time_s + spec.sample_time_s();
      if (!(target > 2 * spec.sample_time_s())) continue;
      (p == Phase::kShortCircuit ? candidate.short_circuit : candidate.arc) =
          DesignPhaseForSettling(model, p, spec, target, options);
      retuned = true;
    }
    if (!retuned) break;
    Finish(&candidate, options);
    if (candidate.meets_spec) return candidate;
    ++designs;
    if (SwitchedLoopLateness(*candidate.noise_free_closed_loop, spec) <
        SwitchedLoopLateness(best, spec)) {
      best = *candidate.noise_free_closed_loop;
    }
    last = std::move(candidate);
  }
  NoteFastestSwitchedLoop(spec, best, designs, &design);
  return design;
}

}  // namespace

ControllerDesign DesignController(const CircuitModel& model,
                                  const ControlSpec& spec,
                                  const ControllerDesignOptions& options) {
  ValidateCircuitModel(model);
  spec.Validate();
  options.Validate();
  ControllerDesign nominal = DesignNominal(model, spec, options);
  // A phase that settles in time nominally and fails only its scenarios:
  // what the minimax is for (a spec the rate cannot meet is not).
  const auto fails_scenarios = [](const PhaseDesign& d) {
    return d.discrete_loop.meets_settling && d.meets_step && !d.scenarios.passes;
  };
  const bool fallback = options.robust_fallback && !nominal.meets_spec &&
                        (fails_scenarios(nominal.short_circuit) || fails_scenarios(nominal.arc));
  if (!options.robust && !fallback) return nominal;
  ControllerDesign robust;
  robust.model = model;
  robust.spec = spec;
  NominalBeside beside;
  // The fallback makes robust only the phases that fail a scenario; a
  // phase that misses its settling time keeps its design and what it says
  // of the rate.
  for (Phase p : {Phase::kShortCircuit, Phase::kArc}) {
    if (!options.robust && !fails_scenarios(nominal.phase(p))) {
      (p == Phase::kShortCircuit ? robust.short_circuit : robust.arc) = nominal.phase(p);
      RobustPhaseSearch& kept =
          p == Phase::kShortCircuit ? beside.short_circuit_search : beside.arc_search;
      kept.start = kept.gains = nominal.phase(p).gains;
      kept.scenarios = static_cast<int>(nominal.phase(p).scenarios.results.size());
      continue;
    }
    RobustPhaseSearch search = RobustPhasePid(model, p, spec, options.uncertainty,
                                              nominal.phase(p).gains, options.pid,
                                              options.robust_search);
    std::ostringstream method;
    method << "robust minimax over the nominal loop and " << search.scenarios
           << " scenarios, from the nominal " << nominal.phase(p).method;
    (p == Phase::kShortCircuit ? robust.short_circuit : robust.arc) =
        EvaluatePhase(model, p, spec, search.gains, options, method.str());
    (p == Phase::kShortCircuit ? beside.short_circuit_search : beside.arc_search) =
        std::move(search);
  }
  Finish(&robust, options);
  beside.short_circuit = nominal.short_circuit;
  beside.arc = nominal.arc;
  beside.meets_spec = nominal.meets_spec;
  beside.message = nominal.message;
  std::ostringstream note;
  note.precision(4);
  for (Phase p : {Phase::kShortCircuit, Phase::kArc}) {
    const RobustPhaseSearch& s = beside.search(p);
    if (s.evaluations == 0) {
      note << "\nrobust " << PhaseName(p) << ": the nominal design, which "
           << (nominal.phase(p).meets_spec ? "meets its spec" : "fails no scenario");
      continue;
    }
    note << "\nrobust " << PhaseName(p) << ": worst case " << s.start_cost << " -> " << s.cost
         << " (1 or less: the nominal settling time met and every scenario passed) in "
         << s.evaluations << " evaluations; the nominal design "
         << (nominal.phase(p).meets_spec ? "meets" : "misses") << " its spec";
  }
  if (!options.robust) {
    note << "\nthe robust design is taken because the nominal design misses its spec:\n"
         << nominal.message;
  }
  robust.message += note.str();
  robust.nominal = std::move(beside);
  return robust;
}

ControllerDesign EvaluateController(const CircuitModel& model,
                                    const ControlSpec& spec,
                                    const SwitchedPidGains& gains,
                                    const ControllerDesignOptions& options) {
  ValidateCircuitModel(model);
  spec.Validate();
  options.Validate();
  ControllerDesign design;
  design.model = model;
  design.spec = spec;
  design.short_circuit =
      EvaluatePhase(model, Phase::kShortCircuit, spec, gains.short_circuit, options);
  design.arc = EvaluatePhase(model, Phase::kArc, spec, gains.arc, options);
  Finish(&design, options);
  return design;
}

}  // namespace gmaw
