#pragma once
// The whole loop of a current-control engineer, as one library call: from
// weld logs to a rebuilt firmware, with the evidence of every step in one
// report.
//
//   1. measure    gmaw-metrics on the given logs (the process as recorded)
//   2. identify   gmaw-ident: logs -> model.json
//   3. design     gmaw-design: model.json + spec -> design.json
//   4. codegen    gmaw-codegen: design.json -> generated/gain_table.hpp
//   5. firmware   the firmware tree built with arm-none-eabi-gcc:
//                 gmaw_fw.elf/.bin/.hex, map and size report
//   6. simulate   the identified model in open loop at the logs' mean E_W and
//                 in the switched closed loop under the new firmware table,
//                 both switched by the coupled metal transfer calibrated at
//                 that E_W (metal_transfer.h), so that the closed loop's
//                 phase times show the controller's effect; their metrics
//                 side by side (the paper's tables 7 and 9)
//   7. report     report.html
//
// Every output is made in a staging folder inside the output folder and
// moved into place only when all steps have succeeded; the firmware is
// generated and built in a copy of the firmware tree, and the new header
// is written into the user's tree last. A step that fails stops the run
// with its own message and exit status and leaves every previous output,
// and the firmware tree, as they were.

#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "gmaw/model/circuit_model.h"
#include "gmaw/model/machine.h"
#include "gmaw/log/weld_log.h"

namespace gmaw {

// Where the shipped data (data/) and the firmware template are: the
// share/gmaw beside the running executable's bin/ (an installed tree,
// whatever its prefix), else the install prefix the build was configured
// with, else the source tree this build came from; GMAW_DATA_DIR overrides.
std::string DefaultDataDir();

struct PipelineOptions {
  std::vector<std::string> log_paths;  // default: <data>/openloop-paper.csv
  LogReadOptions log_options;          // --columns, --units
  // L and R_L of the source and its cable: the logs cannot tell them, so
  // they are the user's to give with their own logs (ApplyDefaults throws
  // InputError without them); the sample log's are its model's
  // (<data>/model-paper.json).
  std::optional<SourceParameters> known;
  // --set-point: "6.5 m/min" for every log without a `# set_point:` line,
  // "LOG=6.5 m/min" for one log. Logs at two or more set-points are
  // identified per operating point and as a family (model.json's
  // "operating_points"), and the design is a gain schedule over it, which
  // the firmware interpolates (docs/INTERFACES.md, "Set-points").
  std::vector<std::string> set_points;
  std::string spec_path;               // default: <data>/spec-paper.json
  // machine.json (gmaw/model/machine.h): the source's L and R_L when
  // `known` is not given (both given, they must agree), the converter,
  // rates, ADC scaling and trip the design is checked against and the
  // firmware is built for. Checked against the spec by ApplyDefaults,
  // before any step. Default: <data>/machine-paper.json with the sample
  // log, none with the user's logs (the firmware template's board).
  std::string machine_path;
  std::optional<MachineDescription> machine;  // read by ApplyDefaults
  // The firmware tree the gain table is written into and built. Default:
  // the source tree's firmware_template when run from a build tree; for an
  // installed gmaw, whose share/gmaw is package data never written, a copy
  // of the installed template in <output_dir>/firmware.
  std::string firmware_dir;
  std::string firmware_template_dir;  // set by ApplyDefaults when firmware_dir is such a copy
  std::string output_dir = "out";
  // The closed-loop verification: simulated seconds and seed.
  double closed_loop_duration_s = 1.0;
  std::uint64_t seed = 1;
  // The design (controller_design.h): --robust takes the minimax gains
  // over the spec's scenarios for both phases; by default the robust design
  // is taken for a phase whose nominal design fails a scenario (an
  // undetermined parameter at its bound, a margin too thin for the
  // converter's lag); --nominal-only never goes robust.
  bool robust = false;
  bool robust_fallback = true;
  // --method vrft: the gains by VRFT from the logs themselves (they must be
  // excited: a PRBS or multisine E_W), judged on the identified model as
  // given gains are (gmaw-design --from-logs --model).
  bool vrft = false;
  // Go on to codegen and firmware with a design that misses its spec.
  bool allow_miss = false;
  bool quiet = false;

  // Fills the defaults that depend on where the data are and reads the
  // machine; throws InputError when logs are given without the known L
  // and R_L (from --known or the machine), when --known contradicts the
  // machine, or when the spec asks what the machine cannot give.
  void ApplyDefaults();
  // False, with the reason, for an empty output folder or non-positive
  // durations.
  bool IsValid(std::string* error) const;
};

struct PipelineStep {
  std::string name;     // "identify", "design", ...
  int exit_status = 0;  // INTERFACES.md: 0, 1, 2 or 3
  std::string message;  // the step's own words
  double elapsed_s = 0;
};

struct PipelineSummary {
  std::vector<PipelineStep> steps;  // those that ran, the failed one last
  std::vector<std::string> outputs; // files put in place
  int exit_status = 0;
  double elapsed_s = 0;
  bool ok() const { return exit_status == 0; }
};

// Runs the steps in order, printing a line per step to `progress`.
// Throws std::invalid_argument for options that are not IsValid; every
// other failure is a failed step in the summary.
PipelineSummary RunPipeline(PipelineOptions options, std::ostream& progress);

}  // namespace gmaw
