#pragma once
// gmaw-design --model M.json --spec S.json [--machine MC.json] -o D.json [--report R.html]
//             [--robust | --nominal-only] [--allow-miss] [--grid 4,7,10]
// gmaw-design --model M.json --spec S.json --evaluate G.json [--json] [--report R.html]
// gmaw-design --from-logs LOG... --spec S.json [--model M.json] -o D.json [--report R.html]
// gmaw-design --from-logs LOG... --spec S.json --plan-experiment [--precision 0.01]
//             [--estimator output-error|instrumental-variables|least-squares]
//
// Designs the switched PID (one per phase) by root locus, verifies it in
// discrete time as the firmware runs it and in the switched closed loop,
// and writes design.json (design_command.h); or judges given gains the
// same way. Exit status: 0 done; 2 bad usage or input (the file and JSON
// path named); 3 the design or the given gains miss the spec (nothing is
// written: the previous design.json and report stay as they were), unless
// --allow-miss, which writes the design with meets_spec false. A model
// with "operating_points" is designed as a gain schedule (schedule_design.h)
// on its logged set-points or --grid; it misses when any grid point, any
// check between them or the set-point ramp does (exit 3).

#include <iostream>
#include <map>

#include <CLI/CLI.hpp>

#include "gmaw/design/design_command.h"
#include "gmaw/core/errors.h"

namespace gmaw {

struct DesignToolOptions {
  DesignCommandOptions command;
  bool allow_miss = false;
};

inline void AddDesignOptions(CLI::App& app, DesignToolOptions& options) {
  app.description(
      "Designs one PID per welding phase (short circuit, arc) by root locus, verifies it "
      "at the control rate with the computation delay and in the switched closed loop, "
      "and writes design.json; or judges given gains (--evaluate) the same way.");
  DesignCommandOptions& c = options.command;
  app.add_option("--model", c.model_path,
                 "model.json (gmaw-model/1); with --from-logs optional: it verifies the VRFT "
                 "gains")
      ->check(CLI::ExistingFile);
  app.add_option("--spec", c.spec_path, "spec.json (gmaw-spec/1)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--machine", c.machine_path,
                 "machine.json (gmaw-machine/1): the spec's control rate and E_W limits and the "
                 "model's L and R_L must be the machine's; recorded in design.json for codegen")
      ->check(CLI::ExistingFile);
  auto* output = app.add_option("-o,--output", c.output_path, "design.json to write");
  auto* evaluate =
      app.add_option("--evaluate", c.evaluate_path,
                     "gains.json (gmaw-gains/1) to judge instead of designing")
          ->check(CLI::ExistingFile);
  output->excludes(evaluate);
  app.add_option("--from-logs", c.vrft_log_paths,
                 "open-loop weld logs (E_W excited, e.g. a PRBS): design both PIDs by VRFT from "
                 "them, with no model (docs/vrft.md)")
      ->check(CLI::ExistingFile)
      ->excludes(evaluate);
  app.add_flag("--plan-experiment", c.plan_experiment,
               "with --from-logs: say what PRBS (amplitude, clock, length) would give Kp to "
               "--precision, from the VRFT estimate's covariance on these logs; writes nothing")
      ->excludes(evaluate)
      ->excludes(output);
  app.add_option("--precision", c.precision,
                 "with --plan-experiment: the relative standard error asked of Kp (default 0.01)")
      ->check(CLI::Range(1e-6, 0.999));
  app.add_option("--vrft-max-delay", c.vrft.max_auxiliary_delay,
                 "with --from-logs: the longest E_W -> current delay, in samples, the data's "
                 "auxiliary model may find and the reference model then carries (default 1: "
                 "the zero-order hold; more for a converter or sensor lag)")
      ->check(CLI::Range(1, 8));
  app.add_option("--estimator", c.vrft.estimator,
                 "with --from-logs: output-error (default: the VRFT criterion on the current "
                 "simulated by an output-error model of the logs, consistent with the "
                 "current's noise and of the least variance), instrumental-variables "
                 "(consistent, some ten times the variance) or least-squares (biased by the "
                 "noise: a design whose Kp is off by more than 10 % is refused, exit 3)")
      ->transform(CLI::CheckedTransformer(
          std::map<std::string, VrftEstimator>{
              {"output-error", VrftEstimator::kOutputError},
              {"instrumental-variables", VrftEstimator::kInstrumentalVariables},
              {"least-squares", VrftEstimator::kLeastSquares}},
          CLI::ignore_case));
  app.add_flag("--json", c.json, "with --evaluate: the verdict as JSON (gmaw-evaluation/1)")
      ->needs(evaluate);
  app.add_option("--grid", c.grid,
                 "with a model over the set-point (\"operating_points\"): the gain schedule's "
                 "grid, e.g. 4,5.5,7,10 (ascending, inside the family's range; default: the "
                 "logged set-points)")
      ->delimiter(',')
      ->excludes(evaluate);
  app.add_option("--report", c.report_path, "also write an HTML report with the figures");
  app.add_flag("--allow-miss", options.allow_miss,
               "write the design and exit 0 even if it (or the given gains) misses the spec");
  auto* robust =
      app.add_flag("--robust", c.design.robust,
                   "choose each phase's gains by their worst case over the spec's scenarios "
                   "(unmodelled delay and lags, the cable's L, the model's intervals; NLopt "
                   "minimax from the nominal design), the nominal design kept beside them in "
                   "design.json and the report; by default only a phase whose nominal gains "
                   "fail a scenario is designed so")
          ->excludes(evaluate);
  app.add_flag("--nominal-only", [&c](std::int64_t) { c.design.robust_fallback = false; },
               "never the robust design: a nominal design that fails a scenario is a miss")
      ->excludes(robust);
  app.add_flag("--no-robustness", [&c](std::int64_t) { c.design.assess_robustness = false; },
               "skip the Monte Carlo over perturbed models");
}

inline int DesignExitStatus(const DesignCommandResult& result, bool allow_miss) {
  return result.design.meets_spec || allow_miss ? kExitOk : kExitUnusableResult;
}

inline int RunDesign(DesignToolOptions options) {
  options.command.allow_miss = options.allow_miss;
  const DesignCommandResult result = RunDesignCommand(options.command, std::cout);
  const int status = DesignExitStatus(result, options.allow_miss);
  if (status != kExitOk) {
    std::cerr << "gmaw-design: result not usable: the "
              << (options.command.evaluating() ? "given gains miss" : "design misses")
              << " the spec (meets_spec false); nothing written\n";
  }
  return status;
}

}  // namespace gmaw
