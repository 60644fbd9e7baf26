#pragma once
// The firmware's gain table (generated/gain_table.hpp) from a design.json:
// what it is made of, and its text, rendered from the template in the
// firmware tree (templates/gain_table.hpp.in).
//
// Read from design.json ("gmaw-design/1"):
//   $.controller      the ControllerConfig, every float exact
//                     (gmaw/design/controller_config.h)
//   $.meets_spec      whether the design met its spec
//   $.model.sha256    provenance of the model and the spec it was made from
//   $.spec.sha256
//   $.machine.values  the machine (model/machine.h) the design was checked
//   $.machine.sha256  against, when it names one
//   $.short_circuit.gains, $.arc.gains, $.spec.values
//                     the verified gains and the spec: the controller table
//                     is made again from them (MakeControllerConfig, the
//                     design's own code) and must equal $.controller number
//                     for number, or the design is refused
//   $.schedule        the gain schedule, when the design has one
//                     (docs/INTERFACES.md, "design.json's \"schedule\""):
//                     its variable and unit, and every grid point's
//                     set_point, gains ($.schedule.points[i].short_circuit.
//                     gains, .arc.gains), controller (exact, as
//                     $.controller), meets_spec and message; the checks
//                     between the points ($.schedule.between[i]) and along
//                     the ramp ($.schedule.ramp) by their meets_spec.
//                     Each point's controller must be what its gains make
//                     under the spec, and equal $.controller outside the
//                     scheduled fields (the phases' PIDs and ramps, the
//                     arc floor), or the design is refused with the JSON
//                     path (InputError, exit 2); the grid must be strictly
//                     ascending, of 1 to 16 points (ScheduleIsValid)
// and the design file's own sha256. Unknown keys are refused
// (RejectUnknownDesignKeys; in $.schedule and its points, the keys of docs/INTERFACES.md).
//
// Every float goes into the header as a hexadecimal literal
// (ExactFloatLiteral), so the firmware runs the very bits the design
// verified; the same design gives the same bytes.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "gmaw/codegen/template_renderer.h"
#include "gmaw/design/controller_config.h"
#include "gmaw/controller/gain_schedule.h"
#include "gmaw/controller/prbs_excitation.h"
#include "gmaw/sim/excitation.h"
#include "gmaw/model/machine.h"

namespace gmaw {

// design.json's $.schedule, as the firmware runs it.
struct GainScheduleSource {
  std::string variable;  // "wire_feed_speed" or "voltage"
  std::string unit;      // "m/min" or "V"
  std::vector<controller::ScheduledGains> points;  // ascending set-points
  bool meets_spec = false;  // $.schedule.meets_spec
  // When !meets_spec: what misses, naming the point or the check
  // ("$.schedule.points[1] at 7 m/min: ...", "$.schedule.between[2] at
  // 8.5 m/min (7 to 10): the arc misses", "$.schedule.ramp: ...").
  std::string miss;
};

// What the header is generated from.
struct GainTableSource {
  ControllerConfig controller;
  bool meets_spec = false;
  std::string design_sha256;
  std::string model_sha256;
  std::string spec_sha256;
  // $.machine.values, when the design was checked against a machine.
  std::optional<MachineDescription> machine;
  std::string machine_sha256;
  // Empty when $.controller is what the gains make under the spec;
  // otherwise the first differing key ("$.controller.short_circuit.Kp =
  // 42.5 where 4.25 is made ...").
  std::string controller_difference;
  // The excitation build (gmaw-codegen --excitation prbs): the firmware
  // applies this PRBS open loop, its controller off, instead of
  // controlling (prbs_excitation.h). Empty: the controller runs.
  std::optional<controller::PrbsExcitationConfig> excitation;
  // $.schedule; empty: an unscheduled design.
  std::optional<GainScheduleSource> schedule;
};

// The grid the firmware's kSchedule holds: the schedule's points, or for
// an unscheduled design the one point (set_point 0) of $.controller.
std::vector<controller::ScheduledGains> ScheduledPoints(const GainTableSource& source);

// The experiment gmaw-sim's "prbs" excitation runs with `options` at
// `control_rate_Hz` from `seed`, over `duration_s`, as the firmware's
// register and levels: the same bits and, rounded once from the same
// doubles, the same E_W. Throws InputError for options the simulator
// refuses (with the values), a duration of less than one sample or of more
// than 2^32 samples, or levels outside [e_w_min_V, e_w_max_V] (the
// controller's limits, which the duty limits enforce).
controller::PrbsExcitationConfig MakePrbsExcitationConfig(const ExcitationOptions& options,
                                                          double control_rate_Hz,
                                                          std::uint64_t seed, double duration_s,
                                                          double e_w_min_V, double e_w_max_V);

// Reads the keys above from a gmaw-design/1 file. Throws InputError with
// the file and JSON path of a missing or malformed key.
GainTableSource ReadGainTableSource(const std::string& design_path);

// Why a table cannot go into the firmware of `machine`: its control rate
// is not the machine's, or not a whole number of the machine's PWM
// periods of whole timer clocks (16-bit ARR), or its E_W limits need a
// duty outside the machine's duty limits. Empty when it can.
std::string GainTableRefusal(const GainTableSource& source, const MachineDescription& machine);

// The placeholders' values: exact literals (sample_time_s, duty_max,
// short_circuit_Kp, detector_gradient_a, ...), the same values in decimal
// for the header's comments (*_decimal), provenance and version strings;
// the schedule (scheduled, schedule_variable, schedule_unit,
// schedule_size, schedule_points: kSchedule's initialisers,
// schedule_description) and the machine's set-point input
// (set_point_adc_channel, set_point_pin, set_point_gpio_port,
// set_point_gpio_pin, set_point_per_count, set_point_offset_counts,
// set_point_reading_periods, set_point_filter_a, set_point_deadband,
// set_point_description).
TemplateValues GainTableValues(const GainTableSource& source, const MachineDescription& machine,
                               const std::string& tool_version);

}  // namespace gmaw
