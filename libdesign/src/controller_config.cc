#include "gmaw/design/controller_config.h"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "gmaw/core/json_keys.h"

namespace gmaw {
namespace {

using controller::PhaseControllerConfig;
using controller::PidCoefficients;

PhaseControllerConfig MakePhase(const PidGains& gains, const PhaseSpec& spec,
                                double sample_time_s) {
  PhaseControllerConfig phase;
  phase.pid = controller::MakePidCoefficients(gains.Kp, gains.Ti_s, gains.Td_s,
                                              gains.N, sample_time_s);
  phase.ramp_A_per_sample = static_cast<float>(spec.ramp_A_per_s * sample_time_s);
  return phase;
}

std::string Describe(const ControllerConfig& c) {
  const auto pid = [](const PhaseControllerConfig& p) {
    std::ostringstream out;
    out << "{Kp = " << p.pid.Kp << ", b_i = " << p.pid.b_i
        << ", a_d = " << p.pid.a_d << ", b_d = " << p.pid.b_d
        << ", ramp_A_per_sample = " << p.ramp_A_per_sample << "}";
    return out.str();
  };
  std::ostringstream out;
  out << "control_rate_Hz = " << c.control_rate_Hz
      << ", sample_time_s = " << c.sample_time_s << ", e_w_limits_V = ["
      << c.e_w_min_V << ", " << c.e_w_max_V << "], short circuit "
      << pid(c.short_circuit) << ", arc " << pid(c.arc)
      << ", arc_floor_current_A = " << c.arc_floor_current_A
      << ", detector {u_arc_threshold_V = " << c.detector.u_arc_threshold_V
      << ", gradient_a = " << c.detector.gradient_a
      << ", gradient_b_per_s = " << c.detector.gradient_b_per_s
      << ", short_circuit_gradient_A_per_s = "
      << c.detector.short_circuit_gradient_A_per_s
      << ", arc_gradient_A_per_s = " << c.detector.arc_gradient_A_per_s
      << ", reignition_voltage_samples = " << c.detector.reignition_voltage_samples
      << ", short_circuit_voltage_samples = " << c.detector.short_circuit_voltage_samples
      << ", max_short_circuit_samples = " << c.detector.max_short_circuit_samples
      << ", trip_current_A = " << c.detector.trip_current_A << "}";
  return out.str();
}

// The float that `node` holds exactly.
float ExactFloat(const JsonNode& node) {
  const double value = node.Number();
  const float single = static_cast<float>(value);
  if (static_cast<double>(single) != value) {
    node.Fail("expected a single-precision value written exactly, found " +
              node.json().dump() +
              " (the controller's table must be the one that was verified)");
  }
  return single;
}

nlohmann::ordered_json PhaseToJson(const PhaseControllerConfig& phase) {
  nlohmann::ordered_json json;
  json["Kp"] = static_cast<double>(phase.pid.Kp);
  json["b_i"] = static_cast<double>(phase.pid.b_i);
  json["a_d"] = static_cast<double>(phase.pid.a_d);
  json["b_d"] = static_cast<double>(phase.pid.b_d);
  json["ramp_A_per_sample"] = static_cast<double>(phase.ramp_A_per_sample);
  return json;
}

PhaseControllerConfig PhaseFromJson(const JsonNode& node, Phase which) {
  if (which == Phase::kShortCircuit) {
    RejectUnknownKeys(node, {"Kp", "b_i", "a_d", "b_d", "ramp_A_per_sample"});
  } else {
    RejectUnknownKeys(node, {"Kp", "b_i", "a_d", "b_d", "ramp_A_per_sample", "floor_current_A"});
  }
  PhaseControllerConfig phase;
  phase.pid.Kp = ExactFloat(node.At("Kp"));
  phase.pid.b_i = ExactFloat(node.At("b_i"));
  phase.pid.a_d = ExactFloat(node.At("a_d"));
  phase.pid.b_d = ExactFloat(node.At("b_d"));
  phase.ramp_A_per_sample = ExactFloat(node.At("ramp_A_per_sample"));
  return phase;
}

}  // namespace

ControllerConfig MakeControllerConfig(const SwitchedPidGains& gains,
                                      const ControlSpec& spec) {
  gains.short_circuit.Validate();
  gains.arc.Validate();
  spec.Validate();
  const double T = spec.sample_time_s();
  ControllerConfig config;
  config.control_rate_Hz = static_cast<std::uint32_t>(spec.control_rate_Hz);
  config.sample_time_s = static_cast<float>(T);
  config.computation_delay_samples =
      static_cast<std::uint32_t>(spec.computation_delay_samples);
  config.e_w_min_V = static_cast<float>(spec.e_w_min_V);
  config.e_w_max_V = static_cast<float>(spec.e_w_max_V);
  config.short_circuit = MakePhase(gains.short_circuit, spec.short_circuit, T);
  config.arc = MakePhase(gains.arc, spec.arc, T);
  config.arc_floor_current_A = static_cast<float>(spec.floor_current_A);
  const SwitchingSpec& switching = spec.switching;
  config.detector.u_arc_threshold_V =
      static_cast<float>(switching.u_arc_threshold_V);
  controller::SetGradientFilter(config.detector,
                                switching.gradient_filter_time_s, T);
  config.detector.short_circuit_gradient_A_per_s =
      static_cast<float>(switching.short_circuit_gradient_A_per_s);
  config.detector.arc_gradient_A_per_s =
      static_cast<float>(switching.arc_gradient_A_per_s);
  config.detector.reignition_voltage_samples =
      static_cast<std::uint32_t>(switching.reignition_voltage_samples);
  config.detector.short_circuit_voltage_samples =
      static_cast<std::uint32_t>(switching.short_circuit_voltage_samples);
  config.detector.max_short_circuit_samples = static_cast<std::uint32_t>(
      std::llround(switching.max_short_circuit_s * spec.control_rate_Hz));
  config.detector.trip_current_A = static_cast<float>(switching.trip_current_A);
  if (!controller::ControllerConfigIsValid(config)) {
    throw std::invalid_argument("MakeControllerConfig: the table is not usable: " +
                                Describe(config));
  }
  return config;
}

nlohmann::ordered_json ControllerConfigToJson(const ControllerConfig& config) {
  nlohmann::ordered_json json;
  json["discretisation"] = controller::kDiscretisation;
  json["control_rate_Hz"] = config.control_rate_Hz;
  json["sample_time_s"] = static_cast<double>(config.sample_time_s);
  json["computation_delay_samples"] = config.computation_delay_samples;
  json["e_w_limits_V"] = {static_cast<double>(config.e_w_min_V),
                          static_cast<double>(config.e_w_max_V)};
  json["short_circuit"] = PhaseToJson(config.short_circuit);
  json["arc"] = PhaseToJson(config.arc);
  json["arc"]["floor_current_A"] =
      static_cast<double>(config.arc_floor_current_A);
  const auto& d = config.detector;
  auto& detector = json["detector"];
  detector["u_arc_threshold_V"] = static_cast<double>(d.u_arc_threshold_V);
  detector["gradient_a"] = static_cast<double>(d.gradient_a);
  detector["gradient_b_per_s"] = static_cast<double>(d.gradient_b_per_s);
  detector["short_circuit_gradient_A_per_s"] =
      static_cast<double>(d.short_circuit_gradient_A_per_s);
  detector["arc_gradient_A_per_s"] = static_cast<double>(d.arc_gradient_A_per_s);
  detector["reignition_voltage_samples"] = d.reignition_voltage_samples;
  detector["short_circuit_voltage_samples"] = d.short_circuit_voltage_samples;
  detector["max_short_circuit_samples"] = d.max_short_circuit_samples;
  detector["trip_current_A"] = static_cast<double>(d.trip_current_A);
  return json;
}

ControllerConfig ControllerConfigFromJson(const JsonNode& node) {
  const JsonNode method = node.At("discretisation");
  if (method.String() != controller::kDiscretisation) {
    method.Fail("unknown discretisation \"" + method.String() +
                "\", expected \"" + controller::kDiscretisation + "\"");
  }
  ControllerConfig config;
  const JsonNode rate = node.At("control_rate_Hz");
  // The firmware holds both in 32 bits: read in that range, never wrapped.
  constexpr long long kMaxUint32 = 0xFFFFFFFFll;
  config.control_rate_Hz = static_cast<std::uint32_t>(rate.IntegerIn(1, kMaxUint32));
  config.sample_time_s = ExactFloat(node.At("sample_time_s"));
  const JsonNode delay = node.At("computation_delay_samples");
  config.computation_delay_samples = static_cast<std::uint32_t>(delay.IntegerIn(0, kMaxUint32));
  const JsonNode limits = node.At("e_w_limits_V");
  if (limits.ArraySize() != 2) {
    limits.Fail("expected [min, max], found " + limits.json().dump());
  }
  config.e_w_min_V = ExactFloat(limits.At(std::size_t{0}));
  config.e_w_max_V = ExactFloat(limits.At(std::size_t{1}));
  RejectUnknownKeys(node, {"discretisation", "control_rate_Hz", "sample_time_s",
                           "computation_delay_samples", "e_w_limits_V", "short_circuit", "arc",
                           "detector"});
  config.short_circuit = PhaseFromJson(node.At("short_circuit"), Phase::kShortCircuit);
  const JsonNode arc = node.At("arc");
  config.arc = PhaseFromJson(arc, Phase::kArc);
  config.arc_floor_current_A = ExactFloat(arc.At("floor_current_A"));
  const JsonNode detector = node.At("detector");
  RejectUnknownKeys(detector, {"u_arc_threshold_V", "gradient_a", "gradient_b_per_s",
                               "short_circuit_gradient_A_per_s", "arc_gradient_A_per_s",
                               "reignition_voltage_samples", "short_circuit_voltage_samples",
                               "max_short_circuit_samples", "trip_current_A"});
  auto& d = config.detector;
  d.u_arc_threshold_V = ExactFloat(detector.At("u_arc_threshold_V"));
  d.gradient_a = ExactFloat(detector.At("gradient_a"));
  d.gradient_b_per_s = ExactFloat(detector.At("gradient_b_per_s"));
  d.short_circuit_gradient_A_per_s =
      ExactFloat(detector.At("short_circuit_gradient_A_per_s"));
  d.arc_gradient_A_per_s = ExactFloat(detector.At("arc_gradient_A_per_s"));
  // The guards came after the first tables: a table without them keeps the
  // detector's defaults (phase_detector.h).
  if (const auto n = detector.Find("reignition_voltage_samples")) {
    d.reignition_voltage_samples = static_cast<std::uint32_t>(n->IntegerIn(0, kMaxUint32));
  }
  if (const auto n = detector.Find("short_circuit_voltage_samples")) {
    d.short_circuit_voltage_samples = static_cast<std::uint32_t>(n->IntegerIn(0, kMaxUint32));
  }
  if (const auto n = detector.Find("max_short_circuit_samples")) {
    d.max_short_circuit_samples = static_cast<std::uint32_t>(n->IntegerIn(0, kMaxUint32));
  }
  if (const auto trip = detector.Find("trip_current_A")) d.trip_current_A = ExactFloat(*trip);
  if (!controller::ControllerConfigIsValid(config)) {
    node.Fail("not a usable controller table: " + Describe(config));
  }
  return config;
}

std::string FirstControllerConfigDifference(const ControllerConfig& a,
                                            const ControllerConfig& b) {
  std::ostringstream out;
  out.precision(9);
  bool found = false;
  const auto compare = [&](const char* key, double x, double y) {
    if (found || x == y) return;
    found = true;
    out << key << " = " << x << " where " << y << " is made";
  };
  compare("control_rate_Hz", a.control_rate_Hz, b.control_rate_Hz);
  compare("sample_time_s", a.sample_time_s, b.sample_time_s);
  compare("computation_delay_samples", a.computation_delay_samples,
          b.computation_delay_samples);
  compare("e_w_limits_V[0]", a.e_w_min_V, b.e_w_min_V);
  compare("e_w_limits_V[1]", a.e_w_max_V, b.e_w_max_V);
  const auto phase = [&](const std::string& prefix, const PhaseControllerConfig& x,
                         const PhaseControllerConfig& y) {
    compare((prefix + ".Kp").c_str(), x.pid.Kp, y.pid.Kp);
    compare((prefix + ".b_i").c_str(), x.pid.b_i, y.pid.b_i);
    compare((prefix + ".a_d").c_str(), x.pid.a_d, y.pid.a_d);
    compare((prefix + ".b_d").c_str(), x.pid.b_d, y.pid.b_d);
    compare((prefix + ".ramp_A_per_sample").c_str(), x.ramp_A_per_sample, y.ramp_A_per_sample);
  };
  phase("short_circuit", a.short_circuit, b.short_circuit);
  phase("arc", a.arc, b.arc);
  compare("arc.floor_current_A", a.arc_floor_current_A, b.arc_floor_current_A);
  const auto& x = a.detector;
  const auto& y = b.detector;
  compare("detector.u_arc_threshold_V", x.u_arc_threshold_V, y.u_arc_threshold_V);
  compare("detector.gradient_a", x.gradient_a, y.gradient_a);
  compare("detector.gradient_b_per_s", x.gradient_b_per_s, y.gradient_b_per_s);
  compare("detector.short_circuit_gradient_A_per_s", x.short_circuit_gradient_A_per_s,
          y.short_circuit_gradient_A_per_s);
  compare("detector.arc_gradient_A_per_s", x.arc_gradient_A_per_s, y.arc_gradient_A_per_s);
  compare("detector.reignition_voltage_samples", x.reignition_voltage_samples,
          y.reignition_voltage_samples);
  compare("detector.short_circuit_voltage_samples", x.short_circuit_voltage_samples,
          y.short_circuit_voltage_samples);
  compare("detector.max_short_circuit_samples", x.max_short_circuit_samples,
          y.max_short_circuit_samples);
  compare("detector.trip_current_A", x.trip_current_A, y.trip_current_A);
  return out.str();
}

std::string ExactFloatLiteral(float value) {
  if (!std::isfinite(value)) {
    throw std::invalid_argument("ExactFloatLiteral: " + std::to_string(value) +
                                " is not finite");
  }
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%af", static_cast<double>(value));
  return buffer;
}

}  // namespace gmaw
