#include "gmaw/design/design_scenarios.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <unsupported/Eigen/MatrixFunctions>

#include "gmaw/core/json_file.h"
#include "gmaw/core/number_text.h"
#include "gmaw/design/phase_onset.h"
#include "gmaw/design/pid_transfer_function.h"
#include "gmaw/design/plant_transfer_function.h"

namespace gmaw {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
// A discrete settling time is a sum of sample times: rounding.
constexpr double kRounding = 1e-9;

struct ParameterRange {
  const char* name;
  double low;
  double high;
  bool logarithmic;
  const char* unit;
};

// The model file's range of each identified parameter (kCircuitModelRanges).
ParameterRange RangeOf(const std::string& name) {
  const CircuitModelRanges& r = kCircuitModelRanges;
  if (name == "C_F") return {"C_F", r.C_min_F, r.C_max_F, true, "F"};
  if (name == "E_ac_V") return {"E_ac_V", 0.0, r.E_ac_max_V, false, "V"};
  return {name.c_str(), r.resistance_min_ohm, r.resistance_max_ohm, true, "ohm"};
}

double& ParameterOf(CircuitModel& model, const std::string& name) {
  if (name == "R1_ohm") return model.short_circuit.R1_ohm;
  if (name == "R2_ohm") return model.short_circuit.R2_ohm;
  if (name == "C_F") return model.short_circuit.C_F;
  if (name == "R_arc_ohm") return model.arc.R_arc_ohm;
  if (name == "E_ac_V") return model.arc.E_ac_V;
  throw std::invalid_argument("design scenarios: no model parameter named " + name);
}

const std::vector<const char*>& ParameterNames(Phase phase) {
  static const std::vector<const char*> short_circuit = {"R1_ohm", "R2_ohm", "C_F"};
  static const std::vector<const char*> arc = {"R_arc_ohm", "E_ac_V"};
  return phase == Phase::kShortCircuit ? short_circuit : arc;
}

std::string WithUnit(double value, const char* unit) {
  return FormatDouble("%.4g", value) + " " + unit;
}

// The characteristic polynomial of a square matrix, from its eigenvalues.
Polynomial CharacteristicPolynomial(const Eigen::MatrixXd& m) {
  if (m.rows() == 0) return Polynomial::Constant(1.0);
  const Eigen::VectorXcd eigenvalues = m.eigenvalues();
  std::vector<std::complex<double>> roots(eigenvalues.data(),
                                          eigenvalues.data() + eigenvalues.size());
  return Polynomial::FromRoots(roots);
}

}  // namespace

const char* ScenarioKindName(ScenarioKind kind) {
  switch (kind) {
    case ScenarioKind::kExtraDelay: return "extra delay";
    case ScenarioKind::kConverterLag: return "converter lag";
    case ScenarioKind::kSensorLag: return "sensor lag";
    case ScenarioKind::kInductance: return "inductance";
    case ScenarioKind::kCombined: return "combined";
    case ScenarioKind::kParameterInterval: return "parameter interval";
    case ScenarioKind::kUndeterminedParameter: return "undetermined parameter";
  }
  return "?";
}

