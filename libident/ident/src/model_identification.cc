#include "gmaw/ident/model_identification.h"

#include <algorithm>
#include <chrono>
#include <stdexcept>

#include "gmaw/core/errors.h"
#include "gmaw/ident/identification_sensitivity.h"
#include "gmaw/core/number_text.h"
#include "fit_verdict.h"
#include "ident_problem.h"
#include "ident_statistics.h"

namespace gmaw {
namespace {

std::string Volts(double value) { return FormatDouble("%.3g V", value); }

IdentificationSource Describe(const WeldLog& log,
                              const std::vector<PhaseSegment>& segments) {
  IdentificationSource source;
  source.path = log.path;
  source.samples = log.size();
  source.rate_Hz = log.rate_Hz;
  for (const PhaseSegment& segment : segments) {
    (segment.phase == Phase::kShortCircuit ? source.short_circuits : source.arcs)++;
  }
  return source;
}

void RequireIdentifiable(const WeldLog& log) {
  if (!log.has_source_voltage() || !log.has_current() || !log.has_joint_voltage()) {
    throw InputError(log.path +
                     ": identification needs the source voltage E_W, the weld "
                     "current and the joint voltage (columns e_w_V, i_w_A, "
                     "u_arc_V, or --columns)");
  }
}

// Both phases must be there: a log without short circuits is either not
// short-circuit transfer or read with the wrong threshold or columns.
void RequireBothPhases(const WeldLog& log, const IdentificationSource& source,
                       const SegmentationOptions& segmentation) {
  if (source.short_circuits > 0 && source.arcs > 0) return;
  const auto [lo, hi] = std::minmax_element(log.u_arc_V.begin(), log.u_arc_V.end());
  const std::string range = "the joint voltage ranges from " + Volts(*lo) +
                            " to " + Volts(*hi);
  // The channels' faults that show here, before any fit: a joint voltage
  // that is all negative (inverted), or one that never falls to the
  // threshold while the E_W column does (the two swapped).
  std::string hint;
  if (*hi <= 0) {
    hint = "; the joint-voltage channel looks inverted (a DC weld's is positive)";
  } else if (source.short_circuits == 0 && log.has_source_voltage()) {
    const auto [ew_lo, ew_hi] = std::minmax_element(log.e_w_V.begin(), log.e_w_V.end());
    const auto i_lo = std::min_element(log.i_w_A.begin(), log.i_w_A.end());
    if (*ew_lo < segmentation.threshold_V && *lo >= segmentation.threshold_V) {
      hint = "; the E_W column falls to " + Volts(*ew_lo) +
             ": are E_W and u_arc swapped (--columns ew=NAME,uarc=NAME)?";
    } else if (*i_lo < segmentation.threshold_V && *lo >= segmentation.threshold_V) {
      hint = "; the current column falls to " + FormatDouble("%.3g", *i_lo) +
             ", as a joint voltage does: are the current and u_arc swapped "
             "(--columns iw=NAME,uarc=NAME)?";
    }
  }
  if (source.short_circuits == 0) {
    throw InputError(
        log.path + ": no complete short circuit found: a short circuit is "
        "where the joint voltage falls below the threshold of " +
        Volts(segmentation.threshold_V) + ", and " + range +
        " (set the threshold with --threshold-V)" + hint);
  }
  throw InputError(
      log.path + ": no complete arc found: an arc is where the joint voltage "
      "rises above the threshold plus hysteresis, " +
      Volts(segmentation.threshold_V + segmentation.hysteresis_V) + ", and " +
      range + " (set the threshold with --threshold-V)" + hint);
}

void CheckInputs(const SourceParameters& known, const IdentificationOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) {
    throw std::invalid_argument("IdentifyModel: invalid options: " + why);
  }
  CircuitModel check;
  check.known = known;
  ValidateCircuitModel(check);
}

// Combined MSE of both phases, weighted by their samples.
double Pooled(double a, std::size_t na, double b, std::size_t nb) {
  const double n = static_cast<double>(na + nb);
  return n > 0 ? (a * static_cast<double>(na) + b * static_cast<double>(nb)) / n : 0.0;
}

}  // namespace

std::string ModelIdentification::UnusableReason() const {
  for (const PhaseIdentification* p : {&short_circuit, &arc}) {
    if (!p->summary.IsUsable()) {
      return std::string(PhaseName(p->phase)) + ": " +
             TerminationName(p->summary.termination) + ": " + p->summary.message;
    }
  }
  return "";
}

