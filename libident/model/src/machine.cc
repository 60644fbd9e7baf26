#include "gmaw/model/machine.h"

#include <cmath>
#include <cstdio>
#include <string>

#include <nlohmann/json.hpp>

#include "gmaw/core/json_file.h"
#include "gmaw/core/json_keys.h"
#include "gmaw/core/json_range.h"

namespace gmaw {
namespace {

std::string Format(const char* format, double a, double b = 0, double c = 0, double d = 0) {
  char buffer[512];
  std::snprintf(buffer, sizeof buffer, format, a, b, c, d);
  return buffer;
}

AdcScaling ReadChannel(const JsonNode& node, std::string_view per_count_key, double lo,
                       double hi, std::string_view unit) {
  AdcScaling channel;
  channel.per_count = NumberInRange(node.At(per_count_key), lo, hi, unit);
  if (const auto offset = node.Find("offset_counts")) {
    channel.offset_counts =
        NumberInRange(*offset, 0, kMachineRanges.offset_max_counts, "counts");
  }
  RejectUnknownKeys(node, {per_count_key, "offset_counts"});
  return channel;
}

SetPointInput ReadSetPointInput(const JsonNode& node, double control_rate_Hz) {
  const MachineRanges& r = kMachineRanges;
  RejectUnknownKeys(node, {"adc_channel", "pin", "per_count", "offset_counts", "sample_rate_Hz",
                           "time_constant_s", "deadband"});
  SetPointInput input;
  input.adc_channel = static_cast<int>(
      node.At("adc_channel").IntegerIn(r.set_point_channel_min, r.set_point_channel_max));
  const JsonNode pin = node.At("pin");
  input.pin = pin.String();
  if (input.pin != AdcChannelPin(input.adc_channel)) {
    pin.Fail("\"" + input.pin + "\" is not the pin of ADC1's channel " +
             std::to_string(input.adc_channel) + ", which is " + AdcChannelPin(input.adc_channel));
  }
  input.per_count = NumberInRange(node.At("per_count"), r.set_point_per_count_min,
                                  r.set_point_per_count_max, "");
  if (const auto offset = node.Find("offset_counts")) {
    input.offset_counts = NumberInRange(*offset, 0, r.offset_max_counts, "counts");
  }
  const JsonNode rate = node.At("sample_rate_Hz");
  input.sample_rate_Hz =
      NumberInRange(rate, r.set_point_rate_min_Hz, r.set_point_rate_max_Hz, "Hz");
  const double periods = control_rate_Hz / input.sample_rate_Hz;
  if (std::fabs(periods - std::round(periods)) > 1e-9 * periods || std::round(periods) < 1) {
    rate.Fail(Format("%g Hz must divide control_rate_Hz = %g Hz: the main loop reads the input "
                     "once every so many control periods",
                     input.sample_rate_Hz, control_rate_Hz));
  }
  input.time_constant_s =
      NumberInRange(node.At("time_constant_s"), 0, r.set_point_time_constant_max_s, "s");
  const JsonNode deadband = node.At("deadband");
  input.deadband = NumberInRange(deadband, 0, r.set_point_deadband_max, "");
  const double full_scale = (r.adc_full_scale_counts - input.offset_counts) * input.per_count;
  if (!(input.deadband < full_scale)) {
    deadband.Fail(Format("%g is not below the input's full scale, %g ((4095 - %g counts) x %g "
                         "per count): the set-point could never move",
                         input.deadband, full_scale, input.offset_counts, input.per_count));
  }
  return input;
}

}  // namespace

std::string AdcChannelPin(int channel) {
  if (channel >= 0 && channel <= 7) return "PA" + std::to_string(channel);
  if (channel >= 8 && channel <= 9) return "PB" + std::to_string(channel - 8);
  if (channel >= 10 && channel <= 15) return "PC" + std::to_string(channel - 10);
  return {};
}

MachineDescription ReadMachineDescription(const JsonNode& root) {
  const MachineRanges& r = kMachineRanges;
  const CircuitModelRanges& m = kCircuitModelRanges;
  root.RequireSchema("gmaw-machine/1");
  RejectUnknownKeys(root, {"schema", "description", "name", "source", "converter",
                           "control_rate_Hz", "adc", "trips", "set_point_input"});
  MachineDescription machine;
  machine.name = root.At("name").String();

  const JsonNode source = root.At("source");
  RejectUnknownKeys(source, {"L_H", "RL_ohm"});
  machine.source.L_H = NumberInRange(source.At("L_H"), m.L_min_H, m.L_max_H, "H");
  machine.source.RL_ohm =
      NumberInRange(source.At("RL_ohm"), m.resistance_min_ohm, m.resistance_max_ohm, "ohm");

  const JsonNode converter = root.At("converter");
  RejectUnknownKeys(converter,
                    {"full_duty_e_w_V", "duty_limits", "pwm_rate_Hz"});
  machine.full_duty_e_w_V =
      NumberInRange(converter.At("full_duty_e_w_V"), r.full_duty_min_V, r.full_duty_max_V, "V");
  const JsonNode duty = converter.At("duty_limits");
  if (duty.ArraySize() != 2) duty.Fail("expected [duty_min, duty_max]");
  machine.duty_min = NumberInRange(duty.At(std::size_t{0}), 0, 1, "");
  machine.duty_max = NumberInRange(duty.At(std::size_t{1}), 0, 1, "");
  if (!(machine.duty_min < machine.duty_max)) {
    duty.Fail(Format("duty_min = %g must be below duty_max = %g", machine.duty_min,
                     machine.duty_max));
  }

  const JsonNode rate = root.At("control_rate_Hz");
  machine.control_rate_Hz =
      NumberInRange(rate, r.control_rate_min_Hz, r.control_rate_max_Hz, "Hz");
  const JsonNode pwm = converter.At("pwm_rate_Hz");
  machine.pwm_rate_Hz = NumberInRange(pwm, machine.control_rate_Hz, r.pwm_rate_max_Hz, "Hz");
  const double periods = machine.pwm_rate_Hz / machine.control_rate_Hz;
  if (std::fabs(periods - std::round(periods)) > 1e-9 * periods ||
      std::round(periods) > r.pwm_periods_per_step_max) {
    pwm.Fail(Format("%g Hz must be a whole multiple (1 to %g) of control_rate_Hz = %g Hz: "
                    "the controller steps once every so many PWM periods",
                    machine.pwm_rate_Hz, r.pwm_periods_per_step_max, machine.control_rate_Hz));
  }
  if (machine.pwm_rate_Hz != std::round(machine.pwm_rate_Hz)) {
    pwm.Fail(Format("%.9g Hz: the PWM rate is given in whole hertz", machine.pwm_rate_Hz));
  }
  // Centre-aligned PWM: one period is 2 ARR timer clocks, the nearest
  // whole number to the rate asked.
  const double arr = machine.pwm_timer_clock_Hz / (2.0 * machine.pwm_rate_Hz);
  const double rounding = std::fabs(machine.timed_pwm_rate_Hz() / machine.pwm_rate_Hz - 1.0);
  if (std::round(arr) >= 65536 || std::round(arr) < 2 || !(rounding <= r.pwm_rate_rounding_max)) {
    pwm.Fail(Format("%g Hz needs a half period of %g timer clocks at %g Hz: the nearest whole "
                    "number in [2, 65535] (centre-aligned PWM, 16-bit ARR) must give it within "
                    "%g %%",
                    machine.pwm_rate_Hz, arr, machine.pwm_timer_clock_Hz,
                    100 * r.pwm_rate_rounding_max));
  }

  const JsonNode adc = root.At("adc");
  RejectUnknownKeys(adc, {"i_w", "u_arc"});
  machine.i_w = ReadChannel(adc.At("i_w"), "A_per_count", r.current_per_count_min_A,
                            r.current_per_count_max_A, "A");
  machine.u_arc = ReadChannel(adc.At("u_arc"), "V_per_count", r.voltage_per_count_min_V,
                              r.voltage_per_count_max_V, "V");

  const JsonNode trips = root.At("trips");
  RejectUnknownKeys(trips, {"overcurrent_A"});
  const JsonNode trip = trips.At("overcurrent_A");
  machine.overcurrent_trip_A = NumberInRange(trip, r.trip_min_A, r.trip_max_A, "A");
  const double full_scale_A =
      (r.adc_full_scale_counts - machine.i_w.offset_counts) * machine.i_w.per_count;
  if (machine.overcurrent_trip_A >= full_scale_A) {
    trip.Fail(Format("%g A is at or past the current ADC's full scale, %g A ((4095 - %g "
                     "counts) x %g A/count): the trip could never be measured",
                     machine.overcurrent_trip_A, full_scale_A, machine.i_w.offset_counts,
                     machine.i_w.per_count));
  }
  if (const auto input = root.Find("set_point_input")) {
    machine.set_point_input = ReadSetPointInput(*input, machine.control_rate_Hz);
    machine.set_point_input_given = true;
  }
  return machine;
}

MachineDescription ReadMachineDescription(const std::string& path) {
  const JsonDocument document = JsonDocument::Load(path);
  return ReadMachineDescription(document.root());
}

MachineDescription TemplateMachine(double control_rate_Hz) {
  MachineDescription machine;
  machine.name = "Intellimig 500 with the firmware template's board";
  machine.control_rate_Hz = control_rate_Hz;
  machine.pwm_rate_Hz = control_rate_Hz;
  return machine;
}

std::string MachineContradiction(const MachineDescription& machine,
                                 double spec_control_rate_Hz, double spec_e_w_min_V,
                                 double spec_e_w_max_V) {
  if (spec_control_rate_Hz != machine.control_rate_Hz) {
    return Format("the spec's control_rate_Hz = %g Hz is not the machine's control_rate_Hz = "
                  "%g Hz: design for the rate the firmware runs at",
                  spec_control_rate_Hz, machine.control_rate_Hz);
  }
  if (spec_e_w_min_V < machine.e_w_min_V() - 1e-9 || spec_e_w_max_V > machine.e_w_max_V() + 1e-9) {
    return Format("the spec's e_w_limits_V [%g, %g] V lie outside what the converter gives, "
                  "[%g, %g] V (its duty_limits times full_duty_e_w_V)",
                  spec_e_w_min_V, spec_e_w_max_V, machine.e_w_min_V(), machine.e_w_max_V());
  }
  return {};
}

bool IsMachineSource(const MachineDescription& machine, const SourceParameters& known) {
  const auto same = [](double a, double b) { return std::fabs(a - b) <= 1e-9 * std::fabs(b); };
  return same(known.L_H, machine.source.L_H) && same(known.RL_ohm, machine.source.RL_ohm);
}

std::string MachineDescriptionJson(const MachineDescription& machine,
                                   const std::string& description) {
  nlohmann::ordered_json json;
  json["schema"] = "gmaw-machine/1";
  if (!description.empty()) json["description"] = description;
  json["name"] = machine.name;
  json["source"] = {{"L_H", machine.source.L_H}, {"RL_ohm", machine.source.RL_ohm}};
  json["converter"] = {{"full_duty_e_w_V", machine.full_duty_e_w_V},
                       {"duty_limits", {machine.duty_min, machine.duty_max}},
                       {"pwm_rate_Hz", machine.pwm_rate_Hz}};
  json["control_rate_Hz"] = machine.control_rate_Hz;
  json["adc"] = {{"i_w", {{"A_per_count", machine.i_w.per_count},
                          {"offset_counts", machine.i_w.offset_counts}}},
                 {"u_arc", {{"V_per_count", machine.u_arc.per_count},
                            {"offset_counts", machine.u_arc.offset_counts}}}};
  json["trips"] = {{"overcurrent_A", machine.overcurrent_trip_A}};
  if (machine.set_point_input_given) {
    const SetPointInput& s = machine.set_point_input;
    json["set_point_input"] = {{"adc_channel", s.adc_channel},
                               {"pin", s.pin},
                               {"per_count", s.per_count},
                               {"offset_counts", s.offset_counts},
                               {"sample_rate_Hz", s.sample_rate_Hz},
                               {"time_constant_s", s.time_constant_s},
                               {"deadband", s.deadband}};
  }
  return json.dump(2) + "\n";
}

std::string ExampleMachineJson() {
  MachineDescription machine = TemplateMachine();
  machine.set_point_input_given = true;  // the default, shown
  return MachineDescriptionJson(
      machine,
      "gmaw-machine/1, the welding machine (docs/INTERFACES.md). name: for the report and the "
      "firmware header. source: L_H and RL_ohm of the source with its cable, the values "
      "gmaw-ident holds known. converter: E_W = full_duty_e_w_V x duty, duty within "
      "duty_limits; pwm_rate_Hz a whole multiple of control_rate_Hz (the controller steps "
      "once every so many PWM periods). adc: physical value = (counts - offset_counts) x "
      "A_per_count or V_per_count, 12-bit converters. trips: the measured current that forces "
      "the safe state, below the current ADC's full scale. set_point_input (optional, this default "
      "when absent): the operator's potentiometer on ADC1's regular channel adc_channel at pin, "
      "set_point = (counts - offset_counts) x per_count in the gain schedule's unit, read "
      "sample_rate_Hz times a second, filtered with time_constant_s and followed beyond "
      "deadband.");
}

}  // namespace gmaw