ModelUncertainty ReadModelUncertainty(const std::string& model_path) {
  const JsonDocument document = JsonDocument::Load(model_path);
  const JsonNode root = document.root();
  ModelUncertainty uncertainty;
  for (Phase phase : {Phase::kShortCircuit, Phase::kArc}) {
    const auto part = root.Find(PhaseKey(phase));
    if (!part) continue;
    const auto parameters = part->Find("parameters");
    const auto std_error = part->Find("std_error");
    const auto ci95 = part->Find("ci95");
    if (!parameters || (!std_error && !ci95)) continue;  // hand-written
    std::vector<ParameterUncertainty>& out =
        phase == Phase::kShortCircuit ? uncertainty.short_circuit : uncertainty.arc;
    for (const char* name : ParameterNames(phase)) {
      ParameterUncertainty p;
      p.name = name;
      p.estimate = parameters->At(name).Number();
      const auto se = std_error ? std_error->Find(name) : std::nullopt;
      const auto interval = ci95 ? ci95->Find(name) : std::nullopt;
      p.determined = se && !se->json().is_null() && interval;
      if (interval && !interval->json().is_null()) {
        if (interval->ArraySize() != 2) {
          interval->Fail("expected [low, high], found " + interval->json().dump());
        }
        const JsonNode low = interval->At(std::size_t{0});
        const JsonNode high = interval->At(std::size_t{1});
        if (low.json().is_null() || high.json().is_null()) {
          p.determined = false;
        } else {
          p.ci95_low = low.Number();
          p.ci95_high = high.Number();
          if (!(p.ci95_low <= p.estimate && p.estimate <= p.ci95_high)) {
            interval->Fail("expected an interval that holds the estimate " +
                           FormatDouble("%g", p.estimate) + ", found " +
                           interval->json().dump());
          }
        }
      } else {
        p.determined = false;
      }
      if (p.determined && p.estimate > 0 &&
          (p.ci95_high > kUndeterminedIntervalRatio * p.estimate ||
           p.ci95_low * kUndeterminedIntervalRatio < p.estimate)) {
        p.determined = false;
      }
      out.push_back(p);
    }
  }
  return uncertainty;
}

std::vector<DesignScenario> DesignScenarios(const CircuitModel& nominal, Phase phase,
                                            const ScenarioSpec& spec,
                                            const ModelUncertainty& uncertainty) {
  ValidateCircuitModel(nominal);
  std::vector<DesignScenario> scenarios;
  const auto add = [&](ScenarioKind kind, std::string name) -> DesignScenario& {
    DesignScenario s;
    s.kind = kind;
    s.name = std::move(name);
    s.model = nominal;
    scenarios.push_back(s);
    return scenarios.back();
  };
  if (spec.extra_delay_samples > 0) {
    add(ScenarioKind::kExtraDelay,
        std::to_string(spec.extra_delay_samples) + " more sample(s) of delay")
        .extra_delay_samples = spec.extra_delay_samples;
  }
  for (double lag : spec.converter_lag_s) {
    add(ScenarioKind::kConverterLag, "converter lag " + FormatMicroseconds(lag))
        .converter_lag_s = lag;
  }
  for (double lag : spec.sensor_lag_s) {
    add(ScenarioKind::kSensorLag, "current sensor lag " + FormatMicroseconds(lag))
        .sensor_lag_s = lag;
  }
  if (spec.cable_L_H > 0 && spec.cable_L_fraction > 0) {
    for (double sign : {-1.0, 1.0}) {
      const double L = std::clamp(nominal.known.L_H + sign * spec.cable_L_fraction * spec.cable_L_H,
                                  kCircuitModelRanges.L_min_H, kCircuitModelRanges.L_max_H);
      add(ScenarioKind::kInductance,
          "cable L " + FormatDouble("%+.0f", 100 * sign * spec.cable_L_fraction) + " % (L = " +
              WithUnit(L * 1e6, "uH") + ")")
          .model.known.L_H = L;
    }
  }
  if (spec.combined) {
    const auto longest = [](const std::vector<double>& lags) {
      return lags.empty() ? 0.0 : *std::max_element(lags.begin(), lags.end());
    };
    DesignScenario& s = add(ScenarioKind::kCombined, "all at once");
    s.extra_delay_samples = spec.extra_delay_samples;
    s.converter_lag_s = longest(spec.converter_lag_s);
    s.sensor_lag_s = longest(spec.sensor_lag_s);
    s.model.known.L_H =
        std::clamp(nominal.known.L_H - spec.cable_L_fraction * spec.cable_L_H,
                   kCircuitModelRanges.L_min_H, kCircuitModelRanges.L_max_H);
    std::ostringstream name;
    name << "all at once (" << s.extra_delay_samples << " more sample(s), converter lag "
         << FormatMicroseconds(s.converter_lag_s) << ", sensor lag "
         << FormatMicroseconds(s.sensor_lag_s) << ", L = " << WithUnit(s.model.known.L_H * 1e6, "uH")
         << ")";
    s.name = name.str();
  }
  for (const ParameterUncertainty& p : uncertainty.phase(phase)) {
    const ParameterRange range = RangeOf(p.name);
    if (p.determined) {
      if (!spec.parameter_intervals) continue;
      for (double value : {p.ci95_low, p.ci95_high}) {
        const double v = std::clamp(value, range.low, range.high);
        if (!(v > 0) && p.name != "E_ac_V") continue;
        DesignScenario& s = add(ScenarioKind::kParameterInterval,
                                p.name + " = " + WithUnit(v, range.unit) + " (95 % interval)");
        ParameterOf(s.model, p.name) = v;
      }
    } else {
      const int n = spec.undetermined_points;
      for (int k = 0; k < n; ++k) {
        const double x = n == 1 ? 0.5 : static_cast<double>(k) / (n - 1);
        const double v = range.logarithmic
                             ? range.low * std::pow(range.high / range.low, x)
                             : range.low + (range.high - range.low) * x;
        DesignScenario& s = add(ScenarioKind::kUndeterminedParameter,
                                p.name + " = " + WithUnit(v, range.unit) + " (undetermined)");
        ParameterOf(s.model, p.name) = v;
      }
    }
  }
  return scenarios;
}

