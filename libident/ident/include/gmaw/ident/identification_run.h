#pragma once
// What gmaw-ident does, as one call: read the weld logs, identify both
// phases (model_identification.h), score the model on the validation logs,
// and write model.json (model_file.h) and the report
// (identification_report.h). A C++ caller gets the same as the tool.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "gmaw/ident/identification_options.h"
#include "gmaw/ident/model_identification.h"
#include "gmaw/ident/operating_point_identification.h"
#include "gmaw/log/weld_log.h"

namespace gmaw {

struct IdentificationRequest {
  std::vector<std::string> log_paths;
  SourceParameters known;
  LogReadOptions read;  // E_W is required whatever this says
  IdentificationOptions options;
  std::string model_path;                  // model.json to write
  std::vector<std::string> validate_paths;  // scored, not fitted
  std::string report_path;                 // "" for no report
  // Write the model even when its verdict is unusable (model.json's
  // "verdict" records it); otherwise such a fit is UnusableResult.
  bool accept_poor_fit = false;
  // --set-point values, as given: "6.5 m/min" for every log without a
  // `# set_point:` line, "LOG=6.5 m/min" for one log (a fitted or a
  // validation log). operating_point_identification.h.
  std::vector<std::string> set_points;
};

struct IdentificationResult {
  // Logs at one set-point (or none): the identification of all of them.
  // Logs at several: the top-level model (TopLevelIdentification: the
  // family at its centre, the centre point's fit statistics).
  ModelIdentification identification;
  std::vector<ModelValidation> validations;
  // The logs' one set-point, when they have one.
  std::optional<SetPoint> set_point;
  // Logs at 2 or more set-points: every point, the shared tests, the family.
  std::optional<OperatingPointsIdentification> operating_points;
  // Each validation log's set-point, with a family (it is scored on the
  // family there); empty otherwise.
  std::vector<double> validation_set_points;
};

// Logs at several set-points (their `# set_point:` lines or
// request.set_points) are identified per operating point and as a family
// (operating_point_identification.h); a validation log is then scored on
// the family at its own set-point, which must be known and in the range.
//
// Throws InputError for a log that cannot be read or lacks a phase, for
// non-physical known values, for set-points that disagree or are missing
// (ResolveLogSetPoints), or an output that cannot be written; throws
// UnusableResult naming the phase and the reason (Ceres' own message when
// it did not converge) when a phase is not usable, and when the fit's
// verdict is unusable (model_identification.h, FitVerdict: the reasons and
// the likely cause) unless accept_poor_fit (with a family: any point's
// fit, named by its set-point). Either way no output is
// written: the model and the report are both made before either is.
IdentificationResult RunIdentification(const IdentificationRequest& request);

// The plain summary gmaw-ident prints: per phase each parameter with its
// standard error and 95 % interval, the fit and the warnings; both phases'
// MSE beside the paper's; the validation scores.
std::string IdentificationSummaryText(const IdentificationResult& result);

// Parses --known "L_H=1.8e-4,RL_ohm=0.016": both keys, each once, each
// finite and positive. Throws InputError naming --known and the item.
SourceParameters ParseKnownValues(std::string_view text);

}  // namespace gmaw
