#include "gmaw/core/number_text.h"

#include <cmath>
#include <cstdio>
#include <sstream>

namespace gmaw {

std::string FormatDouble(const char* format, double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, format, value);
  return buffer;
}

std::string FormatMicroseconds(double t_s) {
  if (!std::isfinite(t_s)) return "never";
  std::ostringstream out;
  out.precision(4);
  out << t_s * 1e6 << " us";
  return out.str();
}

}  // namespace gmaw
