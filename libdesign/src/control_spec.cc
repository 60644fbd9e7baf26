#include "gmaw/design/control_spec.h"

#include <array>
#include <cmath>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string_view>

#include "gmaw/core/json_keys.h"
#include "gmaw/core/json_range.h"
#include "gmaw/core/number_text.h"

namespace gmaw {
namespace {

constexpr int kMaxComputationDelaySamples = 16;
// What Validate() takes from a program (the design's search for the rate
// that would meet a spec goes beyond what a file may ask): the rate must
// fit the table's 32-bit field.
constexpr double kMaxControlRate_Hz = 10e6;

// The SI unit suffixes of gmaw-spec/1's keys, longest first.
constexpr std::array<std::string_view, 5> kUnitSuffixes = {
    "_A_per_s", "_Hz", "_s", "_V", "_A"};

// `key` in `object`, or nothing when it is absent; but when it is absent
// and a key with the same name in another unit is there (ramp_A_per_ms for
// ramp_A_per_s), that is a unit violation, not an omission.
std::optional<JsonNode> FindSi(const JsonNode& object, std::string_view key) {
  if (auto node = object.Find(key)) return node;
  if (!object.json().is_object()) object.At(key);  // fails: not an object
  for (const std::string_view suffix : kUnitSuffixes) {
    if (key.size() <= suffix.size() ||
        key.substr(key.size() - suffix.size()) != suffix) {
      continue;
    }
    const std::string stem(key.substr(0, key.size() - suffix.size() + 1));
    for (const auto& [name, value] : object.json().items()) {
      if (name.rfind(stem, 0) == 0 && name != key) {
        object.At(name).Fail("gmaw-spec/1 takes SI units: expected \"" +
                             std::string(key) + "\"");
      }
    }
    break;
  }
  return std::nullopt;
}

JsonNode AtSi(const JsonNode& object, std::string_view key) {
  if (auto node = FindSi(object, key)) return *node;
  return object.At(key);  // fails: missing
}

// A list of first-order lags in seconds (scenarios.converter_lag_s ...).
std::vector<double> ReadLags(const JsonNode& object, std::string_view key,
                             std::vector<double> fallback) {
  const auto node = FindSi(object, key);
  if (!node) return fallback;
  if (!node->json().is_array() || node->ArraySize() > kSpecRanges.lags_max) {
    node->Fail("expected an array of at most " + std::to_string(kSpecRanges.lags_max) +
               " lags in s, found " + node->json().dump());
  }
  std::vector<double> lags;
  for (std::size_t k = 0; k < node->ArraySize(); ++k) {
    const JsonNode lag = node->At(k);
    lag.PositiveNumber();
    lags.push_back(NumberInRange(lag, 0, kSpecRanges.lag_max_s, "s"));
  }
  return lags;
}

double InOpenUnitInterval(const JsonNode& node) {
  const double value = node.Number();
  if (!(value > 0 && value < 1)) {
    node.Fail("expected a number in (0, 1), found " + node.json().dump());
  }
  return value;
}

PhaseSpec ReadPhaseSpec(const JsonNode& node, Phase phase) {
  const bool short_circuit = phase == Phase::kShortCircuit;
  PhaseSpec spec;
  const JsonNode settling = AtSi(node, "settling_time_s");
  settling.PositiveNumber();
  spec.settling_time_s =
      NumberInRange(settling, kSpecRanges.settling_time_min_s,
                    short_circuit ? kSpecRanges.short_circuit_settling_time_max_s
                                  : kSpecRanges.arc_settling_time_max_s,
                    "s");
  if (const auto band = node.Find("settling_band")) {
    spec.settling_band = InOpenUnitInterval(*band);
    NumberInRange(*band, kSpecRanges.settling_band_min, kSpecRanges.settling_band_max, "");
  }
  if (const auto overshoot = node.Find("overshoot_max")) {
    spec.overshoot_max = overshoot->NonNegativeNumber();
    NumberInRange(*overshoot, 0, kSpecRanges.overshoot_max_max, "");
  }
  if (const auto rise = FindSi(node, "rise_time_max_s")) {
    spec.rise_time_max_s = rise->PositiveNumber();
    NumberInRange(*rise, kSpecRanges.rise_time_max_min_s, kSpecRanges.rise_time_max_max_s, "s");
  }
  const JsonNode ramp = AtSi(node, "ramp_A_per_s");
  spec.ramp_A_per_s = ramp.Number();
  if (short_circuit && !(spec.ramp_A_per_s > 0)) {
    ramp.Fail("the short circuit's current must rise (ramp > 0), found " +
              ramp.json().dump());
  }
  if (!short_circuit && spec.ramp_A_per_s > 0) {
    ramp.Fail("the arc's current must not rise (ramp <= 0), found " +
              ramp.json().dump());
  }
  if (short_circuit) {
    NumberInRange(ramp, kSpecRanges.short_circuit_ramp_min_A_per_s,
                  kSpecRanges.ramp_max_A_per_s, "A/s");
  } else {
    NumberInRange(ramp, -kSpecRanges.ramp_max_A_per_s, 0, "A/s");
  }
  // The arc's keys are checked once its floor is read (a floor in another
  // unit is a unit violation first).
  if (short_circuit) {
    RejectUnknownKeys(node, {"settling_time_s", "settling_band", "ramp_A_per_s",
                             "overshoot_max", "rise_time_max_s"});
  }
  return spec;
}

std::string Describe(const ControlSpec& s) {
  std::ostringstream out;
  out << "control_rate_Hz = " << s.control_rate_Hz
      << ", computation_delay_samples = " << s.computation_delay_samples
      << ", e_w_limits_V = [" << s.e_w_min_V << ", " << s.e_w_max_V
      << "], short circuit {settling_time_s = "
      << s.short_circuit.settling_time_s
      << ", settling_band = " << s.short_circuit.settling_band
      << ", ramp_A_per_s = " << s.short_circuit.ramp_A_per_s
      << "}, arc {settling_time_s = " << s.arc.settling_time_s
      << ", settling_band = " << s.arc.settling_band
      << ", ramp_A_per_s = " << s.arc.ramp_A_per_s
      << ", floor_current_A = " << s.floor_current_A
      << "}, switching {u_arc_threshold_V = " << s.switching.u_arc_threshold_V
      << ", gradient_filter_time_s = " << s.switching.gradient_filter_time_s
      << ", short_circuit_gradient_A_per_s = "
      << s.switching.short_circuit_gradient_A_per_s
      << ", arc_gradient_A_per_s = " << s.switching.arc_gradient_A_per_s
      << ", reignition_voltage_samples = " << s.switching.reignition_voltage_samples
      << ", max_short_circuit_s = " << s.switching.max_short_circuit_s
      << ", trip_current_A = " << s.switching.trip_current_A
      << "}";
  return out.str();
}

}  // namespace

void ControlSpec::Validate() const {
  const auto finite = [](double x) { return std::isfinite(x); };
  const auto phase_ok = [&](const PhaseSpec& p) {
    return finite(p.settling_time_s) && p.settling_time_s > 0 &&
           finite(p.settling_band) && p.settling_band > 0 &&
           p.settling_band < 1 && finite(p.ramp_A_per_s);
  };
  const SwitchingSpec& w = switching;
  const bool ok =
      finite(control_rate_Hz) && control_rate_Hz > 0 &&
      control_rate_Hz == std::floor(control_rate_Hz) &&
      control_rate_Hz <= kMaxControlRate_Hz &&
      computation_delay_samples >= 0 &&
      computation_delay_samples <= kMaxComputationDelaySamples &&
      finite(e_w_min_V) && finite(e_w_max_V) && e_w_min_V < e_w_max_V &&
      phase_ok(short_circuit) && short_circuit.ramp_A_per_s > 0 &&
      phase_ok(arc) && arc.ramp_A_per_s <= 0 && finite(floor_current_A) &&
      floor_current_A >= 0 && finite(w.u_arc_threshold_V) &&
      w.u_arc_threshold_V > 0 && finite(w.gradient_filter_time_s) &&
      w.gradient_filter_time_s >= 0 &&
      finite(w.short_circuit_gradient_A_per_s) &&
      w.short_circuit_gradient_A_per_s > 0 &&
      finite(w.arc_gradient_A_per_s) && w.arc_gradient_A_per_s <= 0 &&
      w.reignition_voltage_samples >= 0 && w.short_circuit_voltage_samples >= 0 &&
      finite(w.max_short_circuit_s) &&
      w.max_short_circuit_s >= 0 && finite(w.trip_current_A) && w.trip_current_A >= 0;
  if (!ok) {
    throw std::invalid_argument("ControlSpec is not usable: " + Describe(*this));
  }
}

ControlSpec ReadControlSpec(const JsonNode& root) {
  root.RequireSchema("gmaw-spec/1");
  ControlSpec spec;
  if (const auto rate = FindSi(root, "control_rate_Hz")) {
    spec.control_rate_Hz = rate->PositiveNumber();
    if (spec.control_rate_Hz != std::floor(spec.control_rate_Hz) ||
        spec.control_rate_Hz < kSpecRanges.control_rate_min_Hz ||
        spec.control_rate_Hz > kSpecRanges.control_rate_max_Hz) {
      rate->Fail("expected a whole number of hertz in " +
                 DescribeRange(kSpecRanges.control_rate_min_Hz,
                               kSpecRanges.control_rate_max_Hz, "Hz") +
                 " (at least ten samples in a 1 ms short circuit; at most what the "
                 "STM32F407's control step allows), found " + rate->json().dump());
    }
  }
  if (const auto delay = root.Find("computation_delay_samples")) {
    const long long samples = delay->Integer();
    if (samples < 0 || samples > kMaxComputationDelaySamples) {
      delay->Fail("expected an integer in [0, " +
                  std::to_string(kMaxComputationDelaySamples) + "], found " +
                  std::to_string(samples));
    }
    spec.computation_delay_samples = static_cast<int>(samples);
  }
  if (const auto limits = FindSi(root, "e_w_limits_V")) {
    if (limits->ArraySize() != 2) {
      limits->Fail("expected [min, max], found " + limits->json().dump());
    }
    spec.e_w_min_V = limits->At(std::size_t{0}).Number();
    spec.e_w_max_V = limits->At(std::size_t{1}).Number();
    if (!(spec.e_w_min_V < spec.e_w_max_V)) {
      limits->Fail("expected min < max, found " + limits->json().dump());
    }
    NumberInRange(limits->At(std::size_t{0}), -kSpecRanges.e_w_limit_max_V,
                  kSpecRanges.e_w_limit_max_V, "V");
    NumberInRange(limits->At(std::size_t{1}), -kSpecRanges.e_w_limit_max_V,
                  kSpecRanges.e_w_limit_max_V, "V");
    if (!(spec.e_w_max_V - spec.e_w_min_V >= kSpecRanges.e_w_span_min_V)) {
      limits->Fail("expected max - min >= " + FormatDouble("%g", kSpecRanges.e_w_span_min_V) +
                   " V, found " + limits->json().dump());
    }
  }
  const JsonNode arc = root.At("arc");
  spec.short_circuit = ReadPhaseSpec(root.At("short_circuit"), Phase::kShortCircuit);
  spec.arc = ReadPhaseSpec(arc, Phase::kArc);
  if (const auto floor = FindSi(arc, "floor_current_A")) {
    spec.floor_current_A = floor->NonNegativeNumber();
    NumberInRange(*floor, 0, kSpecRanges.floor_current_max_A, "A");
  }
  RejectUnknownKeys(arc, {"settling_time_s", "settling_band", "ramp_A_per_s", "overshoot_max",
                          "rise_time_max_s", "floor_current_A"});
  SwitchingSpec& w = spec.switching;
  w.short_circuit_gradient_A_per_s = 0.25 * spec.short_circuit.ramp_A_per_s;
  if (const auto switching = root.Find("switching")) {
    if (const auto threshold = FindSi(*switching, "u_arc_threshold_V")) {
      w.u_arc_threshold_V = threshold->PositiveNumber();
      NumberInRange(*threshold, kSpecRanges.u_arc_threshold_min_V,
                    kSpecRanges.u_arc_threshold_max_V, "V");
    }
    if (const auto tau = FindSi(*switching, "gradient_filter_time_s")) {
      w.gradient_filter_time_s = tau->NonNegativeNumber();
      NumberInRange(*tau, 0, kSpecRanges.gradient_filter_time_max_s, "s");
    }
    if (const auto g = FindSi(*switching, "short_circuit_gradient_A_per_s")) {
      w.short_circuit_gradient_A_per_s = g->PositiveNumber();
      NumberInRange(*g, kSpecRanges.gradient_threshold_min_A_per_s,
                    kSpecRanges.gradient_threshold_max_A_per_s, "A/s");
    }
    if (const auto g = FindSi(*switching, "arc_gradient_A_per_s")) {
      w.arc_gradient_A_per_s = g->Number();
      if (w.arc_gradient_A_per_s > 0) {
        g->Fail("expected a number <= 0 (the gradient turns negative), found " +
                g->json().dump());
      }
      NumberInRange(*g, -kSpecRanges.gradient_threshold_max_A_per_s, 0, "A/s");
    }
    if (const auto n = switching->Find("reignition_voltage_samples")) {
      w.reignition_voltage_samples =
          static_cast<int>(n->IntegerIn(0, kSpecRanges.reignition_voltage_samples_max));
    }
    if (const auto n = switching->Find("short_circuit_voltage_samples")) {
      w.short_circuit_voltage_samples =
          static_cast<int>(n->IntegerIn(0, kSpecRanges.reignition_voltage_samples_max));
    }
    if (const auto limit = FindSi(*switching, "max_short_circuit_s")) {
      w.max_short_circuit_s = limit->NonNegativeNumber();
      NumberInRange(*limit, 0, kSpecRanges.max_short_circuit_max_s, "s");
    }
    if (const auto trip = FindSi(*switching, "trip_current_A")) {
      w.trip_current_A = trip->NonNegativeNumber();
      NumberInRange(*trip, 0, kSpecRanges.trip_current_max_A, "A");
    }
    RejectUnknownKeys(*switching, {"u_arc_threshold_V", "gradient_filter_time_s",
                                   "short_circuit_gradient_A_per_s", "arc_gradient_A_per_s",
                                   "reignition_voltage_samples",
                                   "short_circuit_voltage_samples", "max_short_circuit_s",
                                   "trip_current_A"});
  }
  if (const auto health = root.Find("loop_health")) {
    LoopHealthSpec& h = spec.loop_health;
    if (const auto spread = health->Find("ramp_error_spread_max")) {
      h.ramp_error_spread_max = spread->PositiveNumber();
      NumberInRange(*spread, 0, kSpecRanges.ramp_error_spread_max_max, "");
    }
    if (const auto rms = FindSi(*health, "oscillation_rms_max_A")) {
      h.oscillation_rms_max_A = rms->PositiveNumber();
      NumberInRange(*rms, 0, kSpecRanges.oscillation_rms_max_max_A, "A");
    }
    if (const auto fraction = health->Find("e_w_limit_fraction_max")) {
      h.e_w_limit_fraction_max = fraction->NonNegativeNumber();
      NumberInRange(*fraction, 0, 1, "");
    }
    if (const auto latency = FindSi(*health, "detection_latency_max_s")) {
      h.detection_latency_max_s = latency->PositiveNumber();
      NumberInRange(*latency, kSpecRanges.detection_latency_max_min_s,
                    kSpecRanges.detection_latency_max_max_s, "s");
    }
    RejectUnknownKeys(*health, {"ramp_error_spread_max", "oscillation_rms_max_A",
                                "e_w_limit_fraction_max", "detection_latency_max_s"});
  }
  if (const auto scenarios = root.Find("scenarios")) {
    ScenarioSpec& c = spec.scenarios;
    if (const auto n = scenarios->Find("extra_delay_samples")) {
      c.extra_delay_samples =
          static_cast<int>(n->IntegerIn(0, kSpecRanges.extra_delay_samples_max));
    }
    c.converter_lag_s = ReadLags(*scenarios, "converter_lag_s", c.converter_lag_s);
    c.sensor_lag_s = ReadLags(*scenarios, "sensor_lag_s", c.sensor_lag_s);
    if (const auto l = FindSi(*scenarios, "cable_L_H")) {
      c.cable_L_H = l->NonNegativeNumber();
      NumberInRange(*l, 0, kSpecRanges.cable_L_max_H, "H");
    }
    if (const auto f = scenarios->Find("cable_L_fraction")) {
      c.cable_L_fraction = f->NonNegativeNumber();
      NumberInRange(*f, 0, kSpecRanges.cable_L_fraction_max, "");
    }
    if (const auto b = scenarios->Find("combined")) c.combined = b->Boolean();
    if (const auto b = scenarios->Find("parameter_intervals")) c.parameter_intervals = b->Boolean();
    if (const auto n = scenarios->Find("undetermined_points")) {
      c.undetermined_points =
          static_cast<int>(n->IntegerIn(0, kSpecRanges.undetermined_points_max));
    }
    if (const auto ms = scenarios->Find("peak_sensitivity_max")) {
      c.peak_sensitivity_max = ms->PositiveNumber();
      NumberInRange(*ms, kSpecRanges.scenario_peak_sensitivity_min,
                    kSpecRanges.scenario_peak_sensitivity_max, "");
    }
    if (const auto f = scenarios->Find("settling_time_factor_max")) {
      c.settling_time_factor_max = f->PositiveNumber();
      NumberInRange(*f, 1, kSpecRanges.settling_time_factor_max_max, "");
    }
    if (const auto e = scenarios->Find("ramp_rate_error_max")) {
      c.ramp_rate_error_max = e->PositiveNumber();
      NumberInRange(*e, 0, 1, "");
    }
    RejectUnknownKeys(*scenarios,
                      {"extra_delay_samples", "converter_lag_s", "sensor_lag_s",
                       "cable_L_H", "cable_L_fraction", "combined", "parameter_intervals", "undetermined_points",
                       "peak_sensitivity_max", "settling_time_factor_max",
                       "ramp_rate_error_max"});
  }
  if (const auto vrft = root.Find("vrft")) {
    VrftSpec v;
    if (const auto r = vrft->Find("reference")) {
      v.reference = r->String();
      if (v.reference != "auto" && v.reference != "integrator" && v.reference != "slow pole")
        r->Fail("\"" + v.reference +
                "\" is no reference model: \"auto\", \"integrator\" or \"slow pole\"");
    }
    if (const auto f = vrft->Find("settling_fraction")) {
      v.settling_fraction = f->PositiveNumber();
      NumberInRange(*f, 0.05, 1.0, "");
    }
    if (const auto n = vrft->Find("max_delay_samples")) {
      v.max_delay_samples = static_cast<int>(n->IntegerIn(1, 8));
    }
    for (const auto& [key, value] :
         {std::pair{"short_circuit_b0", &v.short_circuit_b0}, std::pair{"arc_b0", &v.arc_b0}}) {
      if (const auto b = vrft->Find(key)) {
        *value = b->PositiveNumber();
        if (!(*value < 1.0)) b->Fail("b0 must lie in (0, 1)");
      }
    }
    RejectUnknownKeys(*vrft, {"reference", "settling_fraction", "max_delay_samples",
                              "short_circuit_b0", "arc_b0"});
    spec.vrft = v;
  }
  RejectUnknownKeys(root, {"schema", "description", "control_rate_Hz",
                           "computation_delay_samples", "e_w_limits_V", "short_circuit", "arc",
                           "switching", "loop_health", "scenarios", "vrft"});
  spec.Validate();
  return spec;
}

ControlSpec ReadControlSpec(const std::string& path) {
  const JsonDocument document = JsonDocument::Load(path);
  return ReadControlSpec(document.root());
}

nlohmann::ordered_json PhaseSpecToJson(const PhaseSpec& p) {
  nlohmann::ordered_json json;
  json["settling_time_s"] = p.settling_time_s;
  json["settling_band"] = p.settling_band;
  json["ramp_A_per_s"] = p.ramp_A_per_s;
  if (std::isfinite(p.overshoot_max)) json["overshoot_max"] = p.overshoot_max;
  if (std::isfinite(p.rise_time_max_s)) json["rise_time_max_s"] = p.rise_time_max_s;
  return json;
}

nlohmann::ordered_json ControlSpecToJson(const ControlSpec& spec) {
  nlohmann::ordered_json json;
  json["schema"] = "gmaw-spec/1";
  json["control_rate_Hz"] = spec.control_rate_Hz;
  json["computation_delay_samples"] = spec.computation_delay_samples;
  json["e_w_limits_V"] = {spec.e_w_min_V, spec.e_w_max_V};
  json["short_circuit"] = PhaseSpecToJson(spec.short_circuit);
  json["arc"] = PhaseSpecToJson(spec.arc);
  json["arc"]["floor_current_A"] = spec.floor_current_A;
  auto& switching = json["switching"];
  switching["u_arc_threshold_V"] = spec.switching.u_arc_threshold_V;
  switching["gradient_filter_time_s"] = spec.switching.gradient_filter_time_s;
  switching["short_circuit_gradient_A_per_s"] =
      spec.switching.short_circuit_gradient_A_per_s;
  switching["arc_gradient_A_per_s"] = spec.switching.arc_gradient_A_per_s;
  switching["reignition_voltage_samples"] = spec.switching.reignition_voltage_samples;
  switching["short_circuit_voltage_samples"] = spec.switching.short_circuit_voltage_samples;
  switching["max_short_circuit_s"] = spec.switching.max_short_circuit_s;
  switching["trip_current_A"] = spec.switching.trip_current_A;
  auto& health = json["loop_health"];
  health["ramp_error_spread_max"] = spec.loop_health.ramp_error_spread_max;
  health["oscillation_rms_max_A"] = spec.loop_health.oscillation_rms_max_A;
  health["e_w_limit_fraction_max"] = spec.loop_health.e_w_limit_fraction_max;
  health["detection_latency_max_s"] = spec.loop_health.detection_latency_max_s;
  json["scenarios"] = ScenarioSpecToJson(spec.scenarios);
  if (spec.vrft) {
    auto& v = json["vrft"];
    v["reference"] = spec.vrft->reference;
    v["settling_fraction"] = spec.vrft->settling_fraction;
    v["max_delay_samples"] = spec.vrft->max_delay_samples;
    if (std::isfinite(spec.vrft->short_circuit_b0)) v["short_circuit_b0"] = spec.vrft->short_circuit_b0;
    if (std::isfinite(spec.vrft->arc_b0)) v["arc_b0"] = spec.vrft->arc_b0;
  }
  return json;
}

nlohmann::ordered_json ScenarioSpecToJson(const ScenarioSpec& c) {
  nlohmann::ordered_json json;
  json["extra_delay_samples"] = c.extra_delay_samples;
  json["converter_lag_s"] = c.converter_lag_s;
  json["sensor_lag_s"] = c.sensor_lag_s;
  json["cable_L_H"] = c.cable_L_H;
  json["cable_L_fraction"] = c.cable_L_fraction;
  json["combined"] = c.combined;
  json["parameter_intervals"] = c.parameter_intervals;
  json["undetermined_points"] = c.undetermined_points;
  json["peak_sensitivity_max"] = c.peak_sensitivity_max;
  json["settling_time_factor_max"] = c.settling_time_factor_max;
  json["ramp_rate_error_max"] = c.ramp_rate_error_max;
  return json;
}

std::string ExampleControlSpecJson() {
  // The paper's targets, as data/spec-paper.json holds them; the phase
  // detector's gradient thresholds are left to their defaults.
  nlohmann::ordered_json example;
  example["schema"] = "gmaw-spec/1";
  example["description"] =
      "gmaw-spec/1, what the current controller must do (docs/INTERFACES.md). "
      "control_rate_Hz: the firmware's control rate (the machine's). computation_delay_samples: "
      "samples between the ADC and the new duty. e_w_limits_V: the E_W the converter may "
      "give. Per phase: settling_time_s within settling_band (a fraction of the step) after "
      "a switch, the current's ramp_A_per_s to track (positive in the short circuit, negative "
      "in the arc), the arc's floor_current_A. switching: the phase detector's joint-voltage "
      "threshold (gradient_filter_time_s and the gradient thresholds may be given too). "
      "loop_health (optional, these are the defaults): the switched loop's ramp-error spread "
      "over phases, its noise-free residual oscillation in A rms, the share of steps with E_W "
      "at a limit, the phase detector's latency. scenarios (optional, these are the "
      "defaults): the unmodelled dynamics and model errors each phase's gains must survive "
      "(one more sample of delay, the converter's and the current sensor's first-order lags, "
      "the cable's L -/+ a fraction of it, each identified parameter across its 95 % interval, an undetermined "
      "one over its whole range) and what surviving means (Ms, settling within a factor of "
      "the spec's time, the ramp-rate error).";
  example["control_rate_Hz"] = 100000;
  example["computation_delay_samples"] = 1;
  example["e_w_limits_V"] = {0, 100};
  example["short_circuit"] = {
      {"settling_time_s", 125e-6}, {"settling_band", 0.05}, {"ramp_A_per_s", 60000}};
  example["arc"] = {{"settling_time_s", 500e-6},
                    {"settling_band", 0.05},
                    {"ramp_A_per_s", -20000},
                    {"floor_current_A", 130}};
  example["switching"] = {{"u_arc_threshold_V", 14.4}};
  const LoopHealthSpec health;
  example["loop_health"] = {{"ramp_error_spread_max", health.ramp_error_spread_max},
                            {"oscillation_rms_max_A", health.oscillation_rms_max_A},
                            {"e_w_limit_fraction_max", health.e_w_limit_fraction_max},
                            {"detection_latency_max_s", health.detection_latency_max_s}};
  example["scenarios"] = ScenarioSpecToJson(ScenarioSpec{});
  return example.dump(2) + "\n";
}

}  // namespace gmaw
