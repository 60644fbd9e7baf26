// The weld-log writer: gmaw's own dialect of the CSV, in which every number
// is the shortest text that reads back to the same double, so a log
// survives a write and a read bit for bit.

#include <charconv>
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
  const std::vector<double>* values;
};

void AppendShortest(std::string& out, double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  out.append(buffer, result.ptr);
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

std::string FormatWeldLog(const WeldLog& log) {
  const std::size_t n = log.time_s.size();
  if (n == 0) throw std::invalid_argument("FormatWeldLog: the log has no samples");
  std::vector<OutputColumn> columns = {{"t_s", &log.time_s}};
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

  std::string out;
  // Shortest doubles take at most 24 characters; most take far fewer.
  out.reserve(n * columns.size() * 14 + 256);
  for (const auto& [key, value] : log.metadata) {
    CheckMetadata(key, value);
    out += "# " + key + ": " + value + "\n";
  }
  for (std::size_t c = 0; c < columns.size(); ++c) {
    if (c > 0) out += ',';
    out += columns[c].name;
  }
  out += '\n';
  for (std::size_t k = 0; k < n; ++k) {
    for (std::size_t c = 0; c < columns.size(); ++c) {
      if (c > 0) out += ',';
      AppendShortest(out, (*columns[c].values)[k]);
    }
    out += '\n';
  }
  return out;
}

void WriteWeldLog(const std::string& path, const WeldLog& log) {
  WriteFileAtomically(path, FormatWeldLog(log));
}

}  // namespace gmaw
