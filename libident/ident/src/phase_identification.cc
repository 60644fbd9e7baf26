#include "gmaw/ident/phase_identification.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>

#include "ident_problem.h"
#include "ident_refine.h"
#include "ident_start.h"
#include "ident_diagnosis.h"
#include "ident_statistics.h"

namespace gmaw {

const char* TerminationName(IdentificationTermination termination) {
  switch (termination) {
    case IdentificationTermination::kConverged: return "converged";
    case IdentificationTermination::kNoConvergence: return "no_convergence";
    case IdentificationTermination::kTooFewSegments: return "too_few_segments";
    case IdentificationTermination::kFailure: return "failure";
  }
  return "failure";
}

std::array<double, kMaxPhaseParameters> PhaseIdentification::theta() const {
  std::array<double, kMaxPhaseParameters> theta{};
  for (std::size_t j = 0; j < parameters.size(); ++j) theta[j] = parameters[j].value;
  return theta;
}

namespace {

using ident_internal::FitPoint;
using ident_internal::PhaseModel;
using ident_internal::ResidualWeights;

// Huber's tuning constant for 95 % efficiency at Gaussian noise, and the
// factor that makes the median absolute deviation a standard deviation.
constexpr double kHuberTuning = 1.345;
constexpr double kMadToSigma = 1.4826;
// Alternations of the joint current+voltage fit between the weighted fit
// and the variances' re-estimate: the weights settle after the second.
constexpr int kVarianceAlternations = 2;

// Residuals (weighted, before any robust loss) at the present point.
std::vector<double> Residuals(const PhaseModel& model, const FitPoint& point) {
  std::vector<double> all, r;
  const auto& segments = model.data().segments;
  for (std::size_t k = 0; k < segments.size(); ++k) {
    r.resize(ident_internal::RowCount(segments[k], point.weights));
    ident_internal::EvaluateSegment(model, segments[k], point.initial_currents_A[k],
                                    point.weights, r.data(), nullptr, nullptr);
    all.insert(all.end(), r.begin(), r.end());
  }
  return all;
}

double Median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  const auto middle = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), middle, values.end());
  return *middle;
}

// Mean squared current and voltage residuals at the present point.
std::pair<double, double> OutputVariances(const PhaseModel& model, const FitPoint& point) {
  double sse[2] = {0, 0};
  double count[2] = {0, 0};
  const ResidualWeights only[2] = {{1.0, 0.0}, {0.0, 1.0}};
  std::vector<double> r;
  const auto& segments = model.data().segments;
  for (int o = 0; o < 2; ++o) {
    for (std::size_t k = 0; k < segments.size(); ++k) {
      r.resize(ident_internal::RowCount(segments[k], only[o]));
      ident_internal::EvaluateSegment(model, segments[k], point.initial_currents_A[k],
                                      only[o], r.data(), nullptr, nullptr);
      for (const double value : r) sse[o] += value * value;
      count[o] += static_cast<double>(r.size());
    }
  }
  return {sse[0] / std::max(1.0, count[0]), sse[1] / std::max(1.0, count[1])};
}

void RecordRun(const ident_internal::RefineResult& run, bool first,
               PhaseIdentificationSummary* summary) {
  const ceres::Solver::Summary& s = run.summary;
  if (first) summary->initial_cost = run.initial_cost;
  summary->final_cost = s.final_cost;
  summary->iterations += run.iterations;
  IdentificationTermination termination = IdentificationTermination::kFailure;
  if (s.termination_type == ceres::CONVERGENCE) {
    termination = IdentificationTermination::kConverged;
  } else if (s.termination_type == ceres::NO_CONVERGENCE) {
    termination = IdentificationTermination::kNoConvergence;
  }
  // The first run that fails decides; later ones do not overwrite it.
  if (first || summary->IsUsable()) {
    summary->termination = termination;
    summary->message = s.message;
  }
}

}  // namespace

PhaseIdentification IdentifyPhase(const IdentificationData& data,
                                  const SourceParameters& known,
                                  const IdentificationOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) {
    throw std::invalid_argument("IdentifyPhase: invalid options: " + why);
  }
  CircuitModel check;
  check.known = known;
  ValidateCircuitModel(check);
  const auto started = std::chrono::steady_clock::now();

  PhaseIdentification result;
  result.phase = data.phase;
  result.exclusions = data.exclusions;
  PhaseIdentificationSummary& summary = result.summary;
  const std::string phase = PhaseName(data.phase);
  if (data.segments.size() < options.min_segments) {
    summary.termination = IdentificationTermination::kTooFewSegments;
    summary.message =
        "the logs hold " + std::to_string(data.segments.size()) + " usable " +
        phase + " segment(s); at least " + std::to_string(options.min_segments) +
        " are needed to determine its parameters (" +
        std::to_string(data.exclusions.segments_with_gap) +
        " dropped for a sampling gap, " +
        std::to_string(data.exclusions.segments_too_short) +
        " too short once the samples around the switches are left out)";
    return result;
  }

  PhaseModel model(data, known);
  const ResidualWeights current_only{1.0, 0.0};
  ident_internal::StartPoint chosen = ident_internal::ChooseStart(
      model, ident_internal::EquationErrorCandidates(data, known), current_only);
  std::array<double, kMaxPhaseParameters> start = chosen.theta;
  summary.equation_error_start = start;
  if (options.global_search) {
    summary.global_search = true;
    start = ident_internal::GlobalSearch(model, start, current_only,
                                         options.global_max_evaluations);
    summary.global_start = start;
  }
  model.SetParameters(start);

  FitPoint point;
  point.weights = current_only;
  point.initial_currents_free = options.initial_current == InitialCurrent::kEstimated;
  const bool moved = start != chosen.theta;  // by the global search
  for (std::size_t k = 0; k < data.segments.size(); ++k) {
    const IdentificationSegment& segment = data.segments[k];
    point.initial_currents_A.push_back(
        !point.initial_currents_free ? segment.i_w_A.front()
        : moved ? ident_internal::OptimalInitialCurrent(model, segment, current_only)
                : chosen.initial_currents_A[k]);
  }

  RecordRun(ident_internal::Refine(model, point, options), true, &summary);
  if (options.outputs == FitOutputs::kCurrentAndVoltage) {
    for (int pass = 0; pass < kVarianceAlternations && summary.IsUsable(); ++pass) {
      const auto [var_i, var_u] = OutputVariances(model, point);
      if (!(var_i > 0 && var_u > 0)) break;
      point.weights = {1.0 / std::sqrt(var_i), 1.0 / std::sqrt(var_u)};
      RecordRun(ident_internal::Refine(model, point, options), false, &summary);
    }
  }
  if (options.loss == ResidualLoss::kHuber && summary.IsUsable()) {
    std::vector<double> r = Residuals(model, point);
    const double center = Median(r);
    for (double& value : r) value = std::abs(value - center);
    const double sigma = kMadToSigma * Median(std::move(r));
    if (sigma > 0) {
      point.huber_delta = kHuberTuning * sigma;
      RecordRun(ident_internal::Refine(model, point, options), false, &summary);
    }
  }

  ident_internal::ComputeStatistics(model, point, options, &result);
  ident_internal::DiagnoseResiduals(model, point, &result);
  result.warnings = ident_internal::IdentificationWarnings(result, options);
  for (std::string& warning : ident_internal::DiagnosisWarnings(result)) {
    result.warnings.push_back(std::move(warning));
  }
  summary.solve_time_s = std::chrono::duration<double>(
                             std::chrono::steady_clock::now() - started).count();
  return result;
}

}  // namespace gmaw
