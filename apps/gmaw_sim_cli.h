#pragma once
// gmaw-sim --model M.json (--e-w-V 21.1 | --design D.json) --duration-s 2
//          --rate-Hz 50000 [--seed N] [--truth T.json] -o LOG.csv
//          [transfer, acquisition and excitation options]
// gmaw-sim --process physical [--physical P.json] (--e-w-V 21.1 | --design D.json) ...
//
// Writes the weld log an acquisition system would record from the switched
// circuit of M.json driven in open loop at E_W (process_simulator.h), and
// with --truth the parameters, seed and switching instants it came from.
// With --design, the firmware's controller core runs the weld in closed
// loop with the table of design.json's $.controller
// (closed_loop_simulation.h); --truth then writes the closed-loop record.
// With --process physical the plant is the physical process of P.json
// (physical_process.h; its defaults without --physical) instead of M.json's
// circuit, in open and in closed loop; the transfer options do not apply.
// --set-point "6.5 m/min" writes `# set_point: 6.5 m/min` into the log (and
// the set-point into the truth) and, open loop on a model with
// "operating_points", simulates the family at that set-point; without it,
// a family's top-level model is simulated.

#include <cstdint>
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>

#include "gmaw/design/closed_loop_simulation.h"
#include "gmaw/core/errors.h"
#include "gmaw/model/operating_points.h"
#include "gmaw/model/set_point.h"
#include "gmaw/sim/physical_process.h"
#include "gmaw/sim/process_simulator.h"

