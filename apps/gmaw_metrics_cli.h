#pragma once
// gmaw-metrics LOG... [--json] [--threshold-V 14.4] [--columns ...] [--units ...]
//              [--rate-Hz R] [--e-w-V V]
//
// The paper's performance measures (its tables 7 and 9) of one or several
// weld logs, side by side: a plain table for people, or with --json the
// gmaw-metrics/1 document for programs (keys in INTERFACES.md). Needs only
// time, i_w and u_arc. Exit status: 0 measured; 2 bad usage or a log that
// cannot be read (file:line:column named) or whose measures cannot be
// trusted (an inverted current channel, most cycles clipped at ADC full
// scale); 3 a log holds no complete cycle (arc then short circuit), so its
// measures are empty. Sampling gaps and ADC saturation are warned of on
// stderr and in the JSON's "warnings" (weld_metrics.h).

#include <iostream>
#include <limits>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "gmaw/core/errors.h"
#include "gmaw/core/json_file.h"
#include "gmaw/core/number_text.h"
#include "gmaw/log/weld_metrics.h"

namespace gmaw {

struct MetricsToolOptions {
  std::vector<std::string> log_paths;
  bool json = false;
  SegmentationOptions segmentation;
  std::string columns;  // --columns time=NAME,iw=NAME,uarc=NAME
  std::string units;    // --units time=ms,iw=kA
  double rate_Hz = 0;   // --rate-Hz
  double e_w_V = std::numeric_limits<double>::quiet_NaN();  // --e-w-V
};

inline void AddMetricsOptions(CLI::App& app, MetricsToolOptions& options) {
  app.description(
      "Measures welds as the paper's tables 7 and 9 do: dI/dt in short circuit and in arc, "
      "RMS current and voltage, mean peaks per cycle, arc and short-circuit times (mean and "
      "sd), short circuits per second and IVcc, for each log side by side.");
  app.add_option("LOG", options.log_paths, "weld logs (CSV) with time, i_w and u_arc")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_flag("--json", options.json, "write the gmaw-metrics/1 JSON document instead");
  app.add_option("--threshold-V", options.segmentation.threshold_V,
                 "u_arc below it enters a short circuit")
      ->check(CLI::Validator(
          [](std::string& text) -> std::string {
            double value = 0;
            if (!CLI::detail::lexical_cast(text, value)) {
              return "'" + text + "' is not a number of volts in (0, " +
                     FormatDouble("%g", kMaxThreshold_V) + "] V";
            }
            return ThresholdVoltageProblem(value);
          },
          "V in (0, " + FormatDouble("%g", kMaxThreshold_V) + "]"))
      ->capture_default_str();
  app.add_option("--columns", options.columns,
                 "column names as in the header: time=NAME,iw=NAME,uarc=NAME");
  app.add_option("--units", options.units,
                 "units of columns whose names carry none: time=s|ms|us,iw=A|kA,uarc=V|kV");
  app.add_option("--rate-Hz", options.rate_Hz, "the sample rate, in [1000, 1e7] Hz: time is rebuilt from the sample index (for a time column with repeated values, or none)");
  app.add_option("--e-w-V", options.e_w_V, "a constant source voltage E_W, in (0, 200] V, for a log without an E_W column");
}

// Measures the logs and writes the table or the JSON to `out`; a log
// without a complete cycle is named on `err` and gives exit status 3.
inline int RunMetrics(const MetricsToolOptions& options, std::ostream& out, std::ostream& err) {
  LogReadOptions read;
  if (!options.columns.empty()) read.ParseColumnsFlag(options.columns);
  if (!options.units.empty()) read.ParseUnitsFlag(options.units);
  read.rate_Hz = options.rate_Hz;
  read.constant_source_voltage_V = options.e_w_V;
  read.check_welding_ranges = true;
  const std::vector<WeldMetrics> metrics =
      MeasureWeldLogs(options.log_paths, read, options.segmentation);
  for (const WeldMetrics& m : metrics) {
    for (const WeldMetricsWarning& warning : m.warnings) {
      err << "gmaw-metrics: warning: " << warning.message << "\n";
    }
  }
  out << (options.json ? DumpJson(WeldMetricsReportJson(metrics, options.segmentation))
                       : FormatWeldMetricsTable(metrics));
  int status = kExitOk;
  for (const WeldMetrics& m : metrics) {
    if (m.cycles > 0) continue;
    err << "gmaw-metrics: " << m.path << ": no complete cycle (an arc, then a short circuit) "
        << "with u_arc below " << options.segmentation.threshold_V << " V\n";
    status = kExitUnusableResult;
  }
  return status;
}

}  // namespace gmaw
