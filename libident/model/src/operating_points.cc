#include "gmaw/model/operating_points.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "gmaw/core/chi_square.h"
#include "gmaw/core/errors.h"
#include "gmaw/core/json_file.h"
#include "gmaw/core/json_keys.h"
#include "gmaw/core/json_range.h"
#include "gmaw/core/number_text.h"

namespace gmaw {
namespace {

using Json = nlohmann::ordered_json;

constexpr const char* kParameterNames[kFamilyParameterCount] = {"R1_ohm", "R2_ohm", "C_F",
                                                                "R_arc_ohm", "E_ac_V"};
// The two-sided 95 % quantile of the normal distribution.
constexpr double kZ95 = 1.959963984540054;

std::string G(double value) { return FormatDouble("%.9g", value); }

void CheckIndex(int index) {
  if (index < 0 || index >= kFamilyParameterCount) {
    throw std::invalid_argument("family parameter index " + std::to_string(index) +
                                " outside 0.." + std::to_string(kFamilyParameterCount - 1));
  }
}

// The range kCircuitModelRanges gives parameter `index`, and its unit.
struct ParameterRange {
  double lo, hi;
  const char* unit;
};
ParameterRange RangeOf(int index) {
  const CircuitModelRanges& r = kCircuitModelRanges;
  switch (index) {
    case 2: return {r.C_min_F, r.C_max_F, "F"};
    case 4: return {0, r.E_ac_max_V, "V"};
    default: return {r.resistance_min_ohm, r.resistance_max_ohm, "ohm"};
  }
}

// phi(x) = (1, x, ..., x^d).
std::vector<double> Regressor(double x, int degree) {
  std::vector<double> phi(static_cast<std::size_t>(degree) + 1);
  double power = 1;
  for (double& p : phi) {
    p = power;
    power *= x;
  }
  return phi;
}

double Dot(const std::vector<double>& a, const std::vector<double>& b) {
  double sum = 0;
  for (std::size_t i = 0; i < a.size(); ++i) sum += a[i] * b[i];
  return sum;
}

using Matrix = std::vector<std::vector<double>>;

// The inverse of the symmetric positive definite `a` (at most 3 x 3 here)
// by Gauss-Jordan elimination; x is within [-1, 1] and the points are
// distinct, so X^T W X is well conditioned for d <= K - 1 <= 2.
Matrix Inverse(Matrix a) {
  const std::size_t n = a.size();
  Matrix inverse(n, std::vector<double>(n, 0.0));
  for (std::size_t i = 0; i < n; ++i) inverse[i][i] = 1;
  for (std::size_t col = 0; col < n; ++col) {
    std::size_t pivot = col;
    for (std::size_t row = col + 1; row < n; ++row) {
      if (std::fabs(a[row][col]) > std::fabs(a[pivot][col])) pivot = row;
    }
    std::swap(a[col], a[pivot]);
    std::swap(inverse[col], inverse[pivot]);
    const double d = a[col][col];
    for (std::size_t j = 0; j < n; ++j) {
      a[col][j] /= d;
      inverse[col][j] /= d;
    }
    for (std::size_t row = 0; row < n; ++row) {
      if (row == col) continue;
      const double f = a[row][col];
      for (std::size_t j = 0; j < n; ++j) {
        a[row][j] -= f * a[col][j];
        inverse[row][j] -= f * inverse[col][j];
      }
    }
  }
  return inverse;
}

// The weighted least-squares polynomial of `degree` through (x_k, y_k)
// with errors sigma_k.
ParameterFamily FitPolynomial(const std::vector<double>& x, const std::vector<double>& y,
                              const std::vector<double>& sigma, int degree) {
  const std::size_t n = static_cast<std::size_t>(degree) + 1;
  Matrix normal(n, std::vector<double>(n, 0.0));
  std::vector<double> right(n, 0.0);
  for (std::size_t k = 0; k < x.size(); ++k) {
    const std::vector<double> phi = Regressor(x[k], degree);
    const double w = 1.0 / (sigma[k] * sigma[k]);
    for (std::size_t i = 0; i < n; ++i) {
      right[i] += w * y[k] * phi[i];
      for (std::size_t j = 0; j < n; ++j) normal[i][j] += w * phi[i] * phi[j];
    }
  }
  Matrix covariance = Inverse(normal);
  ParameterFamily family;
  family.degree = degree;
  family.dof = static_cast<int>(x.size()) - static_cast<int>(n);
  family.coefficients.assign(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) family.coefficients[i] = Dot(covariance[i], right);
  for (std::size_t k = 0; k < x.size(); ++k) {
    const double r = (y[k] - Dot(Regressor(x[k], degree), family.coefficients)) / sigma[k];
    family.chi2 += r * r;
  }
  const double ratio = family.dof > 0 ? family.chi2 / family.dof : 0;
  const double scale = ratio > 1 ? ratio : 1;
  family.covariance.assign(n, std::vector<double>(n));
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < n; ++j) {
      family.covariance[i][j] = scale * 0.5 * (covariance[i][j] + covariance[j][i]);
    }
  }
  return family;
}

