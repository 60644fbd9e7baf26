#pragma once
// The process across a welding procedure: one identified model per
// set-point (set_point.h: wire feed in m/min, or the voltage set-point)
// and the smooth family between them, model.json's "operating_points"
// (docs/INTERFACES.md, "Set-points"). gmaw-ident writes it from logs at
// several set-points; gmaw-sim simulates from it at any set-point in its
// range; gmaw-design designs a gain schedule over it.
//
// Each identified parameter p (R1_ohm, R2_ohm, C_F, R_arc_ohm, E_ac_V) is
// a polynomial of low degree d in the set-point s, on the logged range
// [s_min, s_max] scaled to [-1, 1]:
//
//   x    = (s - s_c) / s_h,   s_c = (s_min + s_max) / 2,  s_h = (s_max - s_min) / 2
//   p(s) = sum_{j=0..d} c_j x^j = phi(x)^T c,   phi(x) = (1, x, ..., x^d)
//   Var p(s) = phi(x)^T Sigma_c phi(x),   ci95 = p(s) -/+ 1.96 sqrt(Var p(s))
//
// c is the weighted least-squares fit to the points' estimates p_k with
// their standard errors sigma_k (weights 1 / sigma_k^2), Sigma_c its
// covariance (X^T W X)^-1, scaled by chi^2 / dof when that exceeds 1 (the
// points scatter more than their own errors say). d is the lowest degree
// in 0 .. min(2, K - 1) (K points) whose weighted residual chi^2 is
// consistent with the errors (p-value >= kFamilyDegreePValue), else the
// highest; and, should that polynomial leave kCircuitModelRanges anywhere
// over [s_min, s_max] (an undetermined parameter's wild points), the next
// lower degree that stays inside (degree 0, a weighted mean of values
// inside the range, always does), so that every family written is read
// back. A phase whose parameters the shared-parameters test finds
// common to every point (SharedParametersTest) takes degree 0 at the
// joint fit over every point's logs.
//
// A set-point outside [s_min, s_max] is not designed or simulated:
// the family is an interpolation of what was logged, not a law.

#include <array>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "gmaw/model/set_point.h"
#include "gmaw/model/circuit_model.h"

namespace gmaw {

class JsonNode;

inline constexpr double kFamilyDegreePValue = 0.05;
inline constexpr int kFamilyMaxDegree = 2;

// One parameter's estimate at one operating point (as the identification
// reported it for that point's logs).
struct PointEstimate {
  double value = 0;
  double std_error = 0;
  double ci95_low = 0;
  double ci95_high = 0;
};

// The parameter names, in this order: R1_ohm, R2_ohm, C_F (short
// circuit), R_arc_ohm, E_ac_V (arc).
inline constexpr int kFamilyParameterCount = 5;
const char* FamilyParameterName(int index);
Phase FamilyParameterPhase(int index);
// The parameter `index` of `model`, and the model with it set.
double FamilyParameterValue(const CircuitModel& model, int index);
void SetFamilyParameterValue(CircuitModel& model, int index, double value);

struct OperatingPoint {
  double set_point = 0;            // in the family's unit
  std::vector<std::string> logs;   // the logs identified at this point, as given
  CircuitModel model;              // known values and this point's parameters
  PointEstimate estimates[kFamilyParameterCount];
};

struct ParameterFamily {
  int degree = 0;
  std::vector<double> coefficients;               // c_0 .. c_d
  std::vector<std::vector<double>> covariance;    // Sigma_c, (d+1) x (d+1)
  double chi2 = 0;  // weighted residual of the chosen degree
  int dof = 0;      // K - (d + 1)
  // p(s) and its standard error at the scaled set-point x.
  double Value(double x) const;
  double StdError(double x) const;
};

// Do the operating points share one phase's parameters? Likelihood ratio
// of the joint fit over every point's logs (shared) against a fit per
// point (separate), on the phase's current residual sums of squares:
//   LR = N ln(SSE_shared / SSE_separate) ~ chi^2(p (K - 1))
// and Akaike's criterion of each, AIC = N ln(SSE / N) + 2 k.
// shared: the LR's p-value is at least kSharedPValue and AIC_shared <=
// AIC_separate.
inline constexpr double kSharedPValue = 0.01;
struct SharedParametersTest {
  std::size_t samples = 0;  // N
  double sse_shared_A2 = 0;
  double sse_separate_A2 = 0;
  double lr_statistic = 0;
  int dof = 0;
  double p_value = 1;
  double aic_shared = 0;
  double aic_separate = 0;
  bool shared = false;
};

struct ModelFamily {
  SetPointVariable variable = SetPointVariable::kWireFeedSpeed;
  SourceParameters known;
  std::vector<OperatingPoint> points;  // ascending, distinct set-points, at least 2
  ParameterFamily parameters[kFamilyParameterCount];
  SharedParametersTest short_circuit_shared;
  SharedParametersTest arc_shared;

