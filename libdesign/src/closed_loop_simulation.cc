#include "gmaw/design/closed_loop_simulation.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "gmaw/controller/switched_current_controller.h"
#include "gmaw/design/controller_config.h"
#include "gmaw/design/design_file.h"
#include "gmaw/core/file_io.h"
#include "gmaw/core/output_files.h"
#include "gmaw/core/output_manifest.h"
#include "gmaw/core/json_file.h"
#include "gmaw/log/phase_segmentation.h"
#include "gmaw/model/switched_plant.h"
#include "gmaw/sim/physical_process.h"

namespace gmaw {
namespace {

// The open-loop simulator's streams (process_simulator.cc), so that one
// seed gives the same droplets in open and in closed loop.
constexpr std::uint64_t kTransferStream = 1;
constexpr std::uint64_t kNoiseStream = 2;

constexpr int kMaxComputationDelaySamples = 16;
// The log rate must divide the control rate up to rounding of the ratio.
constexpr double kRateRatioTolerance = 1e-9;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

Phase ToPhase(controller::ControlPhase phase) {
  return phase == controller::ControlPhase::kShortCircuit ? Phase::kShortCircuit
                                                          : Phase::kArc;
}

std::string Shortest(double value) {
  char buffer[32];
  const auto end = std::to_chars(buffer, buffer + sizeof buffer, value).ptr;
  return std::string(buffer, end);
}

void Require(bool ok, const char* name, double value, const char* condition) {
  if (!ok) {
    std::ostringstream message;
    message << "closed-loop simulation: " << name << " = " << value << " must be "
            << condition;
    throw std::invalid_argument(message.str());
  }
}

double Mean(const std::vector<double>& values) {
  if (values.empty()) return kNaN;
  double sum = 0;
  for (const double v : values) sum += v;
  return sum / static_cast<double>(values.size());
}

double Max(const std::vector<double>& values) {
  if (values.empty()) return kNaN;
  return *std::max_element(values.begin(), values.end());
}

double RelativeError(double value, double target) {
  return target == 0 ? kNaN : (value - target) / std::abs(target);
}

// The value at rank ceil(q n) - 1 of the sorted values (NaN: none).
double Percentile(std::vector<double> values, double q) {
  if (values.empty()) return kNaN;
  const auto rank = static_cast<std::size_t>(
      std::max(0.0, std::ceil(q * static_cast<double>(values.size())) - 1.0));
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(rank),
                   values.end());
  return values[rank];
}

// The sample standard deviation of (slope - target) / |target| over the
// phases (NaN under two, or for a target of 0).
double RampErrorSd(const std::vector<double>& slopes, double target) {
  if (slopes.size() < 2 || target == 0) return kNaN;
  double sum = 0, sum_squares = 0;
  for (const double slope : slopes) {
    const double e = (slope - target) / std::abs(target);
    sum += e;
    sum_squares += e * e;
  }
  const double n = static_cast<double>(slopes.size());
  return std::sqrt(std::max(0.0, (sum_squares - sum * sum / n) / (n - 1.0)));
}

// The mean over the `phase` phases of `phases` of the INTERFACES.md ramp
// slope.
double MeanRampSlope(const WeldLog& log, const std::vector<PhaseSegment>& phases,
                     Phase phase) {
  std::vector<double> slopes;
  for (const PhaseSegment& segment : phases) {
    if (segment.phase != phase) continue;
    const double slope = PhaseRampSlope_A_per_s(log, segment);
    if (std::isfinite(slope)) slopes.push_back(slope);
  }
  return Mean(slopes);
}

// What is measured of each true phase, gathered while simulating.
struct PhaseTally {
  std::size_t phases = 0;
  std::size_t ramps = 0;  // phases with a ramp, in the ensemble below
  // The ensemble of the phases' ramps, aligned at their first sample:
  // sums of the increments i_j - i_j-1 and how many phases reach sample j
  // (increments, not i_j - i_0: a phase that ends must not shift the mean
  // of the others); and the sum of the offsets from the switching instants
  // to the first samples.
  std::vector<double> rise_sum_A;
  std::vector<std::size_t> rise_count;
  double offset_sum_s = 0;
  std::vector<double> true_slopes_A_per_s;
  std::vector<double> settling_s;
  std::vector<double> detection_delays_s;
  // The current about its least-squares line once settled (loop health):
  // the sum of squares, the samples and the sign changes.
  double oscillation_sum_squares_A2 = 0;
  std::size_t oscillation_samples = 0;
  std::size_t oscillation_sign_changes = 0;
  std::size_t missed = 0;
  std::size_t late = 0;
  std::size_t false_detections = 0;
};

// The true current of the present phase at the control instants, judged
// when the phase ends: its ramp slope by the INTERFACES.md definition and
// its settling (see the header). The storage is reused from phase to phase.
class TruePhaseRecorder {
 public:
  TruePhaseRecorder(double rate_Hz, const ClosedLoopOptions& options)
      : rate_Hz_(rate_Hz),
        band_(options.settling_band),
        window_(std::max<std::size_t>(
            2, static_cast<std::size_t>(std::llround(options.settling_window_s * rate_Hz)))) {
    samples_.path = "(true current)";
    samples_.sample_time_s = 1.0 / rate_Hz;
    samples_.rate_Hz = rate_Hz;
  }

