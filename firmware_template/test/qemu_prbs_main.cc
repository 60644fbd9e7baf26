// The excitation build's test image for QEMU's netduinoplus2: the proof
// case of prbs_case.hpp on the emulated Cortex-M4F, one record per control
// period on the semihosting console (record_format.hpp), then
// "prbs_tripped" and "prbs_compare_after_trip"; exit status 0, or 2 on a
// fault.

#include <cstdint>

#include "prbs_case.hpp"
#include "record_format.hpp"
#include "semihosting.hpp"

namespace gmaw::fw::test {
namespace {

char buffer[1024 + 64];
std::uint32_t used = 0;

void Flush() {
  buffer[used] = '\0';
  WriteConsole(buffer);
  used = 0;
}

void Put(const char* begin, const char* end) {
  while (begin != end) {
    if (used == 1024) Flush();
    buffer[used++] = *begin++;
  }
}

void PutLine(const char* key, std::uint32_t value) {
  const char* k = key;
  while (*k != '\0') ++k;
  Put(key, k);
  char digits[12];
  char* end = digits + sizeof digits;
  char* p = end;
  do {
    *--p = static_cast<char>('0' + value % 10);
    value /= 10;
  } while (value != 0);
  const char space = ' ', newline = '\n';
  Put(&space, &space + 1);
  Put(p, end);
  Put(&newline, &newline + 1);
}

}  // namespace
}  // namespace gmaw::fw::test

extern "C" void gmaw_control_interrupt() { gmaw::fw::test::Exit(2); }
extern "C" void gmaw_fault_handler() { gmaw::fw::test::Exit(2); }

extern "C" void gmaw_main() {
  using namespace gmaw::fw::test;
  const PrbsCaseOutcome outcome = RunPrbsCase([](const StepRecord& record) {
    char line[kRecordLineLength];
    Put(line, FormatRecord(line, record));
  });
  PutLine("prbs_tripped", outcome.tripped ? 1u : 0u);
  PutLine("prbs_compare_after_trip", outcome.compare_after_trip);
  Flush();
  Exit(0);
}
