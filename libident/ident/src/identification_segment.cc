#include "gmaw/ident/identification_segment.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>

#include "gmaw/core/errors.h"
#include "ident_segment_recursion.h"

namespace gmaw {
namespace {

// Steps closer than this fraction of a log's median step are one step: a
// timestamp printed with a few digits jitters at that level, and a step
// off by 1e-4 moves the predicted current by less than 1e-4 of its change
// over the step.
constexpr double kStepQuantum = 1e-4;
// Fraction of a step by which a timestamp may be rounded.
constexpr double kEdgeTolerance = 1e-3;
// Fewer usable current samples than this and the segment says nothing
// beyond its own initial current.
constexpr std::size_t kMinSegmentSamples = 3;

class StepTable {
 public:
  explicit StepTable(double quantum_s) : quantum_s_(quantum_s) {}

  std::uint16_t Index(double step_s) {
    // Evenly sampled logs repeat one step: a step well inside the last
    // one's rounding interval has its key, without the division and the
    // rounding (the margin is far above their rounding errors).
    if (last_low_s_ < step_s && step_s < last_high_s_) return last_index_;
    const long long key = std::llround(step_s / quantum_s_);
    if (steps_.empty() || key != last_key_) {
      last_key_ = key;
      last_index_ = Lookup(key);
    }
    constexpr double kMargin = 1e-6;  // of a quantum
    last_low_s_ = (static_cast<double>(key) - 0.5 + kMargin) * quantum_s_;
    last_high_s_ = (static_cast<double>(key) + 0.5 - kMargin) * quantum_s_;
    return last_index_;
  }
  std::vector<double> steps() && { return std::move(steps_); }

 private:
  std::uint16_t Lookup(long long key) {
    const auto found = index_.find(key);
    if (found != index_.end()) return found->second;
    if (steps_.size() > std::numeric_limits<std::uint16_t>::max()) {
      throw InputError("the sampling is too irregular to identify from: over " +
                       std::to_string(steps_.size()) +
                       " distinct sample steps");
    }
    const auto index = static_cast<std::uint16_t>(steps_.size());
    steps_.push_back(static_cast<double>(key) * quantum_s_);
    index_.emplace(key, index);
    return index;
  }

