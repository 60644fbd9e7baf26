#include "gmaw/pipeline/pipeline.h"

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstring>
#include <map>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <numeric>
#include <ostream>
#include <sstream>
#include <system_error>

#include "gmaw/codegen/gain_table_codegen.h"
#include "gmaw/design/closed_loop_simulation.h"
#include "gmaw/design/control_spec.h"
#include "gmaw/design/design_command.h"
#include "gmaw/core/errors.h"
#include "gmaw/model/circuit_model.h"
#include "gmaw/core/file_io.h"
#include "gmaw/core/output_files.h"
#include "gmaw/core/output_manifest.h"
#include "gmaw/core/json_file.h"
#include "gmaw/ident/identification_run.h"
#include "gmaw/sim/process_simulator.h"
#include "gmaw/log/weld_metrics.h"
#include "pipeline_report.h"
#include "pipeline_steps.h"

namespace gmaw {
namespace fs = std::filesystem;
using pipeline::PipelineRun;

namespace {

// <prefix>/share/gmaw of the running executable (<prefix>/bin/gmaw-...),
// so that a tree installed with any --prefix finds its own data; empty when
// the executable's path cannot be read.
fs::path ShareDirBesideExecutable() {
  std::error_code error;
  const fs::path executable = fs::read_symlink("/proc/self/exe", error);
  if (error) return {};
  return executable.parent_path().parent_path() / "share" / "gmaw";
}

}  // namespace

std::string DefaultDataDir() {
  if (const char* dir = std::getenv("GMAW_DATA_DIR"); dir != nullptr && *dir != '\0') return dir;
  for (const fs::path& share : {ShareDirBesideExecutable(), fs::path(GMAW_INSTALLED_DATA_DIR)}) {
    if (!share.empty() && fs::exists(share / "data" / "spec-paper.json")) {
      return (share / "data").string();
    }
  }
  return (fs::path(GMAW_SOURCE_TREE_DIR) / "data").string();
}

namespace {

// A default input's path relative to the working folder when it lies
// under it (the main job runs from the source tree: "data/spec-paper.json"),
// else as it is: the files that record their inputs' paths (model.json,
// design.json) and the hashes of those files then do not depend on where
// the tree was cloned.
fs::path Proximate(const fs::path& path) {
  std::error_code error;
  const fs::path here = fs::current_path(error);
  if (error || !path.is_absolute()) return path;
  const fs::path relative = fs::weakly_canonical(path, error).lexically_relative(
      fs::weakly_canonical(here, error));
  if (error || relative.empty() || *relative.begin() == "..") return path;
  return relative;
}

}  // namespace

void PipelineOptions::ApplyDefaults() {
  const fs::path data = Proximate(DefaultDataDir());
  if (log_paths.empty()) {
    log_paths.push_back((data / "openloop-paper.csv").string());
    if (machine_path.empty()) machine_path = (data / "machine-paper.json").string();
  }
  if (!machine_path.empty()) machine = ReadMachineDescription(machine_path);
  if (machine && known) {
    if (!IsMachineSource(*machine, *known)) {
      std::ostringstream message;
      message << "--known L_H=" << known->L_H << ",RL_ohm=" << known->RL_ohm
              << " contradicts " << machine_path << ": $.source L_H = " << machine->source.L_H
              << " H, RL_ohm = " << machine->source.RL_ohm
              << " ohm; give the source's values once (the machine file, or --known alone)";
      throw InputError(message.str());
    }
  }
  if (machine && !known) known = machine->source;
  if (!known) {
    throw InputError(
        "the source's L and R_L are not given: the logs cannot tell them (identifying with "
        "wrong ones fits a wrong model), so give them with --known L_H=...,RL_ohm=... or "
        "--machine machine.json (the inductance and resistance of the source and its cable)");
  }
  if (spec_path.empty()) spec_path = (data / "spec-paper.json").string();
  if (machine) {
    const ControlSpec spec = ReadControlSpec(spec_path);
    const std::string contradiction =
        MachineContradiction(*machine, spec.control_rate_Hz, spec.e_w_min_V, spec.e_w_max_V);
    if (!contradiction.empty()) {
      throw InputError(spec_path + " and " + machine_path + ": " + contradiction);
    }
  }
  if (firmware_dir.empty()) {
    const fs::path installed = data.parent_path() / "firmware_template";
    const bool package_data =
        fs::exists(installed / "templates") &&
        fs::weakly_canonical(data) != fs::weakly_canonical(fs::path(GMAW_SOURCE_TREE_DIR) / "data");
    if (package_data) {
      firmware_template_dir = installed.string();
      firmware_dir = (fs::path(output_dir) / "firmware").string();
    } else {
      firmware_dir = DefaultFirmwareDir();
    }
  }
}

bool PipelineOptions::IsValid(std::string* error) const {
  std::string reason;
  if (output_dir.empty()) reason = "no output folder given";
  else if (!(closed_loop_duration_s > 0 && std::isfinite(closed_loop_duration_s)))
    reason = "closed_loop_duration_s = " + std::to_string(closed_loop_duration_s) + " must be > 0";
  else if (!known || !(known->L_H > 0 && std::isfinite(known->L_H) && known->RL_ohm > 0 &&
                        std::isfinite(known->RL_ohm)))
    reason = "the known L_H and RL_ohm must be finite and positive";
  if (error != nullptr) *error = reason;
  return reason.empty();
}

namespace {

// The output folder's staging area: removed on every exit but the one
// that promotes its files.
class Staging {
 public:
  explicit Staging(const fs::path& output_dir) {
    std::string pattern = (output_dir / ".staging-XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr) {
      throw InputError(output_dir.string() + ": cannot create a staging folder: " +
                       std::strerror(errno));
    }
    path_ = pattern;
    RemoveOnSignal(path_.string());  // SIGINT or SIGTERM leaves no staging behind
  }
  ~Staging() {
    std::error_code ignored;
    fs::remove_all(path_, ignored);
    ForgetOnSignal(path_.string());
  }
  Staging(const Staging&) = delete;
  Staging& operator=(const Staging&) = delete;
  const fs::path& path() const { return path_; }
  std::string File(const std::string& name) const { return (path_ / name).string(); }

