#pragma once
// The gain schedule over the welding procedure's set-point: the switched
// controller designed at each point of a grid s_0 < ... < s_{n-1} on the
// model family's model there (operating_points.h), verified at the grid
// points, between them with the very coefficients the firmware
// interpolates (gain_schedule.h), and along a set-point ramp in the
// switched closed loop with the firmware's scheduled controller.
//
// 1. Grid points: DesignController on family.At(s_j), the scenarios'
//    parameter intervals the family's 95 % intervals at s_j (Estimate),
//    each point's table from MakeControllerConfig.
// 2. Between each pair of neighbouring points, at w in between_weights
//    (0.25, 0.5, 0.75): s = s_j + w (s_{j+1} - s_j) in float, the gains
//    controller::InterpolateGains gives there (the target's float code),
//    judged on family.At(s) in the discrete loop with the computation
//    delay (AnalyseDiscreteLoop): stable, settling (the step's and after a
//    phase change) within the spec's t_s, and Ms within the design's
//    bound (options.design.pid.max_peak_sensitivity). The interpolated
//    coefficients map back to standard-form gains exactly
//    (GainsFromCoefficients): Kp; Ti = Kp T / b_i; a_d > 0:
//    N = b_d / (Kp a_d), Td = a_d N T / (1 - a_d); a_d = 0: Td = 0.
// 3. The ramp: the set-point s(t) = s_min + (s_max - s_min) t / t_r over
//    the run (t_r = ramp_duration_s, the family's range), the plant
//    family.At(s(t)) updated at each reading of the set-point input
//    (SetPointWeldPlant), the controller the firmware's scheduled one:
//    s(t) read as the ADC's counts every reading period, SetPointFilter,
//    InterpolateGains at the set-point in use whenever it changes, SetGains
//    between steps (the firmware's main loop, set_point_input.hpp).
//    Measured: gmaw-metrics' dI/dt per phase of the log in windows of
//    ramp_window_s along the ramp, against the phase's ramp alpha; the
//    largest E_W command step |E_W,k - E_W,k-1| at a step
//    that follows a gain change against the largest elsewhere (steps at
//    a phase change left out of both: the reference restarts there), and
//    what the change itself does to E_W (the same step on the old gains).
//    meets_spec: every window's |error| <= ramp_didt_tolerance in both
//    phases, and no bump: the step at a change no larger than elsewhere.
//
// meets_spec: every point, every check between and the ramp; the message
// names each that misses.

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "gmaw/controller/gain_schedule.h"
#include "gmaw/design/controller_design.h"
#include "gmaw/model/machine.h"
#include "gmaw/model/operating_points.h"

namespace gmaw {

// The firmware's set-point input (machine.json's "set_point_input",
// machine.h SetPointInput, whose defaults these are): read every
// round(control_rate / sample_rate_Hz) control periods as 12-bit counts,
// s = (counts - offset_counts) x per_count in float, filtered with
// a = T_s / (tau + T_s) (T_s the reading period) and the deadband, as the
// firmware's main loop does (firmware_template/src/set_point_input.hpp).
struct SetPointInputOptions {
  double sample_rate_Hz = 1000;
  double time_constant_s = 0.02;
  double deadband = 0.02;  // in the set-point's unit
  double per_count = 0.0036630037;
  double offset_counts = 0;

  static SetPointInputOptions FromMachine(const SetPointInput& input);
  std::uint32_t control_periods_per_reading(double control_rate_Hz) const;
  controller::SetPointFilterConfig FilterConfig(double control_rate_Hz) const;
  // The counts the ADC gives for the set-point `set_point` (rounded,
  // within 0 .. 4095), and the set-point the firmware reads from them.
  std::uint32_t Counts(double set_point) const;
  float SetPointOf(std::uint32_t counts) const;
};

struct ScheduleOptions {
  ControllerDesignOptions design;  // each grid point's design
  // The scenarios' parameter intervals from the family at each point
  // (false: none, as for a hand-written model).
  bool family_uncertainty = true;
  std::vector<double> between_weights = {0.25, 0.5, 0.75};
  bool simulate_ramp = true;
  double ramp_duration_s = 0.5;  // the run: the whole range over it
  SetPointInputOptions input;
  double ramp_window_s = 0.1;       // dI/dt measured per window
  double ramp_didt_tolerance = 0.02;

