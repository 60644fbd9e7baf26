// The weld-log reader: one pass over the bytes (streamed from the file),
// numbers parsed in place straight into the column vectors, so no field is
// ever copied into a string.

#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <fast_float/fast_float.h>

#include "gmaw/core/errors.h"
#include "gmaw/core/input_file.h"
#include "gmaw/log/weld_log.h"

namespace gmaw {
namespace {

constexpr std::size_t kSignalCount = 4;
constexpr double kInfinity = std::numeric_limits<double>::infinity();
// A step longer than this many median steps is a gap in the sampling.
constexpr double kGapFactor = 1.5;

struct SignalInfo {
  LogSignal signal;
  const char* flag_key;  // as --columns and --units spell it
  const char* base;      // the default column name before its unit suffix
  const char* person;    // for messages
  const char* si_unit;
};

constexpr std::array<SignalInfo, kSignalCount> kSignals = {{
    {LogSignal::kTime, "time", "t", "time", "s"},
    {LogSignal::kSourceVoltage, "ew", "e_w", "source voltage", "V"},
    {LogSignal::kCurrent, "iw", "i_w", "weld current", "A"},
    {LogSignal::kJointVoltage, "uarc", "u_arc", "arc voltage", "V"},
}};

struct UnitInfo {
  const char* name;
  const char* si_unit;
  double factor;
};

// The units a column may be in (case-insensitive, so no milli-ampere, whose
// "ma" would read as mega-ampere). µs in both of its code points (the
// micro sign U+00B5 and the Greek mu U+03BC, in UTF-8).
constexpr std::array<UnitInfo, 10> kUnits = {{
    {"s", "s", 1.0},
    {"sec", "s", 1.0},
    {"ms", "s", 1e-3},
    {"us", "s", 1e-6},
    {"\xC2\xB5s", "s", 1e-6},
    {"\xCE\xBCs", "s", 1e-6},
    {"A", "A", 1.0},
    {"kA", "A", 1e3},
    {"V", "V", 1.0},
    {"kV", "V", 1e3},
}};

// The names each signal goes by, normalised (lower case, without spaces,
// `_`, `-` and `.`): gmaw's own, and those acquisition software and
// welding monitors write.
struct SignalNames {
  LogSignal signal;
  std::array<const char*, 8> names;  // nullptr-terminated
};
constexpr std::array<SignalNames, kSignalCount> kSignalNames = {{
    {LogSignal::kTime, {"t", "time", "xvalue", nullptr}},
    {LogSignal::kSourceVoltage, {"ew", "sourcevoltage", "esource", nullptr}},
    {LogSignal::kCurrent,
     {"iw", "i", "current", "weldcurrent", "weldingcurrent", "arccurrent", "iarc", nullptr}},
    {LogSignal::kJointVoltage,
     {"uarc", "u", "v", "voltage", "arcvoltage", "weldvoltage", "weldingvoltage", "uw"}},
}};

char LowerAscii(char c) {
  return (c >= 'A' && c <= 'Z') ? static_cast<char>(c - 'A' + 'a') : c;
}

bool EqualsIgnoreCase(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t k = 0; k < a.size(); ++k) {
    if (LowerAscii(a[k]) != LowerAscii(b[k])) return false;
  }
  return true;
}

std::string_view Trim(std::string_view s) {
  const auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\r'; };
  while (!s.empty() && blank(s.front())) s.remove_prefix(1);
  while (!s.empty() && blank(s.back())) s.remove_suffix(1);
  return s;
}

// A header name without the quotes a spreadsheet may put around it.
std::string_view HeaderName(std::string_view field) {
  field = Trim(field);
  if (field.size() >= 2 && field.front() == '"' && field.back() == '"') {
    field = Trim(field.substr(1, field.size() - 2));
  }
  return field;
}

// The text of a field for a message: printable, and not too long.
std::string Shown(std::string_view text) {
  constexpr std::size_t kMaxShown = 24;
  std::string shown;
  for (char c : text.substr(0, kMaxShown)) {
    shown += (c >= 0x20 && c < 0x7f) ? c : '?';
  }
  if (text.size() > kMaxShown) shown += "...";
  return shown;
}

std::string ShortestText(double value) {
  std::array<char, 32> buffer{};
  const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  return std::string(buffer.data(), result.ptr);
}

// A measured value for a message: six significant digits.
std::string Sig6(double value) {
  std::array<char, 32> buffer{};
  std::snprintf(buffer.data(), buffer.size(), "%.6g", value);
  return buffer.data();
}

const UnitInfo* FindUnit(std::string_view name, std::string_view si_unit) {
  for (const UnitInfo& unit : kUnits) {
    if (unit.si_unit == si_unit && EqualsIgnoreCase(unit.name, name)) return &unit;
  }
  return nullptr;
}

const UnitInfo* FindAnyUnit(std::string_view name) {
  for (const UnitInfo& unit : kUnits) {
    if (EqualsIgnoreCase(unit.name, name)) return &unit;
  }
  return nullptr;
}

// A column name split into what it names and the unit it is written in:
// "t_ms", "Time [ms]", "Time(ms)", "t/ms", "Time ms"; "" for no unit. A
// bracket, parenthesis or slash always marks a unit (known or not); `_` or
// a space only before a known unit, so "i_w" is a name, not i in "w".
struct ColumnName {
  std::string_view base;
  std::string_view unit;
};

ColumnName SplitColumnName(std::string_view name) {
  name = Trim(name);
  if (!name.empty() && (name.back() == ']' || name.back() == ')')) {
    const char open = name.back() == ']' ? '[' : '(';
    const std::size_t at = name.rfind(open);
    if (at != std::string_view::npos) {
      return {Trim(name.substr(0, at)), Trim(name.substr(at + 1, name.size() - at - 2))};
    }
  }
  const std::size_t slash = name.rfind('/');
  if (slash != std::string_view::npos && slash > 0) {
    return {Trim(name.substr(0, slash)), Trim(name.substr(slash + 1))};
  }
  const std::size_t at = name.find_last_of("_ ");
  if (at != std::string_view::npos && at > 0 && FindAnyUnit(name.substr(at + 1)) != nullptr) {
    return {Trim(name.substr(0, at)), name.substr(at + 1)};
  }
  return {name, {}};
}

std::string NormalisedName(std::string_view base) {
  std::string normal;
  for (char c : base) {
    if (c == ' ' || c == '_' || c == '-' || c == '.' || c == '"') continue;
    normal += LowerAscii(c);
  }
  return normal;
}

bool NamesSignal(std::string_view base, LogSignal signal) {
  const std::string normal = NormalisedName(base);
  for (const SignalNames& entry : kSignalNames) {
    if (entry.signal != signal) continue;
    for (const char* known : entry.names) {
      if (known != nullptr && normal == known) return true;
    }
  }
  return false;
}

// The unit a column name carries: "t_ms", "Time [ms]", "Time (ms)", "t/ms".
std::optional<double> UnitFactorOfName(std::string_view name,
                                       std::string_view si_unit) {
  const ColumnName split = SplitColumnName(name);
  if (split.unit.empty()) return std::nullopt;
  const UnitInfo* unit = FindUnit(split.unit, si_unit);
  if (unit == nullptr) return std::nullopt;
  return unit->factor;
}

const char* UnitNameOf(double factor, std::string_view si_unit) {
  for (const UnitInfo& unit : kUnits) {
    if (unit.si_unit == si_unit && unit.factor == factor) return unit.name;
  }
  return "?";
}

const SignalInfo* FindSignalByKey(std::string_view key) {
  for (const SignalInfo& info : kSignals) {
    if (EqualsIgnoreCase(info.flag_key, key) || EqualsIgnoreCase(info.base, key)) {
      return &info;
    }
  }
  return nullptr;
}

// Calls `item(key, value, whole_item)` for each "key=value" of a flag.
template <typename Item>
void ForEachFlagItem(std::string_view flag_name, std::string_view flag,
                     const Item& item) {
  std::size_t start = 0;
  while (start <= flag.size()) {
    std::size_t comma = flag.find(',', start);
    if (comma == std::string_view::npos) comma = flag.size();
    const std::string_view whole = flag.substr(start, comma - start);
    const std::size_t equals = whole.find('=');
    if (equals == std::string_view::npos || Trim(whole.substr(0, equals)).empty() ||
        Trim(whole.substr(equals + 1)).empty()) {
      throw InputError(std::string(flag_name) + ": '" + std::string(whole) +
                       "' is not of the form signal=value (in '" +
                       std::string(flag) + "')");
    }
    item(Trim(whole.substr(0, equals)), Trim(whole.substr(equals + 1)), whole);
    start = comma + 1;
  }
}

const SignalInfo& SignalOfFlagItem(std::string_view flag_name,
                                   std::string_view key, std::string_view whole) {
  const SignalInfo* info = FindSignalByKey(key);
  if (info == nullptr) {
    throw InputError(std::string(flag_name) + ": unknown signal '" +
                     std::string(key) + "' in '" + std::string(whole) +
                     "' (expected time, ew, iw or uarc)");
  }
  return *info;
}

// Line ends: LF (Unix), CRLF (Windows) and a lone CR (classic Mac OS
// exports) alike. The first CR or LF at or after `p`, or `end`.
const char* FindLineEnd(const char* p, const char* end) {
  while (p < end && *p != '\n' && *p != '\r') ++p;
  return p;
}

// Past the line end at `p` (p < end, *p a CR or an LF).
const char* SkipLineEnd(const char* p, const char* end) {
  return (*p == '\r' && p + 1 < end && p[1] == '\n') ? p + 2 : p + 1;
}

// The bytes of `window` up to its last line end that is known whole: a CR
// that ends the window may be the first half of a CRLF, so it waits for
// what follows (0 if there is no such line end).
std::size_t CompleteLinesBytes(std::string_view window) {
  std::size_t n = window.size();
  if (n > 0 && window[n - 1] == '\r') --n;
  if (n == 0) return 0;
  const std::size_t at = window.find_last_of("\r\n", n - 1);
  return at == std::string_view::npos ? 0 : at + 1;
}

// Clinger's fast path, for the numbers logs are made of (a few digits, a
// point, maybe an exponent): with the digits as an integer m < 2^53 and a
// power of ten 10^k with |k| <= 22, both are exact doubles and one IEEE
// multiplication or division rounds m 10^k correctly, so the result is
// the same double fast_float gives. Reads an unsigned number (the caller
// takes the sign). Returns the end of the number, or nullptr for anything
// else (more digits, no digit, a bare exponent mark), which fast_float
// then reads.
const char* ParseShortDecimal(const char* p, const char* end, char point, double* value) {
  static constexpr double kPowersOfTen[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                            1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
                                            1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
  constexpr int kMaxDigits = 15;  // 10^15 < 2^53: m is exact
  std::uint64_t mantissa = 0;
  int digits = 0;
  int fraction_digits = 0;
  const auto is_digit = [](char c) { return static_cast<unsigned char>(c - '0') < 10; };
  while (p < end && is_digit(*p)) {
    mantissa = 10 * mantissa + static_cast<std::uint64_t>(*p - '0');
    ++digits;
    ++p;
  }
  if (p < end && *p == point) {
    ++p;
    while (p < end && is_digit(*p)) {
      mantissa = 10 * mantissa + static_cast<std::uint64_t>(*p - '0');
      ++digits;
      ++fraction_digits;
      ++p;
    }
  }
  if (digits == 0 || digits > kMaxDigits) return nullptr;
  int exponent = 0;
  if (p < end && (*p == 'e' || *p == 'E')) {
    const char* q = p + 1;
    const bool negative_exponent = q < end && *q == '-';
    if (q < end && (*q == '-' || *q == '+')) ++q;
    if (!(q < end && is_digit(*q))) return nullptr;
    while (q < end && is_digit(*q)) {
      if (exponent > 1000) return nullptr;
      exponent = 10 * exponent + (*q - '0');
      ++q;
    }
    if (negative_exponent) exponent = -exponent;
    p = q;
  }
  const int power = exponent - fraction_digits;
  if (power < -22 || power > 22) return nullptr;
  const double m = static_cast<double>(mantissa);
  *value = power < 0 ? m / kPowersOfTen[-power] : m * kPowersOfTen[power];
  return p;
}

// The median of the steps t[k+1] - t[k] (the one at rank n/2 of the n
// steps sorted), exactly but without sorting them all: a subsample's
// median (the pivot) and its neighbours 64 places either side bracket it;
// one pass counts the steps below the bracket and equal to the pivot (a
// regular clock gives few distinct steps, each many times) and keeps the
// few others inside it, among which the median is then selected. If the
// bracket misses, all steps are selected among.
double MedianStep_s(const TimeColumn& t) {
  const std::size_t n = t.size() - 1;
  const std::size_t rank = n / 2;
  const auto step = [&t](std::size_t k) { return t[k + 1] - t[k]; };
  const auto select = [](std::vector<double>& x, std::size_t at) {
    std::nth_element(x.begin(), x.begin() + static_cast<std::ptrdiff_t>(at), x.end());
    return x[at];
  };
  constexpr std::size_t kSubsample = 4096;
  constexpr std::size_t kBracket = 64;
  if (n > 4 * kSubsample) {
    std::vector<double> subsample;
    for (std::size_t j = 0; j < kSubsample; ++j) subsample.push_back(step(j * n / kSubsample));
    std::sort(subsample.begin(), subsample.end());
    const double pivot = subsample[kSubsample / 2];
    const double low = subsample[kSubsample / 2 - kBracket];
    const double high = subsample[kSubsample / 2 + kBracket];
    std::size_t below = 0, at_pivot = 0, inside_below_pivot = 0;
    std::vector<double> inside;  // in [low, high], not the pivot
    t.ForEachStep([&](std::size_t, double s) {
      if (s < low) {
        ++below;
      } else if (s == pivot) {
        ++at_pivot;
      } else if (s <= high) {
        inside.push_back(s);
        inside_below_pivot += s < pivot;
      }
    });
    if (below <= rank && rank < below + inside.size() + at_pivot) {
      const std::size_t at = rank - below;
      if (at < inside_below_pivot) return select(inside, at);
      if (at < inside_below_pivot + at_pivot) return pivot;
      return select(inside, at - at_pivot);
    }
  }
  // Steps spread too widely for the bracket: all of them, those of a long
  // log in float32 to keep the memory at 4 bytes a sample (the median to
  // 6e-8 of itself).
  constexpr std::size_t kExactSteps = std::size_t{1} << 22;
  if (n <= kExactSteps) {
    std::vector<double> steps(n);
    t.ForEachStep([&](std::size_t k, double s) { steps[k] = s; });
    return select(steps, rank);
  }
  std::vector<float> steps(n);
  t.ForEachStep([&](std::size_t k, double s) { steps[k] = static_cast<float>(s); });
  std::nth_element(steps.begin(), steps.begin() + static_cast<std::ptrdiff_t>(rank), steps.end());
  return steps[rank];
}

// The columns are large and written once, front to back: transparent huge
// pages let the kernel map them 2 MB at a time instead of faulting 4-KB
// pages one by one, which costs more than parsing the numbers (numpy
// advises its large arrays the same way). Only a hint: ignored if refused.
void AdviseHugePages(const SampleColumn& column) {
  constexpr std::uintptr_t kPage = 4096;
  constexpr std::size_t kHugePage = std::size_t{2} << 20;
  const auto first = reinterpret_cast<std::uintptr_t>(column.data());
  const std::uintptr_t last = first + column.capacity() * sizeof(float);
  const std::uintptr_t begin = (first + kPage - 1) & ~(kPage - 1);
  const std::uintptr_t end = last & ~(kPage - 1);
  if (end <= begin || end - begin < 2 * kHugePage) return;
  ::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
}

// A column of the log the reader keeps, and where it goes.
struct KeptColumn {
  const SignalInfo* signal = nullptr;
  std::size_t field = 0;
  std::string name;
  double factor = 1.0;
};

// The reader as a state machine fed the log's bytes in order, in pieces
// that end at line ends (the file is streamed through a small buffer; text
// in memory is one piece): first metadata and header, then rows.
class Parser {
 public:
  Parser(std::string name, LogReadOptions options)
      : name_(std::move(name)), options_(std::move(options)), rebuild_time_(options_.rate_Hz > 0) {
    log_.path = name_;
    const double rate = options_.rate_Hz;
    if (!(rate == 0 || (rate >= LogReadOptions::kMinRate_Hz && rate <= LogReadOptions::kMaxRate_Hz))) {
      throw InputError("--rate-Hz: " + ShortestText(rate) +
                       " Hz is outside the accepted range [1000, 1e7] Hz of a weld acquisition");
    }
    const double ew = options_.constant_source_voltage_V;
    if (!std::isnan(ew) && !(ew > 0 && ew <= LogReadOptions::kMaxVoltage_V)) {
      throw InputError("--e-w-V: " + ShortestText(ew) +
                       " V is outside the accepted range (0, 200] V of a welding source");
    }
  }

  // The size of the whole log in bytes, if known: the columns are sized
  // from it.
  void ExpectBytes(std::size_t bytes) { expected_bytes_ = bytes; }

  // Reads the complete lines of `window` (all of it if `last`: the log
  // ends there) and returns how many bytes it used; the caller keeps the
  // rest and passes it again, followed by more.
  std::size_t Feed(std::string_view window, bool last) {
    std::size_t used = 0;
    if (!header_read_) {
      used = ReadMetadataAndHeader(window, last);
      if (!header_read_) {
        if (last) {
          Fail(std::max<std::size_t>(line_, 1), 0,
               "empty weld log: no header line naming the columns");
        }
        return used;
      }
    }
    return used + ParseRows(window.substr(used), last);
  }

  WeldLog Finish() {
    if (rows_begun_) {
      for (std::size_t k = 0; k < kept_.size(); ++k) {
        if (out_[k] != nullptr) out_[k]->resize(samples_);
      }
    }
    if (samples_ < 2) {
      Fail(std::max<std::size_t>(line_, 1), 0,
           "only " + std::to_string(samples_) + " sample(s): a weld log needs at least two");
    }
    if (rebuild_time_) RebuildTime();
    if (std::isfinite(options_.constant_source_voltage_V) && options_.keep_source_voltage) {
      log_.e_w_V.assign(samples_, options_.constant_source_voltage_V);
    }
    MeasureSampling();
    if (options_.check_welding_ranges) CheckWeldingRanges();
    FlagFullScale();
    return std::move(log_);
  }

 private:
  [[noreturn]] void Fail(std::size_t line, std::size_t column,
                         const std::string& message) const {
    throw InputError(FileLocation(name_, line, column) + ": " + message);
  }

  // The delimiter a header line uses most; a tab or `;` wins a tie, since
  // names rarely contain them.
  static char ChooseDelimiter(std::string_view header) {
    const auto count = [&](char c) { return std::count(header.begin(), header.end(), c); };
    const long tabs = count('\t');
    const long semicolons = count(';');
    const long commas = count(',');
    if (tabs > 0 && tabs >= semicolons && tabs >= commas) return '\t';
    if (semicolons > 0 && semicolons >= commas) return ';';
    return ',';
  }

  static std::vector<std::string_view> SplitFields(std::string_view line, char delimiter) {
    std::vector<std::string_view> fields;
    std::size_t start = 0;
    while (true) {
      const std::size_t at = line.find(delimiter, start);
      fields.push_back(
          Trim(line.substr(start, at == std::string_view::npos ? std::string_view::npos
                                                               : at - start)));
      if (at == std::string_view::npos) break;
      start = at + 1;
    }
    return fields;
  }

  // A whole field is one number (a decimal comma allowed where the
  // delimiter is not a comma).
  static bool IsNumber(std::string_view field, char delimiter) {
    if (field.empty()) return false;
    const char* p = field.data();
    const char* const end = p + field.size();
    if (*p == '+' || *p == '-') ++p;
    for (const char point : {'.', ','}) {
      if (point == ',' && delimiter == ',') continue;
      double value = 0;
      const fast_float::parse_options format(fast_float::chars_format::general, point);
      const auto parsed = fast_float::from_chars_advanced(p, end, value, format);
      if (parsed.ec == std::errc() && parsed.ptr == end) return true;
    }
    return false;
  }

  static bool HasNumber(std::string_view line) {
    const char delimiter = ChooseDelimiter(line);
    for (const std::string_view field : SplitFields(line, delimiter)) {
      if (IsNumber(field, delimiter)) return true;
    }
    return false;
  }

  // `header` names columns (none of its fields is a number) and `row`
  // holds as many fields, each empty or a number, one at least.
  static bool IsHeaderOf(std::string_view header, std::string_view row) {
    const char delimiter = ChooseDelimiter(header);
    const std::vector<std::string_view> names = SplitFields(header, delimiter);
    const std::vector<std::string_view> fields = SplitFields(row, delimiter);
    if (names.size() != fields.size()) return false;
    for (const std::string_view name : names) {
      if (IsNumber(HeaderName(name), delimiter)) return false;
    }
    bool any = false;
    for (const std::string_view field : fields) {
      if (field.empty()) continue;
      if (!IsNumber(field, delimiter)) return false;
      any = true;
    }
    return any;
  }

  // Metadata, comments and blank lines, then the header; returns the bytes
  // of the lines it took. The header is found among the first
  // kHeaderSearchLines lines that are neither blank nor comments (weld_log.h);
  // until it is, the lines wait in the window (nothing is used).
  std::size_t ReadMetadataAndHeader(std::string_view window, bool last) {
    constexpr int kHeaderSearchLines = 200;
    std::size_t at = 0;
    if (line_ == 0 && !bom_checked_) {
      if (window.size() < 3 && !last) return 0;
      if (window.substr(0, 3) == "\xEF\xBB\xBF") at = 3;  // UTF-8 byte-order mark
      bom_checked_ = true;
    }
    struct Line {
      std::string_view text;
      std::size_t next = 0;  // the offset after its line end
      bool content = false;  // neither blank nor a comment
    };
    std::vector<Line> lines;
    std::optional<std::size_t> header;
    std::optional<std::size_t> previous_content;
    int content_lines = 0;
    const char* const window_end = window.data() + window.size();
    std::size_t pos = at;
    bool searched_enough = false;
    while (pos < window.size()) {
      const char* const line_begin = window.data() + pos;
      const char* const line_end = FindLineEnd(line_begin, window_end);
      // Without the line end, or with a CR that may be half a CRLF, the
      // line may go on in the next piece.
      if (!last && (line_end == window_end || (*line_end == '\r' && line_end + 1 == window_end))) {
        break;
      }
      Line line;
      line.text = std::string_view(line_begin, static_cast<std::size_t>(line_end - line_begin));
      line.next = line_end == window_end
                      ? window.size()
                      : static_cast<std::size_t>(SkipLineEnd(line_end, window_end) - window.data());
      const std::string_view trimmed = Trim(line.text);
      line.content = !trimmed.empty() && trimmed.front() != '#';
      lines.push_back(line);
      pos = line.next;
      if (!line.content) continue;
      if (previous_content && IsHeaderOf(lines[*previous_content].text, line.text)) {
        header = *previous_content;
        break;
      }
      previous_content = lines.size() - 1;
      if (++content_lines >= kHeaderSearchLines) {
        searched_enough = true;
        break;
      }
    }
    if (!header) {
      if (!searched_enough && !(last && pos >= window.size())) return at;  // wait for more
      // No names over numbers: the first line without a number, or else the
      // first line, is the header (the messages then say what is wrong).
      for (std::size_t k = 0; k < lines.size() && !header; ++k) {
        if (lines[k].content && !HasNumber(lines[k].text)) header = k;
      }
      for (std::size_t k = 0; k < lines.size() && !header; ++k) {
        if (lines[k].content) header = k;
      }
    }
    const std::size_t taken = header ? *header + 1 : lines.size();
    for (std::size_t k = 0; k < taken; ++k) {
      ++line_;
      const std::string_view trimmed = Trim(lines[k].text);
      if (header && k == *header) {
        SplitHeader(lines[k].text);
        MapColumns(line_);
        header_read_ = true;
        return lines[k].next;
      }
      if (trimmed.empty()) continue;
      if (trimmed.front() != '#') {  // an instrument's line before the header
        const char delimiter = ChooseDelimiter(trimmed);
        const std::size_t cut = trimmed.find(delimiter);
        const std::string key(HeaderName(trimmed.substr(0, cut)));
        std::string value;
        if (cut != std::string_view::npos) {
          for (const std::string_view field : SplitFields(trimmed.substr(cut + 1), delimiter)) {
            if (field.empty()) continue;
            value += (value.empty() ? "" : " ") + std::string(HeaderName(field));
          }
        }
        if (!key.empty()) log_.metadata.emplace_back(key, value);
        continue;
      }
      const std::string_view body = Trim(trimmed.substr(1));
      const std::size_t colon = body.find(':');
      if (colon != std::string_view::npos && !Trim(body.substr(0, colon)).empty()) {
        log_.metadata.emplace_back(std::string(Trim(body.substr(0, colon))),
                                   std::string(Trim(body.substr(colon + 1))));
      }
    }
    return lines.empty() ? at : lines.back().next;
  }

  void SplitHeader(std::string_view header) {
    delimiter_ = ChooseDelimiter(header);
    std::size_t start = 0;
    while (true) {
      const std::size_t at = header.find(delimiter_, start);
      header_names_.emplace_back(HeaderName(header.substr(
          start, at == std::string_view::npos ? std::string_view::npos : at - start)));
      if (at == std::string_view::npos) break;
      start = at + 1;
    }
  }

  std::string HeaderList() const {
    std::string list;
    for (const std::string& name : header_names_) {
      if (!list.empty()) list += ", ";
      list += "'" + Shown(name) + "'";
    }
    return list;
  }

  void MapColumns(std::size_t header_line) {
    for (const SignalInfo& info : kSignals) {
      std::vector<std::size_t> matches;
      std::vector<std::size_t> without_unit;  // named as the signal, no usable unit
      std::optional<double> name_factor;
      const auto given = options_.column_names.find(info.signal);
      const auto unit_given = options_.unit_factors.find(info.signal);
      const bool have_unit_flag = unit_given != options_.unit_factors.end();
      for (std::size_t field = 0; field < header_names_.size(); ++field) {
        const std::string& column = header_names_[field];
        if (given != options_.column_names.end()) {
          if (EqualsIgnoreCase(column, Trim(given->second))) {
            matches.push_back(field);
            name_factor = UnitFactorOfName(column, info.si_unit);
          }
          continue;
        }
        const ColumnName split = SplitColumnName(column);
        if (!NamesSignal(split.base, info.signal)) continue;
        const UnitInfo* unit = split.unit.empty() ? nullptr : FindUnit(split.unit, info.si_unit);
        if (unit != nullptr) {
          matches.push_back(field);
          name_factor = unit->factor;
        } else if (split.unit.empty() && have_unit_flag) {
          matches.push_back(field);
        } else {
          without_unit.push_back(field);
        }
      }
      const bool constant_ew = info.signal == LogSignal::kSourceVoltage &&
                               std::isfinite(options_.constant_source_voltage_V);
      const bool required =
          (info.signal == LogSignal::kTime && !(options_.rate_Hz > 0)) ||
          (info.signal == LogSignal::kSourceVoltage && options_.require_source_voltage &&
           !constant_ew) ||
          (info.signal == LogSignal::kCurrent && options_.require_current) ||
          (info.signal == LogSignal::kJointVoltage && options_.require_joint_voltage);
      if (matches.empty()) {
        if (given != options_.column_names.end()) {
          Fail(header_line, 0,
               "no column named '" + given->second + "' (--columns " + info.flag_key +
                   "=" + given->second + "); the header has " + HeaderList());
        }
        if (!required) continue;
        std::string expected, units;
        for (const UnitInfo& unit : kUnits) {
          if (unit.si_unit != std::string_view(info.si_unit)) continue;
          if (static_cast<unsigned char>(unit.name[0]) >= 0x80 || std::strlen(unit.name) > 2) continue;
          expected += (expected.empty() ? "" : " or ") + std::string(info.base) + "_" + unit.name;
          units += (units.empty() ? "" : ", ") + std::string(unit.name);
        }
        std::string unitless;
        if (!without_unit.empty()) {
          unitless = " ('" + Shown(header_names_[without_unit[0]]) + "' names it but carries no unit " +
                     "gmaw knows: give it with --units " + info.flag_key + "=" + units + ")";
        }
        std::string extra;
        if (info.signal == LogSignal::kTime) {
          extra = ", or give the sample rate with --rate-Hz";
        } else if (info.signal == LogSignal::kSourceVoltage) {
          extra = ", or a constant source voltage with --e-w-V";
        }
        Fail(header_line, 0,
             std::string("no ") + info.person + " column: expected " + expected +
                 ", or name it with --columns " + info.flag_key + "=NAME" + extra + unitless +
                 "; the header has " + HeaderList());
      }
      if (constant_ew) {
        Fail(header_line, 0,
             "--e-w-V " + ShortestText(options_.constant_source_voltage_V) +
                 " is for a log without a source voltage column, and this one has '" +
                 header_names_[matches[0]] + "'");
      }
      if (matches.size() > 1) {
        Fail(header_line, 0,
             std::string("more than one ") + info.person + " column: '" +
                 header_names_[matches[0]] + "' (column " + std::to_string(matches[0] + 1) +
                 ") and '" + header_names_[matches[1]] + "' (column " +
                 std::to_string(matches[1] + 1) + "); choose one with --columns " +
                 info.flag_key + "=NAME");
      }
      for (const KeptColumn& kept : kept_) {
        if (kept.field == matches[0]) {
          Fail(header_line, 0,
               "column '" + header_names_[matches[0]] + "' is given as both the " +
                   kept.signal->person + " and the " + info.person);
        }
      }
      if (have_unit_flag && name_factor && *name_factor != unit_given->second) {
        Fail(header_line, 0,
             "column '" + header_names_[matches[0]] + "' is in " +
                 UnitNameOf(*name_factor, info.si_unit) + " by its name, but --units " +
                 info.flag_key + "=" + UnitNameOf(unit_given->second, info.si_unit) +
                 " says otherwise: drop --units " + info.flag_key + ", or correct it");
      }
      // Recognised and checked, but not stored: 4 bytes a sample saved.
      if (info.signal == LogSignal::kSourceVoltage && !options_.keep_source_voltage) continue;
      KeptColumn kept;
      kept.signal = &info;
      kept.field = matches[0];
      kept.name = header_names_[matches[0]];
      kept.factor = have_unit_flag ? unit_given->second : name_factor.value_or(1.0);
      kept_.push_back(kept);
    }
    slot_of_field_.assign(header_names_.size(), -1);
    for (std::size_t k = 0; k < kept_.size(); ++k) {
      slot_of_field_[kept_[k].field] = static_cast<int>(k);
      if (kept_[k].signal->signal == LogSignal::kTime) time_slot_ = static_cast<int>(k);
    }
  }

  // The column of a signal other than time.
  SampleColumn& Column(LogSignal signal) {
    switch (signal) {
      case LogSignal::kTime: break;
      case LogSignal::kSourceVoltage: return log_.e_w_V;
      case LogSignal::kCurrent: return log_.i_w_A;
      case LogSignal::kJointVoltage: return log_.u_arc_V;
    }
    throw std::logic_error("Column: time is a TimeColumn");
  }

  // Room for `rows` samples in every kept column, which are filled in
  // place and grow only if the log has more rows than foreseen.
  void MakeRoom(std::size_t rows) {
    for (std::size_t k = 0; k < kept_.size(); ++k) {
      factor_[k] = kept_[k].factor;
      if (static_cast<int>(k) == time_slot_) continue;  // sealed block by block
      out_[k] = &Column(kept_[k].signal->signal);
      out_[k]->resize(samples_);
      out_[k]->reserve(rows);
      AdviseHugePages(*out_[k]);
      out_[k]->resize_for_writing(rows);
      next_[k] = out_[k]->data() + samples_;
    }
    room_ = rows;
  }

  // The rows the log will have, from the first 64 KB of them, a little
  // over; never more than its bytes can hold (a digit and a delimiter or
  // line end per field).
  std::size_t ForeseenRows(std::string_view rows) const {
    constexpr std::size_t kSampleBytes = 64 * 1024;
    const std::string_view sample = rows.substr(0, kSampleBytes);
    auto line_ends = std::count(sample.begin(), sample.end(), '\n');
    if (line_ends == 0) line_ends = std::count(sample.begin(), sample.end(), '\r');  // CR only
    const auto lines = static_cast<double>(line_ends);
    const std::size_t total = std::max(expected_bytes_, rows.size());
    if (sample.size() == total) return static_cast<std::size_t>(lines) + 1;
    constexpr double kMargin = 1.05;
    const auto foreseen = static_cast<std::size_t>(
        kMargin * lines * static_cast<double>(total) / static_cast<double>(sample.size()));
    return std::min(foreseen + 1024, total / (2 * header_names_.size()) + 1);
  }

  // With `;` or tab between fields a `,` inside a number can only be a
  // decimal comma; the first data row that has either mark decides.
  void DecideDecimalSeparator(std::string_view row) {
    const std::size_t mark = row.find_first_of(".,");
    if (mark == std::string_view::npos) return;
    decimal_point_ = row[mark];
    decimal_decided_ = true;
  }

  static std::string_view FieldText(const char* from, const char* end, char delimiter) {
    const char* stop = from;
    while (stop < end && *stop != delimiter && *stop != '\n' && *stop != '\r') ++stop;
    return {from, static_cast<std::size_t>(stop - from)};
  }

  // The rows of `window` up to its last line end (to its end if `last`);
  // returns the bytes used.
  std::size_t ParseRows(std::string_view window, bool last) {
    const std::size_t stop_at = last ? window.size() : CompleteLinesBytes(window);
    if (stop_at == 0) return 0;
    if (!rows_begun_) {
      rows_begun_ = true;
      decimal_decided_ = delimiter_ == ',';
      MakeRoom(ForeseenRows(window));
    }
    const std::size_t fields = header_names_.size();
    const char* const begin = window.data();
    const char* const end = begin + stop_at;
    const char* p = begin;
    fast_float::parse_options number_format(fast_float::chars_format::general, decimal_point_);
    while (p < end) {
      const char* const row = p;
      if (*p == '#') {  // a comment between rows
        const char* const line_end = FindLineEnd(p, end);
        p = line_end == end ? end : SkipLineEnd(line_end, end);
        ++line_;
        continue;
      }
      if (*p == '\n' || *p == '\r' || *p == ' ' || *p == '\t') {
        const char* q = p;
        while (q < end && (*q == ' ' || *q == '\t')) ++q;
        if (q == end || *q == '\n' || *q == '\r') {  // a blank line: fine at the end only
          if (blank_line_ == 0) blank_line_ = line_ + 1;
          p = q == end ? end : SkipLineEnd(q, end);
          ++line_;
          continue;
        }
      }
      if (blank_line_ != 0) Fail(blank_line_, 0, "empty row between samples");
      if (!decimal_decided_) {
        DecideDecimalSeparator(
            std::string_view(p, static_cast<std::size_t>(FindLineEnd(p, end) - p)));
        number_format = fast_float::parse_options(fast_float::chars_format::general,
                                                  decimal_point_);
      }
      if (samples_ == room_) MakeRoom(room_ + room_ / 2 + 1024);
      const std::size_t line = line_ + 1;
      const auto column = [&](const char* at) { return static_cast<std::size_t>(at - row) + 1; };
      for (std::size_t field = 0; field < fields; ++field) {
        while (p < end && *p == ' ') ++p;
        const char* const field_start = p;
        const int slot = slot_of_field_[field];
        if (slot >= 0) {
          // One whole number: a sign at most once, then digits, the
          // decimal separator and an exponent (both readers below take
          // no sign, so "+-5" or "--5" cannot pass as -5); what follows
          // it must be the field's end, checked after the field.
          const char* number = p;
          const bool negative = number < end && *number == '-';
          if (number < end && (*number == '+' || *number == '-')) ++number;
          const bool signed_again = number < end && (*number == '+' || *number == '-');
          double value = 0;
          const char* const short_end =
              signed_again ? nullptr : ParseShortDecimal(number, end, decimal_point_, &value);
          const auto parsed =
              signed_again ? fast_float::from_chars_result{number, std::errc::invalid_argument}
              : short_end != nullptr
                  ? fast_float::from_chars_result{short_end, std::errc()}
                  : fast_float::from_chars_advanced(number, end, value, number_format);
          if (negative) value = -value;
          if (parsed.ec != std::errc() || parsed.ptr == number) {
            const std::string_view shown = FieldText(p, end, delimiter_);
            Fail(line, column(p),
                 "column '" + kept_[slot].name + "': " +
                     (shown.empty() ? std::string("empty field, expected a number")
                                    : "expected a number, found '" + Shown(shown) + "'"));
          }
          if (!std::isfinite(value)) {
            Fail(line, column(p),
                 "column '" + kept_[slot].name + "': '" + Shown(FieldText(p, end, delimiter_)) +
                     "' is not a finite number (NaN and Inf are not samples)");
          }
          if (slot == time_slot_ && !rebuild_time_) {
            if (samples_ > 0 && !(value > previous_time_)) {
              Fail(line, column(p),
                   "time does not increase: " + Shown(FieldText(p, end, delimiter_)) +
                       " follows " + ShortestText(previous_time_) + " at line " +
                       std::to_string(previous_time_line_) +
                       " (a time printed with too few digits repeats values: give the "
                       "sample rate with --rate-Hz to rebuild time from the sample index)");
            }
            previous_time_ = value;
            previous_time_line_ = line;
          }
          if (slot == time_slot_) {
            log_.time_s.push_back(value * factor_[slot]);
          } else {
            *next_[slot]++ = static_cast<float>(value * factor_[slot]);
          }
          low_[slot] = std::min(low_[slot], value);
          high_[slot] = std::max(high_[slot], value);
          p = parsed.ptr;
        } else {
          while (p < end && *p != delimiter_ && *p != '\n' && *p != '\r') ++p;
        }
        while (p < end && *p == ' ') ++p;
        const bool last_field = field + 1 == fields;
        if (p < end && *p == delimiter_) {
          if (last_field) {
            Fail(line, column(p),
                 "more fields than the header's " + std::to_string(fields) + " columns");
          }
          ++p;
          continue;
        }
        const bool line_end = p < end && (*p == '\n' || *p == '\r');
        if (p == end || line_end) {
          if (!last_field) {
            Fail(line, column(p),
                 std::string(p == end ? "truncated last line: " : "") + "row has " +
                     std::to_string(field + 1) + " field(s), the header has " +
                     std::to_string(fields));
          }
          if (p == end) {
            Fail(line, column(p),
                 "truncated last line: the file does not end with a line end");
          }
          p = SkipLineEnd(p, end);
          ++samples_;
          break;
        }
        Fail(line, column(p),
             "column '" + header_names_[field] + "': unexpected '" + Shown({p, 1}) +
                 "' in '" + Shown(FieldText(field_start, end, delimiter_)) + "'");
      }
      ++line_;
    }
    return stop_at;
  }

  // t_k = t_0 + k / rate: the time column (if any) only gives t_0, and
  // its mean step must agree with the rate given.
  void RebuildTime() {
    constexpr double kRateTolerance = 0.02;  // a clock is good to far better than 2 %
    const TimeColumn& t = log_.time_s;
    const double step = 1.0 / options_.rate_Hz;
    if (time_slot_ >= 0 && t.size() >= 2) {
      const double mean_step = (t.back() - t.front()) / static_cast<double>(t.size() - 1);
      if (!(std::abs(mean_step / step - 1.0) <= kRateTolerance)) {
        throw InputError(name_ + ": the time column '" + kept_[static_cast<std::size_t>(time_slot_)].name +
                         "' has a mean step of " + Sig6(mean_step) +
                         " s, but --rate-Hz " + Sig6(options_.rate_Hz) +
                         " means steps of " + Sig6(step) +
                         " s (they differ by more than 2 %: check the rate, or the "
                         "time column's unit)");
      }
    }
    const double t0 = t.empty() ? 0.0 : t.front();
    log_.time_s = TimeColumn::Uniform(t0, step, samples_);
  }

  std::string ColumnNameOf(LogSignal signal) const {
    for (const KeptColumn& kept : kept_) {
      if (kept.signal->signal == signal) return kept.name;
    }
    return signal == LogSignal::kSourceVoltage ? "--e-w-V" : "time";
  }

  // From the extremes the rows were read with (a positive unit factor
  // scales them as it scales the column); a constant E_W is its value.
  double MaxMagnitude(LogSignal signal) const {
    for (std::size_t k = 0; k < kept_.size(); ++k) {
      if (kept_[k].signal->signal != signal) continue;
      return std::max(std::abs(low_[k]), std::abs(high_[k])) * kept_[k].factor;
    }
    return signal == LogSignal::kSourceVoltage ? std::abs(options_.constant_source_voltage_V) : 0.0;
  }

  double FactorOf(LogSignal signal) const {
    for (const KeptColumn& kept : kept_) {
      if (kept.signal->signal == signal) return kept.factor;
    }
    return 1.0;
  }

  // LogReadOptions::check_welding_ranges.
  void CheckWeldingRanges() {
    const double rate = log_.rate_Hz;
    if (!(rate >= LogReadOptions::kMinRate_Hz && rate <= LogReadOptions::kMaxRate_Hz)) {
      std::string hint;
      if (rate < LogReadOptions::kMinRate_Hz) {
        hint = rate * 1e3 >= LogReadOptions::kMinRate_Hz
                   ? "is the time in ms read as s (--units time=ms, or a name like 'Time [ms]')?"
                   : "is the time in us read as s or ms (--units time=us)?";
      } else {
        hint = "is the time in s read as ms or us (--units time=s)?";
      }
      throw InputError(name_ + ": column '" + ColumnNameOf(LogSignal::kTime) +
                       "': the median step " + Sig6(log_.sample_time_s) +
                       " s is a sample rate of " + Sig6(rate) +
                       " Hz, outside the 1 kHz to 10 MHz of a weld acquisition: " + hint);
    }
    if (has_current()) {
      const double peak = MaxMagnitude(LogSignal::kCurrent);
      const bool in_kA = FactorOf(LogSignal::kCurrent) == 1e3;
      if (peak > LogReadOptions::kMaxCurrent_A) {
        throw InputError(name_ + ": column '" + ColumnNameOf(LogSignal::kCurrent) +
                         "': |i| reaches " + Sig6(peak) +
                         " A, beyond the 2 kA of a welding current: " +
                         (in_kA ? "is the column in A, not kA (--units iw=A)?"
                                : "is it in mA, or a transducer's output not yet scaled to A?"));
      }
      if (peak < LogReadOptions::kMinPeakCurrent_A) {
        throw InputError(name_ + ": column '" + ColumnNameOf(LogSignal::kCurrent) +
                         "': |i| never exceeds " + Sig6(peak) +
                         " A, below the 5 A of any weld: is the column in kA read as A "
                         "(--units iw=kA, or a name like 'I [kA]')?");
      }
    }
    for (const LogSignal signal : {LogSignal::kJointVoltage, LogSignal::kSourceVoltage}) {
      if (Column(signal).empty()) continue;
      const double peak = MaxMagnitude(signal);
      if (peak > LogReadOptions::kMaxVoltage_V) {
        throw InputError(name_ + ": column '" + ColumnNameOf(signal) + "': |" +
                         (signal == LogSignal::kJointVoltage ? "u_arc" : "E_W") +
                         "| reaches " + Sig6(peak) +
                         " V, beyond the 200 V of a welding voltage: " +
                         (FactorOf(signal) == 1e3
                              ? "is the column in V, not kV (--units " +
                                    std::string(signal == LogSignal::kJointVoltage ? "uarc" : "ew") +
                                    "=V)?"
                              : std::string("is it in mV, or is it the current (channels swapped)?")));
      }
    }
  }

  bool has_current() const { return !log_.i_w_A.empty(); }

  void MeasureSampling() {
    const TimeColumn& t = log_.time_s;
    log_.sample_time_s = MedianStep_s(t);
    log_.rate_Hz = 1.0 / log_.sample_time_s;
    double sum = 0, sum_squares = 0;
    std::size_t regular = 0;
    t.ForEachStep([&](std::size_t k, double step) {
      if (step > kGapFactor * log_.sample_time_s) {
        log_.gaps.push_back({k + 1, step});
        return;
      }
      const double deviation = step - log_.sample_time_s;
      sum += deviation;
      sum_squares += deviation * deviation;
      ++regular;
    });
    const double mean = sum / static_cast<double>(regular);
    log_.sample_time_jitter_s =
        std::sqrt(std::max(0.0, sum_squares / static_cast<double>(regular) - mean * mean));
  }

  // Runs of two or more samples at the column's maximum code, and at its
  // minimum when that is negative: a DC weld never drives current or
  // voltage below zero, so a flat negative extreme is the sensor's.
  std::vector<std::size_t> FlatTops(LogSignal signal) {
    const SampleColumn& x = Column(signal);
    std::vector<std::size_t> flagged;
    if (x.empty()) return flagged;
    double minimum = 0, maximum = 0;
    for (std::size_t k = 0; k < kept_.size(); ++k) {
      if (kept_[k].signal->signal != signal) continue;
      // Scaling by a positive unit factor keeps the extremes where they
      // are; they are stored, as every value, rounded to float32.
      minimum = static_cast<float>(low_[k] * kept_[k].factor);
      maximum = static_cast<float>(high_[k] * kept_[k].factor);
    }
    std::size_t k = 0;
    while (k < x.size()) {
      const bool at_top = x[k] == maximum || (minimum < 0 && x[k] == minimum);
      if (!at_top) {
        ++k;
        continue;
      }
      std::size_t run_end = k + 1;
      while (run_end < x.size() && x[run_end] == x[k]) ++run_end;
      if (run_end - k >= 2) {
        for (std::size_t j = k; j < run_end; ++j) flagged.push_back(j);
      }
      k = run_end;
    }
    return flagged;
  }

  void FlagFullScale() {
    log_.current_saturated = FlatTops(LogSignal::kCurrent);
    log_.voltage_saturated = FlatTops(LogSignal::kJointVoltage);
  }

  const std::string name_;
  const LogReadOptions options_;
  const bool rebuild_time_;  // --rate-Hz given
  WeldLog log_;
  std::size_t expected_bytes_ = 0;
  std::size_t line_ = 0;  // lines read so far
  bool bom_checked_ = false;
  bool header_read_ = false;
  bool rows_begun_ = false;
  bool decimal_decided_ = false;
  char delimiter_ = ',';
  char decimal_point_ = '.';
  std::size_t blank_line_ = 0;  // the first blank line after the header, if any
  std::vector<std::string> header_names_;
  std::vector<KeptColumn> kept_;
  std::vector<int> slot_of_field_;
  int time_slot_ = -1;
  // By kept column: its vector, where its next value goes, its extremes.
  // (The unit factor is applied as each value is stored, before its
  // rounding to float32; the extremes are of the values as written.)
  std::array<SampleColumn*, kSignalCount> out_{};
  std::array<float*, kSignalCount> next_{};
  std::array<double, kSignalCount> factor_{{1, 1, 1, 1}};
  std::array<double, kSignalCount> low_{{kInfinity, kInfinity, kInfinity, kInfinity}};
  std::array<double, kSignalCount> high_{{-kInfinity, -kInfinity, -kInfinity, -kInfinity}};
  std::size_t samples_ = 0;
  std::size_t room_ = 0;
  double previous_time_ = 0;
  std::size_t previous_time_line_ = 0;
};

}  // namespace

void LogReadOptions::ParseColumnsFlag(std::string_view flag) {
  ForEachFlagItem("--columns", flag,
                  [&](std::string_view key, std::string_view value, std::string_view whole) {
                    const SignalInfo& info = SignalOfFlagItem("--columns", key, whole);
                    column_names[info.signal] = std::string(value);
                  });
}

void LogReadOptions::ParseUnitsFlag(std::string_view flag) {
  ForEachFlagItem("--units", flag,
                  [&](std::string_view key, std::string_view value, std::string_view whole) {
                    const SignalInfo& info = SignalOfFlagItem("--units", key, whole);
                    const UnitInfo* unit = FindUnit(value, info.si_unit);
                    if (unit == nullptr) {
                      std::string allowed;
                      for (const UnitInfo& u : kUnits) {
                        if (u.si_unit != std::string_view(info.si_unit)) continue;
                        allowed += (allowed.empty() ? "" : ", ") + std::string(u.name);
                      }
                      throw InputError("--units: '" + std::string(value) + "' in '" +
                                       std::string(whole) + "' is not a unit of " +
                                       info.person + " (" + allowed + ")");
                    }
                    unit_factors[info.signal] = unit->factor;
                  });
}

std::string WeldLog::Metadata(std::string_view key) const {
  for (const auto& [name, value] : metadata) {
    if (name == key) return value;
  }
  return "";
}

struct WeldLogStreamReader::Impl {
  Parser parser;
  bool ended = false;
};

WeldLogStreamReader::WeldLogStreamReader(std::string name, const LogReadOptions& options)
    : impl_(std::make_unique<Impl>(Impl{Parser(std::move(name), options)})) {}
WeldLogStreamReader::~WeldLogStreamReader() = default;
WeldLogStreamReader::WeldLogStreamReader(WeldLogStreamReader&&) noexcept = default;
WeldLogStreamReader& WeldLogStreamReader::operator=(WeldLogStreamReader&&) noexcept = default;

void WeldLogStreamReader::ExpectBytes(std::size_t bytes) { impl_->parser.ExpectBytes(bytes); }

std::size_t WeldLogStreamReader::Feed(std::string_view bytes, bool last) {
  if (impl_->ended) throw std::logic_error("WeldLogStreamReader::Feed after the last piece");
  impl_->ended = last;
  return impl_->parser.Feed(bytes, last);
}

WeldLog WeldLogStreamReader::Finish() {
  if (!impl_->ended) {
    throw std::logic_error("WeldLogStreamReader::Finish before the last piece was fed");
  }
  return impl_->parser.Finish();
}

WeldLog ParseWeldLog(std::string_view text, const std::string& name,
                     const LogReadOptions& options) {
  WeldLogStreamReader reader(name, options);
  reader.ExpectBytes(text.size());
  reader.Feed(text, /*last=*/true);
  return reader.Finish();
}

namespace {

// ReadWeldLog's reading, once the file is open.
WeldLog ReadOpenedWeldLog(InputFile& file, const std::string& path,
                          const LogReadOptions& options) {
  WeldLogStreamReader parser(path, options);
  parser.ExpectBytes(file.size_bytes());
  // Streamed through a buffer that stays in the cache: copying from the
  // page cache costs less than mapping the file page by page.
  constexpr std::size_t kBufferBytes = std::size_t{1} << 18;
  std::vector<char> buffer(kBufferBytes);
  std::size_t filled = 0;
  bool at_end = false;
  while (true) {
    while (!at_end && filled < buffer.size()) {
      const std::size_t got = file.Read(buffer.data() + filled, buffer.size() - filled);
      if (got == 0) at_end = true;
      filled += got;
    }
    const std::size_t used = parser.Feed(std::string_view(buffer.data(), filled), at_end);
    if (at_end) break;
    if (used == 0) {
      buffer.resize(2 * buffer.size());  // a line longer than the buffer
    } else {
      std::memmove(buffer.data(), buffer.data() + used, filled - used);
      filled -= used;
    }
  }
  return parser.Finish();
}

}  // namespace

WeldLog ReadWeldLog(const std::string& path, const LogReadOptions& options) {
  InputFile file(path);  // refuses a FIFO, a device or a directory without blocking
  try {
    return ReadOpenedWeldLog(file, path, options);
  } catch (const std::bad_alloc&) {
    const double gigabytes = static_cast<double>(file.size_bytes()) / 1e9;
    char message[400];
    std::snprintf(message, sizeof message,
                  ": out of memory reading this %.3g GB log: its columns take about 12 bytes "
                  "a sample (8 without E_W), about half the file's size for gmaw's own "
                  "format (INTERFACES.md, \"Memory\"); read it on a machine with more, or "
                  "split it",
                  gigabytes);
    throw OutOfMemory(path + message);
  }
}

std::vector<bool> SampleFlags(std::size_t size, const std::vector<std::size_t>& indices) {
  std::vector<bool> flags(size, false);
  for (const std::size_t k : indices) {
    if (k < size) flags[k] = true;
  }
  return flags;
}

}  // namespace gmaw
