// Phase segmentation in passes over runs of samples:
//   1. hysteresis on u_arc gives candidate runs;
//   2. a candidate short circuit is a contact if its voltage lies far below
//      any arc's (median under half the threshold) or if its current rises
//      significantly (the paper's confirmation); otherwise it is a dip of
//      the arc voltage, and joins the arc;
//   3. arcs shorter than their minimum between short circuits are voltage
//      spikes of the bridge, and join it;
//   4. short circuits shorter than their minimum are glitches of the arc;
//   5. a short circuit whose voltage crept over threshold + hysteresis: a
//      candidate arc without a re-ignition's jump of u_arc (a step far
//      above the noise's) whose current does not fall is still the bridge;
//      one whose largest jump lies after its start re-ignites there if the
//      current rose from the short circuit's onset to it (the bridge) and
//      does not after it (the paper's sign change).
// Dips come out before spikes are joined, so that a dip just before a
// contact does not lengthen it. "Significantly" is a t test on the
// least-squares slope of i, so it adapts to each log's noise and sample
// rate without a tuned A/ms level.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "gmaw/core/errors.h"
#include "gmaw/log/phase_segmentation.h"

namespace gmaw {
namespace {

// A slope is significant when it is this many standard errors from zero:
// a flat current in white noise passes by chance with probability about
// 1e-4 for the window sizes used here (t law with 8 or more degrees of
// freedom), while a short circuit's ramp (tens of A/ms over a millisecond)
// stands tens of standard errors out of 2 A of noise.
constexpr double kSignificantSlope_t = 4.0;
// How much of the current tests its trend at a candidate re-ignition: long
// enough for the slope to stand out of the noise (50 samples at 50 kHz
// give a 30 A/ms ramp ten standard errors out of 6 A of noise), short
// enough to stay on the fall that follows re-ignition (an open-loop arc
// decays with L / (R_L + R_arc) = 1.7 ms with the paper's model, its
// controlled ramp lasts several ms); and never fewer samples than give the
// t test 8 degrees of freedom, for slow logs.
constexpr double kSlopeWindow_s = 1e-3;
constexpr std::size_t kMinSlopeWindowSamples = 10;
// A re-ignition lifts u_arc from the bridge's few volts to the arc's tens
// in one step or two, far above the steps of the noise: the largest of
// 10^5 Gaussian steps is under 5 of their standard deviations.
constexpr double kReignitionStepNoiseMultiple = 8.0;
// The noise of those steps is judged around the run's start: at most this
// many samples before it (the bridge) and after it (the arc). 512 steps
// give their standard deviation to about 7 %, and long phases cost no more
// than short ones.
constexpr std::size_t kStepNoiseWindowSamples = 256;
// No arc burns below about 10 V (its cathode and anode falls; E_ac is
// 11 V in the paper's model) while a bridge carries a few volts (R1 i):
// a run whose median voltage is under half the threshold (7.2 V by
// default) is a contact whatever its current does.
constexpr double kContactVoltageFraction = 0.5;
// A fitted rise this small relative to the current is the rounding of a
// constant signal, not a slope.
constexpr double kNegligibleRelativeRise = 1e-9;

// The median of x (the value std::nth_element puts at x.size() / 2), by
// quickselect with branch-free passes: whether a noisy voltage or step
// lies below a pivot is a coin toss, and nth_element's branches on it were
// mispredicted so often that the medians cost more than the rest of the
// segmentation. Each pass counts the values below and at the pivot (the
// median of three), then keeps the side that holds the rank. Reorders x.
double Median(std::vector<double>& x) {
  constexpr int kMaxPasses = 64;  // then std::nth_element (adversarial data)
  double* v = x.data();
  std::size_t size = x.size();
  std::size_t rank = size / 2;
  for (int pass = 0; pass < kMaxPasses && size > 0; ++pass) {
    const double a = v[0], b = v[size / 2], c = v[size - 1];
    const double pivot = std::max(std::min(a, b), std::min(std::max(a, b), c));
    std::size_t below = 0, at = 0, above = 0;
    for (std::size_t k = 0; k < size; ++k) {
      below += v[k] < pivot ? 1 : 0;
      at += v[k] == pivot ? 1 : 0;
      above += v[k] > pivot ? 1 : 0;
    }
    if (below + at + above != size) break;  // a NaN: no order to select by
    if (rank >= below && rank < below + at) return pivot;
    const bool keep_below = rank < below;
    if (!keep_below) rank -= below + at;
    std::size_t kept = 0;
    for (std::size_t k = 0; k < size; ++k) {
      const double value = v[k];
      v[kept] = value;
      kept += (keep_below ? value < pivot : value > pivot) ? 1 : 0;
    }
    size = kept;
  }
  std::nth_element(v, v + rank, v + size);
  return v[rank];
}

struct Run {
  Phase phase;
  std::size_t begin;
  std::size_t end;
};

class Segmenter {
 public:
  Segmenter(const WeldLog& log, const SegmentationOptions& options)
      : t_(log.time_s), i_(log.i_w_A), u_(log.u_arc_V), options_(options) {}

