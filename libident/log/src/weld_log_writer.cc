// The weld-log writer: gmaw's own dialect of the CSV, in which every number
// is the shortest text that reads back to what the log keeps (a signal's
// float32, a time to TimeColumn::kTimeResolution of its step), so a log
// survives a write and a read.

#include <algorithm>
#include <charconv>
#include <limits>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "gmaw/core/file_io.h"
#include "gmaw/core/output_files.h"
#include "gmaw/log/weld_log.h"

namespace gmaw {
namespace {

struct OutputColumn {
  const char* name;
  const SampleColumn* values;
};

// A signal's sample: the shortest text that reads back to the same float32
// (the column's storage), so that a log survives a write and a read bit
// for bit.
void AppendShortest(std::string& out, float value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  out.append(buffer, result.ptr);
}

// A time: the shortest text within TimeColumn::kTimeResolution of a step
// of the value (what the column keeps of a time), "2e-05" rather than the
// "2.0000000000000002e-05" a uniform clock's t_b + j T_b can give.
void AppendTime(std::string& out, double t_s, double step_s) {
  const double tolerance = 0.5 * TimeColumn::kTimeResolution * step_s;
  char buffer[32];
  const auto exact = std::to_chars(buffer, buffer + sizeof buffer, t_s);
  // A time that is already short (the clock's own decimals) is the common
  // case; otherwise the fewest significant digits within the tolerance,
  // which only grow closer as digits are added: a bisection.
  constexpr std::ptrdiff_t kShortTime = 10;
  if (exact.ptr - buffer <= kShortTime) {
    out.append(buffer, exact.ptr);
    return;
  }
  const auto within = [&](int digits, double* back) {
    const auto result = std::to_chars(buffer, buffer + sizeof buffer, t_s,
                                      std::chars_format::general, digits);
    std::from_chars(buffer, result.ptr, *back);
    return std::abs(*back - t_s) <= tolerance;
  };
  int low = 1, high = 17;  // 17 digits always give t_s back
  double back = t_s;
  while (low < high) {
    const int middle = (low + high) / 2;
    if (within(middle, &back)) {
      high = middle;
    } else {
      low = middle + 1;
    }
  }
  if (high < 17) within(high, &back); else back = t_s;
  // That decimal's own shortest form, as for any other number.
  const auto shortest = std::to_chars(buffer, buffer + sizeof buffer, back);
  out.append(buffer, shortest.ptr);
}

void CheckMetadata(const std::string& key, const std::string& value) {
  if (key.empty() || key.find_first_of(":\r\n") != std::string::npos ||
      key.front() == ' ' || key.back() == ' ') {
    throw std::invalid_argument("FormatWeldLog: metadata key '" + key +
                                "' must be non-empty, without ':' or a line end, "
                                "and not begin or end with a space");
  }
  if (value.find_first_of("\r\n") != std::string::npos ||
      (!value.empty() && (value.front() == ' ' || value.back() == ' '))) {
    throw std::invalid_argument("FormatWeldLog: metadata value of '" + key +
                                "' must be one line, not beginning or ending with a space");
  }
}

}  // namespace

namespace {

// The log as text, handed to `write` in pieces of about kChunkBytes.
void ProduceWeldLog(const WeldLog& log, const OutputFiles::ChunkSink& write) {
  const std::size_t n = log.time_s.size();
  if (n == 0) throw std::invalid_argument("FormatWeldLog: the log has no samples");
  std::vector<OutputColumn> columns;
  const OutputColumn optional[] = {
      {"e_w_V", &log.e_w_V}, {"i_w_A", &log.i_w_A}, {"u_arc_V", &log.u_arc_V}};
  for (const OutputColumn& column : optional) {
    if (column.values->empty()) continue;
    if (column.values->size() != n) {
      throw std::invalid_argument("FormatWeldLog: column " + std::string(column.name) +
                                  " has " + std::to_string(column.values->size()) +
                                  " samples, time has " + std::to_string(n));
    }
    columns.push_back(column);
  }
  for (std::size_t k = 0; k < n; ++k) {
    if (!std::isfinite(log.time_s[k])) {
      throw std::invalid_argument("FormatWeldLog: t_s sample " + std::to_string(k) +
                                  " is not finite");
    }
  }
  for (const OutputColumn& column : columns) {
    for (std::size_t k = 0; k < n; ++k) {
      if (!std::isfinite((*column.values)[k])) {
        throw std::invalid_argument("FormatWeldLog: " + std::string(column.name) +
                                    " sample " + std::to_string(k) + " is not finite");
      }
    }
  }
  for (std::size_t k = 1; k < n; ++k) {
    if (!(log.time_s[k] > log.time_s[k - 1])) {
      throw std::invalid_argument("FormatWeldLog: time does not increase at sample " +
                                  std::to_string(k) + " (" + std::to_string(log.time_s[k - 1]) +
                                  " s then " + std::to_string(log.time_s[k]) + " s)");
    }
  }

  constexpr std::size_t kChunkBytes = std::size_t{1} << 20;
  std::string out;
  out.reserve(kChunkBytes + 256);
  for (const auto& [key, value] : log.metadata) {
    CheckMetadata(key, value);
    out += "# " + key + ": " + value + "\n";
  }
  out += "t_s";
  for (const OutputColumn& column : columns) {
    out += ',';
    out += column.name;
  }
  out += '\n';
  for (std::size_t k = 0; k < n; ++k) {
    // Kept to a fraction of the shorter of its two steps (a gap's long
    // step does not loosen it).
    double step_s = std::numeric_limits<double>::infinity();
    if (k + 1 < n) step_s = log.time_s[k + 1] - log.time_s[k];
    if (k > 0) step_s = std::min(step_s, log.time_s[k] - log.time_s[k - 1]);
    AppendTime(out, log.time_s[k], n > 1 ? step_s : 0.0);
    for (const OutputColumn& column : columns) {
      out += ',';
      AppendShortest(out, static_cast<float>((*column.values)[k]));
    }
    out += '\n';
    if (out.size() >= kChunkBytes) {
      write(out);
      out.clear();
    }
  }
  write(out);
}

}  // namespace

std::string FormatWeldLog(const WeldLog& log) {
  std::string text;
  ProduceWeldLog(log, [&text](std::string_view chunk) { text.append(chunk); });
  return text;
}

void StageWeldLog(OutputFiles& outputs, const std::string& path, const WeldLog& log) {
  outputs.Stage(path, [&log](const OutputFiles::ChunkSink& write) { ProduceWeldLog(log, write); });
}

void WriteWeldLog(const std::string& path, const WeldLog& log) {
  OutputFiles outputs;
  StageWeldLog(outputs, path, log);
  outputs.Commit();
}

}  // namespace gmaw
