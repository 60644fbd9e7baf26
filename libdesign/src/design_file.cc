#include "gmaw/design/design_file.h"

#include <cmath>

#include "gmaw/core/file_io.h"
#include "gmaw/core/output_files.h"
#include "gmaw/core/json_file.h"
#include "gmaw/core/json_keys.h"

namespace gmaw {
namespace {

using Json = nlohmann::ordered_json;

constexpr char kDesignSchema[] = "gmaw-design/1";
constexpr char kEvaluationSchema[] = "gmaw-evaluation/1";


Json Points(const std::vector<std::complex<double>>& points) {
  Json array = Json::array();
  for (const auto& p : points) array.push_back({p.real(), p.imag()});
  return array;
}

Json ModelToJson(const CircuitModel& model, const DesignSources& sources) {
  Json j;
  j["path"] = sources.model_path;
  j["sha256"] = sources.model_sha256;
  j["known"]["L_H"] = model.known.L_H;
  j["known"]["RL_ohm"] = model.known.RL_ohm;
  auto& sc = j["short_circuit"]["parameters"];
  sc["R1_ohm"] = model.short_circuit.R1_ohm;
  sc["R2_ohm"] = model.short_circuit.R2_ohm;
  sc["C_F"] = model.short_circuit.C_F;
  auto& arc = j["arc"]["parameters"];
  arc["R_arc_ohm"] = model.arc.R_arc_ohm;
  arc["E_ac_V"] = model.arc.E_ac_V;
  return j;
}

Json SearchToJson(const PidDesignResult& r) {
  Json j;
  j["domain"] = DesignDomainName(r.domain);
  j["feasible"] = r.feasible;
  j["evaluations"] = r.evaluations;
  j["message"] = r.message;
  return j;
}

Json RobustToJson(const NominalBeside& nominal);

Json ClosedLoopToJson(const ControllerDesign& design) {
  Json j;
  const ClosedLoopOptions& o = design.closed_loop_options;
  j["options"]["duration_s"] = o.duration_s;
  j["options"]["seed"] = o.seed;
  j["options"]["transfer"] = TransferModelName(o.transfer.model);
  j["options"]["plant_substeps"] = o.plant_substeps;
  j["options"]["log_rate_Hz"] = o.log_rate_Hz;
  j["options"]["initial_current_A"] = o.initial_current_A;
  j["options"]["current_noise_sd_A"] = o.acquisition.current_noise_sd_A;
  j["options"]["adc_bits"] = o.acquisition.adc_bits;
  const ClosedLoopResults& r = design.closed_loop->results;
  j["results"] = ClosedLoopResultsToJson(r);
  j["noise_free_results"] = ClosedLoopResultsToJson(design.noise_free_closed_loop->results);
  j["didt_tolerance"] = design.didt_tolerance;
  for (Phase p : {Phase::kShortCircuit, Phase::kArc}) {
    const ClosedLoopPhaseResult& phase = r.phase(p);
    j["didt_within_tolerance"][PhaseKey(p)] =
        phase.phases > 0 && std::isfinite(phase.didt_error) &&
        std::abs(phase.didt_error) <= design.didt_tolerance;
  }
  return j;
}

// The parts design.json and the evaluation share.
void PutVerdict(const ControllerDesign& design, Json* j) {
  (*j)["short_circuit"] =
      PhaseDesignToJson(design.short_circuit, design.controller.short_circuit);
  (*j)["arc"] = PhaseDesignToJson(design.arc, design.controller.arc);
  (*j)["controller"] = ControllerConfigToJson(design.controller);
  if (design.closed_loop) (*j)["closed_loop"] = ClosedLoopToJson(design);
  if (design.robustness) (*j)["robustness"] = RobustnessToJson(*design.robustness);
  if (design.nominal) (*j)["robust"] = RobustToJson(*design.nominal);
  (*j)["meets_spec"] = design.meets_spec;
  (*j)["message"] = design.message;
}

// $.robust: per phase the minimax search and the nominal design it
// started from (its gains, figures and scenarios), and the nominal verdict.
Json RobustToJson(const NominalBeside& nominal) {
  Json j;
  for (Phase p : {Phase::kShortCircuit, Phase::kArc}) {
    const PhaseDesign& d = nominal.phase(p);
    Json& phase = j[PhaseKey(p)];
    phase["search"] = RobustPhaseSearchToJson(nominal.search(p));
    Json& n = phase["nominal"];
    n["gains"] = PidGainsToJson(d.gains);
    n["method"] = d.method;
    n["discrete"] = LoopAnalysisToJson(d.discrete_loop);
    if (!d.scenarios.results.empty()) n["scenarios"] = PhaseScenariosToJson(d.scenarios);
    n["meets_spec"] = d.meets_spec;
    n["message"] = d.message;
  }
  j["nominal_meets_spec"] = nominal.meets_spec;
  j["nominal_message"] = nominal.message;
  return j;
}

Json Header(const char* schema, const ControllerDesign& design,
            const DesignSources& sources) {
  Json j;
  j["schema"] = schema;
  j["generator"] = std::string("gmaw-design ") + GMAW_VERSION;
  j["model"] = ModelToJson(design.model, sources);
  j["spec"]["path"] = sources.spec_path;
  j["spec"]["sha256"] = sources.spec_sha256;
  j["spec"]["values"] = ControlSpecToJson(design.spec);
  if (sources.machine) {
    j["machine"]["path"] = sources.machine_path;
    j["machine"]["sha256"] = sources.machine_sha256;
    j["machine"]["values"] = Json::parse(MachineDescriptionJson(*sources.machine));
  }
  return j;
}

}  // namespace

Json LoopAnalysisToJson(const LoopAnalysis& a) {
  Json j;
  j["domain"] = a.is_discrete() ? "discrete" : "continuous";
  if (a.is_discrete()) {
    j["sample_time_s"] = a.sample_time_s;
    j["computation_delay_samples"] = a.computation_delay_samples;
    j["discretisation"]["controller"] = controller::kDiscretisation;
    j["discretisation"]["plant"] = "zero-order hold (exact)";
  }
  j["stable"] = a.stable;
  j["closed_loop_poles"] = Points(a.closed_loop_poles);
  j["dominant_poles"] = Points(a.pole_settling.dominant_poles);
  j["cancelled_poles"] = Points(a.pole_settling.cancelled_poles);
  const SettlingRegion region{a.spec.settling_time_s, a.spec.settling_band};
  j["settling_region"]["decay_rate_per_s"] = region.decay_rate_per_s();
  if (a.is_discrete()) j["settling_region"]["z_radius"] = region.z_radius(a.sample_time_s);
  j["settling_time_from_poles_s"] = JsonNumber(a.pole_settling.settling_time_s);
  j["settling_time_from_response_s"] = JsonNumber(a.settling_time_from_response_s);
  j["onset"]["current_A"] = a.onset.current_A;
  j["onset"]["e_w_offset_V"] = a.onset.e_w_offset_V;
  j["settling_time_after_switch_s"] = JsonNumber(a.settling_time_after_switch_s);
  j["ramp_duration_s"] = a.ramp_duration_s;
  j["ramp_rate_error"] = JsonNumber(a.ramp_rate_error);
  j["settling_band"] = a.spec.settling_band;
  j["velocity_constant_per_s"] = JsonNumber(a.velocity_constant_per_s);
  j["ramp_tracking_error_A"] = JsonNumber(a.ramp_tracking_error_A);
  auto& m = j["margins"];
  m["gain_margin_dB"] = JsonNumber(a.margins.gain_margin_dB);
  m["phase_crossover_rad_per_s"] = JsonNumber(a.margins.phase_crossover_rad_per_s);
  m["phase_margin_deg"] = JsonNumber(a.margins.phase_margin_deg);
  m["gain_crossover_rad_per_s"] = JsonNumber(a.margins.gain_crossover_rad_per_s);
  m["peak_sensitivity"] = JsonNumber(a.margins.peak_sensitivity);
  m["peak_sensitivity_rad_per_s"] = JsonNumber(a.margins.peak_sensitivity_rad_per_s);
  j["meets_settling"] = a.meets_settling;
  return j;
}

Json PhaseDesignToJson(const PhaseDesign& d,
                       const controller::PhaseControllerConfig& coefficients) {
  Json j;
  j["gains"] = PidGainsToJson(d.gains);
  double w_a = 0, w_b = 0;
  ZerosOfGains(d.gains, &w_a, &w_b);
  j["zeros_rad_per_s"] = {JsonNumber(w_a), JsonNumber(w_b)};
  j["high_frequency_gain_V_per_A"] = d.gains.Kp * (1 + d.gains.N);
  j["method"] = d.method;
  j["retuned_in_z_plane"] = d.retuned_in_z_plane;
  if (d.continuous_design) j["search"]["continuous"] = SearchToJson(*d.continuous_design);
  if (d.z_plane_design) j["search"]["z_plane"] = SearchToJson(*d.z_plane_design);
  j["spec"] = PhaseSpecToJson(d.discrete_loop.spec);
  j["continuous"] = LoopAnalysisToJson(d.continuous_loop);
  j["discrete"] = LoopAnalysisToJson(d.discrete_loop);
  auto& c = j["discrete"]["coefficients"];
  c["Kp"] = static_cast<double>(coefficients.pid.Kp);
  c["b_i"] = static_cast<double>(coefficients.pid.b_i);
  c["a_d"] = static_cast<double>(coefficients.pid.a_d);
  c["b_d"] = static_cast<double>(coefficients.pid.b_d);
  auto& step = j["discrete"]["step"];
  step["rise_time_s"] = JsonNumber(d.step.rise_time_s);
  step["overshoot"] = JsonNumber(d.step.overshoot);
  step["settling_time_s"] = JsonNumber(d.step.settling_time_s);
  step["meets_spec"] = d.meets_step;
  j["settling_margin_s"] = JsonNumber(d.settling_margin_s);
  if (!d.scenarios.results.empty()) j["scenarios"] = PhaseScenariosToJson(d.scenarios);
  if (!d.meets_spec && d.continuous_design) {
    j["fastest_settling_time_s"] = JsonNumber(d.fastest_settling_time_s);
    j["control_rate_that_meets_Hz"] = JsonNumber(d.control_rate_that_meets_Hz);
  }
  j["meets_spec"] = d.meets_spec;
  j["message"] = d.message;
  return j;
}

Json DesignToJson(const ControllerDesign& design, const DesignSources& sources) {
  Json j = Header(kDesignSchema, design, sources);
  PutVerdict(design, &j);
  return j;
}

Json EvaluationToJson(const ControllerDesign& evaluation,
                      const DesignSources& sources) {
  Json j = Header(kEvaluationSchema, evaluation, sources);
  j["gains"]["path"] = sources.gains_path;
  j["gains"]["sha256"] = sources.gains_sha256;
  PutVerdict(evaluation, &j);
  return j;
}

void WriteDesignFile(const std::string& path, const ControllerDesign& design,
                     const DesignSources& sources) {
  WriteFileAtomically(path, DumpJson(DesignToJson(design, sources)));
}

void RejectUnknownDesignKeys(const JsonNode& root) {
  RejectUnknownKeys(root, {"schema", "generator", "description", "model", "spec", "machine",
                           "short_circuit", "arc", "controller", "closed_loop", "robustness",
                           "robust", "method", "vrft", "meets_spec", "message"});
  if (const auto model = root.Find("model")) {
    RejectUnknownKeys(*model, {"path", "sha256", "known", "short_circuit", "arc"});
  }
  if (const auto spec = root.Find("spec")) {
    RejectUnknownKeys(*spec, {"path", "sha256", "values"});
  }
  if (const auto machine = root.Find("machine")) {
    RejectUnknownKeys(*machine, {"path", "sha256", "values"});
  }
  for (const char* phase : {"short_circuit", "arc"}) {
    if (const auto node = root.Find(phase)) {
      RejectUnknownKeys(*node, {"gains", "zeros_rad_per_s", "high_frequency_gain_V_per_A",
                                "method", "retuned_in_z_plane", "search", "spec",
                                "continuous", "discrete", "settling_margin_s", "scenarios",
                                "fastest_settling_time_s", "control_rate_that_meets_Hz",
                                "meets_spec", "message"});
    }
  }
}

DesignFile ReadDesignFile(const std::string& path) {
  const JsonDocument document = JsonDocument::Load(path);
  const JsonNode root = document.root();
  root.RequireSchema(kDesignSchema);
  RejectUnknownDesignKeys(root);
  DesignFile file;
  file.gains.short_circuit = ReadPidGains(root.At("short_circuit").At("gains"));
  file.gains.arc = ReadPidGains(root.At("arc").At("gains"));
  file.controller = ControllerConfigFromJson(root.At("controller"));
  file.meets_spec = root.At("meets_spec").Boolean();
  file.model_sha256 = root.At("model").At("sha256").String();
  file.spec_sha256 = root.At("spec").At("sha256").String();
  return file;
}

}  // namespace gmaw
