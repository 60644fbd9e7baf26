#pragma once
// What the gains must survive beyond the nominal model: explicit scenarios
// of unmodelled dynamics and model error (spec.json's "scenarios",
// control_spec.h), each a discrete loop at the firmware's rate judged as
// the nominal one is (loop_analysis.h),
//
//   L_s(z) = C(z) z^-(d + d_s) P_s(z),
//   P_s(z) = Z{ (1 - e^-sT)/s  P_s(s) G_conv(s) G_sens(s) },
//   G_conv(s) = 1 / (tau_conv s + 1),  G_sens(s) = 1 / (tau_sens s + 1),
//
// with P_s the phase's plant (eq. 29 or 32) at the scenario's parameters,
// d_s extra samples of delay, and the lags sampled with the plant by the
// zero-order hold (an exact discretisation of the whole cascade, not a
// product of separately sampled parts). The scenarios of a phase:
//   - one more sample of delay (extra_delay_samples);
//   - the converter's output lag, each of converter_lag_s;
//   - the current sensor's lag, each of sensor_lag_s (in the loop as the
//     controller sees it: the settling judged is the measured current's);
//   - L -/+ f L_cable (cable_L_fraction, cable_L_H): the cable's part of
//     the known L as it is laid out;
//   - if `combined`, all of these at once: the extra delay, the longest
//     converter lag and the longest sensor lag in cascade, L at its lowest;
//   - each identified parameter of the phase at both ends of its 95 %
//     interval (model.json's ci95, within the model file's range), the
//     others at their estimates;
//   - a parameter the logs did not determine (no standard error, or an
//     interval wider than kUndeterminedIntervalRatio each way) swept
//     log-spaced over the model file's whole range for it
//     (kCircuitModelRanges: the range gmaw-ident searched, where the data
//     could not tell one value from another).
// A scenario passes when its loop is stable, Ms <= peak_sensitivity_max,
// the later of its step's and its switch's settling is within
// settling_time_factor_max times the spec's, and |ramp-rate error| <=
// ramp_rate_error_max. Its cost (for the minimax of --robust) is the
// largest of settling / (factor t_s) and |ramp error| / ramp_rate_error_max,
// so that a cost <= 1 is a pass on both.

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "gmaw/design/control_spec.h"
#include "gmaw/design/loop_analysis.h"
#include "gmaw/design/pid_gains.h"
#include "gmaw/design/transfer_function.h"
#include "gmaw/model/circuit_model.h"

namespace gmaw {

// An interval wider than this ratio each way around the estimate
// (e^{1.96 s} with s the relative standard error above 1) says the logs
// hardly determine the parameter: it is swept over its range instead.
inline constexpr double kUndeterminedIntervalRatio = 7.0;

// One identified parameter as model.json gives it.
struct ParameterUncertainty {
  std::string name;        // "R1_ohm", ... as in model.json
  double estimate = 0;
  double ci95_low = 0;     // meaningful when determined
  double ci95_high = 0;
  bool determined = true;
};

// What the identification says of its parameters: empty for a hand-written
// model (the paper's table), which then gets no interval scenarios.
struct ModelUncertainty {
  std::vector<ParameterUncertainty> short_circuit;
  std::vector<ParameterUncertainty> arc;
  const std::vector<ParameterUncertainty>& phase(Phase p) const {
    return p == Phase::kShortCircuit ? short_circuit : arc;
  }
  bool empty() const { return short_circuit.empty() && arc.empty(); }
};

// Reads $.<phase>.std_error and ci95 of a gmaw-model/1 file: a parameter
// with both is determined unless its interval is wider than the ratio
// above; with a null standard error or interval it is not. A file without
// them (hand-written) gives an empty uncertainty. Throws InputError with
// the JSON path of a malformed interval.
ModelUncertainty ReadModelUncertainty(const std::string& model_path);

enum class ScenarioKind {
  kExtraDelay,
  kConverterLag,
  kSensorLag,
  kInductance,
  kCombined,
  kParameterInterval,
  kUndeterminedParameter,
};
// "extra delay", "converter lag", ... for design.json and the report.
const char* ScenarioKindName(ScenarioKind kind);

struct DesignScenario {
  ScenarioKind kind = ScenarioKind::kExtraDelay;
  std::string name;  // for people: "converter lag 20 us", "R2_ohm = 10 ohm (undetermined)"
  CircuitModel model;
  int extra_delay_samples = 0;
  double converter_lag_s = 0;
  double sensor_lag_s = 0;
};

// The scenarios of one phase, in the order above.
std::vector<DesignScenario> DesignScenarios(const CircuitModel& nominal, Phase phase,
                                            const ScenarioSpec& spec,
                                            const ModelUncertainty& uncertainty);

// G(s) sampled with a zero-order hold at T: the exact discretisation of
// its controllable canonical realisation (Eigen's matrix exponential).
// Throws std::invalid_argument unless G is continuous, strictly proper
// and T > 0.
TransferFunction ZeroOrderHold(const TransferFunction& continuous, double sample_time_s);

// The scenario's loop, as DiscretePhaseLoop builds the nominal one.
PhaseLoop ScenarioPhaseLoop(const DesignScenario& scenario, Phase phase,
                            const PidGains& gains, const ControlSpec& spec);

struct ScenarioResult {
  DesignScenario scenario;
  bool stable = false;
  double peak_sensitivity = 0;
  double gain_margin_dB = 0;
  double phase_margin_deg = 0;
  double settling_time_s = 0;  // the later of the step's and the switch's (+inf: never)
  double ramp_rate_error = 0;  // NaN when unstable
  double cost = 0;             // see above; +infinity when unstable
  bool passes = false;
};

struct PhaseScenarios {
  ScenarioSpec spec;  // what they were judged against
  std::vector<ScenarioResult> results;
  std::size_t failing = 0;
  std::size_t worst = 0;  // index of the largest cost
  bool passes = true;     // every scenario passes (true when there is none)
  double worst_cost() const {
    return results.empty() ? 0.0 : results[worst].cost;
  }
};

// `analysis` with the margins computed (peak_sensitivity_only is ignored).
PhaseScenarios AssessScenarios(const CircuitModel& nominal, Phase phase,
                               const PidGains& gains, const ControlSpec& spec,
                               const ModelUncertainty& uncertainty,
                               const LoopAnalysisOptions& analysis = {.points_per_decade = 50});

// One scenario's figures and verdict from its loop's analysis.
ScenarioResult JudgeScenario(const DesignScenario& scenario, const LoopAnalysis& analysis,
                             const ScenarioSpec& spec);

// design.json's "scenarios" of a phase: each scenario's name, kind,
// figures and verdict, the count failing and the worst.
nlohmann::ordered_json PhaseScenariosToJson(const PhaseScenarios& scenarios);
// "converter lag 30 us: Ms 1.95, settles in 210 us, ramp error 0.4 %"
std::string DescribeScenario(const ScenarioResult& result);

}  // namespace gmaw