namespace gmaw {

struct SimToolOptions {
  std::string model_path;
  std::string output_path;
  std::string truth_path;
  std::string design_path;  // closed loop: design.json (gmaw-design/1)
  std::string process = "circuit";  // or "physical"
  std::string physical_path;        // gmaw-physical/1, with --process physical
  // Everything the simulation needs but the model; --e-w-V sets
  // simulation.excitation.e_w_V.
  ProcessSimulationOptions simulation;
  bool rate_given = false;  // --rate-Hz on the command line
  std::string set_point;    // --set-point "6.5 m/min" (ParseSetPoint), or empty
};

inline void AddSimOptions(CLI::App& app, SimToolOptions& options) {
  app.description(
      "Simulates the paper's switched circuit welding (or, with --process physical, the "
      "physical process) in open or closed loop and writes the weld log an acquisition "
      "system would record, with its truth.");
  app.option_defaults()->always_capture_default();
  ProcessSimulationOptions& sim = options.simulation;

  app.add_option("--process", options.process,
                 "the plant: circuit (M.json's switched circuit) or physical "
                 "(the physical process of --physical)")
      ->check(CLI::IsMember({"circuit", "physical"}));
  app.add_option("--model", options.model_path,
                 "model.json (gmaw-model/1); required with --process circuit")
      ->check(CLI::ExistingFile);
  app.add_option("--physical", options.physical_path,
                 "the physical process's parameters (gmaw-physical/1); with --process "
                 "physical, its defaults when absent")
      ->check(CLI::ExistingFile);
  // --model belongs to the circuit, --physical to the physical process.
  app.parse_complete_callback([&options] {
    const bool physical = options.process == "physical";
    if (!physical && options.model_path.empty()) {
      throw CLI::RequiredError("--model (the circuit's model; or --process physical)");
    }
    if (physical && !options.model_path.empty()) {
      throw CLI::ValidationError("--model", "is the circuit's; --process physical takes --physical");
    }
    if (!physical && !options.physical_path.empty()) {
      throw CLI::ValidationError("--physical", "needs --process physical");
    }
  });
  // Exactly one way of driving the source; a closed-loop mode joins this
  // group with its own option.
  auto* source = app.add_option_group("Source", "what drives E_W (exactly one)");
  source
      ->add_option("--e-w-V", sim.excitation.e_w_V,
                   "open loop: source voltage E_W, or the operating point of an excitation")
      ->check(CLI::Range(0.0, 1000.0));
  source
      ->add_option("--design", options.design_path,
                   "closed loop: design.json whose $.controller runs the weld "
                   "(the excitation options do not apply)")
      ->check(CLI::ExistingFile);
  source->require_option(1);
  app.add_option("--duration-s", sim.duration_s, "simulated time")
      ->check(CLI::PositiveNumber);
  app.add_option("--rate-Hz", sim.acquisition.rate_Hz,
                 "sample rate (closed loop: must divide the control rate; when not given, "
                 "every control step's sample, or every so many's with E_W their mean, at "
                 "or above 50 kHz)")
      ->check(CLI::PositiveNumber)
      ->each([&options](const std::string&) { options.rate_given = true; });
  app.add_option("--seed", sim.seed, "seed of the transfer, noise and PRBS draws");
  app.add_option("--set-point", options.set_point,
                 "the welding procedure's set-point, \"6.5 m/min\" or \"21.5 V\": written "
                 "into the log and the truth; with a model that has \"operating_points\", "
                 "the family's model at it is simulated");
  app.add_option("--truth", options.truth_path,
                 "also write the truth (gmaw-truth/1): parameters, seed, switching instants");
  app.add_option("-o,--output", options.output_path, "the weld log (CSV)")->required();

  auto* transfer = app.add_option_group(
      "Metal transfer",
      "renewal: log-normal phase durations; coupled: pinch and gap driven by the current");
  transfer
      ->add_option_function<std::string>(
          "--transfer",
          [&sim](const std::string& name) {
            sim.transfer.model =
                name == "coupled" ? TransferModel::kCoupled : TransferModel::kRenewal;
          },
          "renewal or coupled")
      ->check(CLI::IsMember({"renewal", "coupled"}))
      ->default_str(TransferModelName(sim.transfer.model));
  RenewalTransferOptions& renewal = sim.transfer.renewal;
  transfer->add_option("--arc-mean-s", renewal.arc.mean_s, "arc duration: mean");
  transfer->add_option("--arc-sd-s", renewal.arc.sd_s, "arc duration: standard deviation");
  transfer->add_option("--arc-min-s", renewal.arc.min_s, "arc duration: lower clip");
  transfer->add_option("--arc-max-s", renewal.arc.max_s, "arc duration: upper clip");
  transfer->add_option("--sc-mean-s", renewal.short_circuit.mean_s,
                       "short-circuit duration: mean");
  transfer->add_option("--sc-sd-s", renewal.short_circuit.sd_s,
                       "short-circuit duration: standard deviation");
  transfer->add_option("--sc-min-s", renewal.short_circuit.min_s,
                       "short-circuit duration: lower clip");
  transfer->add_option("--sc-max-s", renewal.short_circuit.max_s,
                       "short-circuit duration: upper clip");
  CoupledTransferOptions& coupled = sim.transfer.coupled;
  transfer->add_option("--wire-feed-m-per-s", coupled.wire_feed_m_per_s,
                       "coupled: wire feed speed v_feed");
  transfer->add_option("--melting-m-per-A-s", coupled.melting_m_per_A_s,
                       "coupled: melting rate k_melt");
  transfer->add_option("--calibrate-coupled-V", sim.coupled_calibration_e_w_V,
                       "coupled: recalibrate the pinch and gap laws on this model at this "
                       "E_W to the renewal durations (0: the laws calibrated on the "
                       "paper's model at 21.1 V)")
      ->check(CLI::NonNegativeNumber);

  AcquisitionOptions& acquisition = sim.acquisition;
  auto* adc = app.add_option_group("Acquisition", "noise and ADC of i and u_arc");
  adc->add_option("--current-noise-A", acquisition.current_noise_sd_A,
                  "rms Gaussian noise on i")
      ->check(CLI::NonNegativeNumber);
  adc->add_option("--voltage-noise-V", acquisition.voltage_noise_sd_V,
                  "rms Gaussian noise on u_arc")
      ->check(CLI::NonNegativeNumber);
  adc->add_option("--adc-bits", acquisition.adc_bits, "ADC resolution (0: ideal)")
      ->check(CLI::Range(0, 24));
  adc->add_option("--current-full-scale-A", acquisition.current_full_scale_A,
                  "the current ADC reads [-FS, FS)")
      ->check(CLI::PositiveNumber);
  adc->add_option("--voltage-full-scale-V", acquisition.voltage_full_scale_V,
                  "the voltage ADC reads [-FS, FS)")
      ->check(CLI::PositiveNumber);

  ExcitationOptions& excitation = sim.excitation;
  auto* input = app.add_option_group("Excitation", "E_W around the operating point --e-w-V");
  input
      ->add_option_function<std::string>(
          "--excitation",
          [&excitation](const std::string& name) {
            excitation.kind = name == "prbs"        ? ExcitationKind::kPrbs
                              : name == "multisine" ? ExcitationKind::kMultisine
                                                    : ExcitationKind::kConstant;
          },
          "constant, prbs or multisine")
      ->check(CLI::IsMember({"constant", "prbs", "multisine"}))
      ->default_str(ExcitationKindName(excitation.kind));
  input->add_option("--amplitude-V", excitation.amplitude_V,
                    "PRBS: E_W +/- this; multisine: peak deviation")
      ->check(CLI::PositiveNumber);
  input->add_option("--band-low-Hz", excitation.band_low_Hz, "lowest excited frequency")
      ->check(CLI::PositiveNumber);
  input->add_option("--band-high-Hz", excitation.band_high_Hz, "highest excited frequency")
      ->check(CLI::PositiveNumber);
  input->add_option("--lines", excitation.multisine_lines, "multisine: number of lines")
      ->check(CLI::PositiveNumber);
}

// Closed loop: the one call into the library, with the simulation options
// that apply (the log's rate is --rate-Hz).
inline int RunClosedLoopSim(const SimToolOptions& options) {
  const bool physical = options.process == "physical";
  const ProcessSimulationOptions& sim = options.simulation;
  ClosedLoopOptions closed;
  if (sim.set_point) {
    // The closed loop simulates the model file's top-level model: a
    // family's model at another set-point would be silently replaced.
    if (!physical && ReadModelFamily(options.model_path)) {
      throw InputError("options: --set-point with --design on a model with "
                       "\"operating_points\" (" + options.model_path +
                       "): the closed loop simulates one model; give the family's model at "
                       "the set-point as its own file");
    }
    closed.metadata.emplace_back("set_point", FormatSetPoint(*sim.set_point));
  }
  closed.duration_s = sim.duration_s;
  closed.seed = sim.seed;
  closed.transfer = sim.transfer;
  closed.acquisition = sim.acquisition;
  closed.log_rate_Hz = sim.acquisition.rate_Hz;
  closed.log_rate_follows_control = !options.rate_given;
  const ClosedLoopSimulation simulation = [&] {
    try {
      if (physical) {
        return SimulatePhysicalClosedLoopToFiles(options.physical_path, options.design_path,
                                                 closed, options.output_path,
                                                 options.truth_path);
      }
      return SimulateClosedLoopToFiles(options.model_path, options.design_path, closed,
                                       options.output_path, options.truth_path);
    } catch (const std::invalid_argument& error) {
      throw InputError(std::string("options: ") + error.what());
    }
  }();
  const ClosedLoopResults& r = simulation.results;
  std::cout << "gmaw-sim: closed loop, " << r.control_steps << " control steps, "
            << simulation.switches.size() << " switching instants, dI/dt "
            << r.short_circuit.didt_A_per_s / 1000 << " A/ms in short circuit (target "
            << r.short_circuit.target_didt_A_per_s / 1000 << "), "
            << r.arc.didt_A_per_s / 1000 << " A/ms in arc (target "
            << r.arc.target_didt_A_per_s / 1000 << ") -> " << options.output_path << "\n";
  return kExitOk;
}

// Open loop: the one call into the library; --design branches to the
// closed loop.
inline int RunSim(SimToolOptions options) {
  if (!options.set_point.empty()) {
    options.simulation.set_point = ParseSetPoint(options.set_point, "options: --set-point");
  }
  const bool physical = options.process == "physical";
  if (physical && !options.model_path.empty()) {
    throw InputError("options: --model is the circuit's; --process physical takes --physical");
  }
  if (!physical && !options.physical_path.empty()) {
    throw InputError("options: --physical needs --process physical");
  }
  if (!physical && options.model_path.empty()) {
    throw InputError("options: --model is required (or --process physical)");
  }
  if (!options.design_path.empty()) return RunClosedLoopSim(options);
  if (physical) {
    const PhysicalSimulation simulation = [&] {
      try {
        return SimulatePhysicalProcessToFiles(options.physical_path, options.simulation,
                                              options.output_path, options.truth_path);
      } catch (const std::invalid_argument& error) {
        throw InputError(std::string("options: ") + error.what());
      }
    }();
    std::cout << "gmaw-sim: physical process, " << simulation.log.size() << " samples, "
              << simulation.switches.size() << " switching instants -> "
              << options.output_path << "\n";
    return kExitOk;
  }
  // The simulator's preconditions are all on what the options say, so a
  // broken one is bad usage here.
  const ProcessSimulation simulation = [&] {
    try {
      return SimulateProcessToFiles(options.model_path, options.simulation,
                                    options.output_path, options.truth_path);
    } catch (const std::invalid_argument& error) {
      throw InputError(std::string("options: ") + error.what());
    }
  }();
  std::cout << "gmaw-sim: " << simulation.truth.samples << " samples, "
            << simulation.truth.switches.size() << " switching instants -> "
            << options.output_path << "\n";
  return kExitOk;
}

}  // namespace gmaw