  void Begin(Phase phase, double start_s) {
    phase_ = phase;
    start_s_ = start_s;
    samples_.time_s.clear();
    samples_.i_w_A.clear();
    samples_.u_arc_V.clear();
    ramp_end_ = kNoRampEnd;
  }

  // One control instant of the phase; `reference_held` when the
  // controller's arc reference sits at its floor (the ramp is over).
  void Add(double t_s, double current_A, double joint_voltage_V, bool reference_held) {
    if (reference_held && phase_ == Phase::kArc && ramp_end_ == kNoRampEnd) {
      ramp_end_ = samples_.time_s.size();
    }
    samples_.time_s.push_back(t_s);
    samples_.i_w_A.push_back(current_A);
    samples_.u_arc_V.push_back(joint_voltage_V);
  }

  // The phase is over: adds its measures to `tally`, the ramp being alpha.
  void End(double alpha_A_per_s, PhaseTally* tally) const {
    const std::size_t n = samples_.size();
    if (n < 2) return;
    ++tally->phases;
    PhaseSegment whole;
    whole.phase = phase_;
    whole.end = n;
    const double slope = PhaseRampSlope_A_per_s(samples_, whole);
    if (std::isfinite(slope)) tally->true_slopes_A_per_s.push_back(slope);
    const std::size_t ramp_end = std::min(ramp_end_, n);
    const SampleColumn& i = samples_.i_w_A;
    const std::size_t settled = SettledAt(
        [&](std::size_t j) { return i[j]; }, ramp_end, alpha_A_per_s);
    if (settled < ramp_end) tally->settling_s.push_back(samples_.time_s[settled] - start_s_);
    AddOscillation(i, ramp_end / 2, ramp_end, tally);
    // A phase whose reference sits at its floor from its first sample (an
    // arc that re-ignites at or below the floor current) has no ramp: it
    // adds nothing to the ensemble of ramps.
    if (ramp_end == 0) return;
    if (tally->rise_sum_A.size() < ramp_end) {
      tally->rise_sum_A.resize(ramp_end, 0.0);
      tally->rise_count.resize(ramp_end, 0);
    }
    ++tally->ramps;
    ++tally->rise_count[0];
    for (std::size_t j = 1; j < ramp_end; ++j) {
      tally->rise_sum_A[j] += i[j] - i[j - 1];
      ++tally->rise_count[j];
    }
    tally->offset_sum_s += samples_.time_s[0] - start_s_;
  }

  // The first sample j0 after which every window of the ramp [0,
  // ramp_end) starting at j >= j0 has the least-squares slope of
  // current(j) within the band of alpha; ramp_end when there is none.
  template <typename Current>
  std::size_t SettledAt(const Current& current, std::size_t ramp_end, double alpha) const {
    if (ramp_end < window_) return ramp_end;
    // Least squares over equally spaced samples k = 0 .. W-1:
    // slope = sum (k - (W-1)/2) i_k / sum (k - (W-1)/2)^2, per sample.
    const double w = static_cast<double>(window_);
    const double centre = 0.5 * (w - 1.0);
    const double sxx = w * (w * w - 1.0) / 12.0;
    const double tolerance = band_ * std::abs(alpha);
    for (std::size_t j = ramp_end - window_ + 1; j-- > 0;) {
      double sxy = 0;
      for (std::size_t k = 0; k < window_; ++k) {
        sxy += (static_cast<double>(k) - centre) * current(j + k);
      }
      if (std::abs(sxy / sxx * rate_Hz_ - alpha) > tolerance) {
        return j + 1 > ramp_end - window_ ? ramp_end : j + 1;
      }
    }
    return 0;
  }