  std::vector<PhaseSegment> Segment() {
    if (t_.size() < 2) return {};
    Hysteresis();
    Flip(Phase::kShortCircuit, [&](const Run& run) { return !IsContact(run); });
    Flip(Phase::kArc, [&](const Run& run) { return Duration_s(run) < options_.min_arc_s; });
    Flip(Phase::kShortCircuit,
         [&](const Run& run) { return Duration_s(run) < options_.min_short_circuit_s; });
    ResolveCreep();
    std::vector<PhaseSegment> phases;
    // The first and the last runs began before or end after the log.
    for (std::size_t r = 1; r + 1 < runs_.size(); ++r) {
      PhaseSegment phase;
      phase.phase = runs_[r].phase;
      phase.begin = runs_[r].begin;
      phase.end = runs_[r].end;
      phase.start_s = t_[phase.begin];
      phase.end_s = t_[phase.end];
      phases.push_back(phase);
    }
    return phases;
  }

 private:
  void Hysteresis() {
    const double enter_V = options_.threshold_V;
    const double leave_V = options_.threshold_V + options_.hysteresis_V;
    Phase state = u_[0] < enter_V ? Phase::kShortCircuit : Phase::kArc;
    std::size_t begin = 0;
    for (std::size_t k = 1; k < u_.size(); ++k) {
      const bool switches = state == Phase::kArc ? u_[k] < enter_V : u_[k] > leave_V;
      if (!switches) continue;
      runs_.push_back({state, begin, k});
      state = state == Phase::kArc ? Phase::kShortCircuit : Phase::kArc;
      begin = k;
    }
    runs_.push_back({state, begin, u_.size()});
  }

  bool IsContact(const Run& run) const {
    std::vector<double> u(u_.begin() + static_cast<std::ptrdiff_t>(run.begin),
                          u_.begin() + static_cast<std::ptrdiff_t>(run.end));
    return Median(u) < kContactVoltageFraction * options_.threshold_V ||
           SlopeT(run.begin, run.end) > kSignificantSlope_t;
  }

  // Whether the current rises significantly just after sample `begin`,
  // looking no further than `end`.
  bool RisesAfter(std::size_t begin, std::size_t end) const {
    std::size_t stop = begin;
    while (stop < end &&
           (t_[stop] - t_[begin] < kSlopeWindow_s || stop - begin < kMinSlopeWindowSamples)) {
      ++stop;
    }
    return SlopeT(begin, stop) > kSignificantSlope_t;
  }

  double Step_V(std::size_t k) const { return u_[k] - u_[k - 1]; }

  // The standard deviation of the voltage's sample-to-sample steps over
  // [begin, end), from their median absolute deviation so that the jumps
  // themselves do not count.
  double StepNoise_V(std::size_t begin, std::size_t end) const {
    std::vector<double> steps;
    for (std::size_t k = std::max<std::size_t>(begin, 1); k < end; ++k) steps.push_back(Step_V(k));
    if (steps.empty()) return 0;
    const double center = Median(steps);
    for (double& step : steps) step = std::abs(step - center);
    constexpr double kGaussianMadToSd = 1.4826;
    return kGaussianMadToSd * Median(steps);
  }

  void ResolveCreep() {
    std::vector<Run> resolved;
    for (std::size_t r = 0; r < runs_.size(); ++r) {
      const Run run = runs_[r];
      // The last run counts too: its start ends the last complete phase.
      if (r == 0 || run.phase != Phase::kArc) {
        Append(resolved, run);
        continue;
      }
      Run& short_circuit = resolved.back();
      std::size_t jump = run.begin;
      for (std::size_t k = run.begin + 1; k < run.end; ++k) {
        if (Step_V(k) > Step_V(jump)) jump = k;
      }
      const double noise_V =
          StepNoise_V(std::max(short_circuit.begin, run.begin - std::min(run.begin, kStepNoiseWindowSamples)),
                      std::min(run.end, run.begin + kStepNoiseWindowSamples));
      const bool reignites =
          Step_V(jump) > std::max(options_.hysteresis_V, kReignitionStepNoiseMultiple * noise_V);
      if (!reignites) {
        // The voltage crept over threshold + hysteresis without the jump of
        // a re-ignition: still the bridge, unless the current falls.
        if (SlopeT(run.begin, run.end) < -kSignificantSlope_t) {
          resolved.push_back(run);
        } else {
          short_circuit.end = run.end;
        }
        continue;
      }
      const Run tail{Phase::kArc, jump, run.end};
      // The current over the whole bridge up to the jump: the more samples,
      // the surer the rise, and a creeping bridge's current rises all along.
      if (jump > run.begin && SlopeT(short_circuit.begin, jump) > kSignificantSlope_t &&
          !RisesAfter(jump, run.end) && Duration_s(tail) >= options_.min_arc_s) {
        short_circuit.end = jump;  // the bridge held until the voltage jumped
        resolved.push_back(tail);
      } else {
        resolved.push_back(run);
      }
    }
    runs_ = std::move(resolved);
  }

