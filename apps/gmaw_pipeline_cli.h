#pragma once
// gmaw-pipeline [LOG... (--known L_H=1.8e-4,RL_ohm=0.016 | --machine MC.json)] [--spec S.json]
//               [--firmware DIR] [-o OUT] [--allow-miss] [--quiet]
//
// The main job: identify, design, generate the gain table, rebuild the
// firmware, verify in the switched closed loop, and write one report
// (pipeline.h). With no LOG, the sample log shipped in data/.

#include <iostream>
#include <limits>
#include <string>

#include <map>

#include <CLI/CLI.hpp>

#include "gmaw/pipeline/pipeline.h"
#include "gmaw/ident/identification_run.h"
#include "gmaw/core/errors.h"

namespace gmaw {

struct PipelineCommandOptions {
  PipelineOptions pipeline;
  std::string known;    // "L_H=...,RL_ohm=..."
  std::string columns;  // --columns
  std::string units;    // --units
  double rate_Hz = 0;   // --rate-Hz
  double e_w_V = std::numeric_limits<double>::quiet_NaN();  // --e-w-V
};

inline void AddPipelineOptions(CLI::App& app, PipelineCommandOptions& options) {
  app.description(
      "From weld logs to a rebuilt firmware: identifies the switched circuit model, designs "
      "the switched PID, writes the firmware's gain table, builds the firmware, verifies the "
      "design in the switched closed loop and writes everything, with report.html, into the "
      "output folder. With no LOG, runs on the sample log in data/.");
  app.add_option("LOG", options.pipeline.log_paths, "weld logs (CSV) with t, e_w, i_w, u_arc")
      ->check(CLI::ExistingFile);
  app.add_option("--known", options.known,
                 "the source's L and R_L (with its cable), e.g. L_H=1.8e-4,RL_ohm=0.016: "
                 "required with your own logs (the sample log's are its model's)");
  app.add_option("--set-point", options.pipeline.set_points,
                 "the set-point of the logs without a `# set_point:` line (\"6.5 m/min\", or "
                 "\"21.5 V\"), or of one log (\"LOG=6.5 m/min\"); repeatable. Logs at two or more "
                 "set-points give a model family and a gain schedule over it");
  app.add_option("--spec", options.pipeline.spec_path, "spec.json (default: data/spec-paper.json)")
      ->check(CLI::ExistingFile);
  app.add_option("--machine", options.pipeline.machine_path,
                 "machine.json (gmaw-machine/1): the source's L and R_L, the converter, rates, "
                 "ADC scaling and trip, checked against the spec before any step (default with "
                 "the sample log: data/machine-paper.json)")
      ->check(CLI::ExistingFile);
  app.add_option("--firmware", options.pipeline.firmware_dir,
                 "firmware tree to write the gain table into and build (default: this source "
                 "tree's firmware_template; installed: a copy of the template in OUT/firmware)")
      ->check(CLI::ExistingDirectory);
  app.add_option("-o,--output", options.pipeline.output_dir, "output folder")
      ->capture_default_str();
  app.add_option("--columns", options.columns, "column names: time=NAME,ew=NAME,iw=NAME,uarc=NAME");
  app.add_option("--units", options.units, "units where names carry none: time=ms,iw=kA");
  app.add_option("--rate-Hz", options.rate_Hz, "the sample rate, in [1000, 1e7] Hz: time is rebuilt from the sample index (for a time column with repeated values, or none)");
  app.add_option("--e-w-V", options.e_w_V, "a constant source voltage E_W, in (0, 200] V, for a log without an E_W column");
  app.add_option("--closed-loop-s", options.pipeline.closed_loop_duration_s,
                 "simulated seconds of the closed-loop verification")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--seed", options.pipeline.seed, "seed of the simulations")->capture_default_str();
  auto* robust = app.add_flag(
      "--robust", options.pipeline.robust,
      "design each phase's gains by their worst case over the spec's scenarios (gmaw-design "
      "--robust); by default only for a phase whose nominal gains fail a scenario");
  app.add_option("--method", options.pipeline.vrft,
                 "model (default): design on the identified model by root locus; vrft: tune the "
                 "PIDs from the logs themselves by VRFT (the logs' E_W must be excited), judged "
                 "on the identified model")
      ->transform(CLI::CheckedTransformer(std::map<std::string, bool>{{"model", false},
                                                                      {"vrft", true}},
                                          CLI::ignore_case))
      ->excludes(robust);
  app.add_flag("--nominal-only", [&options](std::int64_t) { options.pipeline.robust_fallback = false; },
               "never take the robust design: a nominal design that misses stops the run")
      ->excludes(robust);
  app.add_flag("--allow-miss", options.pipeline.allow_miss,
               "go on to codegen and firmware with a design that misses its spec");
  app.add_flag("--quiet", options.pipeline.quiet, "print only failures");
}

inline int RunPipelineCommand(PipelineCommandOptions options) {
  if (!options.known.empty()) options.pipeline.known = ParseKnownValues(options.known);
  if (!options.columns.empty()) options.pipeline.log_options.ParseColumnsFlag(options.columns);
  if (!options.units.empty()) options.pipeline.log_options.ParseUnitsFlag(options.units);
  options.pipeline.log_options.rate_Hz = options.rate_Hz;
  options.pipeline.log_options.constant_source_voltage_V = options.e_w_V;
  options.pipeline.log_options.check_welding_ranges = true;
  const PipelineSummary summary = RunPipeline(options.pipeline, std::cerr);
  if (!summary.ok()) {
    const PipelineStep& failed = summary.steps.back();
    std::cerr << "gmaw-pipeline: stopped at '" << failed.name << "' (exit " << summary.exit_status
              << "); the previous outputs in " << options.pipeline.output_dir
              << " are as they were\n";
    return summary.exit_status;
  }
  if (!options.pipeline.quiet) {
    std::cout << "gmaw-pipeline: done in " << summary.elapsed_s << " s; wrote:\n";
    for (const std::string& output : summary.outputs) std::cout << "  " << output << "\n";
  }
  return kExitOk;
}

}  // namespace gmaw
