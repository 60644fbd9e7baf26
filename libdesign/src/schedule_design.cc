#include "gmaw/design/schedule_design.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "gmaw/core/errors.h"
#include "gmaw/design/controller_config.h"
#include "gmaw/design/loop_analysis.h"
#include "gmaw/log/phase_segmentation.h"
#include "gmaw/log/weld_metrics.h"
#include "gmaw/sim/process_simulator.h"
#include "gmaw/sim/weld_plant.h"

namespace gmaw {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// The open-loop simulator's stream for the metal transfer
// (closed_loop_simulation.cc), so that the ramp's droplets are those of a
// run of the same seed.
constexpr std::uint64_t kScheduleTransferStream = 1;
// The index of a phase in the ramp's [short circuit, arc] arrays.
constexpr int ScheduleIndex(Phase p) { return p == Phase::kShortCircuit ? 0 : 1; }

void RequireOption(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("ScheduleOptions: " + what);
}

std::string Number(double value) {
  std::ostringstream text;
  text.precision(6);
  text << value;
  return text.str();
}

controller::ControllerConfig WithGains(const ControllerConfig& base,
                                       const controller::ScheduledGains& gains) {
  ControllerConfig config = base;
  config.short_circuit = gains.short_circuit;
  config.arc = gains.arc;
  config.arc_floor_current_A = gains.arc_floor_current_A;
  return config;
}

BetweenPhaseCheck CheckPhaseBetween(const CircuitModel& model, Phase phase,
                                    const controller::PidCoefficients& coefficients,
                                    const ControlSpec& spec, const ScheduleOptions& options) {
  BetweenPhaseCheck check;
  check.gains = GainsFromCoefficients(coefficients, spec.sample_time_s());
  check.loop = AnalyseDiscreteLoop(model, phase, check.gains, spec, options.design.verification);
  check.stable = check.loop.stable;
  check.settling_time_s = std::max(check.loop.settling_time_from_response_s,
                                   check.loop.settling_time_after_switch_s);
  check.peak_sensitivity = check.loop.margins.peak_sensitivity;
  check.meets_spec = check.stable && check.loop.meets_settling &&
                     check.peak_sensitivity <= options.design.pid.max_peak_sensitivity;
  return check;
}

// The firmware's main loop around the controller on the ramp: the
// set-point input read every reading period as the ADC's counts, filtered,
// and the gains of the set-point in use handed over between steps
// (set_point_input.hpp); and the E_W command's steps.
class ScheduleRampObserver final : public ControlStepObserver {
 public:
  ScheduleRampObserver(const std::vector<controller::ScheduledGains>& table,
                       const SetPointInputOptions& input, double control_rate_Hz, double from,
                       double to, double duration_s)
      : table_(table),
        input_(input),
        periods_per_reading_(input.control_periods_per_reading(control_rate_Hz)),
        from_(from),
        to_(to),
        duration_s_(duration_s) {
    filter_.Init(input.FilterConfig(control_rate_Hz), input.SetPointOf(input.Counts(from)));
  }

  double SetPointAt(double t_s) const {
    return from_ + (to_ - from_) * std::clamp(t_s / duration_s_, 0.0, 1.0);
  }
  std::uint32_t periods_per_reading() const { return periods_per_reading_; }
  float set_point_in_use() const { return filter_.in_use(); }

  void BeforeStep(std::size_t k, double t_s, float i_sample_A, float u_sample_V,
                  controller::SwitchedCurrentController& controller) override {
    changed_ = false;
    if (k == 0 || k % periods_per_reading_ != 0) return;
    if (filter_.Step(input_.SetPointOf(input_.Counts(SetPointAt(t_s))))) {
      // The same step on the gains in use before the change: what the
      // change itself does to E_W.
      controller::SwitchedCurrentController unchanged = controller;
      unchanged_V_ = unchanged.Step(i_sample_A, u_sample_V);
      controller.SetGains(controller::InterpolateGains(
          table_.data(), static_cast<std::uint32_t>(table_.size()), filter_.in_use()));
      changed_ = true;
      ++gain_changes_;
    }
  }

