#include "gmaw/design/design_command.h"

#include <cmath>
#include <cstdio>
#include <ostream>

#include "gmaw/design/control_spec.h"
#include "gmaw/design/design_report.h"
#include "gmaw/design/plant_transfer_function.h"
#include "gmaw/model/operating_points.h"
#include "gmaw/core/errors.h"
#include "gmaw/core/file_io.h"
#include "gmaw/core/output_files.h"
#include "gmaw/core/json_file.h"
#include "gmaw/core/output_manifest.h"

namespace gmaw {

namespace {

// The spec's half of CheckDesignInputsAgainstMachine: what it asks of the
// machine (MachineContradiction), named with both files.
void CheckSpecAgainstMachine(const MachineDescription& machine, const std::string& machine_path,
                             const ControlSpec& spec, const std::string& spec_path) {
  const std::string contradiction = MachineContradiction(
      machine, spec.control_rate_Hz, spec.e_w_min_V, spec.e_w_max_V);
  if (!contradiction.empty()) {
    throw InputError(spec_path + " and " + machine_path + ": " + contradiction);
  }
}

}  // namespace

void CheckDesignInputsAgainstMachine(const MachineDescription& machine,
                                     const std::string& machine_path,
                                     const CircuitModel& model, const std::string& model_path,
                                     const ControlSpec& spec, const std::string& spec_path) {
  CheckSpecAgainstMachine(machine, machine_path, spec, spec_path);
  if (!IsMachineSource(machine, model.known)) {
    char message[300];
    std::snprintf(message, sizeof message,
                  ": the model's known L_H = %g H, RL_ohm = %g ohm are not the machine's "
                  "source L_H = %g H, RL_ohm = %g ohm: identify with the machine's values "
                  "(gmaw-ident --known, or the pipeline's --machine)",
                  model.known.L_H, model.known.RL_ohm, machine.source.L_H,
                  machine.source.RL_ohm);
    throw InputError(model_path + " and " + machine_path + message);
  }
}

void DesignCommandOptions::Validate() const {
  if (plan_experiment) {
    if (!from_logs())
      throw InputError("gmaw-design: --plan-experiment needs --from-logs LOG... (the logs at hand)");
    return;
  }
  if (evaluating() == !output_path.empty()) {
    throw InputError(
        "gmaw-design: give either -o D.json (design) or --evaluate G.json "
        "(judge given gains), not both");
  }
  if (json && !evaluating()) {
    throw InputError("gmaw-design: --json applies to --evaluate only");
  }
  if (from_logs() && evaluating()) {
    throw InputError("gmaw-design: --from-logs designs; --evaluate judges given gains: not both");
  }
  if (model_path.empty() && !from_logs()) {
    throw InputError("gmaw-design: --model M.json is required (or --from-logs LOG... for VRFT)");
  }
}

namespace {

// "vrft (instrumental-variables)" and the like: the method a phase's
// gains came from.
std::string VrftMethod(const VrftOptions& options) {
  return std::string("vrft (") + VrftEstimatorName(options.estimator) + ")";
}

// --from-logs's logs, as the options read them, E_W required.
std::vector<WeldLog> ReadVrftLogs(const DesignCommandOptions& options) {
  LogReadOptions read = options.log_read;
  read.require_source_voltage = true;
  std::vector<WeldLog> logs;
  for (const std::string& path : options.vrft_log_paths) logs.push_back(ReadWeldLog(path, read));
  return logs;
}

DesignCommandResult RunVrftDesignCommand(const DesignCommandOptions& options,
                                         std::ostream& out) {
  if (options.plan_experiment) {
    const ControlSpec spec = ReadControlSpec(options.spec_path);
    const std::vector<WeldLog> logs = ReadVrftLogs(options);
    DesignCommandResult result;
    result.vrft = DesignVrft(VrftSegmentsFromLogs(logs, spec), spec, options.vrft);
    result.plan = PlanExperiment(logs, *result.vrft, options.precision);
    result.design.meets_spec = true;
    out << result.plan->message << "\n";
    return result;
  }
  std::vector<std::string> inputs = {options.spec_path};
  for (const std::string& log : options.vrft_log_paths) inputs.push_back(log);
  if (!options.model_path.empty()) inputs.push_back(options.model_path);
  if (!options.machine_path.empty()) inputs.push_back(options.machine_path);
  OutputFiles outputs(inputs);
  outputs.Declare(options.output_path);
  if (!options.report_path.empty()) outputs.Declare(options.report_path);
  DesignCommandResult result;
  DesignSources& sources = result.sources;
  const ControlSpec spec = ReadControlSpec(options.spec_path);
  sources.spec_path = options.spec_path;
  sources.spec_sha256 = Sha256OfFile(options.spec_path);
  std::optional<CircuitModel> model;
  if (!options.model_path.empty()) {
    CheckAgainstOutputManifest(options.model_path);
    model = ReadCircuitModel(options.model_path);
    sources.model_path =
        options.recorded_model_path.empty() ? options.model_path : options.recorded_model_path;
    sources.model_sha256 = Sha256OfFile(options.model_path);
  }
  if (!options.machine_path.empty()) {
    sources.machine = ReadMachineDescription(options.machine_path);
    sources.machine_path = options.machine_path;
    sources.machine_sha256 = Sha256OfFile(options.machine_path);
    if (model) {
      CheckDesignInputsAgainstMachine(*sources.machine, options.machine_path, *model,
                                      options.model_path, spec, options.spec_path);
    } else {
      CheckSpecAgainstMachine(*sources.machine, options.machine_path, spec, options.spec_path);
    }
  }
  const std::vector<WeldLog> logs = ReadVrftLogs(options);
  result.vrft = DesignVrft(VrftSegmentsFromLogs(logs, spec), spec, options.vrft);
  const VrftDesign& vrft = *result.vrft;

  std::string json, report;
  if (model) {
    ControllerDesignOptions design_options = options.design;
    design_options.uncertainty = ReadModelUncertainty(options.model_path);
    result.design = EvaluateController(*model, spec, vrft.gains(), design_options);
    ControllerDesign& design = result.design;
    design.short_circuit.method = VrftMethod(options.vrft);
    design.arc.method = VrftMethod(options.vrft);
    design.meets_spec = design.meets_spec && vrft.meets_spec;
    design.message = vrft.message + "\n" + design.message;
    const ControllerDesign model_based = DesignController(*model, spec, design_options);
    nlohmann::ordered_json document = DesignToJson(design, sources);
    document["method"] = "vrft";
    document["vrft"] = VrftDesignToJson(vrft);
    for (Phase phase : {Phase::kShortCircuit, Phase::kArc}) {
      auto& beside = document["vrft"]["model_based"][PhaseKey(phase)];
      beside["gains"] = PidGainsToJson(model_based.phase(phase).gains);
      beside["meets_spec"] = model_based.phase(phase).meets_spec;
    }
    json = DumpJson(document);
    if (!options.report_path.empty()) {
      HtmlReport html = DesignReport(design, sources);
      AddVrftSection(html, vrft, &design, &model_based);
      report = html.Render();
    }
  } else {
    result.design.spec = spec;
    result.design.meets_spec = vrft.meets_spec;
    result.design.message = vrft.message;
    nlohmann::ordered_json document;
    document["schema"] = "gmaw-vrft/1";
    document["generator"] = std::string("gmaw-design ") + GMAW_VERSION;
    document["spec"]["path"] = sources.spec_path;
    document["spec"]["sha256"] = sources.spec_sha256;
    document["spec"]["values"] = ControlSpecToJson(spec);
    document["method"] = "vrft";
    for (Phase phase : {Phase::kShortCircuit, Phase::kArc})
      document[PhaseKey(phase)]["gains"] = PidGainsToJson(vrft.phase(phase).gains);
    document["vrft"] = VrftDesignToJson(vrft);
    document["meets_spec"] = vrft.meets_spec;
    document["message"] = vrft.message;
    json = DumpJson(document);
    if (!options.report_path.empty()) {
      HtmlReport html("gmaw-design: VRFT from " + std::to_string(logs.size()) + " log(s)");
      AddVrftSection(html, vrft, nullptr, nullptr);
      report = html.Render();
    }
  }
  outputs.Stage(options.output_path, json);
  if (!options.report_path.empty()) outputs.Stage(options.report_path, report);
  result.outputs_written = result.design.meets_spec || options.allow_miss;
  if (result.outputs_written) outputs.Commit();
  out << result.design.message << "\n";
  return result;
}

}  // namespace

DesignCommandResult RunDesignCommand(const DesignCommandOptions& options,
                                     std::ostream& out) {
  options.Validate();
  if (options.from_logs()) return RunVrftDesignCommand(options, out);
  // The outputs are checked before any work: none may be an input.
  std::vector<std::string> inputs = {options.model_path, options.spec_path};
  if (options.evaluating()) inputs.push_back(options.evaluate_path);
  if (!options.machine_path.empty()) inputs.push_back(options.machine_path);
  OutputFiles outputs(inputs);
  if (!options.evaluating()) outputs.Declare(options.output_path);
  if (!options.report_path.empty()) outputs.Declare(options.report_path);
  DesignCommandResult result;
  DesignSources& sources = result.sources;
  // A model or gains file from a pipeline's output folder must be of the
  // run the folder's manifest lists (output_manifest.h).
  CheckAgainstOutputManifest(options.model_path);
  if (options.evaluating()) CheckAgainstOutputManifest(options.evaluate_path);
  // A model over the set-point (model.json's "operating_points") is
  // designed as a gain schedule; its top-level model is the family at its
  // centre (operating_points.h), what an unscheduled design is made on.
  const std::optional<ModelFamily> family = ReadModelFamily(options.model_path);
  const CircuitModel model =
      family ? family->At(family->centre()) : ReadCircuitModel(options.model_path);
  const ControlSpec spec = ReadControlSpec(options.spec_path);
  if (!options.machine_path.empty()) {
    sources.machine = ReadMachineDescription(options.machine_path);
    sources.machine_path = options.machine_path;
    sources.machine_sha256 = Sha256OfFile(options.machine_path);
    CheckDesignInputsAgainstMachine(*sources.machine, options.machine_path, model,
                                    options.model_path, spec, options.spec_path);
  }
  sources.model_path =
      options.recorded_model_path.empty() ? options.model_path : options.recorded_model_path;
  sources.model_sha256 = Sha256OfFile(options.model_path);
  sources.spec_path = options.spec_path;
  sources.spec_sha256 = Sha256OfFile(options.spec_path);
  SwitchedPidGains gains;
  if (options.evaluating()) {
    gains = ReadGainsFile(options.evaluate_path);
    sources.gains_path = options.evaluate_path;
    sources.gains_sha256 = Sha256OfFile(options.evaluate_path);
  }
  if (!options.grid.empty() && !family) {
    throw InputError("--grid: " + options.model_path +
                     " has no \"operating_points\" (a model at one set-point): no schedule "
                     "to design");
  }
  if (family && !options.evaluating()) {
    ScheduleOptions schedule_options = options.schedule;
    schedule_options.design = options.design;
    // The ramp reads the set-point as the machine's input does.
    if (sources.machine) {
      schedule_options.input = SetPointInputOptions::FromMachine(sources.machine->set_point_input);
    }
    const std::vector<double> grid = ScheduleGrid(
        *family, options.grid,
        options.grid.empty() ? options.model_path + ": $.operating_points.points" : "--grid");
    result.schedule = DesignSchedule(*family, spec, grid, schedule_options);
    const ScheduleDesign& schedule = *result.schedule;
    result.design = ScheduleTopLevelDesign(schedule);
    const double ms_max = schedule_options.design.pid.max_peak_sensitivity;
    std::string report;
    if (!options.report_path.empty()) {
      HtmlReport html = DesignReport(result.design, sources);
      AddScheduleSection(html, schedule);
      report = html.Render();
    }
    outputs.Stage(options.output_path,
                  DumpJson(ScheduleDesignToJson(schedule, sources, ms_max)));
    if (!options.report_path.empty()) outputs.Stage(options.report_path, report);
    result.outputs_written = result.design.meets_spec || options.allow_miss;
    if (result.outputs_written) outputs.Commit();
    out << result.design.message << "\n";
    return result;
  }
  // The identification's intervals, for the scenarios (design_scenarios.h).
  ControllerDesignOptions design_options = options.design;
  design_options.uncertainty = ReadModelUncertainty(options.model_path);
  result.design = options.evaluating()
                      ? EvaluateController(model, spec, gains, design_options)
                      : DesignController(model, spec, design_options);
  const ControllerDesign& design = result.design;
  // Everything is formatted (the report's figures drawn) before anything
  // is written, so that a failure leaves the previous outputs as they were;
  // a design that misses its spec is a failure too, unless allowed.
  const std::string report =
      options.report_path.empty() ? "" : DesignReport(design, sources).Render();
  if (!options.evaluating()) {
    outputs.Stage(options.output_path, DumpJson(DesignToJson(design, sources)));
  }
  if (!options.report_path.empty()) outputs.Stage(options.report_path, report);
  result.outputs_written = design.meets_spec || options.allow_miss;
  if (result.outputs_written) outputs.Commit();
  if (options.evaluating() && options.json) {
    out << DumpJson(EvaluationToJson(design, sources));
  } else {
    out << design.message << "\n";
  }
  return result;
}

}  // namespace gmaw
