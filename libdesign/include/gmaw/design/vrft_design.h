#pragma once
// gmaw-design --from-logs: both phases' PIDs by VRFT (vrft.h) from
// open-loop weld logs, and what the data alone say of them.
//
// The logs: each needs E_W, the current and the joint voltage; its phases
// are found by phase_segmentation.h with the spec's threshold; a log
// written in closed loop (its metadata names a design) is refused, since
// the current's noise then reaches E_W through the controller and the
// instruments are no longer independent of it. The log's rate must be a
// whole multiple m of the control rate: the current is taken every m-th
// sample and E_W averaged over each control period (the E_W the plant
// integrates over it). Segments holding a sampling gap or a saturated
// sample are left out, and so are segments shorter than the filters'
// transient (vrft.h); how many, is said.
//
// Verdict from the data: each phase's gains are valid, the loop closed
// with the data's auxiliary model is stable and settles within the spec's
// time, and, when least squares is the estimator asked for, its Kp is
// within least_squares_bias_max of the instrumental-variables estimate
// (otherwise the noise's bias makes the design unusable: exit 3 with the
// bias). With a model (--model), gmaw-design also judges the gains as it
// judges any (EvaluateController).

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "gmaw/design/control_spec.h"
#include "gmaw/design/vrft.h"
#include "gmaw/log/phase_segmentation.h"
#include "gmaw/log/weld_log.h"

namespace gmaw {

struct VrftLogSummary {
  std::string path;
  std::string sha256;
  double rate_Hz = 0;
  int decimation = 1;
  int short_circuit_segments = 0;
  int arc_segments = 0;
  int segments_left_out = 0;  // a gap or a saturated sample in them
};

struct VrftPhaseSegments {
  std::vector<VrftSegment> short_circuit;
  std::vector<VrftSegment> arc;
  std::vector<VrftLogSummary> logs;
  const std::vector<VrftSegment>& phase(Phase p) const {
    return p == Phase::kShortCircuit ? short_circuit : arc;
  }
};

// Throws InputError naming the log for a log VRFT cannot use (see above).
VrftPhaseSegments VrftSegmentsFromLogs(const std::vector<WeldLog>& logs,
                                       const ControlSpec& spec);

struct VrftDesign {
  VrftOptions options;
  std::vector<VrftLogSummary> logs;
  VrftPhaseResult short_circuit;
  VrftPhaseResult arc;
  bool meets_spec = false;  // from the data alone
  std::string message;
  const VrftPhaseResult& phase(Phase p) const {
    return p == Phase::kShortCircuit ? short_circuit : arc;
  }
  SwitchedPidGains gains() const { return {short_circuit.gains, arc.gains}; }
};

// Both phases; throws InputError when a phase cannot be designed from the
// data (with what is missing).
VrftDesign DesignVrft(const VrftPhaseSegments& segments, const ControlSpec& spec,
                      const VrftOptions& options = {});

// gmaw-design --plan-experiment: the PRBS that determines Kp to a
// relative standard error `precision`, from the VRFT estimate's
// covariance on the logs at hand. The IV estimate's variance falls as
// 1 / (A^2 N): with the logs' amplitude A (half E_W's range), clock and
// total duration, a relative error s on Kp needs the duration times
// (s / precision)^2 at the same amplitude, or the amplitude times
// s / precision at the same duration (at most E_0: E_W cannot go below
// zero). The clock is kept (the shortest run of a constant E_W, in
// samples), and the b_i the same experiment would give is said too.
struct ExperimentPlanPhase {
  Phase phase = Phase::kShortCircuit;
  double Kp_relative_error = 0;
  double b_i_relative_error = 0;
  double duration_needed_s = 0;     // at the logs' amplitude
  double amplitude_needed_V = 0;    // over the logs' duration
  bool amplitude_feasible = true;   // amplitude_needed_V <= E_0
  double b_i_relative_error_at_plan = 0;  // with duration_needed_s
};
struct ExperimentPlan {
  double precision = 0.01;
  double duration_s = 0;      // of the logs, together
  double amplitude_V = 0;     // half the range of E_W
  double operating_point_V = 0;  // E_0: the mean of E_W
  int clock_samples = 0;      // at the logs' rate
  double rate_Hz = 0;
  ExperimentPlanPhase short_circuit;
  ExperimentPlanPhase arc;
  std::string message;
};
ExperimentPlan PlanExperiment(const std::vector<WeldLog>& logs, const VrftDesign& design,
                              double precision);

nlohmann::ordered_json VrftPhaseToJson(const VrftPhaseResult& result);
// design.json's "vrft" section: the options, the logs, each phase.
nlohmann::ordered_json VrftDesignToJson(const VrftDesign& design);

}  // namespace gmaw
