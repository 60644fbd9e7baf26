#include "gmaw/design/design_command.h"

#include <cmath>
#include <cstdio>
#include <ostream>

#include "gmaw/design/control_spec.h"
#include "gmaw/design/design_report.h"
#include "gmaw/core/errors.h"
#include "gmaw/core/file_io.h"
#include "gmaw/core/output_files.h"
#include "gmaw/core/json_file.h"
#include "gmaw/core/output_manifest.h"

namespace gmaw {

void CheckDesignInputsAgainstMachine(const MachineDescription& machine,
                                     const std::string& machine_path,
                                     const CircuitModel& model, const std::string& model_path,
                                     const ControlSpec& spec, const std::string& spec_path) {
  const std::string contradiction = MachineContradiction(
      machine, spec.control_rate_Hz, spec.e_w_min_V, spec.e_w_max_V);
  if (!contradiction.empty()) {
    throw InputError(spec_path + " and " + machine_path + ": " + contradiction);
  }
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
  if (evaluating() == !output_path.empty()) {
    throw InputError(
        "gmaw-design: give either -o D.json (design) or --evaluate G.json "
        "(judge given gains), not both");
  }
  if (json && !evaluating()) {
    throw InputError("gmaw-design: --json applies to --evaluate only");
  }
}

DesignCommandResult RunDesignCommand(const DesignCommandOptions& options,
                                     std::ostream& out) {
  options.Validate();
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
  const CircuitModel model = ReadCircuitModel(options.model_path);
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
