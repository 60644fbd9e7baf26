#include "gmaw/log/weld_metrics.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "gmaw/core/errors.h"
#include "gmaw/core/json_file.h"

namespace gmaw {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// INTERFACES.md's definition of the ramp of a phase.
constexpr double kSmoothingWindow_s = 0.1e-3;
constexpr double kRampEndFraction = 0.02;

double Mean(const std::vector<double>& x) {
  if (x.empty()) return kNaN;
  double sum = 0;
  for (double v : x) sum += v;
  return sum / static_cast<double>(x.size());
}

double SampleStandardDeviation(const std::vector<double>& x) {
  if (x.size() < 2) return kNaN;
  const double mean = Mean(x);
  double sum = 0;
  for (double v : x) sum += (v - mean) * (v - mean);
  return std::sqrt(sum / static_cast<double>(x.size() - 1));
}

double RootMeanSquare(const SampleColumn& x, std::size_t begin, std::size_t end) {
  if (end <= begin) return kNaN;
  double sum = 0;
  for (std::size_t k = begin; k < end; ++k) sum += x[k] * x[k];
  return std::sqrt(sum / static_cast<double>(end - begin));
}

double MedianStep_s(const TimeColumn& t) {
  std::vector<double> steps;
  for (std::size_t k = 1; k < t.size(); ++k) steps.push_back(t[k] - t[k - 1]);
  if (steps.empty()) return kNaN;
  const auto middle = steps.begin() + static_cast<std::ptrdiff_t>(steps.size() / 2);
  std::nth_element(steps.begin(), middle, steps.end());
  return *middle;
}

double SlopeOf(const TimeColumn& t, const SampleColumn& y, std::size_t begin,
               std::size_t end) {
  const double n = static_cast<double>(end - begin);
  double t_mean = 0, y_mean = 0;
  for (std::size_t k = begin; k < end; ++k) {
    t_mean += t[k] - t[begin];
    y_mean += y[k];
  }
  t_mean /= n;
  y_mean /= n;
  double sxx = 0, sxy = 0;
  for (std::size_t k = begin; k < end; ++k) {
    const double dt = t[k] - t[begin] - t_mean;
    sxx += dt * dt;
    sxy += dt * (y[k] - y_mean);
  }
  return sxy / sxx;
}

double RampSlope(const WeldLog& log, const PhaseSegment& phase, double sample_time_s) {
  if (phase.size() < 2) return kNaN;
  const SampleColumn& i = log.i_w_A;
  const auto window =
      static_cast<std::size_t>(std::max(1.0, std::round(kSmoothingWindow_s / sample_time_s)));
  const std::size_t half = window / 2;
  // Running sums give the centred average over [k - half, k + half] within
  // the phase.
  std::vector<double> prefix(phase.size() + 1, 0.0);
  for (std::size_t k = 0; k < phase.size(); ++k) prefix[k + 1] = prefix[k] + i[phase.begin + k];
  std::vector<double> smooth(phase.size());
  for (std::size_t k = 0; k < phase.size(); ++k) {
    const std::size_t lo = k >= half ? k - half : 0;
    const std::size_t hi = std::min(phase.size(), k + half + 1);
    smooth[k] = (prefix[hi] - prefix[lo]) / static_cast<double>(hi - lo);
  }
  const auto [low, high] = std::minmax_element(smooth.begin(), smooth.end());
  const double range = *high - *low;
  const bool rising = phase.phase == Phase::kShortCircuit;
  std::size_t stop = 0;
  while (stop + 1 < smooth.size()) {
    const bool reached = rising ? smooth[stop] >= *high - kRampEndFraction * range
                                : smooth[stop] <= *low + kRampEndFraction * range;
    if (reached) break;
    ++stop;
  }
  stop = std::max<std::size_t>(stop, 1);  // a slope needs two samples
  return SlopeOf(log.time_s, i, phase.begin, phase.begin + stop + 1);
}

void CheckLog(const WeldLog& log) {
  if (!log.has_current() || !log.has_joint_voltage()) {
    throw InputError(log.path + ": weld metrics need the weld current (i_w_A) and the arc "
                     "voltage (u_arc_V)");
  }
  if (log.i_w_A.size() != log.size() || log.u_arc_V.size() != log.size()) {
    throw std::invalid_argument("ComputeWeldMetrics: " + log.path +
                                ": columns of different lengths");
  }
}

double SampleTime_s(const WeldLog& log) {
  return log.sample_time_s > 0 ? log.sample_time_s : MedianStep_s(log.time_s);
}

std::string Shortest(double value, int significant = 3) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*g", significant, value);
  return buffer;
}