TransferFunction ZeroOrderHold(const TransferFunction& g, double T) {
  if (g.is_discrete() || !(T > 0) || !std::isfinite(T) ||
      g.numerator.degree() >= g.denominator.degree()) {
    std::ostringstream message;
    message << "ZeroOrderHold: need a strictly proper G(s) and T > 0 (T = " << T
            << ", numerator degree " << g.numerator.degree() << ", denominator degree "
            << g.denominator.degree() << ")";
    throw std::invalid_argument(message.str());
  }
  // Controllable canonical form of N / D with D monic:
  //   x' = A x + B u, y = C x, A the companion matrix of D, B = e_n.
  const int n = g.denominator.degree();
  const double a0 = g.denominator.leading();
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i + 1 < n; ++i) A(i, i + 1) = 1.0;
  for (int j = 0; j < n; ++j) A(n - 1, j) = -g.denominator.coefficient(j) / a0;
  Eigen::RowVectorXd C = Eigen::RowVectorXd::Zero(n);
  for (int j = 0; j < n; ++j) C(j) = g.numerator.coefficient(j) / a0;
  // exp([A B; 0 0] T) = [Phi Gamma; 0 1].
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n + 1, n + 1);
  M.topLeftCorner(n, n) = A * T;
  M(n - 1, n) = T;
  const Eigen::MatrixXd E = M.exp();
  const Eigen::MatrixXd Phi = E.topLeftCorner(n, n);
  const Eigen::VectorXd Gamma = E.topRightCorner(n, 1);
  // C (zI - Phi)^-1 Gamma = [det(zI - Phi + Gamma C) - det(zI - Phi)] / det(zI - Phi).
  const Polynomial denominator = CharacteristicPolynomial(Phi);
  const Polynomial numerator =
      CharacteristicPolynomial(Phi - Gamma * C) - denominator;
  // The difference's leading coefficient is zero up to rounding: drop it.
  std::vector<double> c = numerator.coefficients();
  double size = 0;
  for (double v : c) size = std::max(size, std::abs(v));
  while (!c.empty() && std::abs(c.front()) <= 1e-12 * size) c.erase(c.begin());
  return {Polynomial(c), denominator, T};
}

PhaseLoop ScenarioPhaseLoop(const DesignScenario& scenario, Phase phase,
                            const PidGains& gains, const ControlSpec& spec) {
  const double T = spec.sample_time_s();
  PhaseLoop loop = DiscretePhaseLoop(scenario.model, phase, gains, T,
                                     spec.computation_delay_samples +
                                         scenario.extra_delay_samples);
  if (scenario.converter_lag_s > 0 || scenario.sensor_lag_s > 0) {
    TransferFunction cascade = PlantTransferFunction(scenario.model, phase);
    for (double lag : {scenario.converter_lag_s, scenario.sensor_lag_s}) {
      if (lag > 0) {
        cascade = Series(cascade, {Polynomial::Constant(1.0), Polynomial({lag, 1.0}), 0.0});
      }
    }
    loop.plant = ZeroOrderHold(cascade, T);
  }
  return loop;
}