  void AfterStep(std::size_t k, double, float e_w_command_V,
                 const controller::SwitchedCurrentController& controller) override {
    const controller::ControlPhase phase = controller.phase();
    if (k > 0 && phase == previous_phase_) {
      const double step = std::abs(static_cast<double>(e_w_command_V) - previous_V_);
      double& largest = changed_ ? at_changes_V_ : elsewhere_V_;
      largest = std::max(largest, step);
    }
    if (changed_) {
      bump_V_ = std::max(bump_V_, std::abs(static_cast<double>(e_w_command_V - unchanged_V_)));
    }
    previous_V_ = e_w_command_V;
    previous_phase_ = phase;
  }

  std::size_t gain_changes() const { return gain_changes_; }
  double at_changes_V() const { return at_changes_V_; }
  double elsewhere_V() const { return elsewhere_V_; }
  double bump_V() const { return bump_V_; }

 private:
  const std::vector<controller::ScheduledGains>& table_;
  SetPointInputOptions input_;
  std::uint32_t periods_per_reading_;
  double from_, to_, duration_s_;
  controller::SetPointFilter filter_;
  bool changed_ = false;
  std::size_t gain_changes_ = 0;
  double previous_V_ = 0;
  controller::ControlPhase previous_phase_ = controller::ControlPhase::kArc;
  double at_changes_V_ = 0;
  double elsewhere_V_ = 0;
  float unchanged_V_ = 0;
  double bump_V_ = 0;
};

}  // namespace

SetPointInputOptions SetPointInputOptions::FromMachine(const SetPointInput& input) {
  SetPointInputOptions options;
  options.sample_rate_Hz = input.sample_rate_Hz;
  options.time_constant_s = input.time_constant_s;
  options.deadband = input.deadband;
  options.per_count = input.per_count;
  options.offset_counts = input.offset_counts;
  return options;
}

std::uint32_t SetPointInputOptions::control_periods_per_reading(double control_rate_Hz) const {
  return static_cast<std::uint32_t>(
      std::max<long long>(1, std::llround(control_rate_Hz / sample_rate_Hz)));
}

controller::SetPointFilterConfig SetPointInputOptions::FilterConfig(double control_rate_Hz) const {
  // machine.h's SetPointInput::filter_a: T_s the whole reading period.
  const double t_s =
      static_cast<double>(control_periods_per_reading(control_rate_Hz)) / control_rate_Hz;
  controller::SetPointFilterConfig config;
  config.a = static_cast<float>(t_s / (time_constant_s + t_s));
  config.deadband = static_cast<float>(deadband);
  return config;
}

std::uint32_t SetPointInputOptions::Counts(double set_point) const {
  constexpr double kFullScaleCounts = 4095;  // 12-bit
  const double counts = std::round(set_point / per_count + offset_counts);
  return static_cast<std::uint32_t>(std::clamp(counts, 0.0, kFullScaleCounts));
}

float SetPointInputOptions::SetPointOf(std::uint32_t counts) const {
  // set_point_input.hpp's SetPoint, in float as the firmware computes it.
  return (static_cast<float>(counts) - static_cast<float>(offset_counts)) *
         static_cast<float>(per_count);
}

void ScheduleOptions::Validate() const {
  design.Validate();
  for (double w : between_weights) {
    RequireOption(std::isfinite(w) && w > 0 && w < 1,
                  "between_weights holds " + Number(w) + " (need each in (0, 1))");
  }
  RequireOption(std::isfinite(ramp_duration_s) && ramp_duration_s > 0,
                "ramp_duration_s = " + Number(ramp_duration_s) + " (need > 0)");
  RequireOption(std::isfinite(ramp_window_s) && ramp_window_s > 0,
                "ramp_window_s = " + Number(ramp_window_s) + " (need > 0)");
  RequireOption(std::isfinite(ramp_didt_tolerance) && ramp_didt_tolerance > 0 &&
                    ramp_didt_tolerance < 1,
                "ramp_didt_tolerance = " + Number(ramp_didt_tolerance) + " (need in (0, 1))");
  RequireOption(std::isfinite(input.sample_rate_Hz) && input.sample_rate_Hz > 0,
                "input.sample_rate_Hz = " + Number(input.sample_rate_Hz) + " (need > 0)");
  RequireOption(std::isfinite(input.time_constant_s) && input.time_constant_s >= 0,
                "input.time_constant_s = " + Number(input.time_constant_s) + " (need >= 0)");
  RequireOption(std::isfinite(input.deadband) && input.deadband >= 0,
                "input.deadband = " + Number(input.deadband) + " (need >= 0)");
  RequireOption(std::isfinite(input.per_count) && input.per_count > 0,
                "input.per_count = " + Number(input.per_count) + " (need > 0)");
  RequireOption(std::isfinite(input.offset_counts) && input.offset_counts >= 0,
                "input.offset_counts = " + Number(input.offset_counts) + " (need >= 0)");
}

