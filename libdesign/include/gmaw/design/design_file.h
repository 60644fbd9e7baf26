#pragma once
// design.json ("schema": "gmaw-design/1", INTERFACES.md): everything a
// design is, written so that the firmware's generator and a reviewer can
// each find what they need.
//
//   { "schema": "gmaw-design/1",
//     "generator": "gmaw-design 0.1.0",
//     "model": { "path", "sha256", "known", "short_circuit": {"parameters"},
//                "arc": {"parameters"} },
//     "spec":  { "path", "sha256", "values": <the gmaw-spec/1 document> },
//     ["machine": { "path", "sha256", "values": <the gmaw-machine/1 document> }],
//     "short_circuit" | "arc": {
//        "gains": { "Kp", "Ti_s", "Td_s", "N" },
//        "zeros_rad_per_s": [w_a, w_b], "high_frequency_gain_V_per_A",
//        "method", "retuned_in_z_plane", "search": {...},
//        "spec": { "settling_time_s", "settling_band", "ramp_A_per_s" },
//        "continuous": <loop>, "discrete": <loop> + "coefficients",
//        "settling_margin_s", ["fastest_settling_time_s",
//        "control_rate_that_meets_Hz"], "meets_spec", "message" },
//     "controller": ControllerConfigToJson(...)  (what gmaw-codegen reads),
//     "closed_loop": { "options", "results", "noise_free_results" (the
//                      same run without noise or quantisation), "didt_tolerance",
//                      "didt_within_tolerance": { "short_circuit", "arc" } },
//     "robustness": RobustnessToJson(...),
//     "meets_spec": true | false, "message": "..." }
//
// where <loop> is
//   { "domain": "continuous" | "discrete",
//     ["sample_time_s", "computation_delay_samples", "discretisation"],
//     "stable", "closed_loop_poles": [[re, im], ...] (in s, or in z),
//     "dominant_poles", "cancelled_poles", "settling_region":
//     { "decay_rate_per_s", ["z_radius"] }, "settling_time_from_poles_s",
//     "settling_time_from_response_s", "onset": { "current_A",
//     "e_w_offset_V" }, "settling_time_after_switch_s", "ramp_duration_s",
//     "ramp_rate_error", "settling_band",
//     "velocity_constant_per_s", "ramp_tracking_error_A",
//     "margins": { "gain_margin_dB", "phase_crossover_rad_per_s",
//                  "phase_margin_deg", "gain_crossover_rad_per_s",
//                  "peak_sensitivity", "peak_sensitivity_rad_per_s" },
//     "meets_settling" }
// Numbers that are infinite or undefined (no phase crossover, a loop that
// never settles) are null. The same design gives the same bytes.
//
// gmaw-design --evaluate --json writes the same phase objects, closed loop
// and verdict under "schema": "gmaw-evaluation/1", with "gains": {"path",
// "sha256"} in place of the search.

#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "gmaw/design/controller_config.h"
#include "gmaw/design/controller_design.h"
#include "gmaw/design/pid_gains.h"
#include "gmaw/design/schedule_design.h"
#include "gmaw/model/machine.h"

namespace gmaw {

// Where a design's inputs came from, as recorded in it.
struct DesignSources {
  std::string model_path;
  std::string model_sha256;
  std::string spec_path;
  std::string spec_sha256;
  std::string gains_path;    // --evaluate only
  std::string gains_sha256;
  // --machine: the machine the design was checked against, written into
  // design.json ($.machine: path, sha256, values) for gmaw-codegen.
  std::optional<MachineDescription> machine;
  std::string machine_path;
  std::string machine_sha256;
};

nlohmann::ordered_json LoopAnalysisToJson(const LoopAnalysis& analysis);
nlohmann::ordered_json PhaseDesignToJson(const PhaseDesign& design,
                                         const controller::PhaseControllerConfig& coefficients);

nlohmann::ordered_json DesignToJson(const ControllerDesign& design,
                                    const DesignSources& sources);
nlohmann::ordered_json EvaluationToJson(const ControllerDesign& evaluation,
                                        const DesignSources& sources);

// A gain schedule's design.json (schedule_design.h): the design at the grid
// point nearest the family's centre at the top level, its verdict the
// schedule's (meets_spec false when any point, check between or the ramp
// misses, the message naming which), and
//   "schedule": { "variable", "unit", "interpolation", "grid",
//     "points": [ { "set_point", "model": {short_circuit, arc: {parameters}},
//                   "short_circuit", "arc": <PhaseDesignToJson>,
//                   "controller": <ControllerConfigToJson>,
//                   "closed_loop": { "didt_error": {short_circuit, arc}, "meets_spec" },
//                   "meets_spec", "message" }, ... ],
//     "between": [ { "set_point", "from", "to", "weight",
//                    "coefficients": { "short_circuit" | "arc": {Kp, b_i, a_d, b_d,
//                                      ramp_A_per_sample}, "arc_floor_current_A" },
//                    "short_circuit" | "arc": { "settling_time_s", "peak_sensitivity",
//                                               "stable", "meets_spec", "gains",
//                                               "peak_sensitivity_max" },
//                    "meets_spec", "message" }, ... ],
//     "ramp": { "from", "to", "duration_s", "didt_error_max": {short_circuit, arc},
//               "e_w_step_max_V", "e_w_step_max_at_changes_V", "gain_changes",
//               "meets_spec", "gain_change_effect_max_V",
//               "input": {sample_rate_Hz, time_constant_s, deadband},
//               "didt_tolerance", "target_didt_A_per_s", "windows": [...],
//               "plant_updates", "message" },
//     "meets_spec", "message" }
// (docs/INTERFACES.md, "Set-points").
nlohmann::ordered_json ScheduleToJson(const ScheduleDesign& schedule, double peak_sensitivity_max);
nlohmann::ordered_json ScheduleDesignToJson(const ScheduleDesign& schedule,
                                            const DesignSources& sources,
                                            double peak_sensitivity_max);
// The top-level design of a schedule: the centre point's, with the
// schedule's verdict.
ControllerDesign ScheduleTopLevelDesign(const ScheduleDesign& schedule);

// DesignToJson, written atomically.
void WriteDesignFile(const std::string& path, const ControllerDesign& design,
                     const DesignSources& sources);

// What a design.json gives back to a program that uses it.
struct DesignFile {
  SwitchedPidGains gains;
  ControllerConfig controller;
  bool meets_spec = false;
  std::string model_sha256;
  std::string spec_sha256;
};

// Throws InputError with the JSON path of a key the writer above does not
// write (and "description"), at the top level, in $.model, $.spec and in
// the phase objects, with the nearest known key ($.controller's keys:
// ControllerConfigFromJson; the gains': ReadPidGains; $.spec.values':
// ReadControlSpec).
void RejectUnknownDesignKeys(const JsonNode& root);

// Throws InputError with the file and JSON path of an unknown schema, a
// missing, malformed or unknown key.
DesignFile ReadDesignFile(const std::string& path);

}  // namespace gmaw
