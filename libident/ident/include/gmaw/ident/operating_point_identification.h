#pragma once
// Identification across a welding procedure: logs recorded at several
// set-points (set_point.h), each operating point identified on its own
// logs, the test of whether the points share each phase's parameters,
// and the family of models between them (operating_points.h).
//
// With K >= 2 distinct set-points s_1 < ... < s_K:
// 1. each point k is identified alone, IdentifyModel on its logs only: the
//    logs-agree-with-the-joint-model test applies inside a point, never
//    across set-points (logs at different set-points are not expected to
//    share one model);
// 2. per phase (p parameters), the joint fit over every log (shared
//    parameters) against the K per-point fits (separate), on the current's
//    residual sums of squares over the same N samples:
//      LR = N ln(SSE_shared / SSE_separate)  ~  chi^2(p (K - 1))
//      AIC_shared = N ln(SSE_shared / N) + 2 p,
//      AIC_separate = N ln(SSE_separate / N) + 2 p K
//    (each segment's initial current is a nuisance parameter of both and
//    cancels); shared when the p-value >= kSharedPValue and AIC_shared <=
//    AIC_separate;
// 3. FitModelFamily on each point's estimates (value, std_error, ci95 as the
//    point's PhaseIdentification reports them). A std_error the data leave
//    undetermined (NaN or zero) is taken as the value itself (a 100 %
//    error: the point then weighs next to nothing in the family's fit).

#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "gmaw/ident/identification_options.h"
#include "gmaw/ident/model_identification.h"
#include "gmaw/log/weld_log.h"
#include "gmaw/model/operating_points.h"
#include "gmaw/model/set_point.h"

namespace gmaw {

// gmaw-ident's --set-point values: "6.5 m/min" (every log without a
// `# set_point:` line) or "LOG=6.5 m/min" (that log, as named on the
// command line). Parsed with ParseSetPoint.
struct SetPointFlags {
  std::optional<SetPoint> every;
  std::vector<std::pair<std::string, SetPoint>> per_log;
};

// Throws InputError naming the flag: a malformed set-point, "LOG=" with no
// set-point, the default given twice, or one log given twice.
SetPointFlags ParseSetPointFlags(const std::vector<std::string>& flags);

// Each log's set-point: its `# set_point:` line (LogSetPoint), else its
// LOG= flag, else the default flag, else none. Throws InputError (exit 2)
// - naming the flag, for a LOG= that names none of `logs` (nor of
//   `other_paths`, the validation logs, which may be named too);
// - naming the log, its line and the flag, when a LOG= flag disagrees with
//   the log's line;
// - naming a log of each, for logs in two variables (m/min and V);
// - naming the logs without one, when some logs have a set-point and
//   others none (a log cannot be placed in the procedure).
std::vector<std::optional<SetPoint>> ResolveLogSetPoints(
    const std::vector<WeldLog>& logs, const SetPointFlags& flags,
    const std::vector<std::string>& other_paths = {});

// The set-point of one log not fitted (a validation log): its line, else
// its LOG= flag, else the default; the same disagreement refused.
std::optional<SetPoint> ResolveOneSetPoint(const WeldLog& log, const SetPointFlags& flags);

// One operating point: its set-point, its logs, and their identification.
struct OperatingPointIdentification {
  double set_point = 0;                 // in the variable's unit
  std::vector<std::size_t> log_indices;  // into the logs given
  std::vector<std::string> log_paths;
  ModelIdentification identification;   // IdentifyModel on these logs only
};

struct OperatingPointsIdentification {
  SetPointVariable variable = SetPointVariable::kWireFeedSpeed;
  std::vector<OperatingPointIdentification> points;  // ascending set-points
  // Each phase fitted over every log at once (the shared-parameters
  // hypothesis), for the test only.
  PhaseIdentification joint_short_circuit;
  PhaseIdentification joint_arc;
  ModelFamily family;
  // The point nearest the family's centre (the lower one of two as near):
  // the top-level model file's phase statistics come from its fit.
  std::size_t centre_point = 0;

  // Every point's identification converged in both phases.
  bool IsUsable() const;
  // "at 6.5 m/min: short circuit: ..." for the first that did not.
  std::string UnusableReason() const;
};

// The shared-parameters test of one phase (above): `joint` fitted over
// every log, `separate` the same phase fitted per point.
SharedParametersTest TestSharedParameters(const PhaseIdentification& joint,
                                          const std::vector<const PhaseIdentification*>& separate);

// Identifies each point, the joint fits and the family. `set_points[k]` is
// logs[k]'s; at least two distinct values, one variable. Throws as
// IdentifyModel does (InputError naming a log without both phases), and
// std::invalid_argument for fewer than two set-points or mismatched sizes.
// The family is fitted only when every point converged (IsUsable);
// otherwise `family` is left empty.
OperatingPointsIdentification IdentifyOperatingPoints(const std::vector<WeldLog>& logs,
                                                      const std::vector<SetPoint>& set_points,
                                                      const SourceParameters& known,
                                                      const IdentificationOptions& options);

// The one model a single-model reader sees: the family at its centre
// (family.At(centre())) as the parameters, each parameter's standard error
// the family's there, its 95 % interval exp(ln theta -/+ 1.96 sd) with
// sd = std_error / theta as the identification's own (always positive;
// a shared phase's is then its joint fit's); the phases' fit, residuals,
// diagnosis, solver and warnings those of the centre point's fit; the
// sources and segments of every log; the MSE of both phases pooled over
// every point's own fit; the agreement of every point's logs within their
// point; the verdict covering every point (its reasons prefixed with the
// point's set-point).
// Needs the family (IsUsable); throws std::invalid_argument otherwise.
ModelIdentification TopLevelIdentification(const OperatingPointsIdentification& points);

}  // namespace gmaw