std::vector<double> ScheduleGrid(const ModelFamily& family, const std::vector<double>& asked,
                                 const std::string& where) {
  std::vector<double> grid = asked;
  if (grid.empty()) {
    for (const OperatingPoint& point : family.points) grid.push_back(point.set_point);
  }
  const std::string unit = SetPointUnit(family.variable);
  const std::string range = "[" + Number(family.min_set_point()) + ", " +
                            Number(family.max_set_point()) + "] " + unit;
  if (grid.size() < 2 || grid.size() > controller::kMaxSchedulePoints) {
    throw InputError(where + ": a schedule needs 2 to " +
                     std::to_string(controller::kMaxSchedulePoints) + " set-points, found " +
                     std::to_string(grid.size()));
  }
  for (std::size_t j = 0; j < grid.size(); ++j) {
    const double s = grid[j];
    if (!std::isfinite(s) || !family.Covers(s)) {
      throw InputError(where + ": set-point " + Number(s) + " " + unit +
                       " is outside the model family's range " + range);
    }
    if (j > 0 && !(s > grid[j - 1])) {
      throw InputError(where + ": set-points must be strictly ascending, found " +
                       Number(grid[j - 1]) + " then " + Number(s));
    }
  }
  // The firmware's table holds the set-points in float: each grid point is
  // designed at its float (inside the range: the float next to it inward
  // when the nearest lies outside), and two that round to one float are
  // one point.
  std::vector<double> exact(grid.size());
  for (std::size_t j = 0; j < grid.size(); ++j) {
    float f = static_cast<float>(grid[j]);
    if (!family.Covers(f)) {
      f = std::nextafter(f, static_cast<float>(f > grid[j] ? -INFINITY : INFINITY));
    }
    exact[j] = f;
    if (j > 0 && !(exact[j] > exact[j - 1])) {
      throw InputError(where + ": set-points " + Number(grid[j - 1]) + " and " +
                       Number(grid[j]) + " are one in the firmware's float");
    }
  }
  return exact;
}

ModelUncertainty FamilyUncertainty(const ModelFamily& family, double set_point) {
  ModelUncertainty uncertainty;
  for (int index = 0; index < kFamilyParameterCount; ++index) {
    const PointEstimate e = family.Estimate(index, set_point);
    // A family written by hand (standard errors of 0, intervals of no
    // width) states its parameters exactly: no scenario for them, as for
    // a hand-written model.
    if (e.std_error == 0 && e.ci95_low == e.ci95_high) continue;
    ParameterUncertainty p;
    p.name = FamilyParameterName(index);
    p.estimate = e.value;
    p.ci95_low = e.ci95_low;
    p.ci95_high = e.ci95_high;
    p.determined = std::isfinite(e.std_error) && e.std_error > 0 && e.ci95_low <= e.value &&
                   e.value <= e.ci95_high;
    if (p.determined && p.estimate > 0 &&
        (p.ci95_high > kUndeterminedIntervalRatio * p.estimate ||
         p.ci95_low * kUndeterminedIntervalRatio < p.estimate)) {
      p.determined = false;
    }
    (FamilyParameterPhase(index) == Phase::kShortCircuit ? uncertainty.short_circuit
                                                         : uncertainty.arc)
        .push_back(p);
  }
  return uncertainty;
}

controller::ScheduledGains ScheduledGainsOf(double set_point, const ControllerConfig& config) {
  controller::ScheduledGains g;
  g.set_point = static_cast<float>(set_point);
  g.short_circuit = config.short_circuit;
  g.arc = config.arc;
  g.arc_floor_current_A = config.arc_floor_current_A;
  return g;
}

