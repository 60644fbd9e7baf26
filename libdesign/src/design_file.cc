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

namespace {

Json FloatNumber(float value) { return JsonNumber(static_cast<double>(value)); }

Json CoefficientsToJson(const controller::PhaseControllerConfig& c) {
  Json j;
  j["Kp"] = FloatNumber(c.pid.Kp);
  j["b_i"] = FloatNumber(c.pid.b_i);
  j["a_d"] = FloatNumber(c.pid.a_d);
  j["b_d"] = FloatNumber(c.pid.b_d);
  j["ramp_A_per_sample"] = FloatNumber(c.ramp_A_per_sample);
  return j;
}

Json PhaseDidt(const double (&values)[2]) {
  Json j;
  j["short_circuit"] = JsonNumber(values[0]);
  j["arc"] = JsonNumber(values[1]);
  return j;
}

}  // namespace

Json ScheduleToJson(const ScheduleDesign& schedule, double peak_sensitivity_max) {
  Json j;
  j["variable"] = SetPointVariableKey(schedule.variable);
  j["unit"] = SetPointUnit(schedule.variable);
  j["interpolation"] = "linear in the set-point, each coefficient (gain_schedule.h)";
  j["grid"] = schedule.grid;
  Json& points = j["points"] = Json::array();
  for (const SchedulePoint& point : schedule.points) {
    const ControllerDesign& d = point.design;
    Json p;
    p["set_point"] = point.set_point;
    const Json model = ModelToJson(d.model, DesignSources{});
    p["model"]["short_circuit"] = model["short_circuit"];
    p["model"]["arc"] = model["arc"];
    p["short_circuit"] = PhaseDesignToJson(d.short_circuit, d.controller.short_circuit);
    p["arc"] = PhaseDesignToJson(d.arc, d.controller.arc);
    p["controller"] = ControllerConfigToJson(d.controller);
    for (Phase phase : {Phase::kShortCircuit, Phase::kArc}) {
      p["closed_loop"]["didt_error"][PhaseKey(phase)] =
          d.closed_loop ? JsonNumber(d.closed_loop->results.phase(phase).didt_error) : Json();
    }
    p["closed_loop"]["meets_spec"] = point.closed_loop_meets_spec;
    p["meets_spec"] = d.meets_spec;
    p["message"] = d.message;
    points.push_back(std::move(p));
  }
  Json& between = j["between"] = Json::array();
  for (const BetweenCheck& check : schedule.between) {
    Json b;
    b["set_point"] = check.set_point;
    b["from"] = check.from;
    b["to"] = check.to;
    b["weight"] = check.weight;
    b["coefficients"]["short_circuit"] = CoefficientsToJson(check.coefficients.short_circuit);
    b["coefficients"]["arc"] = CoefficientsToJson(check.coefficients.arc);
    b["coefficients"]["arc_floor_current_A"] =
        FloatNumber(check.coefficients.arc_floor_current_A);
    for (Phase phase : {Phase::kShortCircuit, Phase::kArc}) {
      const BetweenPhaseCheck& c = check.phase(phase);
      Json& n = b[PhaseKey(phase)];
      n["settling_time_s"] = JsonNumber(c.settling_time_s);
      n["peak_sensitivity"] = JsonNumber(c.peak_sensitivity);
      n["stable"] = c.stable;
      n["meets_spec"] = c.meets_spec;
      n["gains"] = PidGainsToJson(c.gains);
      n["peak_sensitivity_max"] = peak_sensitivity_max;
    }
    b["meets_spec"] = check.meets_spec;
    b["message"] = check.message;
    between.push_back(std::move(b));
  }
  if (schedule.ramp) {
    const ScheduleRamp& r = *schedule.ramp;
    Json& ramp = j["ramp"];
    ramp["from"] = r.from;
    ramp["to"] = r.to;
    ramp["duration_s"] = r.duration_s;
    ramp["didt_error_max"] = PhaseDidt(r.didt_error_max);
    ramp["e_w_step_max_V"] = r.e_w_step_max_V;
    ramp["e_w_step_max_at_changes_V"] = r.e_w_step_max_at_changes_V;
    ramp["gain_changes"] = r.gain_changes;
    ramp["gain_change_effect_max_V"] = r.gain_change_effect_max_V;
    ramp["meets_spec"] = r.meets_spec;
    ramp["input"]["sample_rate_Hz"] = r.input.sample_rate_Hz;
    ramp["input"]["time_constant_s"] = r.input.time_constant_s;
    ramp["input"]["deadband"] = r.input.deadband;
    ramp["didt_tolerance"] = r.didt_tolerance;
    ramp["target_didt_A_per_s"] = PhaseDidt(r.target_didt_A_per_s);
    ramp["plant_updates"] = r.plant_updates;
    Json& windows = ramp["windows"] = Json::array();
    for (const RampWindow& w : r.windows) {
      Json n;
      n["start_s"] = w.start_s;
      n["end_s"] = w.end_s;
      n["set_point"] = {w.set_point_start, w.set_point_end};
      n["phases"]["short_circuit"] = w.phases[0];
      n["phases"]["arc"] = w.phases[1];
      n["didt_A_per_s"] = PhaseDidt(w.didt_A_per_s);
      n["didt_error"] = PhaseDidt(w.didt_error);
      windows.push_back(std::move(n));
    }
    ramp["message"] = r.message;
  }
  j["meets_spec"] = schedule.meets_spec;
  j["message"] = schedule.message;
  return j;
}

ControllerDesign ScheduleTopLevelDesign(const ScheduleDesign& schedule) {
  ControllerDesign top = schedule.points.at(schedule.centre_index).design;
  top.meets_spec = top.meets_spec && schedule.meets_spec;
  top.message = top.message + "\n" + schedule.message;
  return top;
}

Json ScheduleDesignToJson(const ScheduleDesign& schedule, const DesignSources& sources,
                          double peak_sensitivity_max) {
  const ControllerDesign top = ScheduleTopLevelDesign(schedule);
  Json j = DesignToJson(top, sources);
  // "schedule" before the verdict, which closes the document.
  j.erase("meets_spec");
  j.erase("message");
  j["schedule"] = ScheduleToJson(schedule, peak_sensitivity_max);
  j["meets_spec"] = top.meets_spec;
  j["message"] = top.message;
  return j;
}

void WriteDesignFile(const std::string& path, const ControllerDesign& design,
                     const DesignSources& sources) {
  WriteFileAtomically(path, DumpJson(DesignToJson(design, sources)));
}

void RejectUnknownDesignKeys(const JsonNode& root) {
  RejectUnknownKeys(root, {"schema", "generator", "description", "model", "spec", "machine",
                           "short_circuit", "arc", "controller", "closed_loop", "robustness",
                           "robust", "method", "vrft", "schedule", "meets_spec", "message"});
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