// Whether a sorted list of sample indices holds one in [begin, end].
bool HoldsIndexIn(const std::vector<std::size_t>& sorted, std::size_t begin, std::size_t end) {
  const auto at = std::lower_bound(sorted.begin(), sorted.end(), begin);
  return at != sorted.end() && *at <= end;
}

double Median(std::vector<double> x) {
  const auto middle = x.begin() + static_cast<std::ptrdiff_t>(x.size() / 2);
  std::nth_element(x.begin(), middle, x.end());
  return *middle;
}

// The median of a column from at most kMedianSamples of its samples,
// evenly spread: a sign test needs no more, and a log of gigabytes is not
// copied whole.
double SubsampledMedian(const SampleColumn& x) {
  constexpr std::size_t kMedianSamples = std::size_t{1} << 20;
  const std::size_t stride = std::max<std::size_t>(1, x.size() / kMedianSamples);
  std::vector<double> subsample;
  subsample.reserve(x.size() / stride + 1);
  for (std::size_t k = 0; k < x.size(); k += stride) subsample.push_back(x[k]);
  return Median(std::move(subsample));
}

void WarnOfGaps(const WeldLog& log, double sample_time_s, WeldMetrics& m) {
  if (log.gaps.empty()) return;
  m.sampling_gaps = log.gaps.size();
  for (const SamplingGap& gap : log.gaps) {
    m.longest_gap_ms = std::max(m.longest_gap_ms, gap.duration_s * 1e3);
  }
  m.warnings.push_back(
      {"sampling_gaps",
       log.path + ": " + std::to_string(m.sampling_gaps) + " gap(s) in the time column, the " +
           "longest " + Shortest(m.longest_gap_ms) + " ms (the sample time is " +
           Shortest(sample_time_s * 1e6) + " us); " + std::to_string(m.phases_excluded) +
           " phase(s) overlapping a gap left out of the per-phase measures (a phase may hide "
           "in a gap)",
       false});
}

void WarnOfSaturation(const WeldLog& log, WeldMetrics& m) {
  const auto clip_level = [](const SampleColumn& x, const std::vector<std::size_t>& at) {
    return Shortest(x[at.front()], 6);
  };
  if (!log.current_saturated.empty()) {
    m.current_saturated_samples = log.current_saturated.size();
    const bool refuses = static_cast<double>(m.current_clipped_cycles) >
                         kMaxClippedCycleFraction * static_cast<double>(m.cycles);
    m.warnings.push_back(
        {"current_saturated",
         log.path + ": " + std::to_string(m.current_saturated_samples) +
             " sample(s) of the weld current sit at " +
             clip_level(log.i_w_A, log.current_saturated) +
             " A, a flat top the reader takes for the ADC's full scale; " +
             std::to_string(m.current_clipped_cycles) + " of " + std::to_string(m.cycles) +
             " cycle(s) have their peak there, so i_peak_mean_A and the dI/dt are the clip's, "
             "not the weld's" +
             (refuses ? ": more than " + Shortest(100 * kMaxClippedCycleFraction) +
                            " % of the cycles are clipped, the peaks and ramps cannot be "
                            "trusted (measure with a current range above the weld's peak)"
                      : ""),
         refuses});
  }
  if (!log.voltage_saturated.empty()) {
    m.voltage_saturated_samples = log.voltage_saturated.size();
    m.warnings.push_back(
        {"voltage_saturated",
         log.path + ": " + std::to_string(m.voltage_saturated_samples) +
             " sample(s) of the arc voltage sit at " +
             clip_level(log.u_arc_V, log.voltage_saturated) +
             " V, a flat top the reader takes for the ADC's full scale; u_peak_mean_V is the "
             "clip's where a cycle holds one",
         false});
  }
}

