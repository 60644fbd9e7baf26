#include "gmaw/codegen/gain_table.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "gmaw/core/errors.h"
#include "gmaw/core/json_file.h"
#include "gmaw/core/json_keys.h"
#include "gmaw/design/control_spec.h"
#include "gmaw/design/design_file.h"
#include "gmaw/design/pid_gains.h"

namespace gmaw {
namespace {

constexpr char kDesignSchema[] = "gmaw-design/1";

std::string Sha256At(const JsonNode& parent, std::string_view key) {
  const JsonNode node = parent.At(key).At("sha256");
  const std::string value = node.String();
  bool hex = value.size() == 64;
  for (const char c : value) hex = hex && ((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'));
  if (!hex) node.Fail("expected 64 lower-case hexadecimal digits, found \"" + value + "\"");
  return value;
}

std::string Decimal(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", value);
  return text;
}

void PutFloat(TemplateValues& values, const std::string& name, float value) {
  values[name] = ExactFloatLiteral(value);
  values[name + "_decimal"] = Decimal(value);
}

void PutPhase(TemplateValues& values, const std::string& prefix,
              const controller::PhaseControllerConfig& phase) {
  PutFloat(values, prefix + "_Kp", phase.pid.Kp);
  PutFloat(values, prefix + "_b_i", phase.pid.b_i);
  PutFloat(values, prefix + "_a_d", phase.pid.a_d);
  PutFloat(values, prefix + "_b_d", phase.pid.b_d);
  PutFloat(values, prefix + "_ramp_A_per_sample", phase.ramp_A_per_sample);
}

float Duty(double e_w_V, const MachineDescription& machine) {
  return static_cast<float>(e_w_V / machine.full_duty_e_w_V);
}

// "7 m/min": a set-point of the schedule for a message.
std::string SetPointText(double value, const std::string& unit) {
  return Decimal(value) + (unit.empty() ? std::string() : " " + unit);
}

// The scheduled fields of `point` over everything else of `top`: what the
// point's controller must be outside the phases' PIDs, ramps and floor.
ControllerConfig WithScheduledFields(const ControllerConfig& top, const ControllerConfig& point) {
  ControllerConfig c = top;
  c.short_circuit = point.short_circuit;
  c.arc = point.arc;
  c.arc_floor_current_A = point.arc_floor_current_A;
  return c;
}

// $.schedule.points[i]: its controller, checked against its gains under
// the spec and against the top-level controller (InputError with the
// JSON path otherwise).
controller::ScheduledGains ReadSchedulePoint(const JsonNode& point, const ControlSpec& spec,
                                             const ControllerConfig& top) {
  RejectUnknownKeys(point, {"set_point", "model", "short_circuit", "arc", "controller",
                            "closed_loop", "meets_spec", "message"});
  const JsonNode controller_node = point.At("controller");
  const ControllerConfig given = ControllerConfigFromJson(controller_node);
  const SwitchedPidGains gains{ReadPidGains(point.At("short_circuit").At("gains")),
                               ReadPidGains(point.At("arc").At("gains"))};
  ControllerConfig made;
  try {
    made = MakeControllerConfig(gains, spec);
  } catch (const std::invalid_argument& error) {
    controller_node.Fail(std::string("the point's gains and the spec make no usable table: ") +
                         error.what());
  }
  if (const std::string difference = FirstControllerConfigDifference(given, made);
      !difference.empty()) {
    controller_node.Fail(difference + " from the point's gains (" + point.path() +
                         ".short_circuit.gains, .arc.gains) under the spec ($.spec.values): "
                         "the table is not the one that was verified");
  }
  if (const std::string difference =
          FirstControllerConfigDifference(given, WithScheduledFields(top, given));
      !difference.empty()) {
    controller_node.Fail(
        "differs from $.controller outside the scheduled fields (the phases' PIDs and ramps, "
        "the arc floor): " + difference + " in $.controller; every point runs on one rate, "
        "one set of limits and one detector");
  }
  controller::ScheduledGains g;
  const JsonNode set_point = point.At("set_point");
  const double value = set_point.Number();
  g.set_point = static_cast<float>(value);
  if (static_cast<double>(g.set_point) != value) {
    set_point.Fail("expected a set-point that is exactly a float (the firmware's grid), found " +
                   Decimal(value));
  }
  g.short_circuit = given.short_circuit;
  g.arc = given.arc;
  g.arc_floor_current_A = given.arc_floor_current_A;
  return g;
}

// What of the schedule misses its spec: the first point, check between
// points, or the ramp whose meets_spec is false, with its message.
std::string ScheduleMiss(const JsonNode& schedule, const std::string& unit) {
  const auto message_of = [](const JsonNode& node) {
    const auto message = node.Find("message");
    return message && message->json().is_string() ? ": " + message->String() : std::string();
  };
  const JsonNode points = schedule.At("points");
  for (std::size_t i = 0; i < points.ArraySize(); ++i) {
    const JsonNode point = points.At(i);
    if (!point.At("meets_spec").Boolean()) {
      return point.path() + " at " + SetPointText(point.At("set_point").Number(), unit) +
             " misses its spec" + message_of(point);
    }
  }
  if (const auto between = schedule.Find("between")) {
    for (std::size_t i = 0; i < between->ArraySize(); ++i) {
      const JsonNode check = between->At(i);
      if (check.At("meets_spec").Boolean()) continue;
      std::string phases;
      for (const char* phase : {"short_circuit", "arc"}) {
        const auto node = check.Find(phase);
        if (node && node->Find("meets_spec") && !node->At("meets_spec").Boolean()) {
          phases += std::string(phases.empty() ? "" : " and ") +
                    (std::string(phase) == "arc" ? "the arc" : "the short circuit");
        }
      }
      return check.path() + " at " + SetPointText(check.At("set_point").Number(), unit) +
             " (between " + SetPointText(check.At("from").Number(), unit) + " and " +
             SetPointText(check.At("to").Number(), unit) + "): " +
             (phases.empty() ? std::string("misses") : phases + " misses") +
             " the spec with the interpolated gains";
    }
  }
  if (const auto ramp = schedule.Find("ramp"); ramp && !ramp->At("meets_spec").Boolean()) {
    return ramp->path() + " (from " + SetPointText(ramp->At("from").Number(), unit) + " to " +
           SetPointText(ramp->At("to").Number(), unit) +
           "): the set-point ramp misses the spec";
  }
  return schedule.path() + ".meets_spec is false" + message_of(schedule);
}

GainScheduleSource ReadSchedule(const JsonNode& schedule, const ControlSpec& spec,
                                const ControllerConfig& top) {
  RejectUnknownKeys(schedule, {"variable", "unit", "interpolation", "grid", "points", "between",
                               "ramp", "meets_spec", "message"});
  GainScheduleSource source;
  source.variable = schedule.At("variable").String();
  source.unit = schedule.At("unit").String();
  const JsonNode points = schedule.At("points");
  const std::size_t size = points.ArraySize();
  if (size < 1 || size > controller::kMaxSchedulePoints) {
    points.Fail("expected 1 to " + std::to_string(controller::kMaxSchedulePoints) +
                " grid points (the firmware's kMaxSchedulePoints), found " + std::to_string(size));
  }
  for (std::size_t i = 0; i < size; ++i) {
    source.points.push_back(ReadSchedulePoint(points.At(i), spec, top));
    if (i > 0 && !(source.points[i].set_point > source.points[i - 1].set_point)) {
      points.At(i).At("set_point").Fail("the grid's set-points must ascend strictly: " +
                                        Decimal(source.points[i].set_point) + " after " +
                                        Decimal(source.points[i - 1].set_point));
    }
  }
  if (const auto grid = schedule.Find("grid")) {
    bool same = grid->ArraySize() == size;
    for (std::size_t i = 0; same && i < size; ++i) {
      same = grid->At(i).Number() == static_cast<double>(source.points[i].set_point);
    }
    if (!same) grid->Fail("is not the points' set-points ($.schedule.points[i].set_point)");
  }
  if (!controller::ScheduleIsValid(source.points.data(),
                                   static_cast<std::uint32_t>(source.points.size()))) {
    points.Fail("the grid is not one the firmware can run (ScheduleIsValid)");
  }
  source.meets_spec = schedule.At("meets_spec").Boolean();
  if (!source.meets_spec) source.miss = ScheduleMiss(schedule, source.unit);
  return source;
}

// A phase's designated initialiser in kSchedule, `indent` the column of
// its opening brace plus one.
std::string PhaseInitialiser(const controller::PhaseControllerConfig& phase, std::size_t indent) {
  const std::string pid_indent(indent + 8, ' ');  // under ".Kp"
  return "{.pid = {.Kp = " + ExactFloatLiteral(phase.pid.Kp) + ",\n" + pid_indent +
         ".b_i = " + ExactFloatLiteral(phase.pid.b_i) + ",\n" + pid_indent +
         ".a_d = " + ExactFloatLiteral(phase.pid.a_d) + ",\n" + pid_indent +
         ".b_d = " + ExactFloatLiteral(phase.pid.b_d) + "},\n" + std::string(indent, ' ') +
         ".ramp_A_per_sample = " + ExactFloatLiteral(phase.ramp_A_per_sample) + "}";
}

void PutScheduleValues(TemplateValues& values, const GainTableSource& source) {
  const std::vector<controller::ScheduledGains> points = ScheduledPoints(source);
  values["scheduled"] = source.schedule ? "true" : "false";
  values["schedule_variable"] = source.schedule ? source.schedule->variable : "";
  values["schedule_unit"] = source.schedule ? source.schedule->unit : "";
  values["schedule_size"] = std::to_string(points.size());
  std::string text;
  for (const controller::ScheduledGains& p : points) {
    text += "    {.set_point = " + ExactFloatLiteral(p.set_point) + ",\n" +
            "     .short_circuit = " + PhaseInitialiser(p.short_circuit, 23) + ",\n" +
            "     .arc = " + PhaseInitialiser(p.arc, 13) + ",\n" +
            "     .arc_floor_current_A = " + ExactFloatLiteral(p.arc_floor_current_A) + "},\n";
  }
  values["schedule_points"] = text;
  if (!source.schedule) {
    values["schedule_description"] =
        "none: the one table above at every set-point (kSchedule holds it as its one point)";
    return;
  }
  const GainScheduleSource& s = *source.schedule;
  std::string grid;
  for (const controller::ScheduledGains& p : points) {
    grid += (grid.empty() ? "" : ", ") + Decimal(p.set_point);
  }
  values["schedule_description"] =
      std::to_string(points.size()) + " points over the " + s.variable + " at " + grid + " " +
      s.unit + " (design.json's $.schedule), every coefficient linear in between "
      "(gmaw/controller/gain_schedule.h); meets its spec: " + (s.meets_spec ? "true" : "false");
}

void PutSetPointInputValues(TemplateValues& values, const MachineDescription& machine,
                            const std::string& unit) {
  const SetPointInput& in = machine.set_point_input;
  values["set_point_adc_channel"] = std::to_string(in.adc_channel) + "u";
  values["set_point_pin"] = in.pin;
  values["set_point_gpio_port"] = std::to_string(in.pin.size() > 1 ? in.pin[1] - 'A' : 0) + "u";
  values["set_point_gpio_pin"] = (in.pin.size() > 2 ? in.pin.substr(2) : std::string("0")) + "u";
  PutFloat(values, "set_point_per_count", static_cast<float>(in.per_count));
  PutFloat(values, "set_point_offset_counts", static_cast<float>(in.offset_counts));
  const std::uint32_t periods = in.control_periods_per_reading(machine.control_rate_Hz);
  values["set_point_reading_periods"] = std::to_string(periods) + "u";
  PutFloat(values, "set_point_filter_a", static_cast<float>(in.filter_a(machine.control_rate_Hz)));
  PutFloat(values, "set_point_deadband", static_cast<float>(in.deadband));
  const std::string per_unit = unit.empty() ? std::string() : " " + unit;
  values["set_point_description"] =
      "ADC1 channel " + std::to_string(in.adc_channel) + " on " + in.pin +
      ", set_point = (counts - " + Decimal(in.offset_counts) + ") x " + Decimal(in.per_count) +
      per_unit + ", read every " + std::to_string(periods) + " control periods (" +
      Decimal(machine.control_rate_Hz / periods) + " Hz), filtered with tau = " +
      Decimal(in.time_constant_s) + " s (a = " + Decimal(in.filter_a(machine.control_rate_Hz)) +
      "), deadband " + Decimal(in.deadband) + per_unit +
      (machine.set_point_input_given ? "" : " (the template's default)");
}

}  // namespace

std::vector<controller::ScheduledGains> ScheduledPoints(const GainTableSource& source) {
  if (source.schedule) return source.schedule->points;
  controller::ScheduledGains one;
  one.set_point = 0.0f;
  one.short_circuit = source.controller.short_circuit;
  one.arc = source.controller.arc;
  one.arc_floor_current_A = source.controller.arc_floor_current_A;
  return {one};
}

GainTableSource ReadGainTableSource(const std::string& design_path) {
  const JsonDocument document = JsonDocument::Load(design_path);
  const JsonNode root = document.root();
  root.RequireSchema(kDesignSchema);
  // $.schedule is read below with its own keys; the rest as every design.
  const auto schedule = root.Find("schedule");
  if (schedule) {
    nlohmann::json rest = root.json();
    rest.erase("schedule");
    RejectUnknownDesignKeys(JsonNode(rest, root.file(), "$"));
  } else {
    RejectUnknownDesignKeys(root);
  }
  GainTableSource source;
  const JsonNode controller = root.At("controller");
  source.controller = ControllerConfigFromJson(controller);
  // The table the design's gains make under its spec, by the design's own
  // code: anything else in $.controller was not what was verified.
  const ControlSpec spec = ReadControlSpec(root.At("spec").At("values"));
  const SwitchedPidGains gains{ReadPidGains(root.At("short_circuit").At("gains")),
                               ReadPidGains(root.At("arc").At("gains"))};
  try {
    const ControllerConfig made = MakeControllerConfig(gains, spec);
    const std::string difference = FirstControllerConfigDifference(source.controller, made);
    if (!difference.empty()) {
      source.controller_difference =
          "$.controller." + difference +
          " from the design's gains ($.short_circuit.gains, $.arc.gains) under its spec "
          "($.spec.values): the table is not the one that was verified";
    }
  } catch (const std::invalid_argument& error) {
    root.At("controller").Fail(std::string("the design's gains and spec make no usable table: ") +
                               error.what());
  }
  source.meets_spec = root.At("meets_spec").Boolean();
  source.design_sha256 = document.sha256();
  source.model_sha256 = Sha256At(root, "model");
  source.spec_sha256 = Sha256At(root, "spec");
  if (const auto machine = root.Find("machine")) {
    source.machine = ReadMachineDescription(machine->At("values"));
    source.machine_sha256 = Sha256At(root, "machine");
  }
  if (schedule) source.schedule = ReadSchedule(*schedule, spec, source.controller);
  return source;
}

std::string GainTableRefusal(const GainTableSource& source, const MachineDescription& machine) {
  const std::uint32_t rate_Hz = source.controller.control_rate_Hz;
  if (static_cast<double>(rate_Hz) != machine.control_rate_Hz) {
    return "the design's control rate of " + std::to_string(rate_Hz) +
           " Hz is not the machine's " + Decimal(machine.control_rate_Hz) + " Hz (" +
           machine.name + ")";
  }
  const std::uint64_t pwm_Hz = static_cast<std::uint64_t>(machine.pwm_rate_Hz);
  const std::uint32_t arr = pwm_Hz == 0 ? 0 : machine.pwm_half_period_counts();
  if (pwm_Hz == 0 || static_cast<double>(pwm_Hz) != machine.pwm_rate_Hz || arr > 0xFFFF ||
      arr < 2 ||
      !(std::abs(machine.timed_pwm_rate_Hz() / machine.pwm_rate_Hz - 1.0) <=
        kMachineRanges.pwm_rate_rounding_max)) {
    return "a PWM rate of " + Decimal(machine.pwm_rate_Hz) +
           " Hz is not within 0.5 % of a whole centre-aligned PWM period of the " +
           std::to_string(machine.pwm_timer_clock_Hz) + " Hz timer with a 16-bit ARR";
  }
  const double duty_min = source.controller.e_w_min_V / machine.full_duty_e_w_V;
  const double duty_max = source.controller.e_w_max_V / machine.full_duty_e_w_V;
  const double slack = 1e-6;  // float rounding of the limits
  if (duty_min >= machine.duty_min - slack && duty_max <= machine.duty_max + slack) return {};
  char message[300];
  std::snprintf(message, sizeof message,
                "the E_W limits [%g, %g] V need a duty in [%g, %g], outside the converter's "
                "[%g, %g] at %g V full duty",
                static_cast<double>(source.controller.e_w_min_V),
                static_cast<double>(source.controller.e_w_max_V), duty_min, duty_max,
                machine.duty_min, machine.duty_max, machine.full_duty_e_w_V);
  return message;
}

TemplateValues GainTableValues(const GainTableSource& source, const MachineDescription& machine,
                               const std::string& tool_version) {
  const MachineDescription& stage = machine;
  const ControllerConfig& c = source.controller;
  TemplateValues values;
  values["tool_version"] = tool_version;
  values["design_sha256"] = source.design_sha256;
  values["model_sha256"] = source.model_sha256;
  values["spec_sha256"] = source.spec_sha256;
  values["meets_spec"] = source.meets_spec ? "true" : "false";
  values["discretisation"] = controller::kDiscretisation;
  values["control_rate_Hz"] = std::to_string(c.control_rate_Hz);
  values["computation_delay_samples"] = std::to_string(c.computation_delay_samples);
  PutFloat(values, "sample_time_s", c.sample_time_s);
  PutFloat(values, "full_duty_e_w_V", static_cast<float>(stage.full_duty_e_w_V));
  PutFloat(values, "duty_min", Duty(c.e_w_min_V, stage));
  PutFloat(values, "duty_max", Duty(c.e_w_max_V, stage));
  PutFloat(values, "e_w_min_V", c.e_w_min_V);
  PutFloat(values, "e_w_max_V", c.e_w_max_V);
  PutPhase(values, "short_circuit", c.short_circuit);
  PutPhase(values, "arc", c.arc);
  PutFloat(values, "arc_floor_current_A", c.arc_floor_current_A);
  PutFloat(values, "u_arc_threshold_V", c.detector.u_arc_threshold_V);
  PutFloat(values, "detector_gradient_a", c.detector.gradient_a);
  PutFloat(values, "detector_gradient_b_per_s", c.detector.gradient_b_per_s);
  PutFloat(values, "detector_short_circuit_gradient_A_per_s",
           c.detector.short_circuit_gradient_A_per_s);
  PutFloat(values, "detector_arc_gradient_A_per_s", c.detector.arc_gradient_A_per_s);
  // The machine: the board's scaling and trip, the converter's limit.
  values["machine_name"] = machine.name;
  values["machine_sha256"] = source.machine ? source.machine_sha256 : "none (the template's board)";
  values["pwm_rate_Hz"] = std::to_string(static_cast<std::uint64_t>(machine.pwm_rate_Hz));
  values["pwm_periods_per_control_step"] = std::to_string(machine.pwm_periods_per_control_step());
  values["pwm_half_period_counts"] = std::to_string(machine.pwm_half_period_counts());
  const auto rate_text = [](double rate_Hz) {  // to a millihertz
    char text[32];
    std::snprintf(text, sizeof text, "%.9g", rate_Hz);
    return std::string(text);
  };
  values["pwm_timed_rate_Hz"] = rate_text(machine.timed_pwm_rate_Hz());
  values["control_timed_rate_Hz"] = rate_text(machine.timed_control_rate_Hz());
  PutFloat(values, "converter_duty_min", static_cast<float>(machine.duty_min));
  PutFloat(values, "converter_duty_max", static_cast<float>(machine.duty_max));
  PutFloat(values, "i_w_A_per_count", static_cast<float>(machine.i_w.per_count));
  PutFloat(values, "i_w_offset_counts", static_cast<float>(machine.i_w.offset_counts));
  PutFloat(values, "u_arc_V_per_count", static_cast<float>(machine.u_arc.per_count));
  PutFloat(values, "u_arc_offset_counts", static_cast<float>(machine.u_arc.offset_counts));
  PutFloat(values, "overcurrent_trip_A", static_cast<float>(machine.overcurrent_trip_A));
  for (const auto& [name, samples] :
       {std::pair{"detector_reignition_voltage_samples", c.detector.reignition_voltage_samples},
        std::pair{"detector_short_circuit_voltage_samples",
                  c.detector.short_circuit_voltage_samples},
        std::pair{"detector_max_short_circuit_samples", c.detector.max_short_circuit_samples}}) {
    values[name] = std::to_string(samples) + "u";
    values[std::string(name) + "_decimal"] = std::to_string(samples);
  }
  PutFloat(values, "detector_trip_current_A", c.detector.trip_current_A);
  // The excitation build (prbs_excitation.h): off unless asked for.
  const controller::PrbsExcitationConfig x =
      source.excitation ? *source.excitation : controller::PrbsExcitationConfig{};
  values["excitation_build"] = source.excitation ? "true" : "false";
  for (const auto& [name, value] :
       {std::pair{"prbs_order", x.order}, std::pair{"prbs_taps", x.taps},
        std::pair{"prbs_initial_state", x.initial_state},
        std::pair{"prbs_bit_samples", x.bit_samples},
        std::pair{"prbs_length_samples", x.length_samples}}) {
    values[name] = std::to_string(value) + "u";
    values[std::string(name) + "_decimal"] = std::to_string(value);
  }
  PutScheduleValues(values, source);
  PutSetPointInputValues(values, machine, source.schedule ? source.schedule->unit : std::string());
  PutFloat(values, "prbs_e_w_high_V", x.e_w_high_V);
  PutFloat(values, "prbs_e_w_low_V", x.e_w_low_V);
  values["excitation_description"] =
      source.excitation
          ? "open loop, the controller off: E_W = " + Decimal(x.e_w_low_V) + " or " +
                Decimal(x.e_w_high_V) + " V by a PRBS of order " + std::to_string(x.order) +
                ", " + std::to_string(x.bit_samples) + " control period(s) a bit, for " +
                std::to_string(x.length_samples) + " periods, then 0 V; the trips armed"
          : "off (the controller runs)";
  return values;
}

}  // namespace gmaw

namespace gmaw {

controller::PrbsExcitationConfig MakePrbsExcitationConfig(const ExcitationOptions& options,
                                                          double control_rate_Hz,
                                                          std::uint64_t seed, double duration_s,
                                                          double e_w_min_V, double e_w_max_V) {
  if (options.kind != ExcitationKind::kPrbs)
    throw InputError("--excitation: only prbs is built into the firmware");
  const double samples = std::floor(duration_s * control_rate_Hz + 0.5);
  if (!(samples >= 1 && samples <= 4294967295.0))
    throw InputError("--duration-s " + Decimal(duration_s) + ": must give from 1 to 2^32 - 1 "
                     "control periods at " + Decimal(control_rate_Hz) + " Hz");
  std::optional<Excitation> excitation;
  try {
    options.Validate();
    excitation.emplace(options, control_rate_Hz, seed);
  } catch (const std::invalid_argument& e) {
    throw InputError(std::string("--excitation prbs: ") + e.what());
  }
  controller::PrbsExcitationConfig c;
  c.order = static_cast<std::uint32_t>(excitation->prbs_order());
  c.taps = excitation->prbs_taps();
  c.initial_state = excitation->prbs_initial_state();
  c.bit_samples = static_cast<std::uint32_t>(excitation->prbs_bit_samples());
  c.length_samples = static_cast<std::uint32_t>(samples);
  // E_0 + A b, b = +/-1, as the simulator computes it, rounded once.
  c.e_w_high_V = static_cast<float>(options.e_w_V + options.amplitude_V * 1);
  c.e_w_low_V = static_cast<float>(options.e_w_V + options.amplitude_V * -1);
  if (!(c.e_w_low_V >= e_w_min_V && c.e_w_high_V <= e_w_max_V))
    throw InputError("--excitation prbs: E_W from " + Decimal(c.e_w_low_V) + " to " +
                     Decimal(c.e_w_high_V) + " V leaves the design's E_W limits [" +
                     Decimal(e_w_min_V) + ", " + Decimal(e_w_max_V) + "] V");
  return c;
}

}  // namespace gmaw
