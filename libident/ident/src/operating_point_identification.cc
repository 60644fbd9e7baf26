#include "gmaw/ident/operating_point_identification.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>

#include "gmaw/core/chi_square.h"
#include "gmaw/core/errors.h"
#include "gmaw/log/log_set_point.h"

namespace gmaw {
namespace {

std::string FlagText(const std::string& flag) { return "--set-point \"" + flag + "\""; }

bool SameSetPoint(const SetPoint& a, const SetPoint& b) {
  return a.variable == b.variable && a.value == b.value;
}

std::string AtSetPoint(SetPointVariable variable, double value) {
  return "at " + FormatSetPoint({variable, value});
}

// The log's line, its LOG= flag or the default, checked against each other.
std::optional<SetPoint> SetPointOf(const WeldLog& log, const SetPointFlags& flags) {
  const std::optional<SetPoint> line = LogSetPoint(log);
  const SetPoint* named = nullptr;
  for (const auto& [path, set_point] : flags.per_log) {
    if (path == log.path) named = &set_point;
  }
  if (line && named && !SameSetPoint(*line, *named)) {
    throw InputError(log.path + ": its metadata says `# set_point: " + FormatSetPoint(*line) +
                     "` and --set-point \"" + log.path + "=" + FormatSetPoint(*named) +
                     "\" disagrees");
  }
  if (line) return line;
  if (named) return *named;
  return flags.every;
}

// The normal distribution's two-sided 95 % quantile.
constexpr double kZ95 = 1.96;

// The standard error a family's fit can weigh: the point's, or the value
// itself where the data left it undetermined.
double UsableStdError(const ParameterEstimate& estimate) {
  if (std::isfinite(estimate.std_error) && estimate.std_error > 0) return estimate.std_error;
  const double magnitude = std::abs(estimate.value);
  return magnitude > 0 ? magnitude : 1.0;
}

PointEstimate ToPointEstimate(const ParameterEstimate& estimate) {
  PointEstimate point;
  point.value = estimate.value;
  point.std_error = UsableStdError(estimate);
  point.ci95_low = std::isfinite(estimate.ci95_low) ? estimate.ci95_low
                                                      : estimate.value - kZ95 * point.std_error;
  point.ci95_high = std::isfinite(estimate.ci95_high) ? estimate.ci95_high
                                                        : estimate.value + kZ95 * point.std_error;
  return point;
}

const ParameterEstimate* FindEstimate(const PhaseIdentification& phase, const std::string& name) {
  for (const ParameterEstimate& e : phase.parameters) {
    if (e.name == name) return &e;
  }
  return nullptr;
}

double SumSquares(const FitStatistics& fit) {
  return fit.mse_current_A2 * static_cast<double>(fit.samples);
}

PhaseIdentification JointPhase(const std::vector<WeldLog>& logs,
                               const std::vector<std::vector<PhaseSegment>>& segments, Phase phase,
                               const SourceParameters& known,
                               const IdentificationOptions& options) {
  const IdentificationData data = PrepareIdentificationData(logs, segments, phase, options);
  return IdentifyPhase(data, known, options);
}

}  // namespace

SetPointFlags ParseSetPointFlags(const std::vector<std::string>& flags) {
  SetPointFlags parsed;
  for (const std::string& flag : flags) {
    const std::size_t equals = flag.rfind('=');
    if (equals == std::string::npos) {
      if (parsed.every) {
        throw InputError(FlagText(flag) + ": a set-point for every log without one is given "
                         "twice (the first: " + FormatSetPoint(*parsed.every) + ")");
      }
      parsed.every = ParseSetPoint(flag, FlagText(flag));
      continue;
    }
    const std::string path = flag.substr(0, equals);
    const std::string value = flag.substr(equals + 1);
    if (path.empty()) throw InputError(FlagText(flag) + ": no log before '=' (LOG=6.5 m/min)");
    if (value.empty()) throw InputError(FlagText(flag) + ": no set-point after '=' (LOG=6.5 m/min)");
    for (const auto& [known_path, set_point] : parsed.per_log) {
      if (known_path == path) {
        throw InputError(FlagText(flag) + ": " + path + " is given a set-point twice (the first: " +
                         FormatSetPoint(set_point) + ")");
      }
    }
    parsed.per_log.emplace_back(path, ParseSetPoint(value, FlagText(flag)));
  }
  return parsed;
}

std::optional<SetPoint> ResolveOneSetPoint(const WeldLog& log, const SetPointFlags& flags) {
  return SetPointOf(log, flags);
}

std::vector<std::optional<SetPoint>> ResolveLogSetPoints(
    const std::vector<WeldLog>& logs, const SetPointFlags& flags,
    const std::vector<std::string>& other_paths) {
  for (const auto& [path, set_point] : flags.per_log) {
    // A named copy: clang 14 does not capture a structured binding.
    const std::string& flag_path = path;
    const bool is_log = std::any_of(logs.begin(), logs.end(),
                                    [&](const WeldLog& log) { return log.path == flag_path; });
    const bool is_other = std::find(other_paths.begin(), other_paths.end(), path) != other_paths.end();
    if (!is_log && !is_other) {
      throw InputError(FlagText(path + "=" + FormatSetPoint(set_point)) + ": " + path +
                       " is not one of the logs given");
    }
  }
  std::vector<std::optional<SetPoint>> set_points;
  set_points.reserve(logs.size());
  for (const WeldLog& log : logs) set_points.push_back(SetPointOf(log, flags));

  const WeldLog* first_known = nullptr;
  const SetPoint* first_set_point = nullptr;
  std::vector<std::string> without;
  for (std::size_t k = 0; k < logs.size(); ++k) {
    if (!set_points[k]) {
      without.push_back(logs[k].path);
      continue;
    }
    if (first_known == nullptr) {
      first_known = &logs[k];
      first_set_point = &*set_points[k];
    } else if (set_points[k]->variable != first_set_point->variable) {
      throw InputError(first_known->path + " is at " + FormatSetPoint(*first_set_point) +
                       " and " + logs[k].path + " at " + FormatSetPoint(*set_points[k]) +
                       ": one procedure's logs share one set-point variable (wire feed in "
                       "m/min or voltage in V), not both");
    }
  }
  if (first_known != nullptr && !without.empty()) {
    std::string names;
    for (const std::string& path : without) names += (names.empty() ? "" : ", ") + path;
    throw InputError(names + (without.size() == 1 ? " has" : " have") +
                     " no set-point while " + first_known->path + " is at " +
                     FormatSetPoint(*first_set_point) +
                     ": give it with --set-point \"LOG=6.5 m/min\" (or --set-point "
                     "\"6.5 m/min\" for every log without a `# set_point:` line)");
  }
  return set_points;
}

bool OperatingPointsIdentification::IsUsable() const {
  return std::all_of(points.begin(), points.end(), [](const OperatingPointIdentification& p) {
    return p.identification.IsUsable();
  });
}

std::string OperatingPointsIdentification::UnusableReason() const {
  for (const OperatingPointIdentification& p : points) {
    if (!p.identification.IsUsable()) {
      return AtSetPoint(variable, p.set_point) + ": " + p.identification.UnusableReason();
    }
  }
  return "";
}

SharedParametersTest TestSharedParameters(const PhaseIdentification& joint,
                                          const std::vector<const PhaseIdentification*>& separate) {
  if (separate.size() < 2) {
    throw std::invalid_argument("TestSharedParameters: " + std::to_string(separate.size()) +
                                " operating points (at least 2)");
  }
  SharedParametersTest test;
  const int p = PhaseParameterCount(joint.phase);
  const int points = static_cast<int>(separate.size());
  test.samples = joint.fit.samples;
  test.sse_shared_A2 = SumSquares(joint.fit);
  bool converged = joint.summary.IsUsable();
  for (const PhaseIdentification* phase : separate) {
    test.sse_separate_A2 += SumSquares(phase->fit);
    converged = converged && phase->summary.IsUsable();
  }
  test.dof = p * (points - 1);
  const double n = static_cast<double>(test.samples);
  if (!(n > 0 && test.sse_shared_A2 > 0 && test.sse_separate_A2 > 0)) {
    test.p_value = 0;
    test.shared = false;
    return test;
  }
  // The separate fits minimise over a larger set: SSE_separate <= SSE_shared
  // up to the solver's tolerance, whose last digits are not evidence.
  test.lr_statistic = std::max(0.0, n * std::log(test.sse_shared_A2 / test.sse_separate_A2));
  test.p_value = ChiSquareSurvival(test.lr_statistic, test.dof);
  test.aic_shared = n * std::log(test.sse_shared_A2 / n) + 2.0 * p;
  test.aic_separate = n * std::log(test.sse_separate_A2 / n) + 2.0 * p * points;
  test.shared = converged && test.p_value >= kSharedPValue && test.aic_shared <= test.aic_separate;
  return test;
}

OperatingPointsIdentification IdentifyOperatingPoints(const std::vector<WeldLog>& logs,
                                                      const std::vector<SetPoint>& set_points,
                                                      const SourceParameters& known,
                                                      const IdentificationOptions& options) {
  if (logs.size() != set_points.size() || logs.empty()) {
    throw std::invalid_argument("IdentifyOperatingPoints: " + std::to_string(logs.size()) +
                                " logs and " + std::to_string(set_points.size()) + " set-points");
  }
  OperatingPointsIdentification result;
  result.variable = set_points.front().variable;
  std::map<double, std::vector<std::size_t>> by_value;
  for (std::size_t k = 0; k < logs.size(); ++k) {
    if (set_points[k].variable != result.variable) {
      throw std::invalid_argument("IdentifyOperatingPoints: set-points in two variables");
    }
    by_value[set_points[k].value].push_back(k);
  }
  if (by_value.size() < 2) {
    throw std::invalid_argument("IdentifyOperatingPoints: the logs are at one set-point");
  }
  std::vector<std::vector<PhaseSegment>> segments(logs.size());
  for (const auto& [value, indices] : by_value) {
    OperatingPointIdentification point;
    point.set_point = value;
    point.log_indices = indices;
    std::vector<WeldLog> point_logs;
    for (const std::size_t k : indices) {
      point.log_paths.push_back(logs[k].path);
      point_logs.push_back(logs[k]);
    }
    point.identification = IdentifyModel(point_logs, known, options);
    for (std::size_t j = 0; j < indices.size(); ++j) {
      segments[indices[j]] = point.identification.segments[j];
    }
    result.points.push_back(std::move(point));
  }
  result.joint_short_circuit = JointPhase(logs, segments, Phase::kShortCircuit, known, options);
  result.joint_arc = JointPhase(logs, segments, Phase::kArc, known, options);

  std::vector<const PhaseIdentification*> sc, arc;
  for (const OperatingPointIdentification& p : result.points) {
    sc.push_back(&p.identification.short_circuit);
    arc.push_back(&p.identification.arc);
  }
  const SharedParametersTest sc_test = TestSharedParameters(result.joint_short_circuit, sc);
  const SharedParametersTest arc_test = TestSharedParameters(result.joint_arc, arc);

  const double centre = 0.5 * (result.points.front().set_point + result.points.back().set_point);
  for (std::size_t k = 1; k < result.points.size(); ++k) {
    if (std::abs(result.points[k].set_point - centre) <
        std::abs(result.points[result.centre_point].set_point - centre)) {
      result.centre_point = k;
    }
  }
  if (!result.IsUsable()) {
    result.family.variable = result.variable;
    result.family.known = known;
    result.family.short_circuit_shared = sc_test;
    result.family.arc_shared = arc_test;
    return result;
  }
  std::vector<OperatingPoint> points;
  for (const OperatingPointIdentification& p : result.points) {
    OperatingPoint point;
    point.set_point = p.set_point;
    point.logs = p.log_paths;
    point.model = p.identification.model;
    for (int index = 0; index < kFamilyParameterCount; ++index) {
      const PhaseIdentification& phase = p.identification.phase(FamilyParameterPhase(index));
      const ParameterEstimate* estimate = FindEstimate(phase, FamilyParameterName(index));
      if (estimate == nullptr) {
        throw std::logic_error(std::string("IdentifyOperatingPoints: no estimate of ") +
                               FamilyParameterName(index));
      }
      point.estimates[index] = ToPointEstimate(*estimate);
    }
    points.push_back(std::move(point));
  }
  // The joint fits' estimates, for the phases the test finds shared.
  std::array<PointEstimate, kFamilyParameterCount> joint{};
  for (int index = 0; index < kFamilyParameterCount; ++index) {
    const PhaseIdentification& phase = FamilyParameterPhase(index) == Phase::kShortCircuit
                                           ? result.joint_short_circuit
                                           : result.joint_arc;
    const ParameterEstimate* estimate = FindEstimate(phase, FamilyParameterName(index));
    joint[static_cast<std::size_t>(index)] =
        estimate != nullptr && phase.summary.IsUsable()
            ? ToPointEstimate(*estimate)
            : PointEstimate{std::nan(""), std::nan(""), std::nan(""), std::nan("")};
  }
  result.family =
      FitModelFamily(result.variable, known, std::move(points), sc_test, arc_test, &joint);
  return result;
}

ModelIdentification TopLevelIdentification(const OperatingPointsIdentification& points) {
  if (points.points.size() < 2 || !points.IsUsable() ||
      points.family.points.size() != points.points.size()) {
    throw std::invalid_argument("TopLevelIdentification: no family (" + points.UnusableReason() + ")");
  }
  const ModelFamily& family = points.family;
  const ModelIdentification& centre = points.points[points.centre_point].identification;
  ModelIdentification top;
  top.model = family.At(family.centre());
  top.short_circuit = centre.short_circuit;
  top.arc = centre.arc;
  for (PhaseIdentification* phase : {&top.short_circuit, &top.arc}) {
    for (ParameterEstimate& e : phase->parameters) {
      for (int index = 0; index < kFamilyParameterCount; ++index) {
        if (e.name != FamilyParameterName(index)) continue;
        // The family's value and standard error there; the interval in
        // ln(theta) as the identification's own (always positive, as a
        // reader of one model expects: the family's linear one may cross
        // zero where a point leaves a parameter undetermined).
        const PointEstimate at = family.Estimate(index, family.centre());
        e.value = at.value;
        e.std_error = at.std_error;
        if (at.value > 0 && std::isfinite(at.std_error)) {
          e.relative_std_error = at.std_error / at.value;
          e.ci95_low = at.value * std::exp(-kZ95 * e.relative_std_error);
          e.ci95_high = at.value * std::exp(kZ95 * e.relative_std_error);
        } else {
          e.relative_std_error = std::numeric_limits<double>::quiet_NaN();
          e.ci95_low = at.ci95_low;
          e.ci95_high = at.ci95_high;
        }
      }
    }
  }
  std::size_t logs = 0;
  for (const OperatingPointIdentification& p : points.points) logs += p.log_indices.size();
  top.sources.resize(logs);
  top.segments.resize(logs);
  double sse_i = 0, sse_u = 0, n_i = 0, n_u = 0;
  FitVerdict& verdict = top.verdict;
  verdict = centre.verdict;
  verdict.usable = true;
  verdict.reasons.clear();
  verdict.causes.clear();
  for (const OperatingPointIdentification& p : points.points) {
    const ModelIdentification& id = p.identification;
    for (std::size_t j = 0; j < p.log_indices.size(); ++j) {
      top.sources[p.log_indices[j]] = id.sources[j];
      top.segments[p.log_indices[j]] = id.segments[j];
    }
    for (const PhaseIdentification* phase : {&id.short_circuit, &id.arc}) {
      sse_i += phase->fit.mse_current_A2 * static_cast<double>(phase->fit.samples);
      sse_u += phase->fit.mse_voltage_V2 * static_cast<double>(phase->fit.voltage_samples);
      n_i += static_cast<double>(phase->fit.samples);
      n_u += static_cast<double>(phase->fit.voltage_samples);
    }
    top.agreement.insert(top.agreement.end(), id.agreement.begin(), id.agreement.end());
    top.elapsed_s += id.elapsed_s;
    if (!id.verdict.usable) {
      verdict.usable = false;
      const std::string at = AtSetPoint(points.variable, p.set_point) + ": ";
      for (const std::string& reason : id.verdict.reasons) verdict.reasons.push_back(at + reason);
      for (const std::string& cause : id.verdict.causes) verdict.causes.push_back(at + cause);
    }
  }
  top.mse_current_A2 = n_i > 0 ? sse_i / n_i : 0.0;
  top.mse_voltage_V2 = n_u > 0 ? sse_u / n_u : 0.0;
  return top;
}

}  // namespace gmaw