  // What is left of the current about its least-squares line over
  // [from, to), the second half of the ramp, where any loop meant to settle
  // within the phase has settled: noise-free, a loop that settles on the
  // ramp leaves nothing but the slow curvature of its last modes, an
  // oscillating one its oscillation (which also keeps the slope from
  // settling).
  static void AddOscillation(const SampleColumn& i, std::size_t from, std::size_t to,
                             PhaseTally* tally) {
    constexpr std::size_t kMinSamples = 8;
    if (to < from + kMinSamples) return;
    const double n = static_cast<double>(to - from);
    const double centre = 0.5 * (n - 1.0);
    double mean = 0, sxy = 0;
    for (std::size_t j = from; j < to; ++j) mean += i[j];
    mean /= n;
    for (std::size_t j = from; j < to; ++j) {
      sxy += (static_cast<double>(j - from) - centre) * (i[j] - mean);
    }
    const double slope = sxy / (n * (n * n - 1.0) / 12.0);
    double previous = 0;
    for (std::size_t j = from; j < to; ++j) {
      const double r = i[j] - mean - slope * (static_cast<double>(j - from) - centre);
      tally->oscillation_sum_squares_A2 += r * r;
      if (j > from && (r > 0) != (previous > 0)) ++tally->oscillation_sign_changes;
      previous = r;
    }
    tally->oscillation_samples += to - from;
  }

  // The settling of the ensemble's mean ramp, over the samples that at
  // least half the phases reach, from the mean switching instant; NaN when
  // it does not settle there.
  double EnsembleSettling_s(const PhaseTally& tally, double alpha) const {
    if (tally.ramps == 0) return kNaN;
    std::size_t length = 0;
    while (length < tally.rise_count.size() &&
           2 * tally.rise_count[length] >= tally.ramps) {
      ++length;
    }
    std::vector<double> mean_rise_A(length, 0.0);
    for (std::size_t j = 1; j < length; ++j) {
      mean_rise_A[j] = mean_rise_A[j - 1] +
                       tally.rise_sum_A[j] / static_cast<double>(tally.rise_count[j]);
    }
    const std::size_t settled =
        SettledAt([&](std::size_t j) { return mean_rise_A[j]; }, length, alpha);
    if (settled >= length) return kNaN;
    return static_cast<double>(settled) / rate_Hz_ +
           tally.offset_sum_s / static_cast<double>(tally.ramps);
  }

 private:
  static constexpr std::size_t kNoRampEnd = static_cast<std::size_t>(-1);

  double rate_Hz_;
  double band_;
  std::size_t window_;
  Phase phase_ = Phase::kArc;
  double start_s_ = 0;
  WeldLog samples_;
  std::size_t ramp_end_ = kNoRampEnd;
};

}  // namespace

void ClosedLoopOptions::Validate() const {
  transfer.Validate();
  acquisition.Validate();
  Require(std::isfinite(duration_s) && duration_s > 0, "duration_s", duration_s,
          "finite and > 0");
  Require(std::isfinite(log_rate_Hz) && log_rate_Hz > 0, "log_rate_Hz", log_rate_Hz,
          "finite and > 0");
  Require(plant_substeps >= 1, "plant_substeps", plant_substeps, ">= 1");
  Require(std::isfinite(initial_current_A) && initial_current_A >= 0,
          "initial_current_A", initial_current_A, "finite and >= 0");
  Require(std::isfinite(settling_band) && settling_band > 0 && settling_band < 1,
          "settling_band", settling_band, "in (0, 1)");
  Require(std::isfinite(settling_window_s) && settling_window_s > 0,
          "settling_window_s", settling_window_s, "finite and > 0");
  Require(std::isfinite(late_detection_s) && late_detection_s > 0, "late_detection_s",
          late_detection_s, "finite and > 0");
}

double ClosedLoopLogRate_Hz(double control_rate_Hz, double wanted_log_rate_Hz) {
  Require(std::isfinite(control_rate_Hz) && control_rate_Hz > 0, "control_rate_Hz",
          control_rate_Hz, "finite and > 0");
  Require(std::isfinite(wanted_log_rate_Hz) && wanted_log_rate_Hz > 0, "log_rate_Hz",
          wanted_log_rate_Hz, "finite and > 0");
  const double decimation =
      std::max(1.0, std::floor(control_rate_Hz / wanted_log_rate_Hz * (1 + kRateRatioTolerance)));
  return control_rate_Hz / decimation;
}