 private:
  fs::path path_;
};

// Every file a run puts in the output folder, besides manifest.json.
constexpr std::array<const char*, 12> kOutputNames = {
    "closedloop-sim.csv", "design.json",  "gain_table.hpp",   "gmaw_fw.bin",
    "gmaw_fw.elf",        "gmaw_fw.hex",  "gmaw_fw.map",      "gmaw_fw.size.txt",
    "metrics.json",       "model.json",   "openloop-sim.csv", "report.html"};

// The output folder, made if missing; refused if it is a file, or if any
// output the run would write there (or into the firmware tree) is one of
// its inputs: checked before any work (output_files.h's rules).
void CheckOutputs(const PipelineOptions& options) {
  const fs::path output_dir(options.output_dir);
  std::error_code error;
  if (fs::exists(output_dir, error) && !fs::is_directory(output_dir, error)) {
    throw InputError(options.output_dir + ": the output folder is a file; give a folder (-o DIR)");
  }
  fs::create_directories(output_dir, error);
  if (error) {
    throw InputError(options.output_dir + ": cannot make the output folder: " + error.message());
  }
  std::vector<std::string> inputs = options.log_paths;
  inputs.push_back(options.spec_path);
  if (!options.machine_path.empty()) inputs.push_back(options.machine_path);
  OutputFiles outputs(inputs);
  for (const char* name : kOutputNames) outputs.Declare((output_dir / name).string());
  outputs.Declare((output_dir / kManifestFileName).string());
  if (options.firmware_template_dir.empty()) {
    outputs.Declare(GainTableHeaderPath(options.firmware_dir));
  }
}

// Puts the staged files in place as one set (output_manifest.h): the
// manifest says "committing" while the files are renamed, "complete" after.
std::vector<std::string> CommitOutputs(const fs::path& staging, const fs::path& output_dir) {
  std::map<std::string, std::string> files;
  for (const char* name : kOutputNames) {
    const fs::path staged = staging / name;
    if (!fs::is_regular_file(staged)) {
      throw std::logic_error("pipeline: the run made no " + std::string(name));
    }
    files[name] = Sha256OfFile(staged.string());
  }
  WriteOutputManifest(output_dir.string(), files, /*complete=*/false);
  std::vector<std::string> outputs;
  for (const auto& [name, sha256] : files) {
    const fs::path target = output_dir / name;
    fs::rename(staging / name, target);
    outputs.push_back(target.string());
  }
  WriteOutputManifest(output_dir.string(), files, /*complete=*/true);
  outputs.push_back((output_dir / kManifestFileName).string());
  return outputs;
}

double MeanSourceVoltage_V(const std::vector<WeldLog>& logs) {
  double sum = 0;
  std::size_t count = 0;
  for (const WeldLog& log : logs) {
    sum = std::accumulate(log.e_w_V.begin(), log.e_w_V.end(), sum);
    count += log.e_w_V.size();
  }
  return count > 0 ? sum / static_cast<double>(count) : 0.0;
}

}  // namespace

PipelineSummary RunPipeline(PipelineOptions options, std::ostream& progress) {
  options.ApplyDefaults();
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("pipeline options: " + error);
  const auto start = std::chrono::steady_clock::now();
  PipelineSummary summary;
  const fs::path output_dir(options.output_dir);
  CheckOutputs(options);
  Staging staging(output_dir);
  PipelineRun run;
  run.options = options;

  const auto step = [&](const std::string& name, const std::function<std::string()>& body) {
    PipelineStep result;
    result.name = name;
    const auto step_start = std::chrono::steady_clock::now();
    try {
      result.message = body();
    } catch (const InputError& failure) {
      result.exit_status = kExitBadInput;
      result.message = failure.what();
    } catch (const UnusableResult& failure) {
      result.exit_status = kExitUnusableResult;
      result.message = failure.what();
    } catch (const std::exception& failure) {
      result.exit_status = kExitFailure;
      result.message = failure.what();
    }
    result.elapsed_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - step_start).count();
    if (!options.quiet || result.exit_status != 0) {
      progress << "gmaw-pipeline: " << name << (result.exit_status == 0 ? "" : " FAILED")
               << " (" << std::lround(result.elapsed_s * 1000) << " ms): " << result.message
               << "\n";
    }
    summary.steps.push_back(result);
    summary.exit_status = result.exit_status;
    run.steps.push_back(result);
    return result.exit_status == 0;
  };

