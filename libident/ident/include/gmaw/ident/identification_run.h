#pragma once
// What gmaw-ident does, as one call: read the weld logs, identify both
// phases (model_identification.h), score the model on the validation logs,
// and write model.json (model_file.h) and the report
// (identification_report.h). A C++ caller gets the same as the tool.

#include <string>
#include <string_view>
#include <vector>

#include "gmaw/ident/identification_options.h"
#include "gmaw/ident/model_identification.h"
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
};

struct IdentificationResult {
  ModelIdentification identification;
  std::vector<ModelValidation> validations;
};

// Throws InputError for a log that cannot be read or lacks a phase, for
// non-physical known values, or an output that cannot be written; throws
// UnusableResult naming the phase and the reason (Ceres' own message when
// it did not converge) when a phase is not usable, and when the fit's
// verdict is unusable (model_identification.h, FitVerdict: the reasons and
// the likely cause) unless accept_poor_fit. Either way no output is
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