// The family's lowest and highest value over x in [-1, 1].
std::pair<double, double> Extremes(const ParameterFamily& family) {
  std::vector<double> xs = {-1, 0, 1};
  if (family.degree == 2 && family.coefficients[2] != 0) {
    const double vertex = -family.coefficients[1] / (2 * family.coefficients[2]);
    if (vertex > -1 && vertex < 1) xs.push_back(vertex);
  }
  double lo = family.Value(xs[0]), hi = lo;
  for (const double x : xs) {
    lo = std::min(lo, family.Value(x));
    hi = std::max(hi, family.Value(x));
  }
  return {lo, hi};
}

// The lowest degree whose residual is consistent with the errors, else the
// highest; then, while the polynomial leaves `range` somewhere over the
// logged set-points, the degree below (degree 0, the weighted mean of
// values inside the range, always stays inside it).
ParameterFamily ChooseDegree(const std::vector<double>& x, const std::vector<double>& y,
                             const std::vector<double>& sigma, const ParameterRange& range) {
  const int max_degree = std::min(kFamilyMaxDegree, static_cast<int>(x.size()) - 1);
  int degree = 0;
  for (; degree < max_degree; ++degree) {
    const ParameterFamily family = FitPolynomial(x, y, sigma, degree);
    if (ChiSquareSurvival(family.chi2, family.dof) >= kFamilyDegreePValue) break;
  }
  for (;; --degree) {
    ParameterFamily family = FitPolynomial(x, y, sigma, degree);
    const auto [lo, hi] = Extremes(family);
    if (degree == 0 || (lo >= range.lo && hi <= range.hi)) return family;
  }
}

std::string RangeText(const ModelFamily& family) {
  const char* unit = SetPointUnit(family.variable);
  return "[" + G(family.min_set_point()) + ", " + G(family.max_set_point()) + "] " + unit;
}

Json TestToJson(const SharedParametersTest& test) {
  Json json;
  json["test"] = "likelihood ratio";
  json["samples"] = test.samples;
  json["sse_shared_A2"] = JsonNumber(test.sse_shared_A2);
  json["sse_separate_A2"] = JsonNumber(test.sse_separate_A2);
  json["lr_statistic"] = JsonNumber(test.lr_statistic);
  json["dof"] = test.dof;
  json["p_value"] = JsonNumber(test.p_value);
  json["aic_shared"] = JsonNumber(test.aic_shared);
  json["aic_separate"] = JsonNumber(test.aic_separate);
  json["shared"] = test.shared;
  return json;
}

// A number the writer may have written as null (not finite).
double NumberOrNull(const JsonNode& node) {
  return node.json().is_null() ? std::nan("") : node.Number();
}