  const bool done =
      step("measure",
           [&] {
             // Measuring needs no E_W (a welding monitor records only U
             // and I); identifying does, and says so.
             const LogReadOptions& read = options.log_options;
             for (const std::string& path : options.log_paths) {
               run.logs.push_back(ReadWeldLog(path, read));
               run.measured.push_back(ComputeWeldMetrics(run.logs.back()));
             }
             std::ostringstream message;
             message << run.logs.size() << " log(s), " << run.measured.front().cycles
                     << " cycles in the first at " << run.logs.front().rate_Hz << " Hz";
             return message.str();
           }) &&
      step("identify",
           [&] {
             IdentificationRequest request;
             request.log_paths = options.log_paths;
             request.known = *options.known;
             request.read = options.log_options;
             request.set_points = options.set_points;
             request.model_path = staging.File("model.json");
             run.identification = RunIdentification(request);
             const CircuitModel& model = run.identification.identification.model;
             std::ostringstream message;
             if (run.identification.operating_points) {
               const ModelFamily& family = run.identification.operating_points->family;
               message << family.points.size() << " operating points from "
                       << FormatSetPoint({family.variable, family.min_set_point()}) << " to "
                       << FormatSetPoint({family.variable, family.max_set_point()})
                       << ", a family of each parameter; at the centre: ";
             }
             message << "R1 " << model.short_circuit.R1_ohm << " ohm, R2 "
                     << model.short_circuit.R2_ohm << " ohm, C " << model.short_circuit.C_F
                     << " F; R_arc " << model.arc.R_arc_ohm << " ohm, E_ac " << model.arc.E_ac_V
                     << " V -> model.json";
             return message.str();
           }) &&
      step("design",
           [&] {
             DesignCommandOptions design;
             design.allow_miss = options.allow_miss;
             design.model_path = staging.File("model.json");
             design.recorded_model_path = "model.json";
             design.spec_path = options.spec_path;
             design.machine_path = options.machine_path;
             design.output_path = staging.File("design.json");
             design.design.robust = options.robust;
             design.design.robust_fallback = options.robust_fallback;
             if (options.vrft) {
               design.vrft_log_paths = options.log_paths;
               design.log_read = options.log_options;
             }
             std::ostringstream out;
             DesignCommandResult result = RunDesignCommand(design, out);
             run.vrft = result.vrft;
             run.schedule = result.schedule;
             run.design = std::move(result.design);
             run.design_sources = result.sources;
             run.design_sources.model_path = "model.json";
             // A schedule's top level carries its verdict and message
             // (ScheduleTopLevelDesign): a miss anywhere is the design's.
             if (!run.design->meets_spec && !options.allow_miss) {
               throw UnusableResult("the design misses its spec: " + run.design->message);
             }
             if (run.schedule) {
               return "a gain schedule over " + std::to_string(run.schedule->points.size()) +
                      " set-points: " + run.schedule->message + " -> design.json";
             }
             return run.design->message + " -> design.json";
           }) &&
      step("codegen",
           [&] {
             run.staged_firmware = staging.File("firmware");
             pipeline::CopyFirmwareTree(options.firmware_template_dir.empty()
                                            ? options.firmware_dir
                                            : options.firmware_template_dir,
                                        run.staged_firmware);
             CodegenOptions codegen;
             codegen.design_path = staging.File("design.json");
             codegen.firmware_dir = run.staged_firmware;
             codegen.allow_miss = options.allow_miss;
             const CodegenSummary result = GenerateGainTable(codegen);
             if (!result.ok()) throw UnusableResult(result.message);
             run.machine_name = result.machine_name;
             run.gain_table = ReadFile(result.header_path);
             WriteFileAtomically(staging.File("gain_table.hpp"), run.gain_table);
             return "generated/gain_table.hpp, " + std::to_string(run.gain_table.size()) +
                    " bytes, sha256 " + Sha256Hex(run.gain_table).substr(0, 12);
           }) &&
      step("firmware",
           [&] {
             run.firmware = pipeline::BuildFirmware(run.staged_firmware,
                                                    staging.File("firmware-build"),
                                                    staging.path().string());
             std::ostringstream message;
             message << "gmaw_fw.elf: flash " << run.firmware.sizes["flash_bytes"]
                     << " bytes, RAM " << run.firmware.sizes["ram_bytes"] << " bytes";
             if (run.firmware.instructions_per_step_mean > 0) {
               message << "; " << std::lround(run.firmware.instructions_per_step_mean)
                       << " instructions per control step (at most "
                       << std::lround(run.firmware.instructions_per_step_worst) << ")";
             }
             return message.str();
           }) &&
      step("simulate",
           [&] {
             const CircuitModel& model = run.identification.identification.model;
             // Both runs switch by the coupled metal transfer, calibrated at
             // the logs' mean E_W on the identified model: the current then
             // drives the phases' lengths, so the closed loop's IVcc and
             // phase times show what the controller does to the transfer
             // (with independent draws they would be the open loop's).
             const double e_w_V = MeanSourceVoltage_V(run.logs);
             MetalTransferOptions transfer;
             std::string transfer_note = "coupled metal transfer";
             try {
               const CoupledTransferOptions defaults;
               transfer.coupled = CalibrateCoupledTransfer(
                   model, e_w_V, RenewalTransferOptions{}, defaults.wire_feed_m_per_s,
                   defaults.melting_m_per_A_s);
               transfer.model = TransferModel::kCoupled;
             } catch (const std::invalid_argument& error) {
               transfer_note = std::string("renewal metal transfer (the coupled one cannot be "
                                           "calibrated here: ") + error.what() + ")";
             }
             ProcessSimulationOptions open_loop;
             open_loop.duration_s = options.closed_loop_duration_s;
             open_loop.seed = options.seed;
             open_loop.excitation.e_w_V = e_w_V;
             open_loop.transfer = transfer;
             run.open_loop = SimulateProcess(model, open_loop).log;
             run.open_loop.path = "openloop-sim.csv";
             WriteWeldLog(staging.File("openloop-sim.csv"), run.open_loop);
             run.open_loop_metrics = ComputeWeldMetrics(run.open_loop);

             ClosedLoopOptions closed_loop;
             closed_loop.duration_s = options.closed_loop_duration_s;
             closed_loop.seed = options.seed;
             closed_loop.transfer = transfer;
             // Every control step's samples, or every so many's (E_W their
             // mean) where the loop is faster than the default log.
             closed_loop.log_rate_Hz = ClosedLoopLogRate_Hz(
                 run.design->controller.control_rate_Hz, closed_loop.log_rate_Hz);
             run.closed_loop = SimulateClosedLoop(model, run.design->controller, closed_loop);
             run.closed_loop->log.path = "closedloop-sim.csv";
             WriteWeldLog(staging.File("closedloop-sim.csv"), run.closed_loop->log);
             run.closed_loop_metrics = run.closed_loop->results.metrics;
             pipeline::WriteMetrics(staging.File("metrics.json"), run);
             std::ostringstream message;
             message << "closed loop dI/dt " << run.closed_loop_metrics.didt_sc_A_per_ms
                     << " A/ms (short circuit), " << run.closed_loop_metrics.didt_arc_A_per_ms
                     << " A/ms (arc), " << transfer_note << " -> metrics.json";
             return message.str();
           }) &&
      step("report", [&] {
        pipeline::WriteReport(staging.File("report.html"), run);
        return std::string("report.html");
      });

  if (done) {
    // Everything is made: put it in place, then the new gain table into
    // the user's firmware tree.
    summary.outputs = CommitOutputs(staging.path(), output_dir);
    if (!options.firmware_template_dir.empty()) {
      // An installed gmaw: the firmware it built, with its gain table, is
      // the output folder's own copy, not the package's template.
      std::error_code ignored;
      fs::remove_all(options.firmware_dir, ignored);
      pipeline::CopyFirmwareTree(run.staged_firmware, options.firmware_dir);
    }
    const std::string header = GainTableHeaderPath(options.firmware_dir);
    std::string previous;
    if (fs::exists(header)) previous = ReadFile(header);
    if (previous != run.gain_table) WriteFileAtomically(header, run.gain_table);
    summary.outputs.push_back(header);
  }
  summary.elapsed_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

}  // namespace gmaw
