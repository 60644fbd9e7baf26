#pragma once
// A number read from a JSON file with the physical range it is accepted
// in, so that a value the computations cannot use (1e300 ohm, a gain that
// overflows the controller's float, a ramp of 1e300 A/s) is refused where
// it was written, with its JSON path and the range: "spec.json:
// $.short_circuit.ramp_A_per_s: expected a number in [1000, 1e+06] A/s,
// found 1e+300".

#include <string_view>

#include "gmaw/core/json_file.h"

namespace gmaw {

// The finite number at `node`, which must lie in [lo, hi]; `unit` (may be
// empty) is printed after the range. Throws InputError otherwise.
double NumberInRange(const JsonNode& node, double lo, double hi, std::string_view unit);

// The range as the messages print it: "[1e-06, 10] ohm".
std::string DescribeRange(double lo, double hi, std::string_view unit);

}  // namespace gmaw