SharedParametersTest TestFromJson(const JsonNode& node) {
  RejectUnknownKeys(node, {"test", "samples", "sse_shared_A2", "sse_separate_A2",
                           "lr_statistic", "dof", "p_value", "aic_shared", "aic_separate",
                           "shared"});
  if (node.At("test").String() != "likelihood ratio") {
    node.At("test").Fail("expected \"likelihood ratio\"");
  }
  SharedParametersTest test;
  test.samples = static_cast<std::size_t>(node.At("samples").IntegerIn(0, 1LL << 53));
  test.sse_shared_A2 = NumberOrNull(node.At("sse_shared_A2"));
  test.sse_separate_A2 = NumberOrNull(node.At("sse_separate_A2"));
  test.lr_statistic = NumberOrNull(node.At("lr_statistic"));
  test.dof = static_cast<int>(node.At("dof").IntegerIn(0, 1 << 20));
  const JsonNode p_value = node.At("p_value");
  test.p_value = p_value.json().is_null() ? std::nan("") : NumberInRange(p_value, 0, 1, "");
  test.aic_shared = NumberOrNull(node.At("aic_shared"));
  test.aic_separate = NumberOrNull(node.At("aic_separate"));
  test.shared = node.At("shared").Boolean();
  return test;
}

Json FamilyToJson(const ParameterFamily& family) {
  Json json;
  json["degree"] = family.degree;
  Json coefficients = Json::array();
  for (const double c : family.coefficients) coefficients.push_back(JsonNumber(c));
  json["coefficients"] = coefficients;
  Json covariance = Json::array();
  for (const auto& row : family.covariance) {
    Json json_row = Json::array();
    for (const double v : row) json_row.push_back(JsonNumber(v));
    covariance.push_back(json_row);
  }
  json["covariance"] = covariance;
  json["chi2"] = JsonNumber(family.chi2);
  json["dof"] = family.dof;
  return json;
}

ParameterFamily FamilyFromJson(const JsonNode& node, int index, std::size_t points) {
  RejectUnknownKeys(node, {"degree", "coefficients", "covariance", "chi2", "dof"});
  ParameterFamily family;
  const int max_degree = std::min<int>(kFamilyMaxDegree, static_cast<int>(points) - 1);
  family.degree = static_cast<int>(node.At("degree").IntegerIn(0, max_degree));
  const int n = family.degree + 1;
  const JsonNode coefficients = node.At("coefficients");
  if (coefficients.ArraySize() != static_cast<std::size_t>(n)) {
    coefficients.Fail("expected " + std::to_string(n) + " coefficients (degree " +
                      std::to_string(family.degree) + "), found " +
                      std::to_string(coefficients.ArraySize()));
  }
  for (int j = 0; j < n; ++j) {
    family.coefficients.push_back(coefficients.At(static_cast<std::size_t>(j)).Number());
  }
  const JsonNode covariance = node.At("covariance");
  if (covariance.ArraySize() != static_cast<std::size_t>(n)) {
    covariance.Fail("expected a " + std::to_string(n) + " x " + std::to_string(n) + " matrix");
  }
  for (int i = 0; i < n; ++i) {
    const JsonNode row = covariance.At(static_cast<std::size_t>(i));
    if (row.ArraySize() != static_cast<std::size_t>(n)) {
      row.Fail("expected " + std::to_string(n) + " numbers");
    }
    family.covariance.emplace_back();
    for (int j = 0; j < n; ++j) {
      family.covariance.back().push_back(row.At(static_cast<std::size_t>(j)).Number());
    }
    if (!(family.covariance[i][i] >= 0)) {
      row.At(static_cast<std::size_t>(i)).Fail("a variance must not be negative");
    }
  }
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < i; ++j) {
      if (family.covariance[i][j] != family.covariance[j][i]) {
        covariance.Fail("the covariance must be symmetric");
      }
    }
  }
  family.chi2 = node.At("chi2").NonNegativeNumber();
  family.dof = static_cast<int>(node.At("dof").IntegerIn(0, 1 << 20));
  if (family.dof != static_cast<int>(points) - n) {
    node.At("dof").Fail("expected " + std::to_string(static_cast<int>(points) - n) + " (" +
                        std::to_string(points) + " points less " + std::to_string(n) +
                        " coefficients)");
  }
  const ParameterRange range = RangeOf(index);
  const auto [lo, hi] = Extremes(family);
  if (!(lo >= range.lo && hi <= range.hi)) {
    node.Fail("the family's " + std::string(kParameterNames[index]) + " spans [" + G(lo) +
              ", " + G(hi) + "] over the range, outside " +
              DescribeRange(range.lo, range.hi, range.unit));
  }
  return family;
}

}  // namespace