  double quantum_s_;
  long long last_key_ = 0;
  std::uint16_t last_index_ = 0;
  // The steps, in seconds, that certainly round to last_key_; none at first.
  double last_low_s_ = 0;
  double last_high_s_ = 0;
  std::vector<double> steps_;
  std::map<long long, std::uint16_t> index_;
};

// The median sample step: the reader's measure, or, for a log made in
// memory (by the simulator, say), measured here.
double MedianStep(const WeldLog& log) {
  if (log.sample_time_s > 0) return log.sample_time_s;
  if (log.size() < 2) return 0.0;
  std::vector<double> steps(log.size() - 1);
  for (std::size_t k = 0; k + 1 < log.size(); ++k) steps[k] = log.time_s[k + 1] - log.time_s[k];
  const auto middle = steps.begin() + static_cast<std::ptrdiff_t>(steps.size() / 2);
  std::nth_element(steps.begin(), middle, steps.end());
  return *middle;
}

// A step over this many median steps is a gap (as the reader flags them).
constexpr double kGapFactor = 1.5;

bool HasGap(const WeldLog& log, const PhaseSegment& segment, double median_s) {
  // A gap before the first sample hides the switching instant as well.
  for (std::size_t n = segment.begin; n < segment.end; ++n) {
    if (log.time_s[n] - log.time_s[n - 1] > kGapFactor * median_s) return true;
  }
  return false;
}

}  // namespace

std::size_t IdentificationData::current_samples() const {
  std::size_t count = 0;
  for (const auto& segment : segments) {
    for (const std::uint8_t use : segment.use) count += (use & kUseCurrent) != 0;
  }
  return count;
}

std::size_t IdentificationData::voltage_samples() const {
  std::size_t count = 0;
  for (const auto& segment : segments) {
    for (const std::uint8_t use : segment.use) count += (use & kUseVoltage) != 0;
  }
  return count;
}

IdentificationData PrepareIdentificationData(
    std::span<const WeldLog> logs,
    std::span<const std::vector<PhaseSegment>> segments, Phase phase,
    const IdentificationOptions& options) {
  if (logs.size() != segments.size()) {
    throw std::invalid_argument(
        "PrepareIdentificationData: " + std::to_string(logs.size()) +
        " logs but " + std::to_string(segments.size()) + " segment lists");
  }
  double min_step_s = std::numeric_limits<double>::infinity();
  std::vector<double> median_s;
  for (const WeldLog& log : logs) {
    if (!log.has_source_voltage() || !log.has_current() ||
        !log.has_joint_voltage()) {
      throw std::invalid_argument("PrepareIdentificationData: " + log.path +
                                  " lacks E_W, current or joint voltage");
    }
    median_s.push_back(MedianStep(log));
    if (median_s.back() > 0) min_step_s = std::min(min_step_s, median_s.back());
  }
  IdentificationData data;
  data.phase = phase;
  if (!std::isfinite(min_step_s)) return data;
  StepTable table(kStepQuantum * min_step_s);
  IdentificationExclusions& excluded = data.exclusions;

  for (std::size_t k = 0; k < logs.size(); ++k) {
    const WeldLog& log = logs[k];
    const std::vector<bool> current_full = SampleFlags(log.size(), log.current_saturated);
    const std::vector<bool> voltage_full = SampleFlags(log.size(), log.voltage_saturated);
    for (const PhaseSegment& phase_segment : segments[k]) {
      if (phase_segment.phase != phase) continue;
      if (phase_segment.begin == 0 || phase_segment.end > log.size() ||
          phase_segment.size() < 2) {
        ++excluded.segments_too_short;
        continue;
      }
      if (HasGap(log, phase_segment, median_s[k])) {
        ++excluded.segments_with_gap;
        continue;
      }
      IdentificationSegment segment;
      segment.log_index = k;
      segment.begin = phase_segment.begin;
      segment.start_s = log.time_s[phase_segment.begin];
      const std::size_t b = phase_segment.begin;
      const std::size_t e = phase_segment.end;
      segment.e_w_V = log.e_w_V.span().subspan(b, e - b);
      segment.i_w_A = log.i_w_A.span().subspan(b, e - b);
      segment.u_arc_V = log.u_arc_V.span().subspan(b, e - b);
      // The switch lies somewhere in the step before the first sample;
      // halfway is its expected instant.
      segment.pre_e_w_V = log.e_w_V[b - 1];
      segment.pre_step_index = table.Index(0.5 * (log.time_s[b] - log.time_s[b - 1]));
      segment.uniform_step_index = table.Index(log.time_s[b + 1] - log.time_s[b]);
      for (std::size_t n = b + 1; n + 1 < e; ++n) {
        const std::uint16_t index = table.Index(log.time_s[n + 1] - log.time_s[n]);
        if (segment.step_index.empty() && index != segment.uniform_step_index) {
          segment.step_index.assign(n - b, segment.uniform_step_index);
        }
        if (!segment.step_index.empty()) segment.step_index.push_back(index);
      }
      segment.use.assign(e - b, kUseCurrent | kUseVoltage);
      const double t_first = log.time_s[b];
      const double t_last = log.time_s[e - 1];
      // A sample exactly at the exclusion's edge stays in, whatever the
      // rounding of its timestamp (a log in ms converted to s, say).
      const double edge_s = kEdgeTolerance * median_s[k];
      std::size_t usable = 0;
      for (std::size_t n = b; n < e; ++n) {
        std::uint8_t& use = segment.use[n - b];
        if (log.time_s[n] - t_first < options.exclude_after_switch_s - edge_s) {
          use = 0;
          ++excluded.samples_after_switch;
          continue;
        }
        if (t_last - log.time_s[n] < options.exclude_before_switch_s - edge_s) {
          use = 0;
          ++excluded.samples_before_switch;
          continue;
        }
        if (current_full[n]) {
          use &= static_cast<std::uint8_t>(~kUseCurrent);
          ++excluded.samples_current_full_scale;
        }
        if (voltage_full[n]) {
          use &= static_cast<std::uint8_t>(~kUseVoltage);
          ++excluded.samples_voltage_full_scale;
        }
        usable += (use & kUseCurrent) != 0;
      }
      if (usable < kMinSegmentSamples) {
        ++excluded.segments_too_short;
        continue;
      }
      data.segments.push_back(std::move(segment));
    }
  }
  data.steps_s = std::move(table).steps();
  return data;
}

std::vector<DiscretePhaseSensitivity> DiscretiseSteps(
    const CircuitModel& model, Phase phase, const std::vector<double>& steps_s) {
  std::vector<DiscretePhaseSensitivity> table;
  table.reserve(steps_s.size());
  for (const double step_s : steps_s) {
    table.push_back(DiscretisePhaseWithSensitivity(model, phase, step_s));
  }
  return table;
}

void PredictSegment(const CircuitModel& model, Phase phase,
                    const std::vector<DiscretePhaseSensitivity>& steps,
                    const IdentificationSegment& segment, double i0_A,
                    bool with_derivatives, SegmentPrediction* prediction) {
  const std::size_t n = segment.size();
  const int p = PhaseParameterCount(phase);
  prediction->current_A.resize(n);
  prediction->voltage_V.resize(n);
  const auto store = [&](std::size_t k, const ident_internal::SamplePrediction& s) {
    prediction->current_A[k] = s.current_A;
    prediction->voltage_V[k] = s.voltage_V;
    if (!with_derivatives) return;
    for (int j = 0; j < p; ++j) {
      prediction->current_d_theta[k * p + j] = s.current_d_theta[j];
      prediction->voltage_d_theta[k * p + j] = s.voltage_d_theta[j];
    }
    prediction->current_d_i0[k] = s.current_d_i0;
    prediction->voltage_d_i0[k] = s.voltage_d_i0;
  };
  if (with_derivatives) {
    prediction->current_d_theta.resize(n * p);
    prediction->voltage_d_theta.resize(n * p);
    prediction->current_d_i0.resize(n);
    prediction->voltage_d_i0.resize(n);
    ident_internal::RunSegmentRecursion<ident_internal::Derivatives::kAll>(model, phase, steps.data(),
                                              segment, i0_A, store);
  } else {
    ident_internal::RunSegmentRecursion<ident_internal::Derivatives::kNone>(model, phase, steps.data(),
                                               segment, i0_A, store);
  }
}

}  // namespace gmaw
