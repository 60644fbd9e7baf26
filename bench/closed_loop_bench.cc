// Speed of the switched closed-loop simulation (target: at least 5 million
// controller steps per second), and of the controller core's step alone.
// The paper's model, specification and 5 % gains, default noise and ADC,
// renewal and coupled transfer; the storage is reused from run to run, as
// in a Monte Carlo over models. items_per_second is controller steps.

#include <string>

#include <benchmark/benchmark.h>

#include "gmaw/controller/switched_current_controller.h"
#include "gmaw/design/closed_loop_simulation.h"
#include "gmaw/design/controller_config.h"
#include "gmaw/core/random.h"

namespace gmaw {
namespace {

const std::string kData = std::string(GMAW_SOURCE_DIR) + "/data/";

ControllerConfig PaperTable() {
  return MakeControllerConfig(ReadGainsFile(kData + "gains-paper-5pct.json"),
                              ReadControlSpec(kData + "spec-paper.json"));
}

// Arguments: plant substeps per control period, transfer (0 renewal, 1
// coupled).
void BM_ClosedLoop(benchmark::State& state) {
  const CircuitModel model = ReadCircuitModel(kData + "model-paper.json");
  const ControllerConfig table = PaperTable();
  ClosedLoopOptions options;
  options.duration_s = 0.5;
  options.plant_substeps = static_cast<int>(state.range(0));
  if (state.range(1) == 1) options.transfer.model = TransferModel::kCoupled;
  ClosedLoopSimulation simulation;
  std::uint64_t steps = 0;
  for (auto _ : state) {
    SimulateClosedLoop(model, table, options, &simulation);
    steps += simulation.results.control_steps;
    benchmark::DoNotOptimize(simulation.results.peak_current_A);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(steps));
}
BENCHMARK(BM_ClosedLoop)
    ->ArgNames({"substeps", "coupled"})
    ->Args({1, 0})
    ->Args({2, 0})
    ->Args({4, 0})
    ->Args({4, 1})
    ->Unit(benchmark::kMillisecond);

// The core's step on measurements drawn once (so that the draws are not
// timed): a steady arc with noise.
void BM_ControllerStep(benchmark::State& state) {
  controller::SwitchedCurrentController controller;
  controller.Init(PaperTable());
  controller.Reset(controller::ControlPhase::kArc, 200.0f, 28.0f);
  constexpr int kSamples = 4096;
  float current[kSamples];
  float voltage[kSamples];
  Random random(1);
  for (int k = 0; k < kSamples; ++k) {
    current[k] = static_cast<float>(random.Normal(200.0, 2.0));
    voltage[k] = static_cast<float>(random.Normal(28.6, 0.25));
  }
  int k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(controller.Step(current[k], voltage[k]));
    k = (k + 1) & (kSamples - 1);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_ControllerStep);

}  // namespace
}  // namespace gmaw
BENCHMARK_MAIN();
