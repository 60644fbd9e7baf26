#include "gmaw/design/robustness.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "gmaw/design/controller_config.h"
#include "gmaw/core/random.h"
#include "gmaw/core/json_file.h"

namespace gmaw {
namespace {

constexpr int kParameters = 5;  // R_1, R_2, C, R_arc, E_ac
constexpr double kInfinity = std::numeric_limits<double>::infinity();

CircuitModel Scaled(const CircuitModel& nominal,
                    const std::array<double, kParameters>& factor) {
  CircuitModel m = nominal;
  m.short_circuit.R1_ohm *= factor[0];
  m.short_circuit.R2_ohm *= factor[1];
  m.short_circuit.C_F *= factor[2];
  m.arc.R_arc_ohm *= factor[3];
  m.arc.E_ac_V *= factor[4];
  return m;
}


void Summarise(const std::vector<RobustnessSample>& samples, Phase phase,
               double settling_time_s, RobustnessPhaseSummary* s) {
  s->worst_settling_time_s = 0;
  s->worst_peak_sensitivity = 0;
  s->worst_didt_error = 0;
  s->worst_switch_settling_s = 0;
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const RobustnessPhaseSample& p = samples[k].phase(phase);
    if (!p.stable) ++s->unstable;
    const double settling = p.stable ? p.settling_time_s : kInfinity;
    if (settling <= settling_time_s) ++s->meeting_settling;
    if (settling > s->worst_settling_time_s) {
      s->worst_settling_time_s = settling;
      s->worst_settling_model = k;
    }
    if (p.peak_sensitivity > s->worst_peak_sensitivity) {
      s->worst_peak_sensitivity = p.peak_sensitivity;
      s->worst_peak_sensitivity_model = k;
    }
    // A run with no complete phase to measure counts as the worst.
    const double error = std::isfinite(p.didt_error) ? p.didt_error : kInfinity;
    if (std::abs(error) > std::abs(s->worst_didt_error)) {
      s->worst_didt_error = error;
      s->worst_didt_model = k;
    }
    if (p.missed_detections > 0) ++s->models_missing_detections;
    if (std::isfinite(p.switch_settling_max_s)) {
      s->worst_switch_settling_s = std::max(s->worst_switch_settling_s, p.switch_settling_max_s);
    }
  }
}

nlohmann::ordered_json SummaryToJson(const RobustnessPhaseSummary& s) {
  nlohmann::ordered_json j;
  j["unstable_models"] = s.unstable;
  j["models_meeting_settling"] = s.meeting_settling;
  j["worst_settling_time_s"] = JsonNumber(s.worst_settling_time_s);
  j["worst_settling_model"] = s.worst_settling_model;
  j["worst_peak_sensitivity"] = JsonNumber(s.worst_peak_sensitivity);
  j["worst_peak_sensitivity_model"] = s.worst_peak_sensitivity_model;
  j["worst_didt_error"] = JsonNumber(s.worst_didt_error);
  j["worst_didt_model"] = s.worst_didt_model;
  j["worst_switch_settling_s"] = JsonNumber(s.worst_switch_settling_s);
  j["models_missing_detections"] = s.models_missing_detections;
  return j;
}

}  // namespace

ClosedLoopOptions ShortClosedLoopOptions() {
  ClosedLoopOptions options;
  options.duration_s = 0.06;
  options.acquisition.current_noise_sd_A = 0;
  options.acquisition.voltage_noise_sd_V = 0;
  options.acquisition.adc_bits = 0;
  return options;
}

void RobustnessOptions::Validate() const {
  if (models < (1 << kParameters) || !(perturbation >= 0 && perturbation < 1)) {
    std::ostringstream message;
    message << "RobustnessOptions: models = " << models
            << ", perturbation = " << perturbation << " (need at least "
            << (1 << kParameters) << " models, the box's corners, and a "
            << "perturbation in [0, 1))";
    throw std::invalid_argument(message.str());
  }
  closed_loop.Validate();
  analysis.Validate();
}