ClosedLoopSimulation SimulateClosedLoop(const CircuitModel& model,
                                        const ControllerConfig& controller,
                                        const ClosedLoopOptions& options) {
  ClosedLoopSimulation simulation;
  SimulateClosedLoop(model, controller, options, &simulation);
  return simulation;
}

void SimulateClosedLoop(const CircuitModel& model, const ControllerConfig& config,
                        const ClosedLoopOptions& options,
                        ClosedLoopSimulation* result) {
  ValidateCircuitModel(model);
  options.Validate();
  Require(options.plant_substeps >= 1, "plant_substeps", options.plant_substeps, ">= 1");
  const double substep_s =
      1.0 / (static_cast<double>(config.control_rate_Hz) * options.plant_substeps);
  CircuitWeldPlant plant(model, options.transfer, StreamSeed(options.seed, kTransferStream),
                         options.initial_current_A, substep_s);
  SimulateClosedLoop(plant, config, options, result);
}

void SimulateClosedLoop(WeldPlant& plant, const ControllerConfig& config,
                        const ClosedLoopOptions& options, ClosedLoopSimulation* result,
                        ControlStepObserver* observer) {
  options.Validate();
  if (!controller::ControllerConfigIsValid(config)) {
    throw std::invalid_argument(
        "closed-loop simulation: the controller table is not usable: " +
        DumpJson(ControllerConfigToJson(config)));
  }
  Require(config.computation_delay_samples <= kMaxComputationDelaySamples,
          "computation_delay_samples", config.computation_delay_samples, "<= 16");
  const int delay = static_cast<int>(config.computation_delay_samples);
  const double rate_Hz = config.control_rate_Hz;
  const double ratio = rate_Hz / options.log_rate_Hz;
  const auto decimation = static_cast<std::size_t>(std::llround(ratio));
  if (decimation < 1 || std::abs(ratio - static_cast<double>(decimation)) >
                            kRateRatioTolerance * ratio) {
    throw std::invalid_argument("closed-loop simulation: log_rate_Hz = " +
                                Shortest(options.log_rate_Hz) +
                                " must divide the control rate " + Shortest(rate_Hz) +
                                " Hz");
  }
  const auto n = static_cast<std::size_t>(std::floor(options.duration_s * rate_Hz + 0.5));
  const std::size_t log_n = (n + decimation - 1) / decimation;
  Require(log_n >= 2, "duration_s", options.duration_s, "long enough for two logged samples");

  WeldLog& log = result->log;
  log.path.clear();
  log.metadata = {{"simulator", "gmaw-sim (closed loop)"},
                  {"seed", std::to_string(options.seed)},
                  {"transfer", TransferModelName(options.transfer.model)},
                  {"control_rate_Hz", std::to_string(config.control_rate_Hz)},
                  {"computation_delay_samples", std::to_string(delay)}};
  log.metadata.insert(log.metadata.end(), options.metadata.begin(), options.metadata.end());
  log.time_s.clear();
  log.e_w_V.resize(log_n);
  log.i_w_A.resize(log_n);
  log.u_arc_V.resize(log_n);
  log.sample_time_s = static_cast<double>(decimation) / rate_Hz;
  log.rate_Hz = rate_Hz / static_cast<double>(decimation);
  log.sample_time_jitter_s = 0;
  log.gaps.clear();
  log.current_saturated.clear();
  log.voltage_saturated.clear();
  std::vector<SwitchingInstant>& switches = result->switches;
  switches.clear();

  AcquisitionOptions adc_options = options.acquisition;
  adc_options.rate_Hz = rate_Hz;
  Acquisition adc(adc_options, StreamSeed(options.seed, kNoiseStream));

  const float e_w_min = config.e_w_min_V;
  const float e_w_max = config.e_w_max_V;
  const double steady_arc_V = plant.SteadyArcSourceVoltage_V(options.initial_current_A);
  const float e_w_initial = std::clamp(static_cast<float>(steady_arc_V), e_w_min, e_w_max);
  controller::SwitchedCurrentController controller;
  controller.Init(config);
  controller.Reset(controller::ControlPhase::kArc,
                   static_cast<float>(options.initial_current_A), e_w_initial);

  // E_W,cmd of the last `delay` steps and this one, a ring read at `oldest`.
  float commands[kMaxComputationDelaySamples + 1];
  std::fill(std::begin(commands), std::end(commands), e_w_initial);
  int oldest = 0;

  const double alpha[2] = {static_cast<double>(config.arc.ramp_A_per_sample) * rate_Hz,
                           static_cast<double>(config.short_circuit.ramp_A_per_sample) * rate_Hz};
  PhaseTally tallies[2];  // [0] arc, [1] short circuit
  const auto index = [](Phase p) { return p == Phase::kShortCircuit ? 1 : 0; };
  TruePhaseRecorder recorder(rate_Hz, options);
  recorder.Begin(Phase::kArc, 0.0);
  bool pending = false;  // a true switch the controller has yet to follow
  Phase pending_phase = Phase::kArc;
  double pending_since_s = 0;
  Phase controller_phase = Phase::kArc;

  ClosedLoopResults& r = result->results;
  r = ClosedLoopResults{};
  std::uint64_t at_min = 0, at_max = 0;
  const int substeps = options.plant_substeps;
  const double substep_rate_Hz = rate_Hz * substeps;
  std::vector<SwitchingInstant> step_switches;
  std::size_t log_index = 0;
  std::size_t until_log = 0;
  double e_w_interval_sum_V = 0;
  std::size_t e_w_interval_steps = 0;

  for (std::size_t k = 0; k < n; ++k) {
    // 1, 2: the controller's ADC samples the plant at t_k, the core steps.
    const double t_k = static_cast<double>(k) / rate_Hz;
    const double i_true = plant.current_A();
    const double u_true = plant.joint_voltage_V();
    const AcquiredSample sample =
        adc.Sample(0.0, plant.sensed_current_A(), plant.sensed_voltage_V());
    r.current_saturated += sample.current_saturated;
    r.voltage_saturated += sample.voltage_saturated;
    if (observer) {
      observer->BeforeStep(k, t_k, static_cast<float>(sample.i_w_A),
                           static_cast<float>(sample.u_arc_V), controller);
    }
    const float command = controller.Step(static_cast<float>(sample.i_w_A),
                                          static_cast<float>(sample.u_arc_V));
    if (observer) observer->AfterStep(k, t_k, command, controller);
    at_min += command <= e_w_min;
    at_max += command >= e_w_max;
    // 3: the command of `delay` steps ago is applied now.
    commands[oldest == 0 ? delay : oldest - 1] = command;
    const double e_w = commands[oldest];
    oldest = oldest == delay ? 0 : oldest + 1;

    const Phase now = ToPhase(controller.phase());
    if (now != controller_phase) {
      PhaseTally& tally = tallies[index(now)];
      if (pending && now == pending_phase) {
        const double delay_s = t_k - pending_since_s;
        tally.detection_delays_s.push_back(delay_s);
        tally.late += delay_s > options.late_detection_s;
        pending = false;
      } else {
        ++tally.false_detections;
      }
      controller_phase = now;
    }
    recorder.Add(t_k, i_true, u_true,
                 now == Phase::kArc &&
                     controller.reference_A() <= controller.config().arc_floor_current_A);
    // The log: i and u as sampled at its instants, E_W the mean of what
    // the source applied over the log interval that begins there (the
    // plant's input, which a point sample of a faster loop's E_W is not).
    if (until_log == 0) {
      log.time_s.push_back(t_k);
      log.i_w_A.Set(log_index, sample.i_w_A);
      log.u_arc_V.Set(log_index, sample.u_arc_V);
      ++log_index;
      until_log = decimation;
    }
    --until_log;
    e_w_interval_sum_V += e_w;
    ++e_w_interval_steps;
    if (until_log == 0 || k + 1 == n) {
      log.e_w_V.Set(log_index - 1, e_w_interval_sum_V / static_cast<double>(e_w_interval_steps));
      e_w_interval_sum_V = 0;
      e_w_interval_steps = 0;
    }

    // 4: the plant over the period, its phase ends exact (weld_plant.h).
    for (int s = 0; s < substeps; ++s) {
      const std::uint64_t step_index = static_cast<std::uint64_t>(k) * substeps + s;
      const double t_end = static_cast<double>(step_index + 1) / substep_rate_Hz;
      step_switches.clear();
      plant.Advance(e_w, t_end, &step_switches);
      for (const SwitchingInstant& change : step_switches) {
        const Phase next = change.phase;
        const Phase phase = next == Phase::kArc ? Phase::kShortCircuit : Phase::kArc;
        switches.push_back(change);
        recorder.End(alpha[index(phase)], &tallies[index(phase)]);
        recorder.Begin(next, change.t_s);
        if (pending) ++tallies[index(pending_phase)].missed;
        pending = controller_phase != next;
        pending_phase = next;
        pending_since_s = change.t_s;
      }
    }
  }

  r.control_steps = n;
  r.time_at_e_w_min_s = static_cast<double>(at_min) / rate_Hz;
  r.time_at_e_w_max_s = static_cast<double>(at_max) / rate_Hz;
  r.fraction_at_limits = static_cast<double>(at_min + at_max) / static_cast<double>(n);
  r.peak_current_A = plant.peak_current_A();
  SegmentationOptions segmentation;
  segmentation.threshold_V = config.detector.u_arc_threshold_V;
  const std::vector<PhaseSegment> logged = SegmentPhases(log, segmentation);
  r.metrics = ComputeWeldMetrics(log, logged);
  r.cycles = r.metrics.cycles;
  for (const Phase p : {Phase::kShortCircuit, Phase::kArc}) {
    ClosedLoopPhaseResult& out = p == Phase::kShortCircuit ? r.short_circuit : r.arc;
    const PhaseTally& tally = tallies[index(p)];
    out.phases = tally.phases;
    out.target_didt_A_per_s = alpha[index(p)];
    out.didt_A_per_s = MeanRampSlope(log, logged, p);
    out.didt_error = RelativeError(out.didt_A_per_s, out.target_didt_A_per_s);
    out.true_didt_A_per_s = Mean(tally.true_slopes_A_per_s);
    out.true_didt_error = RelativeError(out.true_didt_A_per_s, out.target_didt_A_per_s);
    out.settled = tally.settling_s.size();
    out.settling_time_mean_s = Mean(tally.settling_s);
    out.settling_time_max_s = Max(tally.settling_s);
    out.mean_response_settling_time_s =
        tally.phases > 0 ? recorder.EnsembleSettling_s(tally, alpha[index(p)]) : kNaN;
    out.detected = tally.detection_delays_s.size();
    out.missed = tally.missed;
    out.late = tally.late;
    out.false_detections = tally.false_detections;
    out.detection_delay_mean_s = Mean(tally.detection_delays_s);
    out.detection_delay_max_s = Max(tally.detection_delays_s);
    out.detection_delay_p95_s = Percentile(tally.detection_delays_s, 0.95);
    out.ramp_error_sd = RampErrorSd(tally.true_slopes_A_per_s, out.target_didt_A_per_s);
    if (tally.oscillation_samples > 0) {
      const double samples = static_cast<double>(tally.oscillation_samples);
      out.oscillation_rms_A = std::sqrt(tally.oscillation_sum_squares_A2 / samples);
      out.oscillation_frequency_Hz =
          0.5 * static_cast<double>(tally.oscillation_sign_changes) * rate_Hz / samples;
    } else {
      out.oscillation_rms_A = kNaN;
      out.oscillation_frequency_Hz = kNaN;
    }
  }
}