ScenarioResult JudgeScenario(const DesignScenario& scenario, const LoopAnalysis& a,
                             const ScenarioSpec& spec) {
  ScenarioResult r;
  r.scenario = scenario;
  r.stable = a.stable;
  r.peak_sensitivity = a.stable ? a.margins.peak_sensitivity : kInfinity;
  r.gain_margin_dB = a.margins.gain_margin_dB;
  r.phase_margin_deg = a.margins.phase_margin_deg;
  r.settling_time_s =
      std::max(a.settling_time_from_response_s, a.settling_time_after_switch_s);
  r.ramp_rate_error = a.ramp_rate_error;
  if (!a.stable) {
    r.cost = kInfinity;
    r.passes = false;
    return r;
  }
  const double allowed_s = spec.settling_time_factor_max * a.spec.settling_time_s;
  r.cost = std::max(r.settling_time_s / allowed_s,
                    std::abs(r.ramp_rate_error) / spec.ramp_rate_error_max);
  if (!std::isfinite(r.cost)) r.cost = kInfinity;
  r.passes = r.peak_sensitivity <= spec.peak_sensitivity_max &&
             r.settling_time_s <= allowed_s * (1 + kRounding) &&
             std::abs(r.ramp_rate_error) <= spec.ramp_rate_error_max;
  return r;
}

PhaseScenarios AssessScenarios(const CircuitModel& nominal, Phase phase,
                               const PidGains& gains, const ControlSpec& spec,
                               const ModelUncertainty& uncertainty,
                               const LoopAnalysisOptions& analysis) {
  spec.Validate();
  LoopAnalysisOptions options = analysis;
  options.peak_sensitivity_only = false;
  PhaseScenarios out;
  out.spec = spec.scenarios;
  for (const DesignScenario& scenario :
       DesignScenarios(nominal, phase, spec.scenarios, uncertainty)) {
    const LoopAnalysis a = AnalyseLoop(
        ScenarioPhaseLoop(scenario, phase, gains, spec), spec.phase(phase),
        PhaseOnsetOf(scenario.model, spec, phase, options.short_circuit_duration_s), options);
    out.results.push_back(JudgeScenario(scenario, a, spec.scenarios));
    const ScenarioResult& r = out.results.back();
    if (!r.passes) ++out.failing;
    if (r.cost > out.results[out.worst].cost ||
        (!r.passes && out.results[out.worst].passes)) {
      out.worst = out.results.size() - 1;
    }
  }
  out.passes = out.failing == 0;
  return out;
}

std::string DescribeScenario(const ScenarioResult& r) {
  std::ostringstream text;
  text.precision(3);
  text << r.scenario.name << ": ";
  if (!r.stable) {
    text << "unstable";
    return text.str();
  }
  text << "Ms " << r.peak_sensitivity << ", phase margin " << r.phase_margin_deg
       << " deg, settles in " << FormatMicroseconds(r.settling_time_s) << ", ramp error "
       << 100 * r.ramp_rate_error << " %" << (r.passes ? "" : " (fails)");
  return text.str();
}

nlohmann::ordered_json PhaseScenariosToJson(const PhaseScenarios& s) {
  using Json = nlohmann::ordered_json;
  Json list = Json::array();
  for (const ScenarioResult& r : s.results) {
    list.push_back({{"name", r.scenario.name},
                    {"kind", ScenarioKindName(r.scenario.kind)},
                    {"stable", r.stable},
                    {"peak_sensitivity", JsonNumber(r.peak_sensitivity)},
                    {"gain_margin_dB", JsonNumber(r.gain_margin_dB)},
                    {"phase_margin_deg", JsonNumber(r.phase_margin_deg)},
                    {"settling_time_s", JsonNumber(r.settling_time_s)},
                    {"ramp_rate_error", JsonNumber(r.ramp_rate_error)},
                    {"cost", JsonNumber(r.cost)},
                    {"passes", r.passes}});
  }
  Json json;
  json["count"] = s.results.size();
  json["failing"] = s.failing;
  json["passes"] = s.passes;
  json["worst"] = s.results.empty() ? Json(nullptr) : Json(s.results[s.worst].scenario.name);
  json["results"] = list;
  return json;
}

}  // namespace gmaw
