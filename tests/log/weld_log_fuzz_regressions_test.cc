// The fuzzer's past crash inputs (tests/fuzz/regressions/weld_log/) and its
// seed corpus (tests/fuzz/corpus/weld_log/), read back in every build: each must be refused with an
// InputError naming the file or read into a whole log
// (tests/fuzz/weld_log_fuzz_check.h), never crash.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "fuzz/kept_inputs.h"
#include "fuzz/weld_log_fuzz_check.h"
#include "gmaw/core/file_io.h"

namespace gmaw {
namespace {

TEST(WeldLogFuzzRegressions, EveryPastCrashInputIsRefusedOrReadWhole) {
  for (const auto& file : fuzz::KeptInputs("tests/fuzz/regressions/weld_log")) {
    const std::string bytes = ReadFile(file.string());
    for (const LogReadOptions& options : fuzz::ReaderOptionSets()) {
      EXPECT_EQ(fuzz::CheckWeldLogBytes(bytes, options), "") << file;
    }
  }
}

TEST(WeldLogFuzzRegressions, EverySeedIsReadWholeByAtLeastOneOfTheToolsReaders) {
  const auto seeds = fuzz::KeptInputs("tests/fuzz/corpus/weld_log");
  ASSERT_GE(seeds.size(), 3u);
  for (const auto& file : seeds) {
    const std::string bytes = ReadFile(file.string());
    int read = 0;
    for (const LogReadOptions& options : fuzz::ReaderOptionSets()) {
      EXPECT_EQ(fuzz::CheckWeldLogBytes(bytes, options), "") << file;
      try {
        ParseWeldLog(bytes, fuzz::kFuzzLogName, options);
        ++read;
      } catch (const InputError&) {
      }
    }
    EXPECT_GE(read, 1) << file << " reaches no further than the header";
  }
}

}  // namespace
}  // namespace gmaw