PidGains GainsFromCoefficients(const controller::PidCoefficients& c, double sample_time_s) {
  PidGains g;
  const double Kp = c.Kp, b_i = c.b_i, a_d = c.a_d, b_d = c.b_d;
  g.Kp = Kp;
  g.Ti_s = Kp * sample_time_s / b_i;
  if (a_d > 0) {
    g.N = b_d / (Kp * a_d);
    g.Td_s = a_d * g.N * sample_time_s / (1 - a_d);
  } else {
    g.Td_s = 0;
    g.N = 10;
  }
  return g;
}

BetweenCheck CheckBetween(const ModelFamily& family, const ControlSpec& spec,
                          const std::vector<controller::ScheduledGains>& table,
                          std::size_t from_index, double weight,
                          const ScheduleOptions& options) {
  BetweenCheck check;
  check.from = table.at(from_index).set_point;
  check.to = table.at(from_index + 1).set_point;
  check.weight = weight;
  const float s = static_cast<float>(check.from + weight * (check.to - check.from));
  check.set_point = s;
  check.coefficients = controller::InterpolateGains(
      table.data(), static_cast<std::uint32_t>(table.size()), s);
  const CircuitModel model = family.At(check.set_point);
  check.short_circuit = CheckPhaseBetween(model, Phase::kShortCircuit,
                                          check.coefficients.short_circuit.pid, spec, options);
  check.arc = CheckPhaseBetween(model, Phase::kArc, check.coefficients.arc.pid, spec, options);
  check.meets_spec = check.short_circuit.meets_spec && check.arc.meets_spec;
  std::ostringstream text;
  text.precision(4);
  text << "between " << check.from << " and " << check.to << " at " << check.set_point << ": ";
  bool first = true;
  for (Phase p : {Phase::kShortCircuit, Phase::kArc}) {
    const BetweenPhaseCheck& c = check.phase(p);
    if (!first) text << "; ";
    first = false;
    text << PhaseName(p) << " settles in " << c.settling_time_s * 1e6 << " us (asked "
         << spec.phase(p).settling_time_s * 1e6 << "), Ms " << c.peak_sensitivity
         << (c.stable ? "" : ", unstable") << (c.meets_spec ? "" : " (misses)");
  }
  check.message = text.str();
  return check;
}