  // Appends `run`, joining it to the last run if they share a phase, so
  // that the runs alternate.
  static void Append(std::vector<Run>& runs, const Run& run) {
    if (!runs.empty() && runs.back().phase == run.phase) {
      runs.back().end = run.end;
    } else {
      runs.push_back(run);
    }
  }

  double Duration_s(const Run& run) const {
    // A run that reaches the log's end is partial and is dropped anyway.
    return run.end < t_.size() ? t_[run.end] - t_[run.begin]
                               : std::numeric_limits<double>::infinity();
  }

  // Relabels the interior runs of `phase` for which `wrong` holds (all
  // judged on the runs as they stood), then joins neighbours that now
  // share a phase.
  template <typename Predicate>
  void Flip(Phase phase, const Predicate& wrong) {
    std::vector<bool> flip(runs_.size(), false);
    for (std::size_t r = 1; r + 1 < runs_.size(); ++r) {
      flip[r] = runs_[r].phase == phase && wrong(runs_[r]);
    }
    for (std::size_t r = 0; r < runs_.size(); ++r) {
      if (flip[r]) {
        runs_[r].phase = runs_[r].phase == Phase::kArc ? Phase::kShortCircuit : Phase::kArc;
      }
    }
    std::vector<Run> joined;
    for (const Run& run : runs_) Append(joined, run);
    runs_ = std::move(joined);
  }

  // The t statistic of the least-squares slope of i over samples
  // [begin, end): slope / standard error. Zero when it cannot be told
  // (fewer than three samples) or when the current is constant.
  double SlopeT(std::size_t begin, std::size_t end) const {
    const std::size_t n = end - begin;
    if (n < 3) return 0;
    double t_mean = 0, i_mean = 0;
    for (std::size_t k = begin; k < end; ++k) {
      t_mean += t_[k] - t_[begin];
      i_mean += i_[k];
    }
    t_mean /= static_cast<double>(n);
    i_mean /= static_cast<double>(n);
    double sxx = 0, sxy = 0, syy = 0;
    for (std::size_t k = begin; k < end; ++k) {
      const double dt = t_[k] - t_[begin] - t_mean;
      const double di = i_[k] - i_mean;
      sxx += dt * dt;
      sxy += dt * di;
      syy += di * di;
    }
    const double slope = sxy / sxx;
    const double rise = slope * (t_[end - 1] - t_[begin]);
    if (std::abs(rise) <= kNegligibleRelativeRise * (std::abs(i_mean) + 1.0)) return 0;
    const double residual = std::max(0.0, syy - slope * sxy);
    const double standard_error = std::sqrt(residual / static_cast<double>(n - 2) / sxx);
    if (standard_error == 0) {
      return slope > 0 ? std::numeric_limits<double>::infinity()
                       : -std::numeric_limits<double>::infinity();
    }
    return slope / standard_error;
  }

  const TimeColumn& t_;
  const SampleColumn& i_;
  const SampleColumn& u_;
  const SegmentationOptions& options_;
  std::vector<Run> runs_;
};

void ValidateOptions(const SegmentationOptions& options) {
  const bool valid = std::isfinite(options.threshold_V) &&
                     std::isfinite(options.hysteresis_V) && options.hysteresis_V >= 0 &&
                     std::isfinite(options.min_short_circuit_s) &&
                     options.min_short_circuit_s >= 0 && std::isfinite(options.min_arc_s) &&
                     options.min_arc_s >= 0;
  if (!valid) {
    throw std::invalid_argument(
        "SegmentationOptions: threshold_V = " + std::to_string(options.threshold_V) +
        ", hysteresis_V = " + std::to_string(options.hysteresis_V) +
        ", min_short_circuit_s = " + std::to_string(options.min_short_circuit_s) +
        ", min_arc_s = " + std::to_string(options.min_arc_s) +
        ": all must be finite, and the last three >= 0");
  }
}

}  // namespace

std::string ThresholdVoltageProblem(double threshold_V) {
  if (std::isfinite(threshold_V) && threshold_V > 0 && threshold_V <= kMaxThreshold_V) {
    return "";
  }
  char text[64];
  std::snprintf(text, sizeof text, "%g", threshold_V);
  char range[64];
  std::snprintf(range, sizeof range, "(0, %g] V", kMaxThreshold_V);
  return std::string("the u_arc threshold must be a finite number of volts in ") + range +
         ", found " + text;
}

std::vector<PhaseSegment> SegmentPhases(const WeldLog& log,
                                        const SegmentationOptions& options) {
  ValidateOptions(options);
  if (!log.has_joint_voltage() || !log.has_current()) {
    throw InputError(log.path + ": phase segmentation needs the arc voltage (u_arc_V) and "
                     "the weld current (i_w_A)");
  }
  if (log.u_arc_V.size() != log.size() || log.i_w_A.size() != log.size()) {
    throw std::invalid_argument(
        "SegmentPhases: " + log.path + " has " + std::to_string(log.size()) + " times, " +
        std::to_string(log.i_w_A.size()) + " currents and " +
        std::to_string(log.u_arc_V.size()) + " voltages");
  }
  return Segmenter(log, options).Segment();
}

}  // namespace gmaw