const char* FamilyParameterName(int index) {
  CheckIndex(index);
  return kParameterNames[index];
}

Phase FamilyParameterPhase(int index) {
  CheckIndex(index);
  return index < 3 ? Phase::kShortCircuit : Phase::kArc;
}

double FamilyParameterValue(const CircuitModel& model, int index) {
  CheckIndex(index);
  switch (index) {
    case 0: return model.short_circuit.R1_ohm;
    case 1: return model.short_circuit.R2_ohm;
    case 2: return model.short_circuit.C_F;
    case 3: return model.arc.R_arc_ohm;
    default: return model.arc.E_ac_V;
  }
}

void SetFamilyParameterValue(CircuitModel& model, int index, double value) {
  CheckIndex(index);
  switch (index) {
    case 0: model.short_circuit.R1_ohm = value; break;
    case 1: model.short_circuit.R2_ohm = value; break;
    case 2: model.short_circuit.C_F = value; break;
    case 3: model.arc.R_arc_ohm = value; break;
    default: model.arc.E_ac_V = value; break;
  }
}

double ParameterFamily::Value(double x) const {
  double value = 0;
  for (auto c = coefficients.rbegin(); c != coefficients.rend(); ++c) value = value * x + *c;
  return value;
}

double ParameterFamily::StdError(double x) const {
  const std::vector<double> phi = Regressor(x, static_cast<int>(coefficients.size()) - 1);
  double variance = 0;
  for (std::size_t i = 0; i < phi.size(); ++i) variance += phi[i] * Dot(covariance[i], phi);
  return std::sqrt(std::max(0.0, variance));
}

bool ModelFamily::Covers(double set_point) const {
  const double tolerance = 1e-9 * std::max(1.0, std::fabs(max_set_point()));
  return set_point >= min_set_point() - tolerance && set_point <= max_set_point() + tolerance;
}

namespace {

double CheckedScaled(const ModelFamily& family, double set_point) {
  if (!family.Covers(set_point)) {
    throw std::out_of_range("set-point " + G(set_point) + " " + SetPointUnit(family.variable) +
                            " is outside the family's range " + RangeText(family) +
                            ": the family interpolates the logged set-points only");
  }
  return std::clamp(family.Scaled(set_point), -1.0, 1.0);
}

}  // namespace

CircuitModel ModelFamily::At(double set_point) const {
  const double x = CheckedScaled(*this, set_point);
  CircuitModel model;
  model.known = known;
  for (int i = 0; i < kFamilyParameterCount; ++i) {
    SetFamilyParameterValue(model, i, parameters[i].Value(x));
  }
  return model;
}

PointEstimate ModelFamily::Estimate(int index, double set_point) const {
  CheckIndex(index);
  const double x = CheckedScaled(*this, set_point);
  PointEstimate estimate;
  estimate.value = parameters[index].Value(x);
  estimate.std_error = parameters[index].StdError(x);
  estimate.ci95_low = estimate.value - kZ95 * estimate.std_error;
  estimate.ci95_high = estimate.value + kZ95 * estimate.std_error;
  return estimate;
}

