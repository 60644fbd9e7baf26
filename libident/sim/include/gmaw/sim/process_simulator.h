#pragma once
// The open-loop GMAW process as an acquisition system would record it:
// the exact switched plant (switched_plant.h) driven by an E_W sequence
// (excitation.h), switched by a metal-transfer model (metal_transfer.h) at
// instants that fall anywhere between samples, and sampled by an
// acquisition (acquisition.h). The result is a weld log and the truth it
// was made from: the parameters, the seed and every switching instant.
//
// The loop, per sampling interval [t_k, t_k+1) with E_W[k] held:
//   log sample k from the plant's state at t_k;
//   advance the plant to t_k+1 and the transfer along the current;
//   if the transfer reports a phase end t_e inside the interval, redo the
//   plant's step to t_e exactly, switch (the current is continuous, v_c
//   starts at 0 at a short-circuit onset), begin the next phase at t_e and
//   go on to t_k+1.
// The log starts at a re-ignition (t = 0, arc) with the arc's steady
// current at E_0, (E_0 - E_ac) / (R_L + R_arc); so its first arc is
// complete in the truth but starts at the log's first sample, which the
// metrics leave out as partial.
//
// Determinism: the transfer, the acquisition noise and the PRBS draw from
// three streams derived from the one seed (SplitMix64 of seed and stream),
// so the same seed gives the same log bytes on every machine, and changing
// the noise leaves the switching instants as they were.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "gmaw/sim/acquisition.h"
#include "gmaw/model/circuit_model.h"
#include "gmaw/model/set_point.h"
#include "gmaw/sim/excitation.h"
#include "gmaw/sim/metal_transfer.h"
#include "gmaw/sim/weld_plant.h"
#include "gmaw/log/weld_log.h"

namespace gmaw {

struct ProcessSimulationOptions {
  double duration_s = 2.0;   // the paper's experiment: 2 s at 50 kHz
  std::uint64_t seed = 1;
  ExcitationOptions excitation;  // E_0 = excitation.e_w_V
  MetalTransferOptions transfer;
  AcquisitionOptions acquisition;
  // When > 0 and the transfer is coupled: recalibrate the coupled laws on
  // the simulated model at this E_W (CalibrateCoupledTransfer, to the
  // renewal laws of `transfer.renewal`, keeping v_feed and k_melt) before
  // simulating; the truth records the laws used. 0 keeps `transfer.coupled`
  // as given (its defaults are calibrated on the paper's model at 21.1 V).
  double coupled_calibration_e_w_V = 0;
  // Extra `# key: value` lines for the log (the tool adds the model
  // file's sha256).
  std::vector<std::pair<std::string, std::string>> metadata;
  // The welding procedure's set-point the weld is at: written into the
  // log's metadata (`# set_point: 6.5 m/min`, after the lines above) and
  // the truth ("set_point"); SimulateProcessToFiles also takes the model
  // of a family file at it (operating_points.h).
  std::optional<SetPoint> set_point;

  // Throws std::invalid_argument naming the value unless duration_s > 0
  // gives at least two samples, and every part is valid.
  void Validate() const;
};

struct ProcessTruth {
  CircuitModel model;
  ProcessSimulationOptions options;
  double initial_current_A = 0;            // at t = 0, in the arc
  std::vector<SwitchingInstant> switches;  // in time order, after t = 0
  std::size_t samples = 0;
  std::size_t current_saturated = 0;  // samples clamped by the ADC
  std::size_t voltage_saturated = 0;

  // The durations of the phases of `phase` that began and ended inside
  // the log (the first arc, from t = 0, counts: it begins at a re-ignition).
  std::vector<double> PhaseDurations_s(Phase phase) const;
};

struct ProcessSimulation {
  WeldLog log;
  ProcessTruth truth;
};

// Simulates `options.duration_s` seconds of open-loop welding of `model`.
ProcessSimulation SimulateProcess(const CircuitModel& model,
                                  const ProcessSimulationOptions& options);
// The same into `result`, reusing its storage: a loop over seeds or
// experiments allocates its samples once.
void SimulateProcess(const CircuitModel& model,
                     const ProcessSimulationOptions& options,
                     ProcessSimulation* result);

// The truth record, "schema": "gmaw-truth/1":
//   { "schema", "model": { "known": {L_H, RL_ohm},
//                          "short_circuit": {"parameters": {R1_ohm, R2_ohm, C_F}},
//                          "arc": {"parameters": {R_arc_ohm, E_ac_V}} },
//     "set_point": { "value": 6.5, "unit": "m/min", "variable": "wire_feed_speed" },
//        (only when the options have one)
//     "seed", "duration_s", "samples", "initial_phase": "arc",
//     "initial_current_A",
//     "excitation": { "kind", "e_w_V", ... },
//     "transfer": { "model": "renewal" | "coupled", its laws },
//     "acquisition": { "rate_Hz", "current_noise_sd_A", ... },
//     "saturated_samples": { "current", "voltage" },
//     "durations": { "arc": {"count", "mean_s", "sd_s"}, "short_circuit": ... },
//     "switches": [ { "t_s": 0.0087..., "phase": "short_circuit" }, ... ] }
// "model" has the layout of a gmaw-model/1 file's known and parameters.
nlohmann::ordered_json ProcessTruthToJson(const ProcessTruth& truth);
// Writes ProcessTruthToJson atomically.
void WriteProcessTruth(const std::string& path, const ProcessTruth& truth);

// What gmaw-sim does in open loop: reads the gmaw-model/1 file at
// `model_path`, simulates, and writes the log to `log_path` and, unless
// `truth_path` is empty, the truth to `truth_path`. Both are formatted
// before either is written, and each is written atomically. The log's
// metadata carries the model file's sha256. With `options.set_point` and a
// file that has "operating_points", the model simulated is the family's at
// that set-point (ModelFamily::At); without either, the file's top-level
// model. Throws InputError for an unreadable model, an unwritable output,
// or a set-point outside the family's range or in another variable (the
// file and the range named).
ProcessSimulation SimulateProcessToFiles(const std::string& model_path,
                                         const ProcessSimulationOptions& options,
                                         const std::string& log_path,
                                         const std::string& truth_path);

// The model `model_path` gives at `set_point` (see SimulateProcessToFiles):
// the family's at the set-point when the file has "operating_points", else
// the file's top-level model.
CircuitModel ReadModelAtSetPoint(const std::string& model_path,
                                 const std::optional<SetPoint>& set_point);

// {"value", "unit", "variable"}: a set-point as the truth and model.json
// record it.
nlohmann::ordered_json SetPointToJson(const SetPoint& set_point);

// The seed of stream `stream` derived from `seed` (SplitMix64).
std::uint64_t StreamSeed(std::uint64_t seed, std::uint64_t stream);

}  // namespace gmaw