ScheduleRamp SimulateScheduleRamp(const ModelFamily& family, const ControlSpec& spec,
                                  const ControllerConfig& base,
                                  const std::vector<controller::ScheduledGains>& table,
                                  const ScheduleOptions& options) {
  ScheduleRamp ramp;
  ramp.from = family.min_set_point();
  ramp.to = family.max_set_point();
  ramp.duration_s = options.ramp_duration_s;
  ramp.input = options.input;
  ramp.didt_tolerance = options.ramp_didt_tolerance;

  ClosedLoopOptions run = options.design.closed_loop;
  run.duration_s = options.ramp_duration_s;
  run.settling_band = std::min(spec.short_circuit.settling_band, spec.arc.settling_band);
  run.log_rate_Hz = ClosedLoopLogRate_Hz(spec.control_rate_Hz, run.log_rate_Hz);
  const double rate_Hz = base.control_rate_Hz;
  ScheduleRampObserver observer(table, options.input, rate_Hz, ramp.from, ramp.to,
                                ramp.duration_s);
  SetPointWeldPlant plant(
      [&](double t_s) {
        return family.At(std::clamp(observer.SetPointAt(t_s), ramp.from, ramp.to));
      },
      static_cast<double>(observer.periods_per_reading()) / rate_Hz, run.transfer,
      StreamSeed(run.seed, kScheduleTransferStream), run.initial_current_A,
      1.0 / (rate_Hz * run.plant_substeps));
  // The firmware's first reading: the filter settled there, its gains.
  const controller::ScheduledGains first = controller::InterpolateGains(
      table.data(), static_cast<std::uint32_t>(table.size()), observer.set_point_in_use());
  ClosedLoopSimulation simulation;
  SimulateClosedLoop(plant, WithGains(base, first), run, &simulation, &observer);
  ramp.results = simulation.results;
  ramp.gain_changes = observer.gain_changes();
  ramp.plant_updates = plant.updates();
  ramp.e_w_step_max_V = observer.elsewhere_V();
  ramp.e_w_step_max_at_changes_V = observer.at_changes_V();
  ramp.gain_change_effect_max_V = observer.bump_V();

  // dI/dt per phase in windows along the ramp: gmaw-metrics' slope of each
  // logged phase, by the window its first sample falls in.
  SegmentationOptions segmentation;
  segmentation.threshold_V = base.detector.u_arc_threshold_V;
  const std::vector<PhaseSegment> segments = SegmentPhases(simulation.log, segmentation);
  const auto windows = static_cast<std::size_t>(
      std::max(1.0, std::ceil(ramp.duration_s / options.ramp_window_s - 1e-9)));
  std::vector<double> sums[2];
  sums[0].assign(windows, 0.0);
  sums[1].assign(windows, 0.0);
  ramp.windows.resize(windows);
  for (std::size_t w = 0; w < windows; ++w) {
    RampWindow& window = ramp.windows[w];
    window.start_s = static_cast<double>(w) * options.ramp_window_s;
    window.end_s = std::min(ramp.duration_s, window.start_s + options.ramp_window_s);
    window.set_point_start = observer.SetPointAt(window.start_s);
    window.set_point_end = observer.SetPointAt(window.end_s);
  }
  for (const PhaseSegment& segment : segments) {
    const double slope = PhaseRampSlope_A_per_s(simulation.log, segment);
    if (!std::isfinite(slope)) continue;
    const auto w = std::min(
        windows - 1,
        static_cast<std::size_t>(std::max(0.0, segment.start_s / options.ramp_window_s)));
    const int p = ScheduleIndex(segment.phase);
    sums[p][w] += slope;
    ++ramp.windows[w].phases[p];
  }
  bool within = true;
  std::ostringstream text;
  text.precision(3);
  for (Phase phase : {Phase::kShortCircuit, Phase::kArc}) {
    const int p = ScheduleIndex(phase);
    double worst = 0;
    bool every_window = true;
    for (std::size_t w = 0; w < windows; ++w) {
      RampWindow& window = ramp.windows[w];
      // The target of the ramp in use mid-window (each point's ramp is the
      // spec's, so the same all along).
      const controller::ScheduledGains gains = controller::InterpolateGains(
          table.data(), static_cast<std::uint32_t>(table.size()),
          static_cast<float>(0.5 * (window.set_point_start + window.set_point_end)));
      const double alpha =
          static_cast<double>((phase == Phase::kShortCircuit ? gains.short_circuit : gains.arc)
                                  .ramp_A_per_sample) *
          rate_Hz;
      if (w == 0) ramp.target_didt_A_per_s[p] = alpha;
      if (window.phases[p] == 0) {
        window.didt_A_per_s[p] = kNaN;
        window.didt_error[p] = kNaN;
        every_window = false;
        continue;
      }
      window.didt_A_per_s[p] = sums[p][w] / static_cast<double>(window.phases[p]);
      window.didt_error[p] = (window.didt_A_per_s[p] - alpha) / std::abs(alpha);
      worst = std::max(worst, std::abs(window.didt_error[p]));
    }
    ramp.didt_error_max[p] = every_window ? worst : kNaN;
    const bool ok = every_window && worst <= ramp.didt_tolerance;
    within = within && ok;
    text << PhaseName(phase) << " dI/dt within " << worst * 100 << " % of its target"
         << (every_window ? "" : " (a window without a complete phase)")
         << (ok ? "" : " (misses)") << "; ";
  }
  const bool bumpless = ramp.e_w_step_max_at_changes_V <= ramp.e_w_step_max_V;
  ramp.meets_spec = within && bumpless && ramp.gain_changes > 0;
  text << ramp.gain_changes << " gain changes, E_W steps at them up to "
       << ramp.e_w_step_max_at_changes_V << " V against " << ramp.e_w_step_max_V
       << " V elsewhere, the changes themselves moving E_W by at most "
       << ramp.gain_change_effect_max_V << " V" << (bumpless ? "" : " (a bump)")
       << (ramp.gain_changes > 0 ? "" : " (the schedule never changed the gains)");
  ramp.message = "ramp " + Number(ramp.from) + " to " + Number(ramp.to) + " " +
                 SetPointUnit(family.variable) + " over " + Number(ramp.duration_s) +
                 " s: " + text.str();
  ramp.log = std::move(simulation.log);
  return ramp;
}

