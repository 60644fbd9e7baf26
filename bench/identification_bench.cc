// The identification's speed on the reference case: a 2-s log at
// 100 kHz (200 000 samples, some 175 short circuits and as many arcs) of
// the paper's circuit, simulated once with a fixed seed into a temporary
// CSV. One core (Ceres with one thread); Google Benchmark's CPU time.
//
//   BM_IdentifyFromCsv   read the CSV and identify both phases: the
//                        issue's figure (target: under 0.1 s)
//   BM_IdentifyModel     the identification alone, log in memory
//   BM_IdentifyModel_CurrentAndVoltage   the joint ML fit
//   BM_DiscretiseWithSensitivity         one Van Loan exponential
//
//   identification_bench [--write-log=PATH] [benchmark flags]
//     --write-log=PATH  write the log to PATH and exit (bench/compare_ident.sh
//                       gives the same file to gmaw-ident and to SciPy)

#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "gmaw/ident/identification_sensitivity.h"
#include "gmaw/ident/model_identification.h"
#include "gmaw/sim/process_simulator.h"
#include "gmaw/log/weld_log.h"

namespace {

constexpr std::uint64_t kSeed = 1;

gmaw::WeldLog MakeLog() {
  gmaw::ProcessSimulationOptions options;
  options.duration_s = 2.0;
  options.acquisition.rate_Hz = 100e3;
  options.seed = kSeed;
  return gmaw::SimulateProcess(gmaw::CircuitModel{}, options).log;
}

const std::string& LogPath() {
  static const std::string path = [] {
    const std::string p = (std::filesystem::temp_directory_path() /
                           ("gmaw-identification-bench-" + std::to_string(::getpid()) + ".csv"))
                              .string();
    gmaw::WriteWeldLog(p, MakeLog());
    return p;
  }();
  return path;
}

gmaw::LogReadOptions IdentReading() {
  gmaw::LogReadOptions read;
  read.require_source_voltage = true;
  return read;
}

void BM_IdentifyFromCsv(benchmark::State& state) {
  const std::string& path = LogPath();
  for (auto _ : state) {
    // Moved in, as gmaw-ident does: a braced list would copy the columns.
    std::vector<gmaw::WeldLog> logs;
    logs.push_back(gmaw::ReadWeldLog(path, IdentReading()));
    const gmaw::ModelIdentification id = gmaw::IdentifyModel(logs, {}, {});
    if (!id.IsUsable()) state.SkipWithError(id.UnusableReason().c_str());
    benchmark::DoNotOptimize(id.model.arc.R_arc_ohm);
  }
}
BENCHMARK(BM_IdentifyFromCsv)->Unit(benchmark::kMillisecond);

void Identify(benchmark::State& state, gmaw::FitOutputs outputs) {
  const std::vector<gmaw::WeldLog> logs = {gmaw::ReadWeldLog(LogPath(), IdentReading())};
  gmaw::IdentificationOptions options;
  options.outputs = outputs;
  for (auto _ : state) {
    const gmaw::ModelIdentification id = gmaw::IdentifyModel(logs, {}, options);
    if (!id.IsUsable()) state.SkipWithError(id.UnusableReason().c_str());
    benchmark::DoNotOptimize(id.model.arc.R_arc_ohm);
  }
}

void BM_IdentifyModel(benchmark::State& state) { Identify(state, gmaw::FitOutputs::kCurrent); }
BENCHMARK(BM_IdentifyModel)->Unit(benchmark::kMillisecond);

void BM_IdentifyModel_CurrentAndVoltage(benchmark::State& state) {
  Identify(state, gmaw::FitOutputs::kCurrentAndVoltage);
}
BENCHMARK(BM_IdentifyModel_CurrentAndVoltage)->Unit(benchmark::kMillisecond);

void BM_DiscretiseWithSensitivity(benchmark::State& state) {
  const gmaw::CircuitModel model;
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        gmaw::DiscretisePhaseWithSensitivity(model, gmaw::Phase::kShortCircuit, 10e-6));
  }
}
BENCHMARK(BM_DiscretiseWithSensitivity)->Unit(benchmark::kMicrosecond);

}  // namespace

int main(int argc, char** argv) {
  for (int k = 1; k < argc; ++k) {
    const std::string_view arg = argv[k];
    if (arg.starts_with("--write-log=")) {
      gmaw::WriteWeldLog(std::string(arg.substr(12)), MakeLog());
      return 0;
    }
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  if (!LogPath().empty()) std::filesystem::remove(LogPath());
  return 0;
}
