#pragma once
// The full gmaw-model/1 file (../INTERFACES.md) of an identification: the
// part every reader needs (known, parameters: ReadCircuitModel in
// circuit_model.h reads it) and what says how far to trust it.
//
//   { "schema": "gmaw-model/1",
//     "known": { "L_H", "RL_ohm" },
//     "set_point": { "variable", "unit", "value" },   (when known)
//     "short_circuit" | "arc": {
//       "parameters":         { "R1_ohm", ... },
//       "std_error":          { ... },            (null: not determined)
//       "relative_std_error": { ... },            (sd of ln theta)
//       "ci95":               { "R1_ohm": [lo, hi], ... },
//       "correlation":        { "parameters": [names], "matrix": [[...]] },
//       "fit": { "mse_current_A2", "mse_voltage_V2", "nrmse_current_pct",
//                "fit_current_pct", "noise_variance_current_A2",
//                "noise_variance_voltage_V2", "segments", "samples",
//                "voltage_samples", "mean_segment_duration_s",
//                "current_range_A": [min, max], "current_mean_A" },
//       "residuals": { "autocorrelation": [lags 1..], "band99",
//                      "autocorrelation_outside", "white",
//                      "input_constant", "input_cross_correlation": [lags 0..]
//                      (null when E_W is constant),
//                      "input_cross_correlation_outside" },
//       "excluded": { "samples_after_switch", "samples_before_switch",
//                     "samples_current_full_scale",
//                     "samples_voltage_full_scale", "segments_with_gap",
//                     "segments_too_short" },
//       "solver": { "termination", "message", "iterations", "initial_cost",
//                   "final_cost", "start": {...}, "global_start": {...} },
//       "warnings": [ "..." ] },
//     "fit": { "mse_current_A2", "mse_voltage_V2" },    (both phases)
//     "identification": { "criterion", "loss", "initial_current",
//                         "global_search", "threshold_V", "hysteresis_V",
//                         "exclude_after_switch_s", "exclude_before_switch_s" },
//     "sources": [ { "path", "sha256", "samples", "rate_Hz",
//                    "short_circuits", "arcs" } ],
//     "validation": [ { "path", "sha256", "samples", "rate_Hz",
//                       "short_circuit": {fit}, "arc": {fit},
//                       "mse_current_A2", "mse_voltage_V2" } ],
//     "verdict": {...},
//     "statistics": { "log_agreement": [...],
//                     "top_level": { "parameters", "phase_statistics", "fit",
//                                    "verdict", "log_agreement" } },
//                    (top_level with a family: what each item comes from)
//     "operating_points": {...} }          (ModelFamilyToJson, with a family)
//
// With a family (logs at several set-points) the top-level "set_point" is
// the family's centre, where the top-level parameters are
// (TopLevelIdentification).
//
// No timing is written: the same logs and options give the same bytes.

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "gmaw/ident/identification_options.h"
#include "gmaw/ident/model_identification.h"
#include "gmaw/ident/operating_point_identification.h"
#include "gmaw/model/set_point.h"

namespace gmaw {

// What model.json says of the procedure's set-points.
struct ModelFileSetPoints {
  std::optional<SetPoint> set_point;  // the top-level "set_point"
  const OperatingPointsIdentification* operating_points = nullptr;  // with a family
};

// model.json's "set_point": { "variable", "unit", "value" }.
nlohmann::ordered_json SetPointJson(const SetPoint& set_point);

// The document; sha256 holds each source's digest (same order as
// result.sources), validation_sha256 each validation log's.
nlohmann::ordered_json ModelFileJson(
    const ModelIdentification& result, const IdentificationOptions& options,
    const std::vector<std::string>& sha256,
    const std::vector<ModelValidation>& validations = {},
    const std::vector<std::string>& validation_sha256 = {},
    const ModelFileSetPoints& set_points = {});

// ModelFileJson with the digests of the files at the sources' paths,
// written atomically to `path`. Throws InputError naming an unreadable
// source or an unwritable output.
void WriteModelFile(const std::string& path, const ModelIdentification& result,
                    const IdentificationOptions& options,
                    const std::vector<ModelValidation>& validations = {});

}  // namespace gmaw
