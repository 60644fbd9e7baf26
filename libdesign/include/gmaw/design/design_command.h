#pragma once
// What gmaw-design does, from file names to files written, so that the
// tool is a parser and one call:
//
//   gmaw-design --model M.json --spec S.json -o D.json [--report R.html] [--grid 4,7,10]
//   gmaw-design --model M.json --spec S.json --evaluate G.json [--json]
//   gmaw-design --from-logs LOG... --spec S.json [--model M.json] -o D.json
//
// --from-logs designs both PIDs by VRFT from open-loop weld logs
// (vrft_design.h), with no model. With --model the VRFT gains are judged
// as given gains are (EvaluateController: the discrete loop, the switched
// closed loop, the scenarios, the Monte Carlo), the model-based design is
// made beside them for comparison, and D.json is a gmaw-design/1 file with
// "method": "vrft" and a "vrft" section, which gmaw-codegen reads like any
// design. Without a model, D.json is a gmaw-vrft/1 file: the gains and
// what the data alone say of them (codegen refuses it: nothing verified
// them on a model of the machine).
//
// Designing writes D.json (design_file.h) and the report if asked, when
// the design meets its spec; a design that misses it writes nothing (the
// previous files stay as they were) unless allow_miss, which writes it
// with meets_spec false. Evaluating judges the gains of G.json
// (gmaw-gains/1) the same way and prints the verdict per phase, as text
// or, with --json, as a gmaw-evaluation/1 document on the output stream.
// The outputs are checked before anything is computed (output_files.h:
// none may be an input), and every output is formatted (the report's
// figures drawn) before all are committed together.

#include <iosfwd>
#include <string>

#include "gmaw/design/controller_design.h"
#include "gmaw/design/design_file.h"
#include "gmaw/design/schedule_design.h"
#include "gmaw/design/vrft_design.h"

namespace gmaw {

struct DesignCommandOptions {
  std::string model_path;
  std::string recorded_model_path;  // the model's path as design.json records it ("": model_path)
  std::string spec_path;
  // --machine: the machine the design is for (model/machine.h). Checked
  // before anything is designed: the spec's control rate and E_W limits
  // and the model's known L and R_L must be the machine's (InputError
  // naming both files otherwise); recorded in design.json.
  std::string machine_path;
  std::string output_path;    // -o: design.json (designing)
  std::string report_path;    // --report: HTML (optional)
  std::string evaluate_path;  // --evaluate: gains.json; evaluate instead
  bool json = false;          // --json: the evaluation as JSON
  bool allow_miss = false;    // --allow-miss: write a design that misses its spec
  ControllerDesignOptions design;
  // --from-logs: VRFT from these logs (the model, if given, verifies).
  std::vector<std::string> vrft_log_paths;
  VrftOptions vrft;
  LogReadOptions log_read;  // how the logs are read (--columns, --units)
  // --plan-experiment: print the PRBS that gives Kp to `precision`
  // (vrft_design.h PlanExperiment) and write nothing.
  bool plan_experiment = false;
  double precision = 0.01;
  // A model with "operating_points" (a family over the set-point) is
  // designed as a gain schedule (schedule_design.h) on `grid` (--grid;
  // empty: the family's logged set-points); InputError (exit 2) for a
  // grid on a model without a family, or one ScheduleGrid refuses. The
  // ramp reads the set-point as --machine's set_point_input says (its
  // defaults without a machine).
  std::vector<double> grid;
  ScheduleOptions schedule;  // its `design` is `design` above

  bool evaluating() const { return !evaluate_path.empty(); }
  bool from_logs() const { return !vrft_log_paths.empty(); }
  // Throws InputError unless either -o or --evaluate is given (not both),
  // --json only with --evaluate, a model unless --from-logs, and
  // --from-logs not with --evaluate.
  void Validate() const;
};

struct DesignCommandResult {
  ControllerDesign design;  // of a schedule: the top level (ScheduleTopLevelDesign)
  std::optional<ScheduleDesign> schedule;
  std::optional<VrftDesign> vrft;  // --from-logs
  std::optional<ExperimentPlan> plan;  // --plan-experiment
  DesignSources sources;
  bool outputs_written = false;  // false: a miss without allow_miss
};

// Throws InputError naming both files when the spec asks of the machine
// what it cannot give (MachineContradiction) or the model was identified
// with another source L and R_L than the machine's.
void CheckDesignInputsAgainstMachine(const MachineDescription& machine,
                                     const std::string& machine_path,
                                     const CircuitModel& model, const std::string& model_path,
                                     const ControlSpec& spec, const std::string& spec_path);

// Reads the inputs (InputError with the file and JSON path of anything
// wrong), designs or evaluates, writes the outputs atomically and prints
// the summary (or the evaluation's JSON) to `out`.
DesignCommandResult RunDesignCommand(const DesignCommandOptions& options,
                                     std::ostream& out);

}  // namespace gmaw
