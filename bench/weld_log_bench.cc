// The weld-log reader's throughput, in MB/s of CSV, on a 50-MB log of
// gmaw's own format (what gmaw-sim writes), generated deterministically
// into a temporary file: short-circuit cycles of the paper's table 7 at
// 50 kHz, with the 12-bit ADC's codes for current and voltage and the
// controller's E_W.
//
//   weld_log_bench [--log=PATH] [--write-log=PATH] [benchmark flags]
//     --write-log=PATH  write the log to PATH and exit (bench/compare_reader.sh
//                       reads the same file with numpy.loadtxt)
//     --log=PATH        time the reader on PATH instead of a generated log

#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "gmaw/core/file_io.h"
#include "gmaw/core/output_files.h"
#include "gmaw/core/random.h"
#include "gmaw/log/weld_log.h"

namespace {

constexpr double kTargetBytes = 50e6;
constexpr double kRate_Hz = 50e3;
constexpr std::uint64_t kSeed = 20240611;

double Quantise(double x, double lsb) { return lsb * std::round(x / lsb); }

// `rows` samples of a controlled weld: 55 A/ms up in 2.5-ms short
// circuits, 22 A/ms down to 137 A in 12.6-ms arcs, with noise.
gmaw::WeldLog MakeLog(std::size_t rows) {
  gmaw::Random random(kSeed);
  gmaw::WeldLog log;
  log.metadata = {{"simulator", "weld_log_bench"}, {"seed", std::to_string(kSeed)}};
  double phase_end_s = random.LogNormal(12.6e-3, 6.8e-3);
  bool short_circuit = false;
  double i = 137, phase_start_s = 0, i_start = 137;
  for (std::size_t k = 0; k < rows; ++k) {
    const double t = static_cast<double>(k) / kRate_Hz;
    if (t >= phase_end_s) {
      short_circuit = !short_circuit;
      phase_start_s = t;
      i_start = i;
      phase_end_s = t + (short_circuit ? random.LogNormal(2.5e-3, 1.5e-3)
                                       : random.LogNormal(12.6e-3, 6.8e-3));
    }
    const double since = t - phase_start_s;
    i = short_circuit ? i_start + 55e3 * since : std::max(137.0, i_start - 22e3 * since);
    const double u = short_circuit ? 0.01 * i : 11 + 0.088 * i;
    log.time_s.push_back(t);
    log.e_w_V.push_back(Quantise(u + 0.016 * i + random.Normal(0, 0.5), 100.0 / 4096));
    log.i_w_A.push_back(Quantise(i + random.Normal(0, 2.0), 0.5));
    log.u_arc_V.push_back(Quantise(u + random.Normal(0, 0.25), 0.0625));
  }
  return log;
}

std::string MakeLogText() {
  constexpr std::size_t kTrialRows = 10000;
  const double bytes_per_row =
      static_cast<double>(gmaw::FormatWeldLog(MakeLog(kTrialRows)).size()) / kTrialRows;
  return gmaw::FormatWeldLog(MakeLog(static_cast<std::size_t>(kTargetBytes / bytes_per_row)));
}

std::string& LogPath() {
  static std::string path;
  return path;
}

void BM_ReadWeldLog(benchmark::State& state) {
  const auto bytes = static_cast<std::int64_t>(std::filesystem::file_size(LogPath()));
  for (auto _ : state) {
    gmaw::WeldLog log = gmaw::ReadWeldLog(LogPath());
    benchmark::DoNotOptimize(log.i_w_A.data());
  }
  state.SetBytesProcessed(state.iterations() * bytes);
}
BENCHMARK(BM_ReadWeldLog)->Unit(benchmark::kMillisecond);

void BM_ParseWeldLogInMemory(benchmark::State& state) {
  const std::string text = gmaw::ReadFile(LogPath());
  for (auto _ : state) {
    gmaw::WeldLog log = gmaw::ParseWeldLog(text, LogPath());
    benchmark::DoNotOptimize(log.i_w_A.data());
  }
  state.SetBytesProcessed(state.iterations() * static_cast<std::int64_t>(text.size()));
}
BENCHMARK(BM_ParseWeldLogInMemory)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  std::vector<char*> passed;
  std::string write_path;
  for (int a = 0; a < argc; ++a) {
    const std::string_view arg = argv[a];
    if (arg.rfind("--log=", 0) == 0) {
      LogPath() = std::string(arg.substr(6));
    } else if (arg.rfind("--write-log=", 0) == 0) {
      write_path = std::string(arg.substr(12));
    } else {
      passed.push_back(argv[a]);
    }
  }
  if (!write_path.empty()) {
    gmaw::WriteFileAtomically(write_path, MakeLogText());
    return 0;
  }
  std::filesystem::path generated;
  if (LogPath().empty()) {
    generated = std::filesystem::temp_directory_path() /
                ("gmaw-weld-log-bench-" + std::to_string(::getpid()) + ".csv");
    gmaw::WriteFileAtomically(generated.string(), MakeLogText());
    LogPath() = generated.string();
  }
  int count = static_cast<int>(passed.size());
  benchmark::Initialize(&count, passed.data());
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  if (!generated.empty()) std::filesystem::remove(generated);
  return 0;
}
