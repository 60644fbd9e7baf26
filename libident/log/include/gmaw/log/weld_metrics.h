#pragma once
// The paper's performance measures of a weld (its tables 7 and 9), from a
// log's time, weld current i and joint voltage u_arc (no E_W needed), with
// the keys and definitions of ../INTERFACES.md ("weld metrics"):
//
//   dI/dt of a phase: the least-squares slope of the raw i over the samples
//     from the phase's first one to the first sample k* at which
//     i_s, i smoothed by a centred moving average over 0.1 ms (truncated
//     at the phase's ends), comes within 2 % of the phase's range of i_s
//     of its extreme:
//       short circuit:  i_s[k*] >= max i_s - 0.02 (max i_s - min i_s)
//       arc:            i_s[k*] <= min i_s + 0.02 (max i_s - min i_s)
//     i.e. the ramp, without a hold or a flat tail. The figure is the mean
//     over the phases (for the arc, the magnitude of that mean).
//   i_rms, u_rms: sqrt(mean of the squares) over the samples of the
//     complete phases (from the first one's start to the last one's end).
//   cycle: a complete arc and the short circuit that follows it;
//     i_peak_mean, u_peak_mean: the mean over the cycles of each cycle's
//     maximum; sc_rate_per_s = cycles / (sum of the cycles' durations).
//   t_arc, t_sc: the durations of the complete phases; mean and sample
//     standard deviation (n - 1; the paper's "D.P.").
//   IVcc = sd(t_sc) / mean(t_sc) + sd(t_arc) / mean(t_arc).
// Partial phases at the log's ends are left out (SegmentPhases drops
// them). A measure that a log cannot give (no complete cycle, one phase
// only for a standard deviation) is NaN, written null in JSON and "-" in
// the table.
//
// What the reader flags is never measured as if it were the weld (each
// comes back as a WeldMetricsWarning; gmaw-metrics prints it on stderr and
// writes it in the JSON):
//   sampling gaps (WeldLog::gaps): a phase that overlaps a gap, i.e. whose
//     samples [begin, end] hold the sample after a gap, has an unknown
//     start or end or hides a phase inside the hole; it is left out of the
//     per-phase measures (dI/dt, durations, IVcc) and so is a cycle that
//     holds it; RMS values keep every sample. Kind "sampling_gaps".
//   ADC saturation (WeldLog::current_saturated, voltage_saturated): a
//     cycle that holds a flagged sample has the clip level for its peak.
//     Kinds "current_saturated", "voltage_saturated". When more than
//     kMaxClippedCycleFraction of the cycles have a clipped current, the
//     mean peak and the dI/dt (the arc's ramp starts from the peak) cannot
//     be trusted: the warning is `refuses_log`.
//   an inverted current channel (a sensor wired backwards): a weld current
//     is positive, and rises in the short circuit, where the joint voltage
//     is low. The log's median current below -kInvertedMedianCurrent_A, or,
//     with kMinPhasesForRampSign short circuits and arcs, a current that
//     falls in the short circuits (mean dI/dt < 0) and rises in the arcs,
//     refuses the log. Kind "current_inverted".

#include <cstddef>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "gmaw/log/phase_segmentation.h"
#include "gmaw/log/weld_log.h"

namespace gmaw {

// The fraction of cycles whose current peak may sit at ADC full scale
// before the peaks and ramps are refused: one cycle in ten biases the mean
// peak by a tenth of how far the clipped peaks went over full scale, which
// no log tells.
inline constexpr double kMaxClippedCycleFraction = 0.10;
// A median current this far below zero is no DC weld's: the sensor is
// reversed (a current sensor's offset at rest is a few ampere).
inline constexpr double kInvertedMedianCurrent_A = 10.0;
// The ramps' signs are read from this many short circuits and arcs at least.
inline constexpr std::size_t kMinPhasesForRampSign = 3;

// Something in the log that the measures must be read with, or without.
struct WeldMetricsWarning {
  std::string kind;     // "sampling_gaps", "current_saturated", "voltage_saturated",
                        // "current_inverted"
  std::string message;  // for people; names the log
  bool refuses_log = false;  // the measures must not be used (gmaw-metrics exits 2)
};

struct WeldMetrics {
  std::string path;          // the log's
  std::size_t samples = 0;
  double rate_Hz = 0;
  std::size_t short_circuits = 0;  // complete ones
  std::size_t arcs = 0;            // complete ones

  double didt_sc_A_per_ms = 0;
  double didt_arc_A_per_ms = 0;  // magnitude
  double i_rms_A = 0;
  double u_rms_V = 0;
  double i_peak_mean_A = 0;
  double u_peak_mean_V = 0;
  double t_arc_mean_ms = 0;
  double t_arc_sd_ms = 0;
  double t_sc_mean_ms = 0;
  double t_sc_sd_ms = 0;
  double sc_rate_per_s = 0;
  double ivcc = 0;
  std::size_t cycles = 0;

  // What the reader flagged and what the measures made of it.
  std::size_t sampling_gaps = 0;
  double longest_gap_ms = 0;
  std::size_t phases_excluded = 0;  // complete phases overlapping a gap, left out
  std::size_t current_saturated_samples = 0;
  std::size_t voltage_saturated_samples = 0;
  std::size_t current_clipped_cycles = 0;  // of the cycles measured
  std::vector<WeldMetricsWarning> warnings;
};

// The measures of one log, segmented with `options`. Throws InputError if
// the log lacks current or joint voltage.
WeldMetrics ComputeWeldMetrics(const WeldLog& log,
                               const SegmentationOptions& options = {});
// The same from phases already found (complete, alternating, in order).
WeldMetrics ComputeWeldMetrics(const WeldLog& log,
                               const std::vector<PhaseSegment>& phases);

// Throws InputError with the message of the first warning of `metrics`
// that refuses its log (an inverted current, too many clipped cycles).
void RefuseUntrustworthyMeasures(const WeldMetrics& metrics);

// Reads each log (ReadWeldLog with `read`) and measures it; what
// gmaw-metrics does. Throws InputError naming the file of a bad log, and
// of a log whose measures cannot be trusted (RefuseUntrustworthyMeasures).
std::vector<WeldMetrics> MeasureWeldLogs(const std::vector<std::string>& paths,
                                         const LogReadOptions& read,
                                         const SegmentationOptions& segmentation);

// dI/dt of one phase as defined above, in A/s (signed); NaN for a phase of
// fewer than two samples.
double PhaseRampSlope_A_per_s(const WeldLog& log, const PhaseSegment& phase);

// One log's measures: "path", "samples", "rate_Hz", "short_circuits",
// "arcs", then the keys of INTERFACES.md in its order, then
// "phases_excluded" and "warnings" ([{"kind", "message"}]); NaN as null.
nlohmann::ordered_json WeldMetricsToJson(const WeldMetrics& metrics);

// gmaw-metrics --json: { "schema": "gmaw-metrics/1", "threshold_V": ...,
// "hysteresis_V": ..., "logs": [ WeldMetricsToJson of each ] }.
nlohmann::ordered_json WeldMetricsReportJson(const std::vector<WeldMetrics>& logs,
                                             const SegmentationOptions& options);

// The plain table for people: one row per measure, one column per log
// (as the paper's tables 7 and 9 set them side by side).
std::string FormatWeldMetricsTable(const std::vector<WeldMetrics>& logs);

}  // namespace gmaw
