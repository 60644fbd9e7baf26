#pragma once
// The switched controller's design, from a model and a spec to the gains
// of both phases, verified as the firmware runs them: what gmaw-design
// does, callable from C++.
//
// Per phase:
//   1. the root-locus design in continuous time (pid_design.h), the
//      paper's method on the paper's model (29) or (32);
//   2. its verification in discrete time at control_rate_Hz with the
//      computation delay and the zero-order hold (loop_analysis.h), with
//      the controller core's own coefficients;
//   3. the same search directly in the z-plane, on the discrete loop,
//      started from the continuous design: a re-tune if the sampled loop
//      missed the settling time or the Ms bound, and otherwise taken if it
//      meets every constraint with a lower noise gain Kp (1 + N); verified
//      again;
//   4. if the result still misses the settling time, the fastest PID at
//      this rate (FastestPhasePid), taken instead when it settles sooner
//      (it may meet the spec without the design's margins); if even that
//      misses, the fastest settling the rate allows and the lowest control
//      rate, in whole hertz, at which a PID would meet it (found by
//      doubling, then bisection to 2 %).
// Then, with both phases' gains: the controller table
// (MakeControllerConfig), the switched closed-loop simulation (dI/dt per
// phase against its target, settling after switches, time at the E_W
// limits, peak current), once as specified and once without noise, and
// the Monte Carlo robustness (robustness.h).
// The switched loop settles later than the discrete loop's step from the
// onset state: its time runs from the true switch, and the phase detector
// enters the new phase some samples after it (the gradient filter's
// latency, more of the settling time at a low control rate). When a phase
// meets the spec in the discrete loop and misses it only in the switched
// loop, it is designed again for a settling time shorter by the excess
// (and one sample), judged against the spec as asked, up to
// kSwitchedLoopRetunes times; the retuned design is taken only if it then
// meets the whole spec (the method says so), else the first is returned,
// its message naming the fastest switched-loop settling of the designs
// tried: what the rate allows them (40 kHz on the paper's model: 133.6 us
// against 125 us).
//
// Each phase's gains are also verified in the discrete loop against the
// scenarios of design_scenarios.h (an extra sample of delay, the
// converter's and the sensor's lags, L -/+ 50 %, the identified
// parameters across their intervals, an undetermined one across its
// range); a phase that fails one is designed again at a lower Ms bound
// (scenario_peak_sensitivities), the first that passes taken.
//
// meets_spec: both phases settle in time in the discrete loop and pass
// their scenarios, and in the
// switched closed loop each phase's dI/dt is within `didt_tolerance` of
// its target and, in the same run without noise (the transient, not the
// noise the loop feeds back), every phase settles after its switch within
// the spec's time; and the phase detector misses no onset, neither in
// those two runs nor in any model of the Monte Carlo (a missed onset runs
// the phase on the other phase's gains: the message says which threshold
// or gains to change). A design that misses is returned whole,
// with meets_spec false and a message saying what is missed; the caller
// decides (gmaw-design exits 3 unless --allow-miss).
//
// EvaluateController judges given gains (gains.json) the same way, without
// designing: per phase, whether they meet the spec and by what margin.

#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "gmaw/design/closed_loop_simulation.h"
#include "gmaw/design/control_spec.h"
#include "gmaw/design/controller_config.h"
#include "gmaw/design/design_scenarios.h"
#include "gmaw/design/loop_analysis.h"
#include "gmaw/design/pid_design.h"
#include "gmaw/design/pid_gains.h"
#include "gmaw/design/robust_design.h"
#include "gmaw/design/robustness.h"
#include "gmaw/design/time_response.h"
#include "gmaw/model/circuit_model.h"

namespace gmaw {

// The design's closed-loop run: 0.5 s, about forty cycles.
ClosedLoopOptions DesignClosedLoopOptions();

struct ControllerDesignOptions {
  PidDesignOptions pid;
  // The final verification: a finer frequency grid than the search's.
  LoopAnalysisOptions verification;
  // Rates tried for a phase that no gain meets: up to this multiple of
  // the spec's control rate.
  double max_rate_factor = 16;
  bool simulate_closed_loop = true;
  ClosedLoopOptions closed_loop = DesignClosedLoopOptions();
  // The paper's worst case on its machine was 5 % (table 9).
  double didt_tolerance = 0.05;
  bool assess_robustness = true;
  RobustnessOptions robustness;
  // The scenarios of design_scenarios.h (the spec's "scenarios"), with the
  // identification's intervals (ReadModelUncertainty; empty: none known).
  // A phase whose gains fail a scenario is designed again with the search's
  // Ms bound lowered to each of scenario_peak_sensitivities in turn, the
  // first design that meets the whole spec taken.
  bool assess_scenarios = true;
  ModelUncertainty uncertainty;
  std::vector<double> scenario_peak_sensitivities = {1.7, 1.5, 1.35};
  // --robust: after the nominal design, each phase's gains chosen by the
  // minimax of robust_design.h from the nominal ones, judged as the nominal
  // design is, the nominal design kept beside them.
  bool robust = false;
  // Without `robust`: when a phase meets its settling time nominally but
  // fails a scenario even at the lower Ms bounds, the robust design for
  // that phase, the nominal kept beside it (gmaw-design's and the pipeline's default;
  // --nominal-only turns it off).
  bool robust_fallback = true;
  RobustSearchOptions robust_search;

