#pragma once
// Numbers as the tools print them and the reports tabulate them.

#include <string>

namespace gmaw {

// printf of one double: FormatDouble("%.3g V", 14.4) is "14.4 V". The
// format takes exactly one floating-point conversion; the text is cut at
// 63 characters.
std::string FormatDouble(const char* format, double value);

// A time in microseconds to 4 significant digits, "90 us"; "never" for a
// time that is not finite (a loop that does not settle).
std::string FormatMicroseconds(double t_s);

}  // namespace gmaw