FitVerdict JudgeIdentification(const std::vector<WeldLog>& logs, const ModelIdentification& id,
                               const IdentificationOptions& options) {
  if (logs.size() != id.segments.size()) {
    throw std::invalid_argument("JudgeIdentification: " + std::to_string(logs.size()) +
                                " logs for " + std::to_string(id.segments.size()) +
                                " segmented ones");
  }
  return ident_internal::JudgeFit(logs, id, options);
}

ModelIdentification IdentifyModel(const std::vector<WeldLog>& logs,
                                  const SourceParameters& known,
                                  const IdentificationOptions& options) {
  CheckInputs(known, options);
  if (logs.empty()) throw std::invalid_argument("IdentifyModel: no logs");
  const auto started = std::chrono::steady_clock::now();
  ModelIdentification result;
  result.model.known = known;
  for (const WeldLog& log : logs) {
    RequireIdentifiable(log);
    result.segments.push_back(SegmentPhases(log, options.segmentation));
    result.sources.push_back(Describe(log, result.segments.back()));
    RequireBothPhases(log, result.sources.back(), options.segmentation);
  }
  for (const Phase phase : {Phase::kShortCircuit, Phase::kArc}) {
    const IdentificationData data =
        PrepareIdentificationData(logs, result.segments, phase, options);
    PhaseIdentification identified = IdentifyPhase(data, known, options);
    if (!identified.parameters.empty()) {
      SetPhaseParameters(phase, identified.theta(), &result.model);
    }
    (phase == Phase::kShortCircuit ? result.short_circuit : result.arc) =
        std::move(identified);
  }
  const FitStatistics& sc = result.short_circuit.fit;
  const FitStatistics& arc = result.arc.fit;
  result.mse_current_A2 = Pooled(sc.mse_current_A2, sc.samples, arc.mse_current_A2, arc.samples);
  result.mse_voltage_V2 = Pooled(sc.mse_voltage_V2, sc.voltage_samples,
                                 arc.mse_voltage_V2, arc.voltage_samples);
  if (result.IsUsable()) {
    if (logs.size() > 1) {
      result.agreement = ident_internal::CompareLogs(
          logs, result, options,
          [&](const WeldLog& log) { return IdentifyModel({log}, known, options); });
    }
    result.verdict = JudgeIdentification(logs, result, options);
  }
  result.elapsed_s = std::chrono::duration<double>(
                         std::chrono::steady_clock::now() - started).count();
  return result;
}

ModelValidation ValidateModel(const CircuitModel& model, const WeldLog& log,
                              const IdentificationOptions& options) {
  CheckInputs(model.known, options);
  ValidateCircuitModel(model);
  RequireIdentifiable(log);
  const std::vector<std::vector<PhaseSegment>> segments = {
      SegmentPhases(log, options.segmentation)};
  ModelValidation validation;
  validation.source = Describe(log, segments.front());
  RequireBothPhases(log, validation.source, options.segmentation);
  const std::span<const WeldLog> logs(&log, 1);
  for (const Phase phase : {Phase::kShortCircuit, Phase::kArc}) {
    const IdentificationData data = PrepareIdentificationData(logs, segments, phase, options);
    ident_internal::PhaseModel phase_model(data, model.known);
    phase_model.SetParameters(PhaseParameters(model, phase));
    ident_internal::FitPoint point;
    point.initial_currents_free = options.initial_current == InitialCurrent::kEstimated;
    for (const IdentificationSegment& segment : data.segments) {
      point.initial_currents_A.push_back(
          point.initial_currents_free
              ? ident_internal::OptimalInitialCurrent(phase_model, segment, point.weights)
              : segment.i_w_A.front());
    }
    PhaseIdentification scored;
    scored.phase = phase;
    ident_internal::ComputeFit(phase_model, point, options, &scored);
    (phase == Phase::kShortCircuit ? validation.short_circuit : validation.arc) = scored.fit;
  }
  const FitStatistics& sc = validation.short_circuit;
  const FitStatistics& arc = validation.arc;
  validation.mse_current_A2 = Pooled(sc.mse_current_A2, sc.samples, arc.mse_current_A2, arc.samples);
  validation.mse_voltage_V2 = Pooled(sc.mse_voltage_V2, sc.voltage_samples,
                                     arc.mse_voltage_V2, arc.voltage_samples);
  return validation;
}

}  // namespace gmaw