// A weld current is positive and rises in the short circuit, where the
// joint voltage is low; a reversed sensor gives the opposite.
void WarnOfInvertedCurrent(const WeldLog& log, const std::vector<double>& sc_slopes,
                           const std::vector<double>& arc_slopes, WeldMetrics& m) {
  const double median_A = SubsampledMedian(log.i_w_A);
  std::string evidence;
  if (median_A < -kInvertedMedianCurrent_A) {
    evidence = "its median is " + Shortest(median_A) + " A, and a weld current is positive";
  } else if (sc_slopes.size() >= kMinPhasesForRampSign &&
             arc_slopes.size() >= kMinPhasesForRampSign && Mean(sc_slopes) < 0 &&
             Mean(arc_slopes) > 0) {
    evidence = "it falls in the short circuits (" + Shortest(Mean(sc_slopes) * 1e-3) +
               " A/ms) and rises in the arcs (+" + Shortest(Mean(arc_slopes) * 1e-3) +
               " A/ms), where a weld's rises while the joint voltage is low";
  }
  if (evidence.empty()) return;
  m.warnings.push_back({"current_inverted",
                        log.path + ": the current channel looks inverted (a sensor wired "
                                   "backwards, or a negative scale): " +
                            evidence + "; fix the sensor, or negate the column",
                        true});
}

std::string FormatNumber(double value, int decimals) {
  if (!std::isfinite(value)) return "-";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, value);
  return buffer;
}

}  // namespace

double PhaseRampSlope_A_per_s(const WeldLog& log, const PhaseSegment& phase) {
  CheckLog(log);
  if (phase.end > log.size() || phase.begin > phase.end) {
    throw std::invalid_argument("PhaseRampSlope_A_per_s: phase [" + std::to_string(phase.begin) +
                                ", " + std::to_string(phase.end) + ") outside the log's " +
                                std::to_string(log.size()) + " samples");
  }
  return RampSlope(log, phase, SampleTime_s(log));
}

WeldMetrics ComputeWeldMetrics(const WeldLog& log, const SegmentationOptions& options) {
  return ComputeWeldMetrics(log, SegmentPhases(log, options));
}

