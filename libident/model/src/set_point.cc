#include "gmaw/model/set_point.h"

#include <charconv>
#include <cmath>
#include <system_error>

#include "gmaw/core/errors.h"
#include "gmaw/core/number_text.h"

namespace gmaw {
namespace {

std::string_view Trimmed(std::string_view text) {
  const auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; };
  while (!text.empty() && blank(text.front())) text.remove_prefix(1);
  while (!text.empty() && blank(text.back())) text.remove_suffix(1);
  return text;
}

[[noreturn]] void Refuse(const std::string& where, std::string_view text,
                         const std::string& reason) {
  throw InputError(where + ": set-point \"" + std::string(text) + "\": " + reason);
}

}  // namespace

const char* SetPointVariableKey(SetPointVariable variable) {
  return variable == SetPointVariable::kWireFeedSpeed ? "wire_feed_speed" : "voltage_set_point";
}

const char* SetPointUnit(SetPointVariable variable) {
  return variable == SetPointVariable::kWireFeedSpeed ? "m/min" : "V";
}

std::optional<SetPointVariable> SetPointVariableFromName(std::string_view name) {
  for (const SetPointVariable variable :
       {SetPointVariable::kWireFeedSpeed, SetPointVariable::kVoltage}) {
    if (name == SetPointVariableKey(variable) || name == SetPointUnit(variable)) return variable;
  }
  return std::nullopt;
}

SetPoint ParseSetPoint(std::string_view text, const std::string& where) {
  const std::string_view trimmed = Trimmed(text);
  const char* const begin = trimmed.data();
  const char* const end = begin + trimmed.size();
  double value = 0;
  // from_chars takes no leading '+' and no hexadecimal without its format:
  // the value is a plain decimal number, as the panel shows it.
  const auto [number_end, error] = std::from_chars(begin, end, value);
  if (error != std::errc() || number_end == begin) {
    Refuse(where, text,
           "expected a number and its unit, \"6.5 m/min\" (wire feed) or \"21.5 V\" (voltage)");
  }
  const std::string_view unit = Trimmed(std::string_view(number_end, end - number_end));
  if (unit.empty()) Refuse(where, text, "the unit is missing (m/min or V)");
  SetPoint set_point;
  if (unit == "m/min") {
    set_point.variable = SetPointVariable::kWireFeedSpeed;
  } else if (unit == "V") {
    set_point.variable = SetPointVariable::kVoltage;
  } else {
    Refuse(where, text,
           "unknown unit \"" + std::string(unit) +
               "\" (m/min or V; the decimal separator is a point)");
  }
  if (!std::isfinite(value)) Refuse(where, text, "the value is not a finite number");
  const double max = set_point.variable == SetPointVariable::kWireFeedSpeed
                         ? kMaxWireFeedSpeed_m_per_min
                         : kMaxVoltageSetPoint_V;
  if (!(value > 0 && value <= max)) {
    Refuse(where, text,
           FormatDouble("expected a value in (0, %g] ", max) + SetPointUnit(set_point.variable));
  }
  set_point.value = value;
  return set_point;
}

std::string FormatSetPoint(const SetPoint& set_point) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, set_point.value);
  return std::string(buffer, result.ptr) + " " + SetPointUnit(set_point.variable);
}

}  // namespace gmaw
