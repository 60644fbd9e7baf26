#include "gmaw/ident/model_file.h"

#include <cmath>
#include <stdexcept>

#include "gmaw/core/file_io.h"
#include "gmaw/core/output_files.h"
#include "gmaw/ident/identification_sensitivity.h"
#include "gmaw/core/json_file.h"

namespace gmaw {
namespace {

using Json = nlohmann::ordered_json;


Json Numbers(const std::vector<double>& values) {
  Json array = Json::array();
  for (const double value : values) array.push_back(JsonNumber(value));
  return array;
}

const char* CriterionName(FitOutputs outputs) {
  return outputs == FitOutputs::kCurrent ? "current" : "current+voltage";
}
const char* LossName(ResidualLoss loss) {
  return loss == ResidualLoss::kSquared ? "squared" : "huber";
}
const char* InitialCurrentName(InitialCurrent initial) {
  return initial == InitialCurrent::kEstimated ? "estimated" : "measured";
}

Json FitJson(const FitStatistics& fit) {
  Json json;
  json["mse_current_A2"] = JsonNumber(fit.mse_current_A2);
  json["mse_voltage_V2"] = JsonNumber(fit.mse_voltage_V2);
  json["nrmse_current_pct"] = JsonNumber(fit.nrmse_current_pct);
  json["fit_current_pct"] = JsonNumber(fit.fit_current_pct);
  json["noise_variance_current_A2"] = JsonNumber(fit.noise_variance_current_A2);
  json["noise_variance_voltage_V2"] = JsonNumber(fit.noise_variance_voltage_V2);
  json["segments"] = fit.segments;
  json["samples"] = fit.samples;
  json["voltage_samples"] = fit.voltage_samples;
  json["mean_segment_duration_s"] = JsonNumber(fit.mean_segment_duration_s);
  json["current_range_A"] = Json::array({JsonNumber(fit.current_min_A), JsonNumber(fit.current_max_A)});
  json["current_mean_A"] = JsonNumber(fit.current_mean_A);
  return json;
}

Json ThetaJson(Phase phase, const std::array<double, kMaxPhaseParameters>& theta) {
  Json json;
  for (int j = 0; j < PhaseParameterCount(phase); ++j) {
    json[PhaseParameterName(phase, j)] = JsonNumber(theta[j]);
  }
  return json;
}

Json PhaseJson(const PhaseIdentification& phase) {
  Json json;
  Json parameters, std_error, relative, ci95;
  Json names = Json::array();
  for (const ParameterEstimate& estimate : phase.parameters) {
    parameters[estimate.name] = JsonNumber(estimate.value);
    std_error[estimate.name] = JsonNumber(estimate.std_error);
    relative[estimate.name] = JsonNumber(estimate.relative_std_error);
    ci95[estimate.name] = Json::array({JsonNumber(estimate.ci95_low), JsonNumber(estimate.ci95_high)});
    names.push_back(estimate.name);
  }
  json["parameters"] = parameters;
  json["std_error"] = std_error;
  json["relative_std_error"] = relative;
  json["ci95"] = ci95;
  Json matrix = Json::array();
  for (Eigen::Index a = 0; a < phase.correlation.rows(); ++a) {
    Json row = Json::array();
    for (Eigen::Index b = 0; b < phase.correlation.cols(); ++b) {
      row.push_back(JsonNumber(phase.correlation(a, b)));
    }
    matrix.push_back(row);
  }
  json["correlation"] = {{"parameters", names}, {"matrix", matrix}};
  json["fit"] = FitJson(phase.fit);

  const ResidualCorrelation& rc = phase.residuals;
  Json residuals;
  residuals["autocorrelation"] = Numbers(rc.autocorrelation);
  residuals["autocorrelation_white_mean"] = Numbers(rc.autocorrelation_white_mean);
  residuals["band99"] = JsonNumber(rc.band99);
  residuals["autocorrelation_outside"] = rc.autocorrelation_outside;
  residuals["white"] = rc.white;
  residuals["input_constant"] = rc.input_constant;
  residuals["input_cross_correlation"] =
      rc.input_constant ? Json(nullptr) : Numbers(rc.input_cross_correlation);
  residuals["input_cross_correlation_outside"] = rc.input_cross_correlation_outside;
  json["residuals"] = residuals;

  const ResidualDiagnosis& d = phase.diagnosis;
  Json diagnosis;
  diagnosis["spectrum"] = {{"windows", d.spectrum.windows},
                           {"frequency_Hz", Numbers(d.spectrum.frequency_Hz)},
                           {"ratio_to_white", Numbers(d.spectrum.ratio)},
                           {"low_band_Hz", JsonNumber(d.spectrum.low_band_Hz)},
                           {"high_band_Hz", JsonNumber(d.spectrum.high_band_Hz)},
                           {"low_fraction", JsonNumber(d.spectrum.low_fraction)},
                           {"high_fraction", JsonNumber(d.spectrum.high_fraction)},
                           {"low_fraction_white", JsonNumber(d.spectrum.low_fraction_white)},
                           {"high_fraction_white", JsonNumber(d.spectrum.high_fraction_white)},
                           {"peak_frequency_Hz", JsonNumber(d.spectrum.peak_frequency_Hz)},
                           {"peak_ratio", JsonNumber(d.spectrum.peak_ratio)},
                           {"low_frequency_misfit", d.spectrum.low_frequency_misfit},
                           {"high_frequency_misfit", d.spectrum.high_frequency_misfit}};
  const ResidualTimeInPhase& t = d.time_in_phase;
  diagnosis["time_in_phase"] = {{"bin_mean_A", Numbers(t.bin_mean_A)},
                                {"bin_rms_A", Numbers(t.bin_rms_A)},
                                {"mean_slope_A", JsonNumber(t.mean_slope_A)},
                                {"mean_trend_t", JsonNumber(t.mean_trend_t)},
                                {"square_slope_A2", JsonNumber(t.square_slope_A2)},
                                {"square_trend_t", JsonNumber(t.square_trend_t)},
                                {"drift", t.drift},
                                {"growing", t.growing}};
  diagnosis["delay"] = {
      {"sum_squares_A2", d.delay.sum_squares_A2.empty() ? Json(nullptr) : Numbers(d.delay.sum_squares_A2)},
      {"best_samples", d.delay.best_samples},
      {"lr_statistic", JsonNumber(d.delay.lr_statistic)},
      {"significant", d.delay.significant}};
  json["diagnosis"] = diagnosis;

  const IdentificationExclusions& ex = phase.exclusions;
  json["excluded"] = {{"samples_after_switch", ex.samples_after_switch},
                      {"samples_before_switch", ex.samples_before_switch},
                      {"samples_current_full_scale", ex.samples_current_full_scale},
                      {"samples_voltage_full_scale", ex.samples_voltage_full_scale},
                      {"segments_with_gap", ex.segments_with_gap},
                      {"segments_too_short", ex.segments_too_short}};

  const PhaseIdentificationSummary& s = phase.summary;
  Json solver;
  solver["termination"] = TerminationName(s.termination);
  solver["message"] = s.message;
  solver["iterations"] = s.iterations;
  solver["initial_cost"] = JsonNumber(s.initial_cost);
  solver["final_cost"] = JsonNumber(s.final_cost);
  solver["start"] = ThetaJson(phase.phase, s.equation_error_start);
  solver["global_start"] = s.global_search ? ThetaJson(phase.phase, s.global_start) : Json(nullptr);
  json["solver"] = solver;
  json["warnings"] = phase.warnings;
  return json;
}

Json SourceJson(const IdentificationSource& source, const std::string& sha256) {
  return {{"path", source.path},
          {"sha256", sha256},
          {"samples", source.samples},
          {"rate_Hz", JsonNumber(source.rate_Hz)},
          {"short_circuits", source.short_circuits},
          {"arcs", source.arcs}};
}

}  // namespace

nlohmann::ordered_json SetPointJson(const SetPoint& set_point) {
  return {{"variable", SetPointVariableKey(set_point.variable)},
          {"unit", SetPointUnit(set_point.variable)},
          {"value", JsonNumber(set_point.value)}};
}

nlohmann::ordered_json ModelFileJson(const ModelIdentification& result,
                                     const IdentificationOptions& options,
                                     const std::vector<std::string>& sha256,
                                     const std::vector<ModelValidation>& validations,
                                     const std::vector<std::string>& validation_sha256,
                                     const ModelFileSetPoints& set_points) {
  if (sha256.size() != result.sources.size() ||
      validation_sha256.size() != validations.size()) {
    throw std::invalid_argument("ModelFileJson: " + std::to_string(sha256.size()) +
                                " digests for " + std::to_string(result.sources.size()) +
                                " sources, " + std::to_string(validation_sha256.size()) +
                                " for " + std::to_string(validations.size()) +
                                " validation logs");
  }
  Json json;
  json["schema"] = "gmaw-model/1";
  json["known"] = {{"L_H", result.model.known.L_H}, {"RL_ohm", result.model.known.RL_ohm}};
  const OperatingPointsIdentification* family = set_points.operating_points;
  if (family != nullptr) {
    json["set_point"] = SetPointJson({family->variable, family->family.centre()});
  } else if (set_points.set_point) {
    json["set_point"] = SetPointJson(*set_points.set_point);
  }
  json["short_circuit"] = PhaseJson(result.short_circuit);
  json["arc"] = PhaseJson(result.arc);
  json["fit"] = {{"mse_current_A2", JsonNumber(result.mse_current_A2)},
                 {"mse_voltage_V2", JsonNumber(result.mse_voltage_V2)}};
  const SegmentationOptions& seg = options.segmentation;
  json["identification"] = {{"criterion", CriterionName(options.outputs)},
                            {"loss", LossName(options.loss)},
                            {"initial_current", InitialCurrentName(options.initial_current)},
                            {"global_search", options.global_search},
                            {"threshold_V", seg.threshold_V},
                            {"hysteresis_V", seg.hysteresis_V},
                            {"exclude_after_switch_s", options.exclude_after_switch_s},
                            {"exclude_before_switch_s", options.exclude_before_switch_s}};
  Json sources = Json::array();
  for (std::size_t k = 0; k < result.sources.size(); ++k) {
    sources.push_back(SourceJson(result.sources[k], sha256[k]));
  }
  json["sources"] = sources;
  Json validation = Json::array();
  for (std::size_t k = 0; k < validations.size(); ++k) {
    Json entry = SourceJson(validations[k].source, validation_sha256[k]);
    entry["short_circuit"] = FitJson(validations[k].short_circuit);
    entry["arc"] = FitJson(validations[k].arc);
    entry["mse_current_A2"] = JsonNumber(validations[k].mse_current_A2);
    entry["mse_voltage_V2"] = JsonNumber(validations[k].mse_voltage_V2);
    validation.push_back(entry);
  }
  json["validation"] = validation;
  const FitVerdict& verdict = result.verdict;
  json["verdict"] = {{"usable", verdict.usable},
                     {"accepted", verdict.accepted},
                     {"reasons", verdict.reasons},
                     {"causes", verdict.causes},
                     {"noise_sd_current_A", {{"short_circuit", JsonNumber(verdict.noise_sd_current_sc_A)},
                                             {"arc", JsonNumber(verdict.noise_sd_current_arc_A)}}},
                     {"L_from_logs_H", std::isfinite(verdict.L_from_logs_H)
                                           ? Json(verdict.L_from_logs_H) : Json(nullptr)},
                     {"RL_from_logs_ohm", std::isfinite(verdict.RL_from_logs_ohm)
                                              ? Json(verdict.RL_from_logs_ohm) : Json(nullptr)}};
  Json agreement = Json::array();
  for (const LogAgreement& a : result.agreement) {
    Json entry = {{"path", a.path}, {"fitted_alone", a.fitted_alone}, {"agrees", a.agrees()}};
    for (const PhaseAgreement* p : {&a.short_circuit, &a.arc}) {
      entry[p == &a.short_circuit ? "short_circuit" : "arc"] = {
          {"samples", p->samples},
          {"mse_own_A2", JsonNumber(p->mse_own_A2)},
          {"mse_joint_A2", JsonNumber(p->mse_joint_A2)},
          {"lr_statistic", JsonNumber(p->lr_statistic)},
          {"dof", p->dof},
          {"p_value", JsonNumber(p->p_value)},
          {"agrees", p->agrees}};
    }
    agreement.push_back(entry);
  }
  json["statistics"] = {{"log_agreement", agreement}};
  if (family != nullptr) {
    const std::string centre = FormatSetPoint({family->variable, family->family.centre()});
    const OperatingPointIdentification& point = family->points[family->centre_point];
    std::string logs;
    for (const std::string& path : point.log_paths) logs += (logs.empty() ? "" : ", ") + path;
    json["statistics"]["top_level"] = {
        {"parameters", "the family at its centre, " + centre +
                           ": parameters, std_error, relative_std_error and ci95 "
                           "(operating_points.family)"},
        {"phase_statistics", "correlation, fit, residuals, diagnosis, excluded, solver and "
                             "warnings of the fit at the operating point " +
                                 FormatSetPoint({family->variable, point.set_point}) +
                                 " (nearest the centre), on its logs: " + logs},
        {"fit", "every operating point's own fit, pooled over its samples"},
        {"verdict", "every operating point's, each reason prefixed with its set-point"},
        {"log_agreement", "each log against its own operating point's model"}};
    json["operating_points"] = ModelFamilyToJson(family->family);
  }
  return json;
}

void WriteModelFile(const std::string& path, const ModelIdentification& result,
                    const IdentificationOptions& options,
                    const std::vector<ModelValidation>& validations) {
  std::vector<std::string> sha256, validation_sha256;
  for (const IdentificationSource& source : result.sources) {
    sha256.push_back(Sha256OfFile(source.path));
  }
  for (const ModelValidation& validation : validations) {
    validation_sha256.push_back(Sha256OfFile(validation.source.path));
  }
  WriteFileAtomically(path, DumpJson(ModelFileJson(result, options, sha256,
                                                   validations, validation_sha256)));
}

}  // namespace gmaw