WeldMetrics ComputeWeldMetrics(const WeldLog& log, const std::vector<PhaseSegment>& phases) {
  CheckLog(log);
  WeldMetrics m;
  m.path = log.path;
  m.samples = log.size();
  const double sample_time_s = SampleTime_s(log);
  m.rate_Hz = log.rate_Hz > 0 ? log.rate_Hz : 1.0 / sample_time_s;

  // The sample after each gap; a phase [begin, end) whose begin..end
  // holds one starts, ends or runs across the hole.
  std::vector<std::size_t> after_gap;
  for (const SamplingGap& gap : log.gaps) after_gap.push_back(gap.index);
  std::sort(after_gap.begin(), after_gap.end());
  std::vector<bool> excluded(phases.size(), false);

  std::vector<double> sc_slopes, arc_slopes, sc_ms, arc_ms;
  for (std::size_t p = 0; p < phases.size(); ++p) {
    const PhaseSegment& phase = phases[p];
    if (phase.end > log.size() || phase.begin >= phase.end ||
        (p > 0 && phase.begin < phases[p - 1].end)) {
      throw std::invalid_argument("ComputeWeldMetrics: phase " + std::to_string(p) +
                                  " is out of order or outside the log");
    }
    if (HoldsIndexIn(after_gap, phase.begin, phase.end)) {
      excluded[p] = true;
      ++m.phases_excluded;
      continue;
    }
    const bool sc = phase.phase == Phase::kShortCircuit;
    const double slope = RampSlope(log, phase, sample_time_s);
    if (std::isfinite(slope)) (sc ? sc_slopes : arc_slopes).push_back(slope);
    (sc ? sc_ms : arc_ms).push_back(phase.duration_s() * 1e3);
  }
  m.short_circuits = sc_ms.size();
  m.arcs = arc_ms.size();
  m.didt_sc_A_per_ms = Mean(sc_slopes) * 1e-3;
  m.didt_arc_A_per_ms = std::abs(Mean(arc_slopes)) * 1e-3;
  const std::size_t begin = phases.empty() ? 0 : phases.front().begin;
  const std::size_t end = phases.empty() ? 0 : phases.back().end;
  m.i_rms_A = RootMeanSquare(log.i_w_A, begin, end);
  m.u_rms_V = RootMeanSquare(log.u_arc_V, begin, end);

  std::vector<double> i_peaks, u_peaks;
  double cycles_s = 0;
  for (std::size_t p = 0; p + 1 < phases.size(); ++p) {
    if (phases[p].phase != Phase::kArc || phases[p + 1].phase != Phase::kShortCircuit) continue;
    if (excluded[p] || excluded[p + 1]) continue;
    const auto from = static_cast<std::ptrdiff_t>(phases[p].begin);
    const auto to = static_cast<std::ptrdiff_t>(phases[p + 1].end);
    if (HoldsIndexIn(log.current_saturated, phases[p].begin, phases[p + 1].end - 1)) {
      ++m.current_clipped_cycles;
    }
    i_peaks.push_back(*std::max_element(log.i_w_A.begin() + from, log.i_w_A.begin() + to));
    u_peaks.push_back(*std::max_element(log.u_arc_V.begin() + from, log.u_arc_V.begin() + to));
    cycles_s += phases[p + 1].end_s - phases[p].start_s;
  }
  m.cycles = i_peaks.size();
  m.i_peak_mean_A = Mean(i_peaks);
  m.u_peak_mean_V = Mean(u_peaks);
  m.sc_rate_per_s = m.cycles > 0 ? static_cast<double>(m.cycles) / cycles_s : kNaN;
  m.t_arc_mean_ms = Mean(arc_ms);
  m.t_arc_sd_ms = SampleStandardDeviation(arc_ms);
  m.t_sc_mean_ms = Mean(sc_ms);
  m.t_sc_sd_ms = SampleStandardDeviation(sc_ms);
  m.ivcc = m.t_sc_sd_ms / m.t_sc_mean_ms + m.t_arc_sd_ms / m.t_arc_mean_ms;
  WarnOfInvertedCurrent(log, sc_slopes, arc_slopes, m);
  WarnOfSaturation(log, m);
  WarnOfGaps(log, sample_time_s, m);
  return m;
}

void RefuseUntrustworthyMeasures(const WeldMetrics& metrics) {
  for (const WeldMetricsWarning& warning : metrics.warnings) {
    if (warning.refuses_log) throw InputError(warning.message);
  }
}

std::vector<WeldMetrics> MeasureWeldLogs(const std::vector<std::string>& paths,
                                         const LogReadOptions& read,
                                         const SegmentationOptions& segmentation) {
  std::vector<WeldMetrics> metrics;
  LogReadOptions measuring = read;
  measuring.keep_source_voltage = false;  // the measures are of i_W and u_arc only
  for (const std::string& path : paths) {
    metrics.push_back(ComputeWeldMetrics(ReadWeldLog(path, measuring), segmentation));
    RefuseUntrustworthyMeasures(metrics.back());
  }
  return metrics;
}

nlohmann::ordered_json WeldMetricsToJson(const WeldMetrics& m) {
  nlohmann::ordered_json json;
  json["path"] = m.path;
  json["samples"] = m.samples;
  json["rate_Hz"] = JsonNumber(m.rate_Hz);
  json["short_circuits"] = m.short_circuits;
  json["arcs"] = m.arcs;
  json["didt_sc_A_per_ms"] = JsonNumber(m.didt_sc_A_per_ms);
  json["didt_arc_A_per_ms"] = JsonNumber(m.didt_arc_A_per_ms);
  json["i_rms_A"] = JsonNumber(m.i_rms_A);
  json["u_rms_V"] = JsonNumber(m.u_rms_V);
  json["i_peak_mean_A"] = JsonNumber(m.i_peak_mean_A);
  json["u_peak_mean_V"] = JsonNumber(m.u_peak_mean_V);
  json["t_arc_mean_ms"] = JsonNumber(m.t_arc_mean_ms);
  json["t_arc_sd_ms"] = JsonNumber(m.t_arc_sd_ms);
  json["t_sc_mean_ms"] = JsonNumber(m.t_sc_mean_ms);
  json["t_sc_sd_ms"] = JsonNumber(m.t_sc_sd_ms);
  json["sc_rate_per_s"] = JsonNumber(m.sc_rate_per_s);
  json["ivcc"] = JsonNumber(m.ivcc);
  json["cycles"] = m.cycles;
  json["phases_excluded"] = m.phases_excluded;
  json["warnings"] = nlohmann::ordered_json::array();
  for (const WeldMetricsWarning& warning : m.warnings) {
    json["warnings"].push_back({{"kind", warning.kind}, {"message", warning.message}});
  }
  return json;
}

