#pragma once
// How the designed controller fares when the identified model is wrong:
// a Monte Carlo over models whose identified parameters, theta_sc =
// (R_1, R_2, C) and theta_ea = (R_arc, E_ac), are each perturbed by up to
// +/- `perturbation` (30 %: about the 95 % confidence intervals of a short
// identification run); L and R_L, known a priori, stay.
//
// The models: first the 2^5 = 32 corners of the box (every parameter at
// -30 % or +30 %: where a worst case of a monotone effect lies), then
// models drawn uniformly in the box (gmaw::Random, fixed seed) up to
// `models`. For each model, with the designed gains:
//   - each phase's discrete loop (loop_analysis.h): stable, settling time
//     (the later of the step response's and the one after a phase
//     change), Ms;
//   - the switched closed loop (closed_loop_simulation.h) over a short
//     noise-free run, every model with the same seed (the same droplets,
//     so the differences are the model's): dI/dt error per phase, on the
//     true current over the exact phases (a perturbed arc voltage can sit
//     inside the segmentation's hysteresis band, where a log-based figure
//     would measure the segmentation, not the loop), and the worst
//     settling after a switch.
// The summary is the worst case over the models of each figure, with the
// index of the model that gave it.

#include <cstddef>
#include <cstdint>
#include <vector>

#include <nlohmann/json.hpp>

#include "gmaw/design/closed_loop_simulation.h"
#include "gmaw/design/control_spec.h"
#include "gmaw/design/loop_analysis.h"
#include "gmaw/design/pid_gains.h"
#include "gmaw/model/circuit_model.h"

namespace gmaw {

// The closed-loop run of each model: 60 ms (about five cycles of each
// phase at the paper's durations), without noise or quantisation, so that
// what differs from model to model is the model's doing (the nominal
// design's own run shows the noise).
ClosedLoopOptions ShortClosedLoopOptions();

struct RobustnessOptions {
  int models = 200;
  double perturbation = 0.30;
  std::uint64_t seed = 5;
  bool simulate_closed_loop = true;
  // A short run per model: long enough for a few cycles of each phase.
  ClosedLoopOptions closed_loop = ShortClosedLoopOptions();
  LoopAnalysisOptions analysis{.points_per_decade = 50};

  // Throws std::invalid_argument unless models >= 32 (the corners),
  // 0 <= perturbation < 1, and the closed-loop options are valid.
  void Validate() const;
};

struct RobustnessPhaseSample {
  bool stable = false;
  double settling_time_s = 0;   // discrete loop: the later of the step's and the switch's
  double peak_sensitivity = 0;  // Ms
  double didt_error = 0;        // closed loop, on the true current (NaN: none)
  double switch_settling_max_s = 0;  // closed loop, worst after a switch (NaN: none)
  std::size_t missed_detections = 0;  // onsets of this phase the detector missed
};

struct RobustnessSample {
  CircuitModel model;
  RobustnessPhaseSample short_circuit;
  RobustnessPhaseSample arc;
  const RobustnessPhaseSample& phase(Phase p) const {
    return p == Phase::kShortCircuit ? short_circuit : arc;
  }
};

struct RobustnessPhaseSummary {
  std::size_t unstable = 0;
  double worst_settling_time_s = 0;  // +infinity if any is unstable
  std::size_t worst_settling_model = 0;
  double worst_peak_sensitivity = 0;
  std::size_t worst_peak_sensitivity_model = 0;
  double worst_didt_error = 0;       // the largest |error|, signed
  std::size_t worst_didt_model = 0;
  double worst_switch_settling_s = 0;
  std::size_t meeting_settling = 0;  // models that settle within the spec
  // Models whose closed loop missed an onset of this phase: the controller
  // then runs the other phase's PID and ramp through it, and the dI/dt
  // errors of both phases show it.
  std::size_t models_missing_detections = 0;
};

struct RobustnessResult {
  RobustnessOptions options;
  std::vector<RobustnessSample> samples;
  RobustnessPhaseSummary short_circuit;
  RobustnessPhaseSummary arc;
  bool all_stable = false;
  const RobustnessPhaseSummary& phase(Phase p) const {
    return p == Phase::kShortCircuit ? short_circuit : arc;
  }
};

// The models of the Monte Carlo (corners, then uniform draws).
std::vector<CircuitModel> PerturbedModels(const CircuitModel& nominal,
                                          const RobustnessOptions& options);

RobustnessResult AssessRobustness(const CircuitModel& nominal,
                                  const ControlSpec& spec,
                                  const SwitchedPidGains& gains,
                                  const RobustnessOptions& options = {});

// design.json's $.robustness: the options and the summary, plus each
// model's figures as arrays (for the histogram).
nlohmann::ordered_json RobustnessToJson(const RobustnessResult& result);

}  // namespace gmaw