namespace {

nlohmann::ordered_json PhaseResultToJson(const ClosedLoopPhaseResult& p) {
  nlohmann::ordered_json json;
  json["phases"] = p.phases;
  json["target_didt_A_per_s"] = p.target_didt_A_per_s;
  json["didt_A_per_s"] = JsonNumber(p.didt_A_per_s);
  json["didt_error"] = JsonNumber(p.didt_error);
  json["true_didt_A_per_s"] = JsonNumber(p.true_didt_A_per_s);
  json["true_didt_error"] = JsonNumber(p.true_didt_error);
  json["settled"] = p.settled;
  json["settling_time_mean_s"] = JsonNumber(p.settling_time_mean_s);
  json["settling_time_max_s"] = JsonNumber(p.settling_time_max_s);
  json["mean_response_settling_time_s"] = JsonNumber(p.mean_response_settling_time_s);
  json["detection"] = {{"detected", p.detected},
                       {"missed", p.missed},
                       {"late", p.late},
                       {"false", p.false_detections},
                       {"delay_mean_s", JsonNumber(p.detection_delay_mean_s)},
                       {"delay_p95_s", JsonNumber(p.detection_delay_p95_s)},
                       {"delay_max_s", JsonNumber(p.detection_delay_max_s)}};
  json["ramp_error_sd"] = JsonNumber(p.ramp_error_sd);
  json["oscillation"] = {{"rms_A", JsonNumber(p.oscillation_rms_A)},
                         {"frequency_Hz", JsonNumber(p.oscillation_frequency_Hz)}};
  return json;
}

nlohmann::ordered_json OptionsToJson(const ClosedLoopOptions& o) {
  const AcquisitionOptions& a = o.acquisition;
  nlohmann::ordered_json transfer = {{"model", TransferModelName(o.transfer.model)}};
  if (o.transfer.model == TransferModel::kRenewal) {
    const auto law = [](const DurationLaw& d) {
      return nlohmann::ordered_json{{"mean_s", d.mean_s}, {"sd_s", d.sd_s},
                                    {"min_s", d.min_s}, {"max_s", d.max_s}};
    };
    transfer["arc"] = law(o.transfer.renewal.arc);
    transfer["short_circuit"] = law(o.transfer.renewal.short_circuit);
  } else {
    const CoupledTransferOptions& c = o.transfer.coupled;
    transfer["wire_feed_m_per_s"] = c.wire_feed_m_per_s;
    transfer["melting_m_per_A_s"] = c.melting_m_per_A_s;
    transfer["pinch_threshold_A2_s"] = {{"mean", c.pinch_threshold_A2_s.mean},
                                        {"sd", c.pinch_threshold_A2_s.sd}};
    transfer["gap_m"] = {{"mean", c.gap_m.mean}, {"sd", c.gap_m.sd}};
    transfer["short_circuit"] = {{"min_s", c.min_short_circuit_s},
                                 {"max_s", c.max_short_circuit_s}};
    transfer["arc"] = {{"min_s", c.min_arc_s}, {"max_s", c.max_arc_s}};
  }
  return {{"duration_s", o.duration_s},
          {"seed", o.seed},
          {"log_rate_Hz", o.log_rate_Hz},
          {"plant_substeps", o.plant_substeps},
          {"initial_current_A", o.initial_current_A},
          {"settling_band", o.settling_band},
          {"settling_window_s", o.settling_window_s},
          {"late_detection_s", o.late_detection_s},
          {"transfer", std::move(transfer)},
          {"acquisition",
           {{"current_noise_sd_A", a.current_noise_sd_A},
            {"voltage_noise_sd_V", a.voltage_noise_sd_V},
            {"adc_bits", a.adc_bits},
            {"current_full_scale_A", a.current_full_scale_A},
            {"voltage_full_scale_V", a.voltage_full_scale_V}}}};
}

}  // namespace

