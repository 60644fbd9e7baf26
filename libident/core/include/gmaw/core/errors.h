#pragma once
// The two kinds of failure every gmaw tool tells apart, and the exit status
// each maps to (../INTERFACES.md): bad input is the user's to fix (exit 2),
// a result that is not usable is the data's or the spec's (exit 3).
//
// Broken preconditions inside the libraries throw std::invalid_argument or
// std::logic_error with the offending values in the message (exit 1).

#include <cstddef>
#include <stdexcept>
#include <string>

namespace gmaw {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;
inline constexpr int kExitBadInput = 2;
inline constexpr int kExitUnusableResult = 3;

// Bad input: a file that cannot be read, a malformed row, a JSON value of
// the wrong type or unit. what() names the file and line (and column) or
// the JSON path, so the user can go straight to it.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// "file:line:column: message" (line and column 1-based; a zero is omitted).
std::string FileLocation(const std::string& path, std::size_t line,
                         std::size_t column = 0);

// A computation that finished but whose result must not be used: an
// identification that did not converge, a design that misses its spec.
class UnusableResult : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Input this machine has not the memory for (a weld log of gigabytes):
// what() names the file, its size and what reading it takes (exit 1).
class OutOfMemory : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace gmaw
