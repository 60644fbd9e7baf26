// The open-loop simulator's speed, samples written to memory per second
// (issue: at least 20 million), and the weld-log writer's speed in MB/s.

#include <benchmark/benchmark.h>

#include "gmaw/sim/process_simulator.h"
#include "gmaw/log/weld_log.h"

namespace gmaw {
namespace {

// The paper's experiment: 2 s at 50 kHz, 100 000 samples; the result's
// storage is reused across iterations as an acquisition's buffer would be.
void SimulateOpenLoop(benchmark::State& state, TransferModel transfer) {
  ProcessSimulationOptions options;
  options.transfer.model = transfer;
  ProcessSimulation result;
  std::uint64_t seed = 1;
  for (auto _ : state) {
    options.seed = seed++;
    SimulateProcess(CircuitModel{}, options, &result);
    benchmark::DoNotOptimize(result.log.i_w_A.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(result.log.size()));
  state.counters["samples_per_s"] = benchmark::Counter(
      static_cast<double>(state.iterations() * result.log.size()), benchmark::Counter::kIsRate);
}

void BM_SimulateOpenLoopRenewal(benchmark::State& state) {
  SimulateOpenLoop(state, TransferModel::kRenewal);
}
BENCHMARK(BM_SimulateOpenLoopRenewal)->Unit(benchmark::kMillisecond);

void BM_SimulateOpenLoopCoupled(benchmark::State& state) {
  SimulateOpenLoop(state, TransferModel::kCoupled);
}
BENCHMARK(BM_SimulateOpenLoopCoupled)->Unit(benchmark::kMillisecond);

// FormatWeldLog of the same 100 000-sample log (four columns), bytes of
// CSV produced per second.
void BM_FormatWeldLog(benchmark::State& state) {
  const ProcessSimulation simulation = SimulateProcess(CircuitModel{}, ProcessSimulationOptions{});
  std::size_t bytes = 0;
  for (auto _ : state) {
    const std::string text = FormatWeldLog(simulation.log);
    bytes = text.size();
    benchmark::DoNotOptimize(text.data());
  }
  state.SetBytesProcessed(state.iterations() * static_cast<std::int64_t>(bytes));
}
BENCHMARK(BM_FormatWeldLog)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace gmaw

BENCHMARK_MAIN();
