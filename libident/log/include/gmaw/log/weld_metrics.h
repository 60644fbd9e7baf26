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

#include <cstddef>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "gmaw/log/phase_segmentation.h"
#include "gmaw/log/weld_log.h"

namespace gmaw {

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
};

// The measures of one log, segmented with `options`. Throws InputError if
// the log lacks current or joint voltage.
WeldMetrics ComputeWeldMetrics(const WeldLog& log,
                               const SegmentationOptions& options = {});
// The same from phases already found (complete, alternating, in order).
WeldMetrics ComputeWeldMetrics(const WeldLog& log,
                               const std::vector<PhaseSegment>& phases);

// Reads each log (ReadWeldLog with `read`) and measures it; what
// gmaw-metrics does. Throws InputError naming the file of a bad log.
std::vector<WeldMetrics> MeasureWeldLogs(const std::vector<std::string>& paths,
                                         const LogReadOptions& read,
                                         const SegmentationOptions& segmentation);

// dI/dt of one phase as defined above, in A/s (signed); NaN for a phase of
// fewer than two samples.
double PhaseRampSlope_A_per_s(const WeldLog& log, const PhaseSegment& phase);

// One log's measures: "path", "samples", "rate_Hz", "short_circuits",
// "arcs", then the keys of INTERFACES.md in its order; NaN as null.
nlohmann::ordered_json WeldMetricsToJson(const WeldMetrics& metrics);

// gmaw-metrics --json: { "schema": "gmaw-metrics/1", "threshold_V": ...,
// "hysteresis_V": ..., "logs": [ WeldMetricsToJson of each ] }.
nlohmann::ordered_json WeldMetricsReportJson(const std::vector<WeldMetrics>& logs,
                                             const SegmentationOptions& options);

// The plain table for people: one row per measure, one column per log
// (as the paper's tables 7 and 9 set them side by side).
std::string FormatWeldMetricsTable(const std::vector<WeldMetrics>& logs);

}  // namespace gmaw
