#pragma once
// gmaw-codegen --design D.json [--firmware DIR] [--machine MC.json] [--allow-miss] [--check]
//              [--excitation prbs --e-w-V 21.1 --amplitude-V 3 --band-low-Hz 20
//               --band-high-Hz 14000 --duration-s 2 --seed 1]
//
// --excitation prbs writes the excitation build's table: the firmware then
// applies that PRBS open loop at the design's control rate, its controller
// off and its trips armed (prbs_excitation.h), and its log is what
// gmaw-design --from-logs reads; the options are gmaw-sim's, and give the
// same E_W to the bit.
//
// Writes DIR/generated/gain_table.hpp from the design (DIR: the firmware
// template of this source tree), with the design's gain schedule
// ($.schedule) when it has one. Exit status: 0 written, unchanged or (with
// --check) up to date; 2 bad usage or input (among them a schedule point
// whose controller is not what its gains make under the spec, or differs
// from $.controller outside the scheduled fields); 3 the design was refused
// (it or its schedule missed the spec without --allow-miss, the message
// naming the point or check, or it needs more duty than the converter
// gives) or, with --check, the header does not match the design.

#include <iostream>

#include <CLI/CLI.hpp>

#include "gmaw/codegen/gain_table_codegen.h"
#include "gmaw/core/errors.h"

namespace gmaw {

inline void AddCodegenOptions(CLI::App& app, CodegenOptions& options) {
  app.description(
      "Writes the firmware's gain table (generated/gain_table.hpp) from a design.json, "
      "rendered from the firmware tree's templates/gain_table.hpp.in.");
  app.add_option("--design", options.design_path, "design.json (gmaw-design/1)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--firmware", options.firmware_dir,
                 "firmware tree holding templates/ and generated/")
      ->check(CLI::ExistingDirectory)
      ->capture_default_str();
  app.add_option("--machine", options.machine_path,
                 "machine.json (gmaw-machine/1) whose board and converter the header is for "
                 "(default: the design's machine, else the template's board)")
      ->check(CLI::ExistingFile);
  app.add_flag("--allow-miss", options.allow_miss,
               "write the table even if the design (or its gain schedule) misses its spec");
  app.add_flag("--check", options.check,
               "write nothing; exit 3 unless the header in the tree matches the design");
  ExcitationRequest& x = options.excitation;
  auto* kind = app.add_option("--excitation", options.excitation_kind,
                              "prbs: the excitation build (open loop, the controller off) "
                              "instead of the controller")
                   ->check(CLI::IsMember({"prbs"}))
                   ->group("Excitation build");
  app.add_option("--e-w-V", x.options.e_w_V, "E_0, the operating point")
      ->needs(kind)->group("Excitation build")->capture_default_str();
  app.add_option("--amplitude-V", x.options.amplitude_V, "E_W = E_0 +/- this")
      ->needs(kind)->group("Excitation build")->capture_default_str();
  app.add_option("--band-low-Hz", x.options.band_low_Hz, "lowest excited frequency")
      ->needs(kind)->group("Excitation build")->capture_default_str();
  app.add_option("--band-high-Hz", x.options.band_high_Hz,
                 "highest excited frequency (sets the clock)")
      ->needs(kind)->group("Excitation build")->capture_default_str();
  app.add_option("--duration-s", x.duration_s, "length of the experiment")
      ->needs(kind)->group("Excitation build")->capture_default_str();
  app.add_option("--seed", x.seed, "the register's initial state, as gmaw-sim --seed")
      ->needs(kind)->group("Excitation build")->capture_default_str();
}

inline int CodegenExitStatus(const CodegenSummary& summary) {
  return summary.ok() ? kExitOk : kExitUnusableResult;
}

inline int RunCodegen(const CodegenOptions& options) {
  if (options.firmware_dir.empty()) {
    throw InputError(
        "give --firmware DIR: an installed gmaw-codegen does not write into its package's "
        "firmware template; copy share/gmaw/firmware_template and give the copy");
  }
  const CodegenSummary summary = GenerateGainTable(options);
  (summary.ok() ? std::cout : std::cerr) << "gmaw-codegen: " << summary.message << "\n";
  return CodegenExitStatus(summary);
}

}  // namespace gmaw
