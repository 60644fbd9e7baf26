#include "gmaw/sim/physical_process.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string_view>

#include "gmaw/core/errors.h"
#include "gmaw/core/file_io.h"
#include "gmaw/core/json_keys.h"
#include "gmaw/core/json_range.h"
#include "gmaw/core/output_files.h"
#include "gmaw/sim/excitation.h"

namespace gmaw {
namespace {

enum Stream : std::uint64_t { kTransferStream = 1, kNoiseStream, kExcitationStream };

// Every number of the parameter file: its group, key, value and accepted
// range. One list for the reader, the writer and Validate.
template <typename Parameters, typename Visit>
void VisitNumbers(Parameters& p, Visit visit) {
  visit("source", "L_H", p.L_H, 1e-6, 1e-2, "H");
  visit("source", "RL_ohm", p.RL_ohm, 0.0, 1.0, "ohm");
  visit("cable", "R_ohm", p.cable_R_ohm, 0.0, 1.0, "ohm");
  visit("cable", "L_H", p.cable_L_H, 0.0, 1e-3, "H");
  visit("wire", "diameter_m", p.wire_diameter_m, 0.6e-3, 2.4e-3, "m");
  visit("wire", "feed_m_per_s", p.wire_feed_m_per_s, 0.01, 0.5, "m/s");
  visit("wire", "ctwd_m", p.ctwd_m, 5e-3, 40e-3, "m");
  visit("melting", "alpha_m_per_A_s", p.melting_alpha_m_per_A_s, 0.0, 2e-3, "m/(A s)");
  visit("melting", "beta_per_A2_s", p.melting_beta_per_A2_s, 0.0, 1e-3, "1/(A^2 s)");
  visit("arc", "U0_V", p.arc_U0_V, 0.0, 40.0, "V");
  visit("arc", "R_col_ohm", p.arc_R_col_ohm, 0.0, 0.2, "ohm");
  visit("arc", "field_V_per_m", p.arc_field_V_per_m, 0.0, 5000.0, "V/m");
  visit("arc", "reignition_length_m", p.reignition_length_m, 0.1e-3, 5e-3, "m");
  visit("stickout", "resistivity_ohm_per_m", p.stickout_resistivity_ohm_per_m, 0.0, 5.0,
        "ohm/m");
  visit("droplet", "residual_volume_m3", p.residual_droplet_m3, 0.0, 1e-8, "m^3");
  visit("bridge", "R_ohm", p.bridge_R_ohm, 1e-4, 0.1, "ohm");
  visit("bridge", "rupture_ratio", p.neck_rupture_ratio, 1.0, 100.0, "");
  visit("bridge", "pinch_threshold_mean_A2_s", p.pinch_threshold_A2_s.mean, 1.0, 1e4, "A^2 s");
  visit("bridge", "pinch_threshold_sd_A2_s", p.pinch_threshold_A2_s.sd, 0.0, 1e4, "A^2 s");
  visit("inverter", "time_constant_s", p.inverter_time_constant_s, 0.0, 1e-3, "s");
  visit("inverter", "pwm_delay_s", p.pwm_delay_s, 0.0, 1e-3, "s");
  visit("sensors", "current_time_constant_s", p.current_sensor_time_constant_s, 0.0, 1e-3, "s");
  visit("sensors", "voltage_time_constant_s", p.voltage_sensor_time_constant_s, 0.0, 1e-3, "s");
  visit("sensors", "current_gain_error", p.current_gain_error, -0.2, 0.2, "");
  visit("sensors", "voltage_gain_error", p.voltage_gain_error, -0.2, 0.2, "");
  visit("sensors", "channel_skew_s", p.channel_skew_s, -20e-6, 20e-6, "s");
  visit("integration", "step_s", p.step_s, 1e-8, 10e-6, "s");
}

template <typename Effects, typename Visit>
void VisitEffects(Effects& e, Visit visit) {
  visit("arc_length_dynamics", e.arc_length_dynamics);
  visit("arc_voltage_length", e.arc_voltage_length);
  visit("stickout_resistance", e.stickout_resistance);
  visit("neck", e.neck);
  visit("droplet", e.droplet);
  visit("random_rupture", e.random_rupture);
  visit("inverter_lag", e.inverter_lag);
  visit("pwm_delay", e.pwm_delay);
  visit("current_sensor_lag", e.current_sensor_lag);
  visit("voltage_sensor_lag", e.voltage_sensor_lag);
  visit("gain_error", e.gain_error);
  visit("channel_skew", e.channel_skew);
}

constexpr const char* kGroups[] = {"source", "cable",   "wire",     "melting",
                                   "arc",    "stickout", "droplet", "bridge",
                                   "inverter", "sensors", "integration"};

double DropletDiameter_m(double volume_m3) {
  return std::cbrt(6.0 * volume_m3 / std::numbers::pi);
}

// y' = (x - y) / tau over h, x linear from x0 to x1: exact.
double FirstOrderHold(double y0, double x0, double x1, double tau, double h) {
  if (tau <= 0) return x1;
  const double a = std::exp(-h / tau);
  return x1 + (y0 - x0) * a - (x1 - x0) * (tau / h) * (1.0 - a);
}

// The value of a history of (t, y) at `t_s`, linear between its points,
// the first value before them.
double Lookup(const std::deque<std::pair<double, double>>& history, double t_s) {
  if (t_s <= history.front().first) return history.front().second;
  for (std::size_t k = history.size(); k-- > 1;) {
    const auto& [t0, y0] = history[k - 1];
    const auto& [t1, y1] = history[k];
    if (t_s >= t0) {
      if (t_s >= t1) return y1;
      return y0 + (y1 - y0) * (t_s - t0) / (t1 - t0);
    }
  }
  return history.front().second;
}

void Push(std::deque<std::pair<double, double>>& history, double t_s, double y, double keep_s) {
  history.emplace_back(t_s, y);
  while (history.size() > 2 && history[1].first < t_s - keep_s) history.pop_front();
}

std::string Shortest(double value) {
  char buffer[32];
  const auto end = std::to_chars(buffer, buffer + sizeof buffer, value).ptr;
  return std::string(buffer, end);
}

}  // namespace

void PhysicalProcessParameters::Validate() const {
  VisitNumbers(*this, [](const char* group, const char* key, double value, double lo,
                         double hi, const char* unit) {
    if (!(std::isfinite(value) && value >= lo && value <= hi)) {
      std::ostringstream message;
      message << "physical process: " << group << "." << key << " = " << value
              << " must be in [" << lo << ", " << hi << "] " << unit;
      throw std::invalid_argument(message.str());
    }
  });
  if (!(reignition_length_m < ctwd_m)) {
    throw std::invalid_argument("physical process: arc.reignition_length_m = " +
                                Shortest(reignition_length_m) +
                                " must be below wire.ctwd_m = " + Shortest(ctwd_m));
  }
  if (effects.droplet && !(DropletDiameter_m(residual_droplet_m3) < reignition_length_m)) {
    throw std::invalid_argument(
        "physical process: the residual droplet's diameter " +
        Shortest(DropletDiameter_m(residual_droplet_m3)) +
        " m must be below arc.reignition_length_m = " + Shortest(reignition_length_m));
  }
}

PhysicalProcessParameters PhysicalProcessFromJson(const JsonNode& root) {
  root.RequireSchema("gmaw-physical/1");
  std::vector<std::string> top = {"schema", "description", "effects"};
  top.insert(top.end(), std::begin(kGroups), std::end(kGroups));
  const std::vector<std::string_view> top_keys(top.begin(), top.end());
  RejectUnknownKeys(root, top_keys);
  PhysicalProcessParameters p;
  for (const char* group : kGroups) {
    const auto node = root.Find(group);
    if (!node) continue;
    std::vector<std::string_view> keys;
    VisitNumbers(p, [&](const char* g, const char* key, double& value, double lo, double hi,
                        const char* unit) {
      if (std::string_view(g) != group) return;
      keys.push_back(key);
      if (const auto number = node->Find(key)) value = NumberInRange(*number, lo, hi, unit);
    });
    if (std::string_view(group) == "sensors") {
      keys.push_back("voltage_at");
      if (const auto at = node->Find("voltage_at")) {
        const std::string where = at->String();
        if (where == "torch") {
          p.voltage_at = VoltageSensing::kTorch;
        } else if (where == "terminals") {
          p.voltage_at = VoltageSensing::kTerminals;
        } else {
          at->Fail("expected \"torch\" or \"terminals\", found " + at->json().dump());
        }
      }
    }
    RejectUnknownKeys(*node, keys);
  }
  if (const auto effects = root.Find("effects")) {
    std::vector<std::string_view> keys;
    VisitEffects(p.effects, [&](const char* key, bool& on) {
      keys.push_back(key);
      if (const auto flag = effects->Find(key)) on = flag->Boolean();
    });
    RejectUnknownKeys(*effects, keys);
  }
  if (!(p.reignition_length_m < p.ctwd_m)) {
    root.At("arc").At("reignition_length_m")
        .Fail("expected a length below wire.ctwd_m = " + Shortest(p.ctwd_m) + " m");
  }
  try {
    p.Validate();
  } catch (const std::invalid_argument& error) {
    root.Fail(error.what());
  }
  return p;
}

PhysicalProcessParameters ReadPhysicalProcess(const std::string& path) {
  const JsonDocument document = JsonDocument::Load(path);
  return PhysicalProcessFromJson(document.root());
}

nlohmann::ordered_json PhysicalProcessToJson(const PhysicalProcessParameters& p) {
  nlohmann::ordered_json json;
  json["schema"] = "gmaw-physical/1";
  VisitNumbers(p, [&](const char* group, const char* key, double value, double, double,
                      const char*) { json[group][key] = value; });
  json["sensors"]["voltage_at"] =
      p.voltage_at == VoltageSensing::kTorch ? "torch" : "terminals";
  VisitEffects(p.effects, [&](const char* key, bool on) { json["effects"][key] = on; });
  return json;
}

PhysicalWeldPlant::PhysicalWeldPlant(const PhysicalProcessParameters& parameters,
                                     std::uint64_t seed, double initial_current_A)
    : p_(parameters), random_(seed) {
  p_.Validate();
  const PhysicalEffects& on = p_.effects;
  eff_.tau_inv = on.inverter_lag ? p_.inverter_time_constant_s : 0.0;
  eff_.t_pwm = on.pwm_delay ? p_.pwm_delay_s : 0.0;
  eff_.tau_I = on.current_sensor_lag ? p_.current_sensor_time_constant_s : 0.0;
  eff_.tau_U = on.voltage_sensor_lag ? p_.voltage_sensor_time_constant_s : 0.0;
  eff_.g_I = on.gain_error ? p_.current_gain_error : 0.0;
  eff_.g_U = on.gain_error ? p_.voltage_gain_error : 0.0;
  eff_.skew = on.channel_skew ? p_.channel_skew_s : 0.0;
  eff_.rho = on.stickout_resistance ? p_.stickout_resistivity_ohm_per_m : 0.0;
  eff_.E_a = p_.arc_field_V_per_m;
  wire_area_m2_ = 0.25 * std::numbers::pi * p_.wire_diameter_m * p_.wire_diameter_m;
  x_.i = std::max(0.0, initial_current_A);
  x_.l = p_.reignition_length_m;
  x_.v = p_.residual_droplet_m3;
  x_.e = SteadyArcSourceVoltage_V(x_.i);
  last_command_V_ = x_.e;
  peak_A_ = x_.i;
  sensor_i_ = (1.0 + eff_.g_I) * x_.i;
  sensor_u_ = (1.0 + eff_.g_U) * PointVoltage(x_, x_.e);
  history_i_.emplace_back(0.0, sensor_i_);
  history_u_.emplace_back(0.0, sensor_u_);
}

double PhysicalWeldPlant::stickout_m() const { return p_.ctwd_m - x_.l; }

double PhysicalWeldPlant::droplet_diameter_m() const { return DropletDiameter_m(x_.v); }

double PhysicalWeldPlant::SteadyArcSourceVoltage_V(double current_A) const {
  const double s = p_.ctwd_m - p_.reignition_length_m;
  return p_.arc_U0_V + eff_.E_a * p_.reignition_length_m +
         (p_.arc_R_col_ohm + eff_.rho * s + p_.RL_ohm + p_.cable_R_ohm) * current_A;
}

double PhysicalWeldPlant::JointVoltage(const State& x) const {
  const double s = p_.ctwd_m - x.l;
  if (phase_ == Phase::kArc) {
    const double l = p_.effects.arc_voltage_length ? x.l : p_.reignition_length_m;
    return p_.arc_U0_V + p_.arc_R_col_ohm * x.i + eff_.E_a * l + eff_.rho * s * x.i;
  }
  const double progress = std::min(1.0, x.p / threshold_A2_s_);
  const double bridge =
      p_.effects.neck
          ? p_.bridge_R_ohm * (1.0 + (p_.neck_rupture_ratio - 1.0) * progress * progress)
          : p_.bridge_R_ohm;
  return (bridge + eff_.rho * s) * x.i;
}

PhysicalWeldPlant::State PhysicalWeldPlant::Derivative(const State& x,
                                                       double command_V) const {
  State d;
  const double e = eff_.tau_inv > 0 ? x.e : command_V;
  d.i = (e - (p_.RL_ohm + p_.cable_R_ohm) * x.i - JointVoltage(x)) /
        (p_.L_H + p_.cable_L_H);
  if (x.i <= 0 && d.i < 0) d.i = 0;  // the output diode
  d.e = eff_.tau_inv > 0 ? (command_V - x.e) / eff_.tau_inv : 0.0;
  if (phase_ == Phase::kArc) {
    const double s = p_.ctwd_m - x.l;
    const double melt =
        p_.melting_alpha_m_per_A_s * x.i + p_.melting_beta_per_A2_s * s * x.i * x.i;
    d.l = p_.effects.arc_length_dynamics ? melt - p_.wire_feed_m_per_s : 0.0;
    d.v = p_.effects.droplet ? wire_area_m2_ * melt : 0.0;
  } else {
    d.p = x.i * x.i;
  }
  return d;
}

double PhysicalWeldPlant::PointVoltage(const State& x, double command_V) const {
  const double u = JointVoltage(x);
  if (p_.voltage_at == VoltageSensing::kTorch) return u;
  return u + p_.cable_R_ohm * x.i + p_.cable_L_H * Derivative(x, command_V).i;
}

PhysicalWeldPlant::State PhysicalWeldPlant::RungeKutta(const State& x, double command_V,
                                                       double h) const {
  const auto add = [](const State& a, const State& d, double f) {
    return State{a.i + f * d.i, a.l + f * d.l, a.v + f * d.v, a.e + f * d.e, a.p + f * d.p};
  };
  const State k1 = Derivative(x, command_V);
  const State k2 = Derivative(add(x, k1, 0.5 * h), command_V);
  const State k3 = Derivative(add(x, k2, 0.5 * h), command_V);
  const State k4 = Derivative(add(x, k3, h), command_V);
  State y = x;
  y.i += h / 6 * (k1.i + 2 * k2.i + 2 * k3.i + k4.i);
  y.l += h / 6 * (k1.l + 2 * k2.l + 2 * k3.l + k4.l);
  y.v += h / 6 * (k1.v + 2 * k2.v + 2 * k3.v + k4.v);
  y.e += h / 6 * (k1.e + 2 * k2.e + 2 * k3.e + k4.e);
  y.p += h / 6 * (k1.p + 2 * k2.p + 2 * k3.p + k4.p);
  if (y.i < 0) y.i = 0;
  if (eff_.tau_inv <= 0) y.e = command_V;
  // The arc burns back no further than the contact tip.
  y.l = std::min(y.l, p_.ctwd_m - p_.reignition_length_m);
  return y;
}

double PhysicalWeldPlant::Event(const State& x) const {
  if (phase_ == Phase::kArc) {
    return p_.effects.droplet ? x.l - DropletDiameter_m(x.v) : x.l;
  }
  return threshold_A2_s_ - x.p;
}

void PhysicalWeldPlant::SwitchPhase(std::vector<SwitchingInstant>* switches) {
  if (phase_ == Phase::kArc) {
    phase_ = Phase::kShortCircuit;
    x_.l = 0;
    x_.p = 0;
    threshold_A2_s_ = p_.effects.random_rupture ? p_.pinch_threshold_A2_s.Draw(random_)
                                                : p_.pinch_threshold_A2_s.mean;
  } else {
    phase_ = Phase::kArc;
    x_.l = p_.reignition_length_m;
    x_.v = p_.residual_droplet_m3;
    x_.p = 0;
  }
  switches->push_back({t_s_, phase_});
}

void PhysicalWeldPlant::Step(double h, double command_V,
                             std::vector<SwitchingInstant>* switches) {
  const State x0 = x_;
  State x1 = RungeKutta(x0, command_V, h);
  const double g0 = Event(x0);
  const double g1 = Event(x1);
  double taken = h;
  bool switch_now = false;
  if (g0 <= 0) {
    taken = 0;
    switch_now = true;
  } else if (g1 <= 0) {
    taken = std::clamp(g0 / (g0 - g1), 0.0, 1.0) * h;
    x1 = RungeKutta(x0, command_V, taken);
    switch_now = true;
  }
  if (taken > 0) {
    const double in_i0 = (1.0 + eff_.g_I) * x0.i;
    const double in_i1 = (1.0 + eff_.g_I) * x1.i;
    const double in_u0 = (1.0 + eff_.g_U) * PointVoltage(x0, command_V);
    const double in_u1 = (1.0 + eff_.g_U) * PointVoltage(x1, command_V);
    sensor_i_ = FirstOrderHold(sensor_i_, in_i0, in_i1, eff_.tau_I, taken);
    sensor_u_ = FirstOrderHold(sensor_u_, in_u0, in_u1, eff_.tau_U, taken);
    x_ = x1;
    t_s_ += taken;
    peak_A_ = std::max(peak_A_, x_.i);
    const double keep_s = std::abs(eff_.skew) + 2 * p_.step_s;
    Push(history_i_, t_s_, sensor_i_, keep_s);
    Push(history_u_, t_s_, sensor_u_, keep_s);
  }
  if (switch_now) {
    SwitchPhase(switches);
    const double rest = h - taken;
    // A phase just begun cannot end at once: l_0 > d(V_0) and P* > 0.
    if (rest > 1e-6 * p_.step_s) Step(rest, command_V, switches);
  }
}

double PhysicalWeldPlant::DelayedCommand_V(double t_s) const {
  const double when = t_s - eff_.t_pwm + 1e-3 * p_.step_s;
  double command = commands_.empty() ? last_command_V_ : commands_.front().second;
  bool found = false;
  for (std::size_t k = commands_.size(); k-- > 0;) {
    if (commands_[k].first <= when) {
      command = commands_[k].second;
      found = true;
      break;
    }
  }
  // Before the first command the source holds its initial output.
  return found ? command : x_.e;
}

void PhysicalWeldPlant::Advance(double e_w_V, double t_end_s,
                                std::vector<SwitchingInstant>* switches) {
  if (commands_.empty() || commands_.back().second != e_w_V) {
    commands_.emplace_back(t_s_, e_w_V);
  }
  // Only the last command issued before now - t_pwm is still needed.
  while (commands_.size() > 1 && commands_[1].first <= t_s_ - eff_.t_pwm - p_.step_s) {
    commands_.pop_front();
  }
  while (t_end_s - t_s_ > 1e-6 * p_.step_s) {
    const double left = t_end_s - t_s_;
    const double h = left <= p_.step_s * (1 + 1e-6) ? left : p_.step_s;
    const double command = DelayedCommand_V(t_s_);
    Step(h, command, switches);
  }
  t_s_ = t_end_s;
}

double PhysicalWeldPlant::joint_voltage_V() const { return JointVoltage(x_); }

double PhysicalWeldPlant::measured_point_voltage_V() const {
  return PointVoltage(x_, DelayedCommand_V(t_s_));
}

double PhysicalWeldPlant::sensed_current_A() const {
  return eff_.skew > 0 ? Lookup(history_i_, t_s_ - eff_.skew) : sensor_i_;
}

double PhysicalWeldPlant::sensed_voltage_V() const {
  return eff_.skew < 0 ? Lookup(history_u_, t_s_ + eff_.skew) : sensor_u_;
}

double PhysicalSteadyArcCurrent_A(const PhysicalProcessParameters& p, double e_w_V) {
  const double l0 = p.reignition_length_m;
  const double rho = p.effects.stickout_resistance ? p.stickout_resistivity_ohm_per_m : 0.0;
  const double resistance =
      p.arc_R_col_ohm + rho * (p.ctwd_m - l0) + p.RL_ohm + p.cable_R_ohm;
  return std::max(0.0, (e_w_V - p.arc_U0_V - p.arc_field_V_per_m * l0) / resistance);
}

PhysicalSimulation SimulatePhysicalProcess(const PhysicalProcessParameters& parameters,
                                           const ProcessSimulationOptions& options) {
  options.Validate();
  parameters.Validate();
  const AcquisitionOptions& acquisition_options = options.acquisition;
  const auto n = static_cast<std::size_t>(
      std::floor(options.duration_s * acquisition_options.rate_Hz + 0.5));
  PhysicalSimulation result;
  result.initial_current_A = PhysicalSteadyArcCurrent_A(parameters, options.excitation.e_w_V);
  WeldLog& log = result.log;
  log.metadata = {{"simulator", "gmaw-sim (open loop)"},
                  {"process", "physical"},
                  {"seed", std::to_string(options.seed)},
                  {"excitation", ExcitationKindName(options.excitation.kind)},
                  {"e_w_V", Shortest(options.excitation.e_w_V)}};
  log.metadata.insert(log.metadata.end(), options.metadata.begin(), options.metadata.end());
  if (options.set_point) log.metadata.emplace_back("set_point", FormatSetPoint(*options.set_point));
  log.time_s.clear();
  log.e_w_V.resize(n);
  log.i_w_A.resize(n);
  log.u_arc_V.resize(n);

  PhysicalWeldPlant plant(parameters, StreamSeed(options.seed, kTransferStream),
                          result.initial_current_A);
  Acquisition acquisition(acquisition_options, StreamSeed(options.seed, kNoiseStream));
  Excitation excitation(options.excitation, acquisition_options.rate_Hz,
                        StreamSeed(options.seed, kExcitationStream));
  for (std::size_t k = 0; k < n; ++k) {
    const double e_w = excitation.Next_V();
    const AcquiredSample sample =
        acquisition.Sample(e_w, plant.sensed_current_A(), plant.sensed_voltage_V());
    log.time_s.push_back(acquisition_options.SampleTime_s(k));
    log.e_w_V.Set(k, sample.e_w_V);
    log.i_w_A.Set(k, sample.i_w_A);
    log.u_arc_V.Set(k, sample.u_arc_V);
    result.current_saturated += sample.current_saturated;
    result.voltage_saturated += sample.voltage_saturated;
    plant.Advance(e_w, acquisition_options.SampleTime_s(k + 1), &result.switches);
  }
  result.peak_current_A = plant.peak_current_A();
  return result;
}

nlohmann::ordered_json PhysicalTruthToJson(const PhysicalProcessParameters& parameters,
                                           const ProcessSimulationOptions& options,
                                           const PhysicalSimulation& simulation) {
  ProcessTruth durations;
  durations.switches = simulation.switches;
  const auto summary = [&](Phase phase) {
    const std::vector<double> d = durations.PhaseDurations_s(phase);
    double mean = 0, m2 = 0;
    for (const double x : d) mean += x;
    if (!d.empty()) mean /= static_cast<double>(d.size());
    for (const double x : d) m2 += (x - mean) * (x - mean);
    const double sd = d.size() > 1 ? std::sqrt(m2 / static_cast<double>(d.size() - 1)) : 0.0;
    return nlohmann::ordered_json{{"count", d.size()}, {"mean_s", mean}, {"sd_s", sd}};
  };
  nlohmann::ordered_json json;
  json["schema"] = "gmaw-physical-truth/1";
  json["process"] = PhysicalProcessToJson(parameters);
  if (options.set_point) json["set_point"] = SetPointToJson(*options.set_point);
  json["seed"] = options.seed;
  json["duration_s"] = options.duration_s;
  json["samples"] = simulation.log.size();
  json["initial_phase"] = PhaseKey(Phase::kArc);
  json["initial_current_A"] = simulation.initial_current_A;
  json["e_w_V"] = options.excitation.e_w_V;
  json["acquisition"] = AcquisitionToJson(options.acquisition);
  json["peak_current_A"] = simulation.peak_current_A;
  json["saturated_samples"] = {{"current", simulation.current_saturated},
                               {"voltage", simulation.voltage_saturated}};
  json["durations"] = {{PhaseKey(Phase::kArc), summary(Phase::kArc)},
                       {PhaseKey(Phase::kShortCircuit), summary(Phase::kShortCircuit)}};
  nlohmann::ordered_json switches = nlohmann::ordered_json::array();
  for (const SwitchingInstant& s : simulation.switches) {
    switches.push_back({{"t_s", s.t_s}, {"phase", PhaseKey(s.phase)}});
  }
  json["switches"] = std::move(switches);
  return json;
}

PhysicalSimulation SimulatePhysicalProcessToFiles(const std::string& physical_path,
                                                  const ProcessSimulationOptions& options,
                                                  const std::string& log_path,
                                                  const std::string& truth_path) {
  std::vector<std::string> inputs;
  if (!physical_path.empty()) inputs.push_back(physical_path);
  OutputFiles outputs(inputs);
  outputs.Declare(log_path);
  if (!truth_path.empty()) outputs.Declare(truth_path);
  const PhysicalProcessParameters parameters =
      physical_path.empty() ? PhysicalProcessParameters{} : ReadPhysicalProcess(physical_path);
  ProcessSimulationOptions with_source = options;
  if (!physical_path.empty()) {
    with_source.metadata.emplace_back("physical_sha256", Sha256OfFile(physical_path));
  }
  PhysicalSimulation simulation = SimulatePhysicalProcess(parameters, with_source);
  StageWeldLog(outputs, log_path, simulation.log);
  if (!truth_path.empty()) {
    outputs.Stage(truth_path,
                  DumpJson(PhysicalTruthToJson(parameters, with_source, simulation)));
  }
  outputs.Commit();
  simulation.log.path = log_path;
  return simulation;
}

}  // namespace gmaw