  double min_set_point() const { return points.front().set_point; }
  double max_set_point() const { return points.back().set_point; }
  double centre() const { return 0.5 * (min_set_point() + max_set_point()); }
  double half_width() const { return 0.5 * (max_set_point() - min_set_point()); }
  double Scaled(double set_point) const { return (set_point - centre()) / half_width(); }
  bool Covers(double set_point) const;  // within the range, to 1e-9 of it
  // The model at `set_point`: the known values and each parameter's
  // family value. Throws std::out_of_range naming the value and the range
  // outside it.
  CircuitModel At(double set_point) const;
  // Parameter `index` at `set_point`, and its 95 % interval.
  PointEstimate Estimate(int index, double set_point) const;
};

// The family fitted to `points` (each with its estimates), `known` and the
// two shared-parameter tests given: the degree chosen and c, Sigma_c
// computed as above. Each point's model takes `known` and its estimates'
// values. Throws std::invalid_argument for fewer than 2 points, set-points
// not ascending and distinct, or a non-positive std_error.
//
// A shared phase's parameters take degree 0: c_0 and its variance are the
// joint fit's value and std_error^2 when `joint` is given (indexed as the
// family's parameters; only the shared phases' entries are read), else the
// weighted mean of the points' values, 1 / sum(1 / sigma_k^2) scaled by
// chi^2 / dof when that exceeds 1. chi2 is the points' weighted residual
// about c_0 either way, dof = K - 1.
ModelFamily FitModelFamily(SetPointVariable variable, const SourceParameters& known,
                           std::vector<OperatingPoint> points,
                           const SharedParametersTest& short_circuit_shared,
                           const SharedParametersTest& arc_shared,
                           const std::array<PointEstimate, kFamilyParameterCount>* joint = nullptr);

// model.json's "operating_points":
//   { "variable": "wire_feed_speed", "unit": "m/min", "range": [s_min, s_max],
//     "points": [ { "set_point", "logs": [...],
//                   "short_circuit": { "parameters": {...}, "std_error": {...}, "ci95": {...} },
//                   "arc": { ... } }, ... ],
//     "shared": { "short_circuit": <test>, "arc": <test> },
//        <test> = { "test": "likelihood ratio", "samples", "sse_shared_A2",
//                   "sse_separate_A2", "lr_statistic", "dof", "p_value",
//                   "aic_shared", "aic_separate", "shared" }
//     "family": { "centre", "half_width",
//                 "<name>": { "degree", "coefficients", "covariance", "chi2", "dof" }, ... } }
nlohmann::ordered_json ModelFamilyToJson(const ModelFamily& family);
// Reads it back (every key above; the known values from the model's
// "known"). Throws InputError with the JSON path of anything missing,
// malformed, out of kCircuitModelRanges (a point's value, or a family's
// anywhere over the range), or unknown. A point's std_error may be 0 and a
// test's statistics null: a hand-written family of exact values
// (data/procedure-family.json).
ModelFamily ModelFamilyFromJson(const JsonNode& operating_points, const SourceParameters& known);
// The family of a gmaw-model/1 file, or nullopt when it has no
// "operating_points". Throws InputError as above, naming the file.
std::optional<ModelFamily> ReadModelFamily(const std::string& model_path);

}  // namespace gmaw
