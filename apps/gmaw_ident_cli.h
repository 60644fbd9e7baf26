#pragma once
// gmaw-ident LOG... --known L_H=1.8e-4,RL_ohm=0.016 -o M.json
//            [--validate LOG] [--report R.html] [--global] [--loss huber]
//            [--fit current+voltage] [--initial-current measured] [--quiet]
//            [--columns ...] [--units ...] [--rate-Hz R] [--e-w-V V]
//            [--accept-poor-fit] [--threshold-V 14.4]
//            [--set-point "6.5 m/min"] [--set-point "LOG=6.5 m/min"]...
//
// Identifies both phases of the switched circuit from the weld logs
// (identification_run.h) and writes model.json (gmaw-model/1); logs at
// several set-points give each operating point's model and the family
// between them (operating_point_identification.h).

#include <unistd.h>

#include <iostream>
#include <limits>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "gmaw/core/errors.h"
#include "gmaw/ident/identification_run.h"

namespace gmaw {

struct IdentToolOptions {
  std::vector<std::string> log_paths;
  std::string known;  // as given to --known, parsed by RunIdent
  std::string output_path;
  std::vector<std::string> validate_paths;
  std::string report_path;
  std::string columns;
  std::string units;
  double rate_Hz = 0;  // --rate-Hz
  double e_w_V = std::numeric_limits<double>::quiet_NaN();  // --e-w-V
  bool accept_poor_fit = false;
  bool quiet = false;
  std::vector<std::string> set_points;  // --set-point, as given
  IdentificationOptions identification;
};

inline void AddIdentOptions(CLI::App& app, IdentToolOptions& options) {
  app.description(
      "Identifies the switched circuit of the GMAW process (short circuit: R1, R2, C; "
      "arc: R_arc, E_ac) from weld logs by output-error fitting, with standard errors, "
      "95 % intervals and identifiability warnings, and writes model.json.");
  app.option_defaults()->always_capture_default();
  IdentificationOptions& id = options.identification;
  app.add_option("logs", options.log_paths, "weld logs (CSV) to fit, all at once")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--known", options.known,
                 "the source's known values, L_H=...,RL_ohm=... (SI units)")
      ->required();
  app.add_option("-o,--output", options.output_path, "model.json to write")->required();
  app.add_option("--validate", options.validate_paths,
                 "a log to score the model on, not fitted (repeatable)")
      ->check(CLI::ExistingFile);
  app.add_option("--report", options.report_path, "an HTML report to write");
  app.add_flag("--global", id.global_search,
               "run NLopt's CRS2 global search within physical bounds first");
  app.add_option_function<std::string>(
         "--loss",
         [&id](const std::string& name) {
           id.loss = name == "huber" ? ResidualLoss::kHuber : ResidualLoss::kSquared;
         },
         "squared (least squares) or huber (robust to current spikes)")
      ->check(CLI::IsMember({"squared", "huber"}))
      ->default_str("squared");
  app.add_option_function<std::string>(
         "--fit",
         [&id](const std::string& name) {
           id.outputs = name == "current+voltage" ? FitOutputs::kCurrentAndVoltage
                                                  : FitOutputs::kCurrent;
         },
         "current (the paper's criterion) or current+voltage (maximum likelihood of both)")
      ->check(CLI::IsMember({"current", "current+voltage"}))
      ->default_str("current");
  app.add_option_function<std::string>(
         "--initial-current",
         [&id](const std::string& name) {
           id.initial_current =
               name == "measured" ? InitialCurrent::kMeasured : InitialCurrent::kEstimated;
         },
         "estimated (a nuisance parameter per segment) or measured (the first sample)")
      ->check(CLI::IsMember({"estimated", "measured"}))
      ->default_str("estimated");
  app.add_option("--threshold-V", id.segmentation.threshold_V,
                 "joint voltage below which the wire is short-circuited")
      ->check(CLI::PositiveNumber);
  app.add_option("--exclude-after-switch-s", id.exclude_after_switch_s,
                 "time after each switch left out of the criterion")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--exclude-before-switch-s", id.exclude_before_switch_s,
                 "time before each switch left out of the criterion")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--min-segments", id.min_segments, "segments a phase needs")
      ->check(CLI::PositiveNumber);
  app.add_option("--max-iterations", id.max_iterations,
                 "Levenberg-Marquardt iterations before giving up")
      ->check(CLI::PositiveNumber);
  app.add_option("--columns", options.columns,
                 "column names as in the header: time=NAME,ew=NAME,iw=NAME,uarc=NAME");
  app.add_option("--units", options.units, "units of unsuffixed columns: time=ms,iw=kA,...");
  app.add_option("--rate-Hz", options.rate_Hz, "the sample rate, in [1000, 1e7] Hz: time is rebuilt from the sample index (for a time column with repeated values, or none)");
  app.add_option("--e-w-V", options.e_w_V, "a constant source voltage E_W, in (0, 200] V, for a log without an E_W column");
  app.add_flag("--accept-poor-fit", options.accept_poor_fit,
               "write model.json even when the fit is unusable (exit 3 otherwise), with "
               "the verdict recorded in it");
  app.add_option("--set-point", options.set_points,
                 "the set-point of every log without a `# set_point:` line (\"6.5 m/min\", "
                 "\"21.5 V\"), or of one log (\"LOG=6.5 m/min\"; repeatable); logs at several "
                 "set-points give a family of models");
  app.add_flag("--quiet", options.quiet, "no progress and no summary");
}

// The one call into the library; prints the summary unless --quiet.
inline int RunIdent(const IdentToolOptions& options) {
  IdentificationRequest request;
  request.log_paths = options.log_paths;
  request.known = ParseKnownValues(options.known);
  if (!options.columns.empty()) request.read.ParseColumnsFlag(options.columns);
  if (!options.units.empty()) request.read.ParseUnitsFlag(options.units);
  request.read.rate_Hz = options.rate_Hz;
  request.read.constant_source_voltage_V = options.e_w_V;
  request.read.check_welding_ranges = true;
  request.accept_poor_fit = options.accept_poor_fit;
  request.options = options.identification;
  request.model_path = options.output_path;
  request.validate_paths = options.validate_paths;
  request.report_path = options.report_path;
  request.set_points = options.set_points;
  if (!options.quiet && isatty(STDERR_FILENO)) {
    request.options.progress = [](const std::string& line) {
      std::cerr << "gmaw-ident: " << line << "\n";
    };
  }
  const IdentificationResult result = RunIdentification(request);
  if (!options.quiet) {
    std::cout << IdentificationSummaryText(result) << "-> " << options.output_path << "\n";
  }
  return kExitOk;
}

}  // namespace gmaw