nlohmann::ordered_json WeldMetricsReportJson(const std::vector<WeldMetrics>& logs,
                                             const SegmentationOptions& options) {
  nlohmann::ordered_json report;
  report["schema"] = "gmaw-metrics/1";
  report["threshold_V"] = options.threshold_V;
  report["hysteresis_V"] = options.hysteresis_V;
  report["logs"] = nlohmann::ordered_json::array();
  for (const WeldMetrics& m : logs) report["logs"].push_back(WeldMetricsToJson(m));
  return report;
}

std::string FormatWeldMetricsTable(const std::vector<WeldMetrics>& logs) {
  struct Row {
    const char* label;
    const char* unit;
    int decimals;
    double (*value)(const WeldMetrics&);
  };
  // The paper's tables' rows in their order, then what they leave implicit.
  static const Row kRows[] = {
      {"dI/dt short circuit", "A/ms", 1, [](const WeldMetrics& m) { return m.didt_sc_A_per_ms; }},
      {"dI/dt arc", "A/ms", 1, [](const WeldMetrics& m) { return m.didt_arc_A_per_ms; }},
      {"I rms", "A", 1, [](const WeldMetrics& m) { return m.i_rms_A; }},
      {"U rms", "V", 1, [](const WeldMetrics& m) { return m.u_rms_V; }},
      {"I peak, mean", "A", 1, [](const WeldMetrics& m) { return m.i_peak_mean_A; }},
      {"U peak, mean", "V", 1, [](const WeldMetrics& m) { return m.u_peak_mean_V; }},
      {"arc time, mean", "ms", 2, [](const WeldMetrics& m) { return m.t_arc_mean_ms; }},
      {"arc time, sd", "ms", 2, [](const WeldMetrics& m) { return m.t_arc_sd_ms; }},
      {"short-circuit time, mean", "ms", 2, [](const WeldMetrics& m) { return m.t_sc_mean_ms; }},
      {"short-circuit time, sd", "ms", 2, [](const WeldMetrics& m) { return m.t_sc_sd_ms; }},
      {"short circuits per second", "1/s", 1, [](const WeldMetrics& m) { return m.sc_rate_per_s; }},
      {"IVcc", "", 3, [](const WeldMetrics& m) { return m.ivcc; }},
      {"cycles", "", 0, [](const WeldMetrics& m) { return static_cast<double>(m.cycles); }},
      {"sample rate", "kHz", 1, [](const WeldMetrics& m) { return m.rate_Hz * 1e-3; }},
  };
  std::vector<std::vector<std::string>> cells;  // [row][column], column 0 the label
  std::vector<std::string> header = {""};
  for (const WeldMetrics& m : logs) header.push_back(m.path);
  cells.push_back(header);
  for (const Row& row : kRows) {
    std::vector<std::string> line = {std::string(row.label) +
                                     (row.unit[0] != '\0' ? std::string(" [") + row.unit + "]" : "")};
    for (const WeldMetrics& m : logs) line.push_back(FormatNumber(row.value(m), row.decimals));
    cells.push_back(line);
  }
  std::vector<std::size_t> width(header.size(), 0);
  for (const auto& line : cells) {
    for (std::size_t c = 0; c < line.size(); ++c) width[c] = std::max(width[c], line[c].size());
  }
  std::string table;
  for (const auto& line : cells) {
    std::string text = line[0] + std::string(width[0] - line[0].size(), ' ');
    for (std::size_t c = 1; c < line.size(); ++c) {
      text += "  " + std::string(width[c] - line[c].size(), ' ') + line[c];  // numbers right
    }
    while (!text.empty() && text.back() == ' ') text.pop_back();
    table += text + "\n";
  }
  return table;
}

}  // namespace gmaw
