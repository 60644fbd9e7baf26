#pragma once
// Weld logs with a known truth for the identification's tests: the
// process simulator (process_simulator.h) on two circuits, at a chosen
// length, rate and seed.
//
// - The paper's circuit (data/model-paper.json): C = 2 F, R2 C = 20 ms,
//   eight times the 2.5-ms short circuits, so R2 and C are nearly
//   unidentifiable from constant-E_W data (a finding the identification
//   must report, not hide).
// - A circuit that is not the paper's: R1 = 15 mOhm, R2 = 12 mOhm,
//   C = 100 mF (R2 C = 1.2 ms, shorter than a short circuit, so every
//   parameter shows; the bridge's voltage stays under 9 V, clear of the
//   14.4-V threshold), R_arc = 50 mOhm, E_ac = 14 V.

#include <array>
#include <cmath>
#include <cstdint>

#include "gmaw/model/circuit_model.h"
#include "gmaw/ident/identification_sensitivity.h"
#include "gmaw/sim/process_simulator.h"

namespace gmaw::testing {

inline CircuitModel PaperCircuit() { return CircuitModel{}; }

inline CircuitModel FastCapacitorCircuit() {
  CircuitModel model;
  model.short_circuit = {0.015, 0.012, 0.100};
  model.arc = {0.050, 14.0};
  return model;
}

struct SimulatedLogOptions {
  double duration_s = 0.5;
  double rate_Hz = 50e3;
  std::uint64_t seed = 1;
  ExcitationKind excitation = ExcitationKind::kConstant;
  double current_full_scale_A = 1024;  // the simulator's default
};

inline ProcessSimulation SimulateLog(const CircuitModel& model,
                                     const SimulatedLogOptions& options) {
  ProcessSimulationOptions simulation;
  simulation.duration_s = options.duration_s;
  simulation.seed = options.seed;
  simulation.acquisition.rate_Hz = options.rate_Hz;
  simulation.acquisition.current_full_scale_A = options.current_full_scale_A;
  simulation.excitation.kind = options.excitation;
  return SimulateProcess(model, simulation);
}

// The variance of the logged current's error: the transducer's Gaussian
// noise plus the ADC's rounding, LSB^2 / 12.
inline double CurrentNoiseVariance_A2(const ProcessSimulationOptions& options) {
  const AcquisitionOptions& a = options.acquisition;
  const double lsb = a.adc_bits > 0 ? 2.0 * a.current_full_scale_A / std::ldexp(1.0, a.adc_bits) : 0.0;
  return a.current_noise_sd_A * a.current_noise_sd_A + lsb * lsb / 12.0;
}

inline std::array<double, kMaxPhaseParameters> Truth(const CircuitModel& model, Phase phase) {
  return PhaseParameters(model, phase);
}

}  // namespace gmaw::testing
