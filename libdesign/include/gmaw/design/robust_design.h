#pragma once
// gmaw-design --robust: one phase's PID chosen by its worst case over the
// scenarios of design_scenarios.h and the nominal model, a minimax
//
//   min_g  J(g),   J(g) = max( c_0(g), c_1(g), ..., c_n(g) ) + penalties,
//
// with c_0 the nominal loop's cost, max(settling / ((1 - m) t_s), |ramp
// error| / e_0), its settling into the band narrowed by f_b, with the
// nominal design's settling margin m, band fraction f_b and ramp-rate error
// e_0 (pid_design.h: 20 %, half the band, 1 %: the room the switched loop's
// detection latency and the noise take), and c_k the k-th scenario's,
// max(settling / (f t_s), |ramp error| / e_max) (f =
// settling_time_factor_max, e_max = ramp_rate_error_max), subject to stability in every scenario and Ms
// within its bound (the search's max_peak_sensitivity nominally, the
// scenarios' peak_sensitivity_max in each scenario, both less
// kRobustSearchMargin, for the verification's exact settling times and
// grid): an Ms beyond its bound adds ten times the excess, and J of gains
// with unstable loops is the sum over them of kUnstablePenalty (1 + rho -
// 1), rho the largest closed-loop pole's modulus, so that the search finds
// its way back to stability. J <= 1
// is a design that meets the nominal settling time and passes every
// scenario; below 1 the search goes on lowering the worst case.
//
// Variables: ln w_a, ln w_b, ln N, ln Kp of the PID's zero form
// (pid_design.h), within the search's bounds; NLopt's Sbplx from the
// nominal design's gains (and from those gains with Kp scaled by each of
// kRobustStartGainFactors: a slower loop is often the robust one), the
// evaluations bounded by max_evaluations per start. The nominal gains are
// kept if nothing better is found, so the robust worst case is never
// worse than the nominal one.

#include <string>

#include <nlohmann/json.hpp>

#include "gmaw/design/control_spec.h"
#include "gmaw/design/design_scenarios.h"
#include "gmaw/design/loop_analysis.h"
#include "gmaw/design/pid_design.h"
#include "gmaw/design/pid_gains.h"
#include "gmaw/model/circuit_model.h"

namespace gmaw {

inline constexpr double kUnstablePenalty = 1e3;
inline constexpr double kRobustSearchMargin = 0.03;
inline constexpr double kRobustStartGainFactors[] = {0.5};

struct RobustSearchOptions {
  int max_evaluations = 300;  // per start
  // The loops inside the search: a coarse grid, Ms only, interpolated
  // settling times (as pid_design.h's search).
  LoopAnalysisOptions analysis{
      .points_per_decade = 40, .interpolate_settling = true, .peak_sensitivity_only = true};

  // Throws std::invalid_argument unless evaluations >= 10 and the analysis is valid.
  void Validate() const;
};

struct RobustPhaseSearch {
  PidGains start;          // the nominal design's gains
  PidGains gains;          // the minimax's
  double start_cost = 0;   // J at the start (search's analysis)
  double cost = 0;         // J at the result
  int evaluations = 0;
  int scenarios = 0;       // n
};

// The minimax of one phase from `nominal` (see above).
RobustPhaseSearch RobustPhasePid(const CircuitModel& model, Phase phase,
                                 const ControlSpec& spec,
                                 const ModelUncertainty& uncertainty,
                                 const PidGains& nominal, const PidDesignOptions& pid,
                                 const RobustSearchOptions& options = {});

// J of given gains, as the search computes it.
double RobustCost(const CircuitModel& model, Phase phase, const ControlSpec& spec,
                  const std::vector<DesignScenario>& scenarios, const PidGains& gains,
                  const PidDesignOptions& pid, const LoopAnalysisOptions& analysis);

nlohmann::ordered_json RobustPhaseSearchToJson(const RobustPhaseSearch& search);

}  // namespace gmaw
