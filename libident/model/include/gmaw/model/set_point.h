#pragma once
// The welding procedure's set-point a log was recorded at: the wire-feed
// speed (m/min) or the voltage set-point (V) of the operator's panel, read
// from the log's metadata line
//
//   # set_point: 6.5 m/min
//
// or given on the command line (--set-point "6.5 m/min"), which then
// overrides a log without the line and must agree with one that has it.
// One procedure's logs share one variable: a family of models is a
// function of one set-point, and logs in m/min and in V are refused
// together (docs/INTERFACES.md, "Set-points").

#include <optional>
#include <string>
#include <string_view>

namespace gmaw {

enum class SetPointVariable { kWireFeedSpeed, kVoltage };

struct SetPoint {
  SetPointVariable variable = SetPointVariable::kWireFeedSpeed;
  double value = 0;  // in the variable's unit: m/min or V
};

// "wire_feed_speed" / "voltage_set_point": the JSON name of the variable.
const char* SetPointVariableKey(SetPointVariable variable);
// "m/min" / "V".
const char* SetPointUnit(SetPointVariable variable);
// From the JSON name ("wire_feed_speed", "voltage_set_point") or the unit
// ("m/min", "V"); nullopt for anything else.
std::optional<SetPointVariable> SetPointVariableFromName(std::string_view name);

// Accepted ranges: wire feed in (0, 30] m/min, voltage in (0, 100] V.
inline constexpr double kMaxWireFeedSpeed_m_per_min = 30.0;
inline constexpr double kMaxVoltageSetPoint_V = 100.0;

// Parses "6.5 m/min", "6.5m/min", "6,5 m/min" is refused, "21.5 V". Throws
// InputError with `where` (a file and its metadata line, or the flag) for
// a missing or unknown unit, a value that is not a finite number, or one
// outside its range.
SetPoint ParseSetPoint(std::string_view text, const std::string& where);
// "6.5 m/min", shortest round-trip value.
std::string FormatSetPoint(const SetPoint& set_point);

}  // namespace gmaw