ModelFamily FitModelFamily(SetPointVariable variable, const SourceParameters& known,
                           std::vector<OperatingPoint> points,
                           const SharedParametersTest& short_circuit_shared,
                           const SharedParametersTest& arc_shared,
                           const std::array<PointEstimate, kFamilyParameterCount>* joint) {
  if (points.size() < 2) {
    throw std::invalid_argument("a model family needs at least 2 operating points, given " +
                                std::to_string(points.size()));
  }
  for (std::size_t k = 0; k < points.size(); ++k) {
    if (!std::isfinite(points[k].set_point) ||
        (k > 0 && !(points[k].set_point > points[k - 1].set_point))) {
      throw std::invalid_argument("operating points' set-points must be finite, ascending and "
                                  "distinct: point " + std::to_string(k) + " at " +
                                  G(points[k].set_point));
    }
    for (int i = 0; i < kFamilyParameterCount; ++i) {
      const PointEstimate& e = points[k].estimates[i];
      if (!(std::isfinite(e.value) && std::isfinite(e.std_error) && e.std_error > 0)) {
        throw std::invalid_argument("operating point at " + G(points[k].set_point) + ": " +
                                    kParameterNames[i] + " = " + G(e.value) + " +/- " +
                                    G(e.std_error) + " needs a finite value and a positive "
                                    "standard error");
      }
    }
  }
  ModelFamily family;
  family.variable = variable;
  family.known = known;
  family.points = std::move(points);
  family.short_circuit_shared = short_circuit_shared;
  family.arc_shared = arc_shared;
  for (OperatingPoint& point : family.points) {
    point.model.known = known;
    for (int i = 0; i < kFamilyParameterCount; ++i) {
      SetFamilyParameterValue(point.model, i, point.estimates[i].value);
    }
  }

  std::vector<double> x;
  for (const OperatingPoint& point : family.points) x.push_back(family.Scaled(point.set_point));
  for (int i = 0; i < kFamilyParameterCount; ++i) {
    std::vector<double> y, sigma;
    for (const OperatingPoint& point : family.points) {
      y.push_back(point.estimates[i].value);
      sigma.push_back(point.estimates[i].std_error);
    }
    const bool shared = FamilyParameterPhase(i) == Phase::kShortCircuit
                            ? short_circuit_shared.shared
                            : arc_shared.shared;
    if (!shared) {
      family.parameters[i] = ChooseDegree(x, y, sigma, RangeOf(i));
      continue;
    }
    // Degree 0: the weighted mean of the points, or the joint fit itself
    // when the caller has it (the better estimate: every log in one fit).
    ParameterFamily constant = FitPolynomial(x, y, sigma, 0);
    const PointEstimate* j = joint ? &(*joint)[i] : nullptr;
    if (j && std::isfinite(j->value) && std::isfinite(j->std_error) && j->std_error > 0) {
      constant.coefficients = {j->value};
      constant.covariance = {{j->std_error * j->std_error}};
      constant.chi2 = 0;
      for (std::size_t k = 0; k < x.size(); ++k) {
        const double r = (y[k] - j->value) / sigma[k];
        constant.chi2 += r * r;
      }
    }
    family.parameters[i] = constant;
  }
  return family;
}

