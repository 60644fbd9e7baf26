#pragma once
// Weld logs: the CSV that acquisition systems write and gmaw-sim writes,
// read into columns in SI units (../INTERFACES.md, "Weld log").
//
// Format: optional `# key: value` metadata and `#` comments, one header
// line naming the columns, then one row per sample. Delimiter `,`, `;` or
// tab, detected from the header line; with `;` or tab the decimal
// separator may be `,`, detected from the data. Columns are found by name,
// case-insensitive, with the unit as suffix: t_s / t_ms / t_us, e_w_V,
// i_w_A / i_w_kA, u_arc_V; other columns are ignored.

#include <cstddef>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace gmaw {

// The four signals a weld log can carry.
enum class LogSignal { kTime, kSourceVoltage, kCurrent, kJointVoltage };

struct LogReadOptions {
  // Column names exactly as written in the header, by signal, overriding
  // the default names (--columns time=NAME,ew=NAME,iw=NAME,uarc=NAME).
  std::map<LogSignal, std::string> column_names;
  // Units by signal where the name does not carry one (--units
  // time=ms,iw=kA): the factor that takes the column to SI.
  std::map<LogSignal, double> unit_factors;
  // Which signals must be present (time is always required).
  bool require_source_voltage = false;  // gmaw-ident needs E_W
  bool require_current = true;
  bool require_joint_voltage = true;

  // Parses "time=NAME,ew=NAME,..." into column_names. Throws InputError
  // naming the flag and the offending item.
  void ParseColumnsFlag(std::string_view flag);
  // Parses "time=ms,iw=kA" into unit_factors (s, ms, us; A, kA; V, kV).
  void ParseUnitsFlag(std::string_view flag);
};

// A gap in the sampling: a time step much longer than the nominal one.
struct SamplingGap {
  std::size_t index = 0;      // the sample after the gap
  double duration_s = 0;      // the step that was seen
};

struct WeldLog {
  std::string path;  // as given; named in every message about this log
  std::vector<std::pair<std::string, std::string>> metadata;  // `# key: value`

  // Samples in SI units; a column the log does not have is empty.
  std::vector<double> time_s;
  std::vector<double> e_w_V;    // source voltage E_W (the control input)
  std::vector<double> i_w_A;    // weld current
  std::vector<double> u_arc_V;  // joint voltage

  // What the reader measured of the sampling.
  double sample_time_s = 0;       // median step
  double rate_Hz = 0;             // 1 / sample_time_s
  double sample_time_jitter_s = 0;  // standard deviation of the steps that are not gaps
  std::vector<SamplingGap> gaps;  // steps over 1.5 x the median

  // Samples at ADC full scale: a flat top at the log's maximum (or
  // minimum, when that is negative: a DC weld drives neither below zero)
  // code, held for two or more samples. They are flagged here and left out
  // by identification, never used silently.
  std::vector<std::size_t> current_saturated;
  std::vector<std::size_t> voltage_saturated;

  std::size_t size() const { return time_s.size(); }
  bool has_source_voltage() const { return !e_w_V.empty(); }
  bool has_current() const { return !i_w_A.empty(); }
  bool has_joint_voltage() const { return !u_arc_V.empty(); }
  // The metadata value for `key`, or "" when absent.
  std::string Metadata(std::string_view key) const;
};

// Reads a weld log. Throws InputError naming file, line and column for a
// malformed row, NaN or Inf, a missing required column, a time that does
// not increase, an empty file or a truncated last line.
WeldLog ReadWeldLog(const std::string& path, const LogReadOptions& options = {});
// The same from text in memory; `name` stands for the file in messages.
WeldLog ParseWeldLog(std::string_view text, const std::string& name,
                     const LogReadOptions& options = {});

// Reads a weld log that arrives in pieces (ReadWeldLog streams a file
// through it; a program can feed it an acquisition as it comes). Feed the
// bytes in order: each call reads the complete lines it is given and
// returns how many bytes it used; give the rest again, followed by what
// comes next. The last call has last = true; Finish then returns the log.
// Errors are those of ParseWeldLog, thrown by the call that meets them;
// Feed after the last piece or Finish before it throws std::logic_error.
class WeldLogStreamReader {
 public:
  explicit WeldLogStreamReader(std::string name, const LogReadOptions& options = {});
  ~WeldLogStreamReader();
  WeldLogStreamReader(WeldLogStreamReader&&) noexcept;
  WeldLogStreamReader& operator=(WeldLogStreamReader&&) noexcept;

  // The size of the whole log in bytes, when known: the columns are sized
  // from it once instead of growing.
  void ExpectBytes(std::size_t bytes);
  std::size_t Feed(std::string_view bytes, bool last);
  WeldLog Finish();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Writes a log in gmaw's own format: metadata as `# key: value`, header
// `t_s,e_w_V,i_w_A,u_arc_V` (columns that are empty are left out), `,`
// delimiter, shortest round-trip numbers, `\n` line ends; atomically.
// The same log gives the same bytes.
std::string FormatWeldLog(const WeldLog& log);
void WriteWeldLog(const std::string& path, const WeldLog& log);

}  // namespace gmaw
