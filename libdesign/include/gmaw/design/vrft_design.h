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

nlohmann::ordered_json VrftPhaseToJson(const VrftPhaseResult& result);
// design.json's "vrft" section: the options, the logs, each phase.
nlohmann::ordered_json VrftDesignToJson(const VrftDesign& design);

}  // namespace gmaw