nlohmann::ordered_json ClosedLoopResultsToJson(const ClosedLoopResults& r) {
  nlohmann::ordered_json json;
  json["control_steps"] = r.control_steps;
  json["cycles"] = r.cycles;
  json["short_circuit"] = PhaseResultToJson(r.short_circuit);
  json["arc"] = PhaseResultToJson(r.arc);
  json["time_at_e_w_min_s"] = r.time_at_e_w_min_s;
  json["time_at_e_w_max_s"] = r.time_at_e_w_max_s;
  json["fraction_at_limits"] = r.fraction_at_limits;
  json["peak_current_A"] = r.peak_current_A;
  json["saturated_samples"] = {{"current", r.current_saturated},
                               {"voltage", r.voltage_saturated}};
  json["metrics"] = WeldMetricsToJson(r.metrics);
  return json;
}

nlohmann::ordered_json ClosedLoopRecordToJson(const CircuitModel& model,
                                              const ControllerConfig& controller,
                                              const ClosedLoopOptions& options,
                                              const ClosedLoopSimulation& simulation) {
  nlohmann::ordered_json json;
  json["schema"] = "gmaw-closed-loop/1";
  json["model"] = {
      {"known", {{"L_H", model.known.L_H}, {"RL_ohm", model.known.RL_ohm}}},
      {"short_circuit",
       {{"parameters",
         {{"R1_ohm", model.short_circuit.R1_ohm},
          {"R2_ohm", model.short_circuit.R2_ohm},
          {"C_F", model.short_circuit.C_F}}}}},
      {"arc",
       {{"parameters",
         {{"R_arc_ohm", model.arc.R_arc_ohm}, {"E_ac_V", model.arc.E_ac_V}}}}}};
  json["controller"] = ControllerConfigToJson(controller);
  json["options"] = OptionsToJson(options);
  json["results"] = ClosedLoopResultsToJson(simulation.results);
  nlohmann::ordered_json switches = nlohmann::ordered_json::array();
  for (const SwitchingInstant& s : simulation.switches) {
    switches.push_back({{"t_s", s.t_s}, {"phase", PhaseKey(s.phase)}});
  }
  json["switches"] = std::move(switches);
  return json;
}