Json ModelFamilyToJson(const ModelFamily& family) {
  Json json;
  json["variable"] = SetPointVariableKey(family.variable);
  json["unit"] = SetPointUnit(family.variable);
  json["range"] = Json::array({JsonNumber(family.min_set_point()),
                               JsonNumber(family.max_set_point())});
  Json points = Json::array();
  for (const OperatingPoint& point : family.points) {
    Json p;
    p["set_point"] = JsonNumber(point.set_point);
    p["logs"] = point.logs;
    for (const Phase phase : {Phase::kShortCircuit, Phase::kArc}) {
      Json parameters, std_error, ci95;
      for (int i = 0; i < kFamilyParameterCount; ++i) {
        if (FamilyParameterPhase(i) != phase) continue;
        const PointEstimate& e = point.estimates[i];
        parameters[kParameterNames[i]] = JsonNumber(FamilyParameterValue(point.model, i));
        std_error[kParameterNames[i]] = JsonNumber(e.std_error);
        ci95[kParameterNames[i]] = Json::array({JsonNumber(e.ci95_low), JsonNumber(e.ci95_high)});
      }
      p[PhaseKey(phase)] = Json{{"parameters", parameters}, {"std_error", std_error},
                                {"ci95", ci95}};
    }
    points.push_back(p);
  }
  json["points"] = points;
  json["shared"] = Json{{"short_circuit", TestToJson(family.short_circuit_shared)},
                        {"arc", TestToJson(family.arc_shared)}};
  Json parameters;
  parameters["centre"] = JsonNumber(family.centre());
  parameters["half_width"] = JsonNumber(family.half_width());
  for (int i = 0; i < kFamilyParameterCount; ++i) {
    parameters[kParameterNames[i]] = FamilyToJson(family.parameters[i]);
  }
  json["family"] = parameters;
  return json;
}

