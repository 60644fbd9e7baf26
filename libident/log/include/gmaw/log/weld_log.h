#pragma once
// Weld logs: the CSV that acquisition systems write and gmaw-sim writes,
// read into columns in SI units (../INTERFACES.md, "Weld log").
//
// Format: optional `# key: value` metadata and `#` comments, one header
// line naming the columns, then one row per sample. Delimiter `,`, `;` or
// tab, detected from the header line; with `;` or tab the decimal
// separator may be `,`, detected from the data.
//
// The header is the first line that names columns (no field of it is a
// number) and is followed by a row of numbers with as many fields, so the
// lines an oscilloscope or a monitor writes before it (`Model,MDO3024`,
// `Sample Interval,1e-05`, `"Waveform Data"`, blank lines) are kept as
// metadata, not taken for the header. Among the first 200 lines with no
// such pair, the first line without a number is the header, as before.
//
// Columns are found by name, case-insensitive, spaces, `_`, `-` and `.`
// ignored: time (t, time, x_value), source voltage (e_w, source voltage),
// weld current (i_w, i, current, weld/welding/arc current) and joint
// voltage (u_arc, u, v, voltage, arc/weld/welding voltage), each with its
// unit written as `t_ms`, `Time [ms]`, `Time(ms)`, `t/ms` or `Time ms`
// (s, sec, ms, us, µs; A, kA; V, kV). A name without a unit is used only
// when --units gives it; other columns are ignored.

#include <cstddef>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "gmaw/log/sample_column.h"

namespace gmaw {

class OutputFiles;

// The four signals a weld log can carry.
enum class LogSignal { kTime, kSourceVoltage, kCurrent, kJointVoltage };

struct LogReadOptions {
  // Column names exactly as written in the header, by signal, overriding
  // the default names (--columns time=NAME,ew=NAME,iw=NAME,uarc=NAME).
  std::map<LogSignal, std::string> column_names;
  // Units by signal where the name does not carry one (--units
  // time=ms,iw=kA): the factor that takes the column to SI.
  std::map<LogSignal, double> unit_factors;
  // Which signals must be present (time is always required, unless the
  // sample rate is given).
  bool require_source_voltage = false;  // gmaw-ident needs E_W
  bool require_current = true;
  bool require_joint_voltage = true;
  // Whether an E_W column is stored (false: it is recognised, as any
  // column the header names, but e_w_V stays empty): a tool that measures
  // the weld, not the source, keeps 8 bytes a sample instead of 12.
  bool keep_source_voltage = true;

  // --rate-Hz: the sample rate, in [1 kHz, 10 MHz]; 0 when not given.
  // Time is then t_k = t_0 + k / rate (t_0 the time column's first value,
  // or 0 without a time column), for a time column printed with too few
  // digits to increase strictly, or none at all. A time column whose mean
  // step differs from 1 / rate by more than 2 % is refused.
  double rate_Hz = 0;
  // --e-w-V: the source voltage E_W held constant at this value, in
  // (0, 200] V, for a log without an E_W column (welding monitors record
  // only U and I); a log that has one is refused. NaN when not given.
  double constant_source_voltage_V = std::numeric_limits<double>::quiet_NaN();

  // Refuse a log whose mapped values are not a weld's (the tools set it;
  // the library's own tests read logs of a few made-up samples):
  //   sample rate in [kMinRate_Hz, kMaxRate_Hz],
  //   max |i| in [kMinPeakCurrent_A, kMaxCurrent_A],
  //   max |u_arc|, max |E_W| <= kMaxVoltage_V,
  // each outside named with its column, the value seen and the likely unit
  // mistake (time in ms read as s, a current in A given as kA, ...).
  bool check_welding_ranges = false;
  static constexpr double kMinRate_Hz = 1e3;
  static constexpr double kMaxRate_Hz = 1e7;
  static constexpr double kMaxCurrent_A = 2e3;
  // A weld current peaks at tens to hundreds of amperes; under 5 A the
  // column is not a welding current in A (kA read as A, an unscaled shunt).
  static constexpr double kMinPeakCurrent_A = 5.0;
  static constexpr double kMaxVoltage_V = 200.0;

  // Parses "time=NAME,ew=NAME,..." into column_names. Throws InputError
  // naming the flag and the offending item.
  void ParseColumnsFlag(std::string_view flag);
  // Parses "time=ms,iw=kA" into unit_factors (s, ms, us; A, kA; V, kV).
  // A unit that contradicts the one a column's name carries is refused
  // when the log is read (`Time [ms]` with --units time=s).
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

  // Samples in SI units; a column the log does not have is empty. The
  // signals are float32 and the time a uniform clock where it is one
  // (sample_column.h): a log takes 12 to 16 bytes a sample in memory.
  TimeColumn time_s;
  SampleColumn e_w_V;    // source voltage E_W (the control input)
  SampleColumn i_w_A;    // weld current
  SampleColumn u_arc_V;  // joint voltage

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

// A flag per sample of a log of `size` samples, true at each of `indices`
// (its current_saturated or voltage_saturated samples; one beyond the log
// is ignored).
std::vector<bool> SampleFlags(std::size_t size, const std::vector<std::size_t>& indices);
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
// delimiter, shortest round-trip numbers (of the float32 a signal is kept
// in; a time to TimeColumn::kTimeResolution of its step), `\n` line ends;
// atomically, streamed.
// The same log gives the same bytes.
std::string FormatWeldLog(const WeldLog& log);
void WriteWeldLog(const std::string& path, const WeldLog& log);
// Stages the log in `outputs` as it is formatted, a megabyte at a time,
// never holding its whole text (OutputFiles commits it with the run).
void StageWeldLog(OutputFiles& outputs, const std::string& path, const WeldLog& log);

}  // namespace gmaw
