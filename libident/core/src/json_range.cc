#include "gmaw/core/json_range.h"

#include <cstdio>
#include <string>

namespace gmaw {
namespace {

// 200000 rather than 2e+05, 1e-06 for small values.
std::string Shortest(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.12g", value);
  return buffer;
}

}  // namespace

std::string DescribeRange(double lo, double hi, std::string_view unit) {
  std::string text = "[" + Shortest(lo) + ", " + Shortest(hi) + "]";
  if (!unit.empty()) {
    text += ' ';
    text += unit;
  }
  return text;
}

double NumberInRange(const JsonNode& node, double lo, double hi, std::string_view unit) {
  if (!node.json().is_number()) node.Number();  // fails: names the type
  const double value = node.json().get<double>();
  if (!(value >= lo && value <= hi)) {
    node.Fail("expected a number in " + DescribeRange(lo, hi, unit) + ", found " +
              node.json().dump());
  }
  return value;
}

}  // namespace gmaw