std::vector<CircuitModel> PerturbedModels(const CircuitModel& nominal,
                                          const RobustnessOptions& options) {
  options.Validate();
  ValidateCircuitModel(nominal);
  std::vector<CircuitModel> models;
  const double d = options.perturbation;
  for (int corner = 0; corner < (1 << kParameters); ++corner) {
    std::array<double, kParameters> factor{};
    for (int j = 0; j < kParameters; ++j) factor[static_cast<std::size_t>(j)] = (corner >> j) & 1 ? 1 + d : 1 - d;
    models.push_back(Scaled(nominal, factor));
  }
  Random random(options.seed);
  while (static_cast<int>(models.size()) < options.models) {
    std::array<double, kParameters> factor{};
    for (double& f : factor) f = random.Uniform(1 - d, 1 + d);
    models.push_back(Scaled(nominal, factor));
  }
  return models;
}

RobustnessResult AssessRobustness(const CircuitModel& nominal,
                                  const ControlSpec& spec,
                                  const SwitchedPidGains& gains,
                                  const RobustnessOptions& options) {
  RobustnessResult result;
  result.options = options;
  const std::vector<CircuitModel> models = PerturbedModels(nominal, options);
  const ControllerConfig controller = MakeControllerConfig(gains, spec);
  // Settling after a switch judged in the spec's band (the tighter one).
  ClosedLoopOptions run = options.closed_loop;
  run.settling_band = std::min(spec.short_circuit.settling_band, spec.arc.settling_band);
  run.log_rate_Hz = ClosedLoopLogRate_Hz(spec.control_rate_Hz, run.log_rate_Hz);
  ClosedLoopSimulation simulation;
  for (const CircuitModel& model : models) {
    RobustnessSample sample;
    sample.model = model;
    for (Phase phase : {Phase::kShortCircuit, Phase::kArc}) {
      const PidGains& g = phase == Phase::kShortCircuit ? gains.short_circuit : gains.arc;
      const LoopAnalysis a = AnalyseDiscreteLoop(model, phase, g, spec, options.analysis);
      RobustnessPhaseSample& p =
          phase == Phase::kShortCircuit ? sample.short_circuit : sample.arc;
      p.stable = a.stable;
      p.settling_time_s =
          std::max(a.settling_time_from_response_s, a.settling_time_after_switch_s);
      p.peak_sensitivity = a.margins.peak_sensitivity;
      p.didt_error = std::numeric_limits<double>::quiet_NaN();
      p.switch_settling_max_s = std::numeric_limits<double>::quiet_NaN();
    }
    if (options.simulate_closed_loop) {
      SimulateClosedLoop(model, controller, run, &simulation);
      for (Phase phase : {Phase::kShortCircuit, Phase::kArc}) {
        RobustnessPhaseSample& p =
            phase == Phase::kShortCircuit ? sample.short_circuit : sample.arc;
        const ClosedLoopPhaseResult& r = simulation.results.phase(phase);
        p.didt_error = r.true_didt_error;
        p.switch_settling_max_s = r.settling_time_max_s;
        p.missed_detections = r.missed;
      }
    }
    result.samples.push_back(sample);
  }
  Summarise(result.samples, Phase::kShortCircuit, spec.short_circuit.settling_time_s,
            &result.short_circuit);
  Summarise(result.samples, Phase::kArc, spec.arc.settling_time_s, &result.arc);
  result.all_stable = result.short_circuit.unstable == 0 && result.arc.unstable == 0;
  return result;
}

nlohmann::ordered_json RobustnessToJson(const RobustnessResult& result) {
  nlohmann::ordered_json j;
  j["models"] = result.samples.size();
  j["perturbation"] = result.options.perturbation;
  j["parameters"] = {"R1_ohm", "R2_ohm", "C_F", "R_arc_ohm", "E_ac_V"};
  j["sampling"] = "the 32 corners of the box, then uniform draws";
  j["seed"] = result.options.seed;
  j["closed_loop_duration_s"] = result.options.closed_loop.duration_s;
  j["closed_loop_seed"] = result.options.closed_loop.seed;
  j["all_stable"] = result.all_stable;
  for (Phase phase : {Phase::kShortCircuit, Phase::kArc}) {
    nlohmann::ordered_json p = SummaryToJson(result.phase(phase));
    nlohmann::ordered_json settling = nlohmann::ordered_json::array();
    nlohmann::ordered_json didt = nlohmann::ordered_json::array();
    for (const RobustnessSample& s : result.samples) {
      settling.push_back(JsonNumber(s.phase(phase).settling_time_s));
      didt.push_back(JsonNumber(s.phase(phase).didt_error));
    }
    p["settling_time_s"] = settling;
    p["didt_error"] = didt;
    j[PhaseKey(phase)] = p;
  }
  return j;
}

}  // namespace gmaw
