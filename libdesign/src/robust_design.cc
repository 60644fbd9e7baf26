#include "gmaw/design/robust_design.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <vector>

#include <nlopt.hpp>

#include "gmaw/design/phase_onset.h"
#include "gmaw/design/pid_gains.h"
#include "gmaw/core/json_file.h"

namespace gmaw {
namespace {

// An Ms beyond its bound costs this much per unit of excess.
constexpr double kPeakSensitivityWeight = 10.0;

struct RobustProblem {
  const CircuitModel* model = nullptr;
  Phase phase = Phase::kShortCircuit;
  const ControlSpec* spec = nullptr;
  const std::vector<DesignScenario>* scenarios = nullptr;
  const PidDesignOptions* pid = nullptr;
  const LoopAnalysisOptions* analysis = nullptr;
  std::array<double, 4> lower{}, upper{};
  int evaluations = 0;
  double best_cost = std::numeric_limits<double>::infinity();
  PidGains best;
};

std::array<double, 4> Variables(const PidGains& gains) {
  double w_a = 0, w_b = 0;
  ZerosOfGains(gains, &w_a, &w_b);
  return {std::log(w_a), std::log(w_b), std::log(gains.N), std::log(gains.Kp)};
}

PidGains GainsOf(const double* x) {
  return GainsFromZeros(std::exp(x[0]), std::exp(x[1]), std::exp(x[2]), std::exp(x[3]));
}

// The largest closed-loop pole's modulus (in z): how far from stable.
double SpectralRadius(const LoopAnalysis& a) {
  double radius = 0;
  for (const auto& p : a.closed_loop_poles) radius = std::max(radius, std::abs(p));
  return radius;
}

// One loop's share of J: its cost against `allowed_s`, and the penalties.
// An unstable loop costs kUnstablePenalty and more the farther its poles
// lie outside the unit circle, so that the search sees the way back.
double LoopCost(const LoopAnalysis& a, double allowed_s, double ramp_error_max,
                double peak_sensitivity_max) {
  if (!a.stable) return kUnstablePenalty * (1 + std::max(0.0, SpectralRadius(a) - 1));
  peak_sensitivity_max *= 1 - kRobustSearchMargin;
  const double settling_s =
      std::max(a.settling_time_from_response_s, a.settling_time_after_switch_s);
  double cost = std::max(settling_s / allowed_s, std::abs(a.ramp_rate_error) / ramp_error_max);
  if (!std::isfinite(cost)) cost = kUnstablePenalty / 2;  // stable but never settles
  if (a.margins.peak_sensitivity > peak_sensitivity_max) {
    cost += kPeakSensitivityWeight * (a.margins.peak_sensitivity - peak_sensitivity_max);
  }
  return cost;
}

double Objective(unsigned n, const double* x, double* gradient, void* data) {
  (void)n;
  (void)gradient;  // derivative-free
  auto* problem = static_cast<RobustProblem*>(data);
  ++problem->evaluations;
  PidGains gains;
  try {
    gains = GainsOf(x);
  } catch (const std::invalid_argument&) {
    return 2 * kUnstablePenalty;
  }
  const double cost = RobustCost(*problem->model, problem->phase, *problem->spec,
                                 *problem->scenarios, gains, *problem->pid, *problem->analysis);
  if (cost < problem->best_cost) {
    problem->best_cost = cost;
    problem->best = gains;
  }
  return cost;
}

}  // namespace

void RobustSearchOptions::Validate() const {
  analysis.Validate();
  if (max_evaluations < 10) {
    throw std::invalid_argument("RobustSearchOptions: max_evaluations = " +
                                std::to_string(max_evaluations) + " (need >= 10)");
  }
}

double RobustCost(const CircuitModel& model, Phase phase, const ControlSpec& spec,
                  const std::vector<DesignScenario>& scenarios, const PidGains& gains,
                  const PidDesignOptions& pid, const LoopAnalysisOptions& analysis) {
  const PhaseSpec& asked = spec.phase(phase);
  const ScenarioSpec& bounds = spec.scenarios;
  // The nominal loop with the nominal design's own margins in time and in
  // amplitude (pid_design.h): the switched loop's detection latency and the
  // noise take the rest, and a slow tail just inside the band is not taken
  // for settled.
  ControlSpec narrowed = spec;
  (phase == Phase::kShortCircuit ? narrowed.short_circuit : narrowed.arc).settling_band *=
      pid.settling_band_fraction;
  const LoopAnalysis nominal = AnalyseDiscreteLoop(model, phase, gains, narrowed, analysis);
  double cost = LoopCost(nominal, (1 - pid.settling_margin) * asked.settling_time_s,
                         pid.max_ramp_rate_error, pid.max_peak_sensitivity);
  double unstable = 0;  // the penalties of the unstable loops, summed
  if (cost >= kUnstablePenalty) unstable += cost;
  for (const DesignScenario& scenario : scenarios) {
    const LoopAnalysis a = AnalyseLoop(
        ScenarioPhaseLoop(scenario, phase, gains, spec), asked,
        PhaseOnsetOf(scenario.model, spec, phase, analysis.short_circuit_duration_s), analysis);
    const double c = LoopCost(a, bounds.settling_time_factor_max * asked.settling_time_s,
                              bounds.ramp_rate_error_max, bounds.peak_sensitivity_max);
    if (c >= kUnstablePenalty) unstable += c;
    cost = std::max(cost, c);
  }
  return unstable > 0 ? unstable : cost;
}

RobustPhaseSearch RobustPhasePid(const CircuitModel& model, Phase phase,
                                 const ControlSpec& spec,
                                 const ModelUncertainty& uncertainty,
                                 const PidGains& nominal, const PidDesignOptions& pid,
                                 const RobustSearchOptions& options) {
  options.Validate();
  pid.Validate();
  spec.Validate();
  const std::vector<DesignScenario> scenarios =
      DesignScenarios(model, phase, spec.scenarios, uncertainty);
  RobustProblem problem;
  problem.model = &model;
  problem.phase = phase;
  problem.spec = &spec;
  problem.scenarios = &scenarios;
  problem.pid = &pid;
  problem.analysis = &options.analysis;
  problem.lower = {std::log(pid.zero_min_rad_per_s), std::log(pid.zero_min_rad_per_s),
                   std::log(pid.N_min), std::log(pid.Kp_min_V_per_A)};
  problem.upper = {std::log(pid.zero_max_rad_per_s), std::log(pid.zero_max_rad_per_s),
                   std::log(pid.N_max), std::log(pid.Kp_max_V_per_A)};
  RobustPhaseSearch search;
  search.start = nominal;
  search.scenarios = static_cast<int>(scenarios.size());
  search.start_cost =
      RobustCost(model, phase, spec, scenarios, nominal, pid, options.analysis);
  problem.best_cost = search.start_cost;
  problem.best = nominal;
  std::vector<std::array<double, 4>> starts = {Variables(nominal)};
  for (double factor : kRobustStartGainFactors) {
    std::array<double, 4> x = starts.front();
    x[3] += std::log(factor);
    starts.push_back(x);
  }
  for (std::array<double, 4> x0 : starts) {
    for (int k = 0; k < 4; ++k) {
      x0[static_cast<std::size_t>(k)] = std::clamp(x0[static_cast<std::size_t>(k)],
                                                   problem.lower[static_cast<std::size_t>(k)],
                                                   problem.upper[static_cast<std::size_t>(k)]);
    }
    nlopt::opt optimiser(nlopt::LN_SBPLX, 4);
    optimiser.set_lower_bounds(std::vector<double>(problem.lower.begin(), problem.lower.end()));
    optimiser.set_upper_bounds(std::vector<double>(problem.upper.begin(), problem.upper.end()));
    optimiser.set_min_objective(Objective, &problem);
    optimiser.set_maxeval(options.max_evaluations);
    optimiser.set_xtol_abs(1e-4);
    optimiser.set_initial_step(0.2);
    std::vector<double> x(x0.begin(), x0.end());
    double cost = 0;
    try {
      optimiser.optimize(x, cost);
    } catch (const nlopt::roundoff_limited&) {
      // The best point so far is kept by the problem.
    }
  }
  search.gains = problem.best;
  search.cost = problem.best_cost;
  search.evaluations = problem.evaluations;
  return search;
}

nlohmann::ordered_json RobustPhaseSearchToJson(const RobustPhaseSearch& s) {
  using Json = nlohmann::ordered_json;
  Json j;
  j["objective"] = "minimax over the nominal loop and the scenarios of max(settling / "
                   "allowed, |ramp error| / ramp_rate_error_max), stability and Ms bounded";
  j["scenarios"] = s.scenarios;
  j["start_gains"] = PidGainsToJson(s.start);
  j["start_cost"] = JsonNumber(s.start_cost);
  j["cost"] = JsonNumber(s.cost);
  j["evaluations"] = s.evaluations;
  return j;
}

}  // namespace gmaw