ClosedLoopSimulation SimulateClosedLoopToFiles(const std::string& model_path,
                                               const std::string& design_path,
                                               const ClosedLoopOptions& options,
                                               const std::string& log_path,
                                               const std::string& record_path) {
  // The outputs are checked before any work: neither may be an input.
  OutputFiles outputs({model_path, design_path});
  outputs.Declare(log_path);
  if (!record_path.empty()) outputs.Declare(record_path);
  CheckAgainstOutputManifest(model_path);
  CheckAgainstOutputManifest(design_path);
  const CircuitModel model = ReadCircuitModel(model_path);
  const JsonDocument design = JsonDocument::Load(design_path);
  design.root().RequireSchema("gmaw-design/1");
  RejectUnknownDesignKeys(design.root());
  const ControllerConfig controller = ControllerConfigFromJson(design.root().At("controller"));
  ClosedLoopOptions with_sources = options;
  if (options.log_rate_follows_control) {
    with_sources.log_rate_Hz =
        ClosedLoopLogRate_Hz(controller.control_rate_Hz, options.log_rate_Hz);
  }
  with_sources.metadata.emplace_back("model_sha256", Sha256OfFile(model_path));
  with_sources.metadata.emplace_back("design_sha256", design.sha256());
  ClosedLoopSimulation simulation = SimulateClosedLoop(model, controller, with_sources);
  StageWeldLog(outputs, log_path, simulation.log);
  if (!record_path.empty()) {
    outputs.Stage(record_path,
                  DumpJson(ClosedLoopRecordToJson(model, controller, with_sources, simulation)));
  }
  outputs.Commit();
  simulation.log.path = log_path;
  return simulation;
}

