#pragma once
// A buffered line writer on the semihosting console, for the test images:
// text, and "key value" lines with a decimal value (no printf on the
// target).

#include <cstdint>

#include "semihosting.hpp"

namespace gmaw::fw::test {

class Console {
 public:
  void Write(const char* begin, const char* end) {
    while (begin != end) {
      if (used_ == kCapacity) Flush();
      buffer_[used_++] = *begin++;
    }
  }
  void Line(const char* key, std::uint32_t value) {
    const char* k = key;
    while (*k != '\0') ++k;
    Write(key, k);
    char digits[12];
    char* end = digits + sizeof digits;
    char* p = end;
    do {
      *--p = static_cast<char>('0' + value % 10);
      value /= 10;
    } while (value != 0);
    const char space = ' ', newline = '\n';
    Write(&space, &space + 1);
    Write(p, end);
    Write(&newline, &newline + 1);
  }
  void Flush() {
    buffer_[used_] = '\0';
    WriteConsole(buffer_);
    used_ = 0;
  }

 private:
  static constexpr std::uint32_t kCapacity = 1024;
  char buffer_[kCapacity + 1];
  std::uint32_t used_ = 0;
};

}  // namespace gmaw::fw::test