  // Throws std::invalid_argument naming the values unless every part is
  // valid, max_rate_factor > 1 and 0 < didt_tolerance < 1.
  void Validate() const;
};

struct PhaseDesign {
  Phase phase = Phase::kShortCircuit;
  PidGains gains;
  // How the gains came about: "root locus (continuous)", "z-plane re-tune",
  // "z-plane refinement (less noise gain)", "fastest at this rate", or
  // "given" (EvaluateController).
  std::string method;
  std::optional<PidDesignResult> continuous_design;
  std::optional<PidDesignResult> z_plane_design;
  bool retuned_in_z_plane = false;
  LoopAnalysis continuous_loop;  // the chosen gains in s
  LoopAnalysis discrete_loop;    // and as the firmware runs them
  // The discrete loop's step response (time_response.h), and whether it
  // keeps within the spec's overshoot_max and rise_time_max_s (true when
  // neither is asked).
  StepCharacteristics step;
  bool meets_step = true;
  // The gains in each scenario of design_scenarios.h (empty when not
  // assessed).
  PhaseScenarios scenarios;
  // The discrete loop settles within the spec's time, its step keeps
  // within the bounds asked, and every scenario passes.
  bool meets_spec = false;
  // spec t_s - discrete settling time (negative: late; -infinity: never).
  double settling_margin_s = 0;
  // When no gain meets the spec at this rate (NaN otherwise; the rate is
  // NaN too if none up to max_rate_factor would).
  double fastest_settling_time_s = std::numeric_limits<double>::quiet_NaN();
  double control_rate_that_meets_Hz = std::numeric_limits<double>::quiet_NaN();
  std::string message;
};

// With --robust: the nominal design the minimax started from, and the
// searches.
struct NominalBeside {
  PhaseDesign short_circuit;
  PhaseDesign arc;
  bool meets_spec = false;
  std::string message;
  RobustPhaseSearch short_circuit_search;
  RobustPhaseSearch arc_search;
  const PhaseDesign& phase(Phase p) const {
    return p == Phase::kShortCircuit ? short_circuit : arc;
  }
  const RobustPhaseSearch& search(Phase p) const {
    return p == Phase::kShortCircuit ? short_circuit_search : arc_search;
  }
};

struct ControllerDesign {
  CircuitModel model;
  ControlSpec spec;
  PhaseDesign short_circuit;
  PhaseDesign arc;
  ControllerConfig controller;
  std::optional<ClosedLoopSimulation> closed_loop;
  // The same run without noise and with an ideal converter.
  std::optional<ClosedLoopSimulation> noise_free_closed_loop;
  ClosedLoopOptions closed_loop_options;
  double didt_tolerance = 0.05;
  std::optional<RobustnessResult> robustness;
  std::optional<NominalBeside> nominal;  // --robust only
  bool meets_spec = false;
  std::string message;

  const PhaseDesign& phase(Phase p) const {
    return p == Phase::kShortCircuit ? short_circuit : arc;
  }
  SwitchedPidGains gains() const { return {short_circuit.gains, arc.gains}; }
};

inline constexpr int kSwitchedLoopRetunes = 2;

// Throws std::invalid_argument for an invalid model, spec or options.
ControllerDesign DesignController(const CircuitModel& model,
                                  const ControlSpec& spec,
                                  const ControllerDesignOptions& options = {});
ControllerDesign EvaluateController(const CircuitModel& model,
                                    const ControlSpec& spec,
                                    const SwitchedPidGains& gains,
                                    const ControllerDesignOptions& options = {});

// One phase only (steps 1 to 4), for callers that design a phase alone.
PhaseDesign DesignPhase(const CircuitModel& model, Phase phase,
                        const ControlSpec& spec,
                        const ControllerDesignOptions& options = {});
PhaseDesign EvaluatePhase(const CircuitModel& model, Phase phase,
                          const ControlSpec& spec, const PidGains& gains,
                          const ControllerDesignOptions& options = {},
                          const std::string& method = "given");
// The phase designed for `target_settling_time_s` instead of the spec's
// (a retune for the switched loop) and judged against `spec` as asked;
// its method names the target.
PhaseDesign DesignPhaseForSettling(const CircuitModel& model, Phase phase,
                                   const ControlSpec& spec, double target_settling_time_s,
                                   const ControllerDesignOptions& options = {});

}  // namespace gmaw