  // Throws std::invalid_argument naming the value unless the design's
  // options are valid, the weights in (0, 1), the durations, rates and
  // tolerance positive and finite (tolerance < 1), the deadband >= 0.
  void Validate() const;
};

// The schedule's grid: `asked` (gmaw-design --grid) or, when empty, the
// family's logged set-points. Throws InputError (naming `where`, e.g.
// "--grid") unless it has at least 2 and at most kMaxSchedulePoints
// values, finite, strictly ascending and each inside the family's range.
// Each is returned as the float the firmware's table holds (the float next
// to it inward when the nearest lies outside the range), so that 6.1 is
// 6.099999904632568: the point designed is the point the firmware runs.
std::vector<double> ScheduleGrid(const ModelFamily& family, const std::vector<double>& asked,
                                 const std::string& where);

// The family's 95 % intervals at `set_point`, as the scenarios take them
// (design_scenarios.h: undetermined when wider than
// kUndeterminedIntervalRatio each way or of no standard error); a
// parameter of standard error 0 and an interval of no width (a family
// written by hand) has none, as a hand-written model's.
ModelUncertainty FamilyUncertainty(const ModelFamily& family, double set_point);

// One point of the firmware's table from its controller.
controller::ScheduledGains ScheduledGainsOf(double set_point, const ControllerConfig& config);
// The standard-form gains of discrete coefficients at `sample_time_s`
// (above; N = 10 when a_d = 0, which then plays no part).
PidGains GainsFromCoefficients(const controller::PidCoefficients& c, double sample_time_s);

struct SchedulePoint {
  double set_point = 0;
  ControllerDesign design;
  // The switched closed loop's dI/dt within the design's tolerance in
  // both phases.
  bool closed_loop_meets_spec = false;
};

struct BetweenPhaseCheck {
  PidGains gains;  // of the interpolated coefficients
  LoopAnalysis loop;
  double settling_time_s = 0;  // the later of the step's and after a switch
  double peak_sensitivity = 0;
  bool stable = false;
  bool meets_spec = false;
};

struct BetweenCheck {
  double set_point = 0;  // as the firmware computes it (float)
  double from = 0;
  double to = 0;
  double weight = 0;
  controller::ScheduledGains coefficients;  // InterpolateGains
  BetweenPhaseCheck short_circuit;
  BetweenPhaseCheck arc;
  bool meets_spec = false;
  std::string message;
  const BetweenPhaseCheck& phase(Phase p) const {
    return p == Phase::kShortCircuit ? short_circuit : arc;
  }
};

struct RampWindow {
  double start_s = 0;
  double end_s = 0;
  double set_point_start = 0;
  double set_point_end = 0;
  std::size_t phases[2] = {0, 0};        // [short circuit, arc]
  double didt_A_per_s[2] = {0, 0};       // NaN: no phase in the window
  double didt_error[2] = {0, 0};
};

struct ScheduleRamp {
  double from = 0;
  double to = 0;
  double duration_s = 0;
  SetPointInputOptions input;
  double didt_tolerance = 0.02;
  double target_didt_A_per_s[2] = {0, 0};  // [short circuit, arc]
  std::vector<RampWindow> windows;
  double didt_error_max[2] = {0, 0};       // largest |error| over the windows
  double e_w_step_max_V = 0;               // elsewhere
  double e_w_step_max_at_changes_V = 0;
  // The largest |E_W,k - E_W,k'| over the steps k at a change, E_W,k' the
  // command the same step would have given on the gains before it: what
  // the change itself does (SetGains' bumpless transfer leaves
  // (b_i,new - b_i,old) e_k-1 and Kp's change times e_k - e_k-1).
  double gain_change_effect_max_V = 0;
  std::size_t gain_changes = 0;
  std::size_t plant_updates = 0;
  ClosedLoopResults results;  // of the whole run
  WeldLog log;                // for the report's figure
  bool meets_spec = false;
  std::string message;
};

struct ScheduleDesign {
  SetPointVariable variable = SetPointVariable::kWireFeedSpeed;
  std::vector<double> grid;
  std::vector<SchedulePoint> points;
  std::vector<BetweenCheck> between;
  std::optional<ScheduleRamp> ramp;
  std::size_t centre_index = 0;  // the grid point nearest the family's centre
  std::vector<controller::ScheduledGains> table;  // what the firmware runs
  bool meets_spec = false;
  std::string message;
};

// Throws std::invalid_argument for invalid options or a spec the design
// refuses, InputError for a grid as ScheduleGrid refuses it.
ScheduleDesign DesignSchedule(const ModelFamily& family, const ControlSpec& spec,
                              const std::vector<double>& grid,
                              const ScheduleOptions& options = {});

// The between-check at set-point `set_point` on `table` (exposed for
// tests and the report).
BetweenCheck CheckBetween(const ModelFamily& family, const ControlSpec& spec,
                          const std::vector<controller::ScheduledGains>& table,
                          std::size_t from_index, double weight,
                          const ScheduleOptions& options);

// The ramp of step 3 on `table`, the controller's fixed fields those of
// `base` (rate, limits, delay, detector).
ScheduleRamp SimulateScheduleRamp(const ModelFamily& family, const ControlSpec& spec,
                                  const ControllerConfig& base,
                                  const std::vector<controller::ScheduledGains>& table,
                                  const ScheduleOptions& options);

}  // namespace gmaw
