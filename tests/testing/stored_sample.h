// A value as a weld log keeps it: its signals are float32
// (libident/log/include/gmaw/log/sample_column.h).
#pragma once

namespace gmaw::testing {

inline double AsStored(double value) { return static_cast<double>(static_cast<float>(value)); }

// The rounding of one value to float32: half of its last place, 2^-24
// relative (6e-8).
inline constexpr double kStoredRelativeRounding = 0x1p-24;

}  // namespace gmaw::testing
