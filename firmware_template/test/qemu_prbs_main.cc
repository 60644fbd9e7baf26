// The excitation build's test image for QEMU's netduinoplus2: the proof
// case of prbs_case.hpp on the emulated Cortex-M4F, one record per control
// period on the semihosting console (record_format.hpp), then
// "prbs_tripped" and "prbs_compare_after_trip"; exit status 0, or 2 on a
// fault.

#include <cstdint>

#include "console.hpp"
#include "prbs_case.hpp"
#include "record_format.hpp"
#include "semihosting.hpp"

namespace gmaw::fw::test {
namespace {

Console console;

}  // namespace
}  // namespace gmaw::fw::test

extern "C" void gmaw_control_interrupt() { gmaw::fw::test::Exit(2); }
extern "C" void gmaw_fault_handler() { gmaw::fw::test::Exit(2); }

extern "C" void gmaw_main() {
  using namespace gmaw::fw::test;
  const PrbsCaseOutcome outcome = RunPrbsCase([](const StepRecord& record) {
    char line[kRecordLineLength];
    console.Write(line, FormatRecord(line, record));
  });
  console.Line("prbs_tripped", outcome.tripped ? 1u : 0u);
  console.Line("prbs_compare_after_trip", outcome.compare_after_trip);
  console.Flush();
  Exit(0);
}
