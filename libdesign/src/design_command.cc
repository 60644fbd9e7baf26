#include "gmaw/design/design_command.h"

#include <ostream>

#include "gmaw/design/control_spec.h"
#include "gmaw/design/design_report.h"
#include "gmaw/core/errors.h"
#include "gmaw/core/file_io.h"
#include "gmaw/core/json_file.h"

namespace gmaw {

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
  DesignCommandResult result;
  DesignSources& sources = result.sources;
  const CircuitModel model = ReadCircuitModel(options.model_path);
  const ControlSpec spec = ReadControlSpec(options.spec_path);
  sources.model_path = options.model_path;
  sources.model_sha256 = Sha256OfFile(options.model_path);
  sources.spec_path = options.spec_path;
  sources.spec_sha256 = Sha256OfFile(options.spec_path);
  SwitchedPidGains gains;
  if (options.evaluating()) {
    gains = ReadGainsFile(options.evaluate_path);
    sources.gains_path = options.evaluate_path;
    sources.gains_sha256 = Sha256OfFile(options.evaluate_path);
  }
  result.design = options.evaluating()
                      ? EvaluateController(model, spec, gains, options.design)
                      : DesignController(model, spec, options.design);
  const ControllerDesign& design = result.design;
  // Everything is formatted (the report's figures drawn) before anything
  // is written, so that a failure leaves the previous outputs as they were.
  const std::string report =
      options.report_path.empty() ? "" : DesignReport(design, sources).Render();
  if (!options.evaluating()) {
    WriteFileAtomically(options.output_path, DumpJson(DesignToJson(design, sources)));
  }
  if (!options.report_path.empty()) WriteFileAtomically(options.report_path, report);
  if (options.evaluating() && options.json) {
    out << DumpJson(EvaluationToJson(design, sources));
  } else {
    out << design.message << "\n";
  }
  return result;
}

}  // namespace gmaw