ClosedLoopSimulation SimulatePhysicalClosedLoopToFiles(const std::string& physical_path,
                                                       const std::string& design_path,
                                                       const ClosedLoopOptions& options,
                                                       const std::string& log_path,
                                                       const std::string& record_path) {
  std::vector<std::string> inputs = {design_path};
  if (!physical_path.empty()) inputs.push_back(physical_path);
  OutputFiles outputs(inputs);
  outputs.Declare(log_path);
  if (!record_path.empty()) outputs.Declare(record_path);
  CheckAgainstOutputManifest(design_path);
  const PhysicalProcessParameters parameters =
      physical_path.empty() ? PhysicalProcessParameters{} : ReadPhysicalProcess(physical_path);
  const JsonDocument design = JsonDocument::Load(design_path);
  design.root().RequireSchema("gmaw-design/1");
  RejectUnknownDesignKeys(design.root());
  const ControllerConfig controller = ControllerConfigFromJson(design.root().At("controller"));
  ClosedLoopOptions with_sources = options;
  if (options.log_rate_follows_control) {
    with_sources.log_rate_Hz =
        ClosedLoopLogRate_Hz(controller.control_rate_Hz, options.log_rate_Hz);
  }
  with_sources.metadata.emplace_back("process", "physical");
  if (!physical_path.empty()) {
    with_sources.metadata.emplace_back("physical_sha256", Sha256OfFile(physical_path));
  }
  with_sources.metadata.emplace_back("design_sha256", design.sha256());
  with_sources.Validate();
  PhysicalWeldPlant plant(parameters, StreamSeed(with_sources.seed, kTransferStream),
                          with_sources.initial_current_A);
  ClosedLoopSimulation simulation;
  SimulateClosedLoop(plant, controller, with_sources, &simulation);
  StageWeldLog(outputs, log_path, simulation.log);
  if (!record_path.empty()) {
    nlohmann::ordered_json record =
        ClosedLoopRecordToJson(CircuitModel{}, controller, with_sources, simulation);
    nlohmann::ordered_json physical;
    for (auto& [key, value] : record.items()) {
      if (key == "model") {
        physical["process"] = PhysicalProcessToJson(parameters);
      } else if (key == "options") {
        value.erase("transfer");
        physical[key] = value;
      } else {
        physical[key] = value;
      }
    }
    outputs.Stage(record_path, DumpJson(physical));
  }
  outputs.Commit();
  simulation.log.path = log_path;
  return simulation;
}

}  // namespace gmaw
