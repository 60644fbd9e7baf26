#include "gmaw/sim/process_simulator.h"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "gmaw/core/errors.h"
#include "gmaw/core/file_io.h"
#include "gmaw/core/output_files.h"
#include "gmaw/core/json_file.h"
#include "gmaw/model/operating_points.h"
#include "gmaw/model/switched_plant.h"

namespace gmaw {

namespace {

enum Stream : std::uint64_t { kTransferStream = 1, kNoiseStream, kExcitationStream };

std::string Shortest(double value) {
  char buffer[32];
  const auto end = std::to_chars(buffer, buffer + sizeof buffer, value).ptr;
  return std::string(buffer, end);
}

std::size_t SampleCount(const ProcessSimulationOptions& options) {
  return static_cast<std::size_t>(
      std::floor(options.duration_s * options.acquisition.rate_Hz + 0.5));
}

}  // namespace

std::uint64_t StreamSeed(std::uint64_t seed, std::uint64_t stream) {
  std::uint64_t x = seed + stream * 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

void ProcessSimulationOptions::Validate() const {
  acquisition.Validate();
  excitation.Validate();
  transfer.Validate();
  if (!(std::isfinite(coupled_calibration_e_w_V) && coupled_calibration_e_w_V >= 0)) {
    throw std::invalid_argument("process simulation: coupled_calibration_e_w_V = " +
                                std::to_string(coupled_calibration_e_w_V) +
                                " must be finite and >= 0");
  }
  if (!(std::isfinite(duration_s) && duration_s > 0 && SampleCount(*this) >= 2)) {
    throw std::invalid_argument(
        "process simulation: duration_s = " + std::to_string(duration_s) +
        " at rate_Hz = " + std::to_string(acquisition.rate_Hz) +
        " must give at least two samples");
  }
}

std::vector<double> ProcessTruth::PhaseDurations_s(Phase phase) const {
  std::vector<double> durations;
  double start = 0.0;
  Phase current = Phase::kArc;
  for (const SwitchingInstant& s : switches) {
    if (current == phase) durations.push_back(s.t_s - start);
    start = s.t_s;
    current = s.phase;
  }
  return durations;
}

ProcessSimulation SimulateProcess(const CircuitModel& model,
                                  const ProcessSimulationOptions& options) {
  ProcessSimulation result;
  SimulateProcess(model, options, &result);
  return result;
}

void SimulateProcess(const CircuitModel& model,
                     const ProcessSimulationOptions& options,
                     ProcessSimulation* result) {
  ValidateCircuitModel(model);
  options.Validate();
  if (options.coupled_calibration_e_w_V > 0 &&
      options.transfer.model == TransferModel::kCoupled) {
    ProcessSimulationOptions calibrated = options;
    const CoupledTransferOptions& given = options.transfer.coupled;
    calibrated.transfer.coupled = CalibrateCoupledTransfer(
        model, options.coupled_calibration_e_w_V, options.transfer.renewal,
        given.wire_feed_m_per_s, given.melting_m_per_A_s);
    calibrated.coupled_calibration_e_w_V = 0;
    SimulateProcess(model, calibrated, result);
    result->truth.options.coupled_calibration_e_w_V =
        options.coupled_calibration_e_w_V;
    return;
  }
  const std::size_t n = SampleCount(options);
  const AcquisitionOptions& acquisition_options = options.acquisition;

  ProcessTruth& truth = result->truth;
  truth.model = model;
  truth.options = options;
  truth.samples = n;
  truth.switches.clear();
  truth.current_saturated = 0;
  truth.voltage_saturated = 0;
  truth.initial_current_A = (options.excitation.e_w_V - model.arc.E_ac_V) /
                            (model.known.RL_ohm + model.arc.R_arc_ohm);

  WeldLog& log = result->log;
  log.path.clear();
  log.metadata = {
      {"simulator", "gmaw-sim (open loop)"},
      {"seed", std::to_string(options.seed)},
      {"transfer", TransferModelName(options.transfer.model)},
      {"excitation", ExcitationKindName(options.excitation.kind)},
      {"e_w_V", Shortest(options.excitation.e_w_V)}};
  log.metadata.insert(log.metadata.end(), options.metadata.begin(),
                      options.metadata.end());
  if (options.set_point) log.metadata.emplace_back("set_point", FormatSetPoint(*options.set_point));
  log.time_s.clear();
  log.e_w_V.resize(n);
  log.i_w_A.resize(n);
  log.u_arc_V.resize(n);

  SwitchedPlant plant(model, Phase::kArc, truth.initial_current_A);
  const auto transfer =
      MakeMetalTransfer(options.transfer, StreamSeed(options.seed, kTransferStream));
  Acquisition acquisition(acquisition_options,
                          StreamSeed(options.seed, kNoiseStream));
  Excitation excitation(options.excitation, acquisition_options.rate_Hz,
                        StreamSeed(options.seed, kExcitationStream));
  transfer->BeginPhase(Phase::kArc, 0.0, plant.current_A());
  const double sample_time_s = acquisition_options.sample_time_s();

  for (std::size_t k = 0; k < n; ++k) {
    const double t_k = acquisition_options.SampleTime_s(k);
    const double e_w = excitation.Next_V();
    const AcquiredSample sample =
        acquisition.Sample(e_w, plant.current_A(), plant.joint_voltage_V());
    log.time_s.push_back(t_k);
    log.e_w_V.Set(k, sample.e_w_V);
    log.i_w_A.Set(k, sample.i_w_A);
    log.u_arc_V.Set(k, sample.u_arc_V);
    truth.current_saturated += sample.current_saturated;
    truth.voltage_saturated += sample.voltage_saturated;

    const double t_next = acquisition_options.SampleTime_s(k + 1);
    double t = t_k;
    while (true) {
      const double i_start = plant.current_A();
      const double v_start = plant.capacitor_voltage_V();
      const Phase phase = plant.phase();
      // A whole interval always uses the one step length, so the plant's
      // cached discretisation serves it (t_k+1 - t_k varies in its last
      // bits).
      plant.Advance(e_w, t == t_k ? sample_time_s : t_next - t);
      const auto end = transfer->Advance(t_next, plant.current_A());
      if (!end) break;
      plant.Reset(phase, i_start, v_start);
      plant.Advance(e_w, *end - t);
      const Phase next =
          phase == Phase::kArc ? Phase::kShortCircuit : Phase::kArc;
      plant.SwitchTo(next);
      truth.switches.push_back({*end, next});
      transfer->BeginPhase(next, *end, plant.current_A());
      t = *end;
    }
  }
}

namespace {

nlohmann::ordered_json LawToJson(const DurationLaw& law) {
  return {{"mean_s", law.mean_s}, {"sd_s", law.sd_s},
          {"min_s", law.min_s},   {"max_s", law.max_s}};
}

nlohmann::ordered_json TransferToJson(const MetalTransferOptions& transfer) {
  nlohmann::ordered_json json = {{"model", TransferModelName(transfer.model)}};
  if (transfer.model == TransferModel::kRenewal) {
    json["arc"] = LawToJson(transfer.renewal.arc);
    json["short_circuit"] = LawToJson(transfer.renewal.short_circuit);
    return json;
  }
  const CoupledTransferOptions& c = transfer.coupled;
  json["wire_feed_m_per_s"] = c.wire_feed_m_per_s;
  json["melting_m_per_A_s"] = c.melting_m_per_A_s;
  json["pinch_threshold_A2_s"] = {{"mean", c.pinch_threshold_A2_s.mean},
                                  {"sd", c.pinch_threshold_A2_s.sd}};
  json["gap_m"] = {{"mean", c.gap_m.mean}, {"sd", c.gap_m.sd}};
  json["short_circuit"] = {{"min_s", c.min_short_circuit_s},
                           {"max_s", c.max_short_circuit_s}};
  json["arc"] = {{"min_s", c.min_arc_s}, {"max_s", c.max_arc_s}};
  return json;
}

nlohmann::ordered_json ExcitationToJson(const ExcitationOptions& e) {
  nlohmann::ordered_json json = {{"kind", ExcitationKindName(e.kind)},
                                 {"e_w_V", e.e_w_V}};
  if (e.kind == ExcitationKind::kConstant) return json;
  json["amplitude_V"] = e.amplitude_V;
  json["band_low_Hz"] = e.band_low_Hz;
  json["band_high_Hz"] = e.band_high_Hz;
  if (e.kind == ExcitationKind::kMultisine) json["lines"] = e.multisine_lines;
  return json;
}

nlohmann::ordered_json DurationSummary(const std::vector<double>& d) {
  double mean = 0, m2 = 0;
  for (const double x : d) mean += x;
  if (!d.empty()) mean /= static_cast<double>(d.size());
  for (const double x : d) m2 += (x - mean) * (x - mean);
  const double sd =
      d.size() > 1 ? std::sqrt(m2 / static_cast<double>(d.size() - 1)) : 0.0;
  return {{"count", d.size()}, {"mean_s", mean}, {"sd_s", sd}};
}

}  // namespace

nlohmann::ordered_json ProcessTruthToJson(const ProcessTruth& truth) {
  const CircuitModel& m = truth.model;
  const ProcessSimulationOptions& o = truth.options;
  nlohmann::ordered_json json;
  json["schema"] = "gmaw-truth/1";
  json["model"] = {
      {"known", {{"L_H", m.known.L_H}, {"RL_ohm", m.known.RL_ohm}}},
      {"short_circuit",
       {{"parameters",
         {{"R1_ohm", m.short_circuit.R1_ohm},
          {"R2_ohm", m.short_circuit.R2_ohm},
          {"C_F", m.short_circuit.C_F}}}}},
      {"arc",
       {{"parameters",
         {{"R_arc_ohm", m.arc.R_arc_ohm}, {"E_ac_V", m.arc.E_ac_V}}}}}};
  if (o.set_point) json["set_point"] = SetPointToJson(*o.set_point);
  json["seed"] = o.seed;
  json["duration_s"] = o.duration_s;
  json["samples"] = truth.samples;
  json["initial_phase"] = PhaseKey(Phase::kArc);
  json["initial_current_A"] = truth.initial_current_A;
  json["excitation"] = ExcitationToJson(o.excitation);
  json["transfer"] = TransferToJson(o.transfer);
  if (o.coupled_calibration_e_w_V > 0 && o.transfer.model == TransferModel::kCoupled) {
    json["transfer"]["calibrated_at_e_w_V"] = o.coupled_calibration_e_w_V;
  }
  json["acquisition"] = AcquisitionToJson(o.acquisition);
  json["saturated_samples"] = {{"current", truth.current_saturated},
                               {"voltage", truth.voltage_saturated}};
  json["durations"] = {
      {PhaseKey(Phase::kArc), DurationSummary(truth.PhaseDurations_s(Phase::kArc))},
      {PhaseKey(Phase::kShortCircuit),
       DurationSummary(truth.PhaseDurations_s(Phase::kShortCircuit))}};
  nlohmann::ordered_json switches = nlohmann::ordered_json::array();
  for (const SwitchingInstant& s : truth.switches) {
    switches.push_back({{"t_s", s.t_s}, {"phase", PhaseKey(s.phase)}});
  }
  json["switches"] = std::move(switches);
  return json;
}

nlohmann::ordered_json SetPointToJson(const SetPoint& set_point) {
  return {{"value", set_point.value},
          {"unit", SetPointUnit(set_point.variable)},
          {"variable", SetPointVariableKey(set_point.variable)}};
}

CircuitModel ReadModelAtSetPoint(const std::string& model_path,
                                 const std::optional<SetPoint>& set_point) {
  if (!set_point) return ReadCircuitModel(model_path);
  const std::optional<ModelFamily> family = ReadModelFamily(model_path);
  if (!family) return ReadCircuitModel(model_path);
  if (family->variable != set_point->variable) {
    throw InputError(model_path + ": the family's set-point is " +
                     SetPointVariableKey(family->variable) + " in " +
                     SetPointUnit(family->variable) + ", not " +
                     FormatSetPoint(*set_point));
  }
  try {
    return family->At(set_point->value);
  } catch (const std::out_of_range& error) {
    throw InputError(model_path + ": $.operating_points: " + error.what());
  }
}

void WriteProcessTruth(const std::string& path, const ProcessTruth& truth) {
  WriteFileAtomically(path, DumpJson(ProcessTruthToJson(truth)));
}

ProcessSimulation SimulateProcessToFiles(const std::string& model_path,
                                         const ProcessSimulationOptions& options,
                                         const std::string& log_path,
                                         const std::string& truth_path) {
  // The outputs are checked before any work: neither may be the model.
  OutputFiles outputs({model_path});
  outputs.Declare(log_path);
  if (!truth_path.empty()) outputs.Declare(truth_path);
  const CircuitModel model = ReadModelAtSetPoint(model_path, options.set_point);
  ProcessSimulationOptions with_source = options;
  with_source.metadata.emplace_back("model_sha256", Sha256OfFile(model_path));
  ProcessSimulation simulation = SimulateProcess(model, with_source);
  StageWeldLog(outputs, log_path, simulation.log);
  if (!truth_path.empty()) outputs.Stage(truth_path, DumpJson(ProcessTruthToJson(simulation.truth)));
  outputs.Commit();
  simulation.log.path = log_path;
  return simulation;
}

}  // namespace gmaw
