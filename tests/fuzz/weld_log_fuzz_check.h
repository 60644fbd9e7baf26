#pragma once
// The promises of the weld-log reader that the fuzzer and the regression
// test hold it to, on any bytes at all: it either refuses the input with
// an InputError that names the file, or returns a log that is whole
// (columns of one length, at least two samples, time increasing, every
// value finite, flags inside the log), that writes and reads back to the
// same numbers, and that segmentation and the weld metrics take without
// throwing anything but InputError; and read in small pieces of varying
// size (WeldLogStreamReader, as ReadWeldLog streams a file) it gives the
// same log or the same error as read whole.

#include <cmath>
#include <algorithm>
#include <limits>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "gmaw/core/errors.h"
#include "gmaw/log/phase_segmentation.h"
#include "gmaw/log/weld_log.h"
#include "gmaw/log/weld_metrics.h"

namespace gmaw::fuzz {

inline const char* kFuzzLogName = "fuzz.csv";

inline std::string CheckReadLog(const WeldLog& log) {
  const std::size_t n = log.size();
  if (n < 2) return "a log of fewer than two samples was returned";
  for (const SampleColumn* column : {&log.e_w_V, &log.i_w_A, &log.u_arc_V}) {
    if (!column->empty() && column->size() != n) return "columns of different lengths";
    for (double value : *column) {
      if (!std::isfinite(value)) return "a value that is not finite was returned";
    }
  }
  for (std::size_t k = 0; k < n; ++k) {
    if (!std::isfinite(log.time_s[k])) return "a time that is not finite was returned";
    if (k > 0 && !(log.time_s[k] > log.time_s[k - 1])) return "time does not increase";
  }
  if (!(log.sample_time_s > 0) || !std::isfinite(log.rate_Hz)) return "no sample time";
  for (const SamplingGap& gap : log.gaps) {
    if (gap.index == 0 || gap.index >= n) return "a gap outside the log";
  }
  for (const auto* flags : {&log.current_saturated, &log.voltage_saturated}) {
    for (std::size_t k = 0; k < flags->size(); ++k) {
      if ((*flags)[k] >= n || (k > 0 && (*flags)[k] <= (*flags)[k - 1])) {
        return "saturation flags out of order or outside the log";
      }
    }
  }
  return "";
}

// Times as the writer keeps them: within TimeColumn::kTimeResolution of
// the shorter step beside each.
inline bool SameTimes(const TimeColumn& a, const TimeColumn& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t k = 0; k < a.size(); ++k) {
    double step_s = std::numeric_limits<double>::infinity();
    if (k + 1 < a.size()) step_s = a[k + 1] - a[k];
    if (k > 0) step_s = std::min(step_s, a[k] - a[k - 1]);
    if (!(std::abs(a[k] - b[k]) <= TimeColumn::kTimeResolution * step_s)) return false;
  }
  return true;
}

inline std::string CheckRoundTrip(WeldLog log) {
  log.metadata.clear();  // free text, which the writer may rightly refuse
  const WeldLog again = ParseWeldLog(FormatWeldLog(log), kFuzzLogName);
  if (!SameTimes(again.time_s, log.time_s) || again.e_w_V != log.e_w_V || again.i_w_A != log.i_w_A ||
      again.u_arc_V != log.u_arc_V) {
    return "the log does not read back to the same numbers";
  }
  return "";
}

inline std::string CheckPhases(const WeldLog& log) {
  if (!log.has_current() || !log.has_joint_voltage()) return "";
  const std::vector<PhaseSegment> phases = SegmentPhases(log);
  for (std::size_t p = 0; p < phases.size(); ++p) {
    if (phases[p].begin >= phases[p].end || phases[p].end >= log.size()) {
      return "a phase outside the log";
    }
    if (p > 0 && (phases[p].begin != phases[p - 1].end || phases[p].phase == phases[p - 1].phase)) {
      return "phases that do not alternate";
    }
  }
  ComputeWeldMetrics(log, phases);
  return "";
}

inline bool SameLog(const WeldLog& a, const WeldLog& b) {
  const auto same_gaps = [](const std::vector<SamplingGap>& x, const std::vector<SamplingGap>& y) {
    if (x.size() != y.size()) return false;
    for (std::size_t k = 0; k < x.size(); ++k) {
      if (x[k].index != y[k].index || x[k].duration_s != y[k].duration_s) return false;
    }
    return true;
  };
  return a.metadata == b.metadata && a.time_s == b.time_s && a.e_w_V == b.e_w_V &&
         a.i_w_A == b.i_w_A && a.u_arc_V == b.u_arc_V && a.sample_time_s == b.sample_time_s &&
         a.sample_time_jitter_s == b.sample_time_jitter_s && same_gaps(a.gaps, b.gaps) &&
         a.current_saturated == b.current_saturated && a.voltage_saturated == b.voltage_saturated;
}

inline std::string CheckPiecewise(std::string_view text, const LogReadOptions& options) {
  std::string whole_error, pieces_error;
  WeldLog whole, pieces;
  try {
    whole = ParseWeldLog(text, kFuzzLogName, options);
  } catch (const InputError& error) {
    whole_error = error.what();
  }
  try {
    WeldLogStreamReader reader(kFuzzLogName, options);
    std::string pending;
    std::size_t at = 0;
    auto state = static_cast<std::uint32_t>(text.size());
    while (true) {
      state = state * 1103515245u + 12345u;  // piece sizes 1 to 16, from the input's length
      const std::size_t piece = 1 + (state >> 16) % 16;
      pending.append(text.substr(std::min(at, text.size()), piece));
      at += piece;
      const bool last = at >= text.size();
      pending.erase(0, reader.Feed(pending, last));
      if (last) break;
    }
    pieces = reader.Finish();
  } catch (const InputError& error) {
    pieces_error = error.what();
  }
  if (whole_error != pieces_error) {
    return "read in pieces: '" + pieces_error + "', read whole: '" + whole_error + "'";
  }
  if (whole_error.empty() && !SameLog(whole, pieces)) return "read in pieces: another log";
  return "";
}

// "" if every promise holds for `text` read with `options`; what broke
// otherwise. Exceptions other than InputError propagate (a crash to the
// fuzzer, a failure to the test).
inline std::string CheckWeldLogBytes(std::string_view text, const LogReadOptions& options) {
  if (std::string broken = CheckPiecewise(text, options); !broken.empty()) return broken;
  WeldLog log;
  try {
    log = ParseWeldLog(text, kFuzzLogName, options);
  } catch (const InputError& error) {
    if (std::string_view(error.what()).substr(0, std::string_view(kFuzzLogName).size() + 1) !=
        std::string(kFuzzLogName) + ":") {
      return std::string("an InputError that does not name the file: ") + error.what();
    }
    return "";
  }
  for (const std::string& broken : {CheckReadLog(log), CheckRoundTrip(log), CheckPhases(log)}) {
    if (!broken.empty()) return broken;
  }
  return "";
}

// The option sets the tools read logs with: gmaw-metrics' and gmaw-ident's.
inline std::vector<LogReadOptions> ReaderOptionSets() {
  LogReadOptions metrics;
  LogReadOptions ident;
  ident.require_source_voltage = true;
  LogReadOptions renamed;
  renamed.ParseColumnsFlag("time=Time [ms],iw=Current,uarc=Voltage [V]");
  renamed.ParseUnitsFlag("iw=kA");
  return {metrics, ident, renamed};
}

}  // namespace gmaw::fuzz