ModelFamily ModelFamilyFromJson(const JsonNode& node, const SourceParameters& known) {
  RejectUnknownKeys(node, {"variable", "unit", "range", "points", "shared", "family"});
  ModelFamily family;
  family.known = known;
  const JsonNode variable = node.At("variable");
  const std::string variable_name = variable.String();
  const auto parsed = SetPointVariableFromName(variable_name);
  if (!parsed || variable_name != SetPointVariableKey(*parsed)) {
    variable.Fail("expected \"wire_feed_speed\" or \"voltage_set_point\", found \"" +
                  variable_name + "\"");
  }
  family.variable = *parsed;
  const JsonNode unit = node.At("unit");
  if (unit.String() != SetPointUnit(family.variable)) {
    unit.Fail(std::string("expected \"") + SetPointUnit(family.variable) + "\" for " +
              variable_name + ", found \"" + unit.String() + "\"");
  }
  const double max_set_point = family.variable == SetPointVariable::kWireFeedSpeed
                                   ? kMaxWireFeedSpeed_m_per_min
                                   : kMaxVoltageSetPoint_V;

  const JsonNode points = node.At("points");
  if (points.ArraySize() < 2) points.Fail("expected at least 2 operating points");
  for (std::size_t k = 0; k < points.ArraySize(); ++k) {
    const JsonNode p = points.At(k);
    RejectUnknownKeys(p, {"set_point", "logs", "short_circuit", "arc"});
    OperatingPoint point;
    const JsonNode set_point = p.At("set_point");
    point.set_point = NumberInRange(set_point, 0, max_set_point, SetPointUnit(family.variable));
    if (!(point.set_point > 0)) set_point.Fail("a set-point must be positive");
    if (k > 0 && !(point.set_point > family.points.back().set_point)) {
      set_point.Fail("the points' set-points must ascend, and be distinct: " +
                     G(point.set_point) + " after " + G(family.points.back().set_point));
    }
    const JsonNode logs = p.At("logs");
    if (!logs.json().is_array()) logs.Fail("expected an array of log names");
    for (std::size_t l = 0; l < logs.ArraySize(); ++l) point.logs.push_back(logs.At(l).String());
    point.model.known = known;
    for (const Phase phase : {Phase::kShortCircuit, Phase::kArc}) {
      const JsonNode phase_node = p.At(PhaseKey(phase));
      RejectUnknownKeys(phase_node, {"parameters", "std_error", "ci95"});
      const JsonNode parameters = phase_node.At("parameters");
      const JsonNode std_error = phase_node.At("std_error");
      const JsonNode ci95 = phase_node.At("ci95");
      const std::vector<std::string_view> names =
          phase == Phase::kShortCircuit
              ? std::vector<std::string_view>{"R1_ohm", "R2_ohm", "C_F"}
              : std::vector<std::string_view>{"R_arc_ohm", "E_ac_V"};
      RejectUnknownKeys(parameters, names);
      RejectUnknownKeys(std_error, names);
      RejectUnknownKeys(ci95, names);
      for (int i = 0; i < kFamilyParameterCount; ++i) {
        if (FamilyParameterPhase(i) != phase) continue;
        const ParameterRange range = RangeOf(i);
        PointEstimate& e = point.estimates[i];
        e.value = NumberInRange(parameters.At(kParameterNames[i]), range.lo, range.hi,
                                range.unit);
        SetFamilyParameterValue(point.model, i, e.value);
        // 0: a hand-written family's exact value (FitModelFamily needs > 0).
        e.std_error = std_error.At(kParameterNames[i]).NonNegativeNumber();
        const JsonNode interval = ci95.At(kParameterNames[i]);
        if (interval.ArraySize() != 2) interval.Fail("expected [low, high]");
        e.ci95_low = interval.At(std::size_t{0}).Number();
        e.ci95_high = interval.At(std::size_t{1}).Number();
        if (!(e.ci95_low <= e.ci95_high)) interval.Fail("expected low <= high");
      }
    }
    family.points.push_back(std::move(point));
  }

  const JsonNode range = node.At("range");
  if (range.ArraySize() != 2 || range.At(std::size_t{0}).Number() != family.min_set_point() ||
      range.At(std::size_t{1}).Number() != family.max_set_point()) {
    range.Fail("expected [" + G(family.min_set_point()) + ", " + G(family.max_set_point()) +
               "], the first and last points' set-points");
  }

  const JsonNode shared = node.At("shared");
  RejectUnknownKeys(shared, {"short_circuit", "arc"});
  family.short_circuit_shared = TestFromJson(shared.At("short_circuit"));
  family.arc_shared = TestFromJson(shared.At("arc"));

  const JsonNode parameters = node.At("family");
  std::vector<std::string_view> family_keys = {"centre", "half_width"};
  family_keys.insert(family_keys.end(), std::begin(kParameterNames), std::end(kParameterNames));
  RejectUnknownKeys(parameters, family_keys);
  // The scaling the coefficients are in: written from the range, so equal
  // to it but for a hand-written file's rounding.
  const auto check_scale = [&](std::string_view key, double expected) {
    const JsonNode value = parameters.At(key);
    if (std::fabs(value.Number() - expected) > 1e-12 * std::max(1.0, std::fabs(expected))) {
      value.Fail("expected " + G(expected) + " (from the range " + RangeText(family) + ")");
    }
  };
  check_scale("centre", family.centre());
  check_scale("half_width", family.half_width());
  for (int i = 0; i < kFamilyParameterCount; ++i) {
    family.parameters[i] =
        FamilyFromJson(parameters.At(kParameterNames[i]), i, family.points.size());
  }
  return family;
}

std::optional<ModelFamily> ReadModelFamily(const std::string& model_path) {
  const JsonDocument document = JsonDocument::Load(model_path);
  const JsonNode root = document.root();
  root.RequireSchema("gmaw-model/1");
  const auto operating_points = root.Find("operating_points");
  if (!operating_points) return std::nullopt;
  const CircuitModelRanges& r = kCircuitModelRanges;
  const JsonNode known_node = root.At("known");
  SourceParameters known;
  known.L_H = NumberInRange(known_node.At("L_H"), r.L_min_H, r.L_max_H, "H");
  known.RL_ohm =
      NumberInRange(known_node.At("RL_ohm"), r.resistance_min_ohm, r.resistance_max_ohm, "ohm");
  return ModelFamilyFromJson(*operating_points, known);
}

}  // namespace gmaw