ScheduleDesign DesignSchedule(const ModelFamily& family, const ControlSpec& spec,
                              const std::vector<double>& grid_asked,
                              const ScheduleOptions& options) {
  options.Validate();
  ScheduleDesign schedule;
  schedule.variable = family.variable;
  schedule.grid = ScheduleGrid(family, grid_asked, "the schedule's grid");
  const std::string unit = SetPointUnit(family.variable);
  std::ostringstream message;
  message.precision(4);
  bool meets = true;
  double nearest = std::numeric_limits<double>::infinity();
  for (std::size_t j = 0; j < schedule.grid.size(); ++j) {
    const double s = schedule.grid[j];
    ControllerDesignOptions design_options = options.design;
    design_options.uncertainty =
        options.family_uncertainty ? FamilyUncertainty(family, s) : ModelUncertainty{};
    SchedulePoint point;
    point.set_point = s;
    point.design = DesignController(family.At(s), spec, design_options);
    const ControllerDesign& d = point.design;
    point.closed_loop_meets_spec = d.closed_loop.has_value();
    if (d.closed_loop) {
      for (Phase p : {Phase::kShortCircuit, Phase::kArc}) {
        const double e = d.closed_loop->results.phase(p).didt_error;
        point.closed_loop_meets_spec =
            point.closed_loop_meets_spec && std::isfinite(e) && std::abs(e) <= d.didt_tolerance;
      }
    }
    if (!d.meets_spec) {
      meets = false;
      message << "point " << s << " " << unit << " misses the spec (";
      std::string parts;
      for (Phase p : {Phase::kShortCircuit, Phase::kArc}) {
        if (!d.phase(p).meets_spec) {
          parts += std::string(parts.empty() ? "" : ", ") + PhaseName(p) +
                   " (its discrete loop or scenarios)";
        }
      }
      if (!point.closed_loop_meets_spec) {
        parts += std::string(parts.empty() ? "" : ", ") + "dI/dt in the switched closed loop";
      }
      message << (parts.empty() ? std::string("the switched closed loop") : parts)
              << "; its design's message in $.schedule.points)\n";
    }
    schedule.table.push_back(ScheduledGainsOf(s, d.controller));
    const double distance = std::abs(s - family.centre());
    if (distance < nearest) {
      nearest = distance;
      schedule.centre_index = j;
    }
    schedule.points.push_back(std::move(point));
  }
  for (std::size_t j = 0; j + 1 < schedule.grid.size(); ++j) {
    for (double w : options.between_weights) {
      BetweenCheck check = CheckBetween(family, spec, schedule.table, j, w, options);
      // The grid as given (the table holds it in float).
      check.from = schedule.grid[j];
      check.to = schedule.grid[j + 1];
      if (!check.meets_spec) {
        meets = false;
        message << check.message << "\n";
      }
      schedule.between.push_back(std::move(check));
    }
  }
  if (options.simulate_ramp) {
    schedule.ramp = SimulateScheduleRamp(
        family, spec, schedule.points[schedule.centre_index].design.controller, schedule.table,
        options);
    if (!schedule.ramp->meets_spec) {
      meets = false;
      message << schedule.ramp->message << "\n";
    }
  }
  schedule.meets_spec = meets;
  std::ostringstream head;
  head << "schedule over " << schedule.grid.size() << " set-points (" << schedule.grid.front()
       << " to " << schedule.grid.back() << " " << unit << "), " << schedule.between.size()
       << " checks between";
  if (meets) {
    head << ": every point, every check between" << (schedule.ramp ? " and the ramp" : "")
         << " meet the spec";
    if (schedule.ramp) head << "\n" << schedule.ramp->message;
  } else {
    head << ": misses the spec:\n" << message.str();
  }
  schedule.message = head.str();
  while (!schedule.message.empty() && schedule.message.back() == '\n') {
    schedule.message.pop_back();
  }
  return schedule;
}

}  // namespace gmaw
