// The JSON readers' fuzzers' past crash inputs (tests/fuzz/regressions/
// NAME/) and their seeds (each data/*.json and tests/golden/*.json of the
// reader's schema, with tests/fuzz/corpus/NAME/), read back in every
// build: each must be refused with an InputError naming the file or be
// read (tests/fuzz/json_fuzz_check.h), never crash; every seed is read.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "fuzz/kept_inputs.h"
#include "fuzz/json_fuzz_check.h"
#include "gmaw/core/file_io.h"

namespace gmaw {
namespace {

std::vector<std::filesystem::path> SeedsOf(const fuzz::JsonReader& reader) {
  std::vector<std::filesystem::path> seeds = fuzz::KeptInputs(std::string("tests/fuzz/corpus/") + reader.name);
  for (const char* folder : {"data", "tests/golden"}) {
    for (const auto& file : fuzz::KeptInputs(folder)) {
      if (file.extension() != ".json") continue;
      // The file's own schema, not one quoted inside it (design.json holds
      // its spec, gmaw-spec/1, and is no spec).
      const nlohmann::json document = nlohmann::json::parse(ReadFile(file.string()));
      if (document.is_object() && document.value("schema", "") == reader.schema) {
        seeds.push_back(file);
      }
    }
  }
  return seeds;
}

TEST(JsonFuzzRegressions, EveryPastCrashInputIsRefusedNamingTheFileOrRead) {
  for (const fuzz::JsonReader& reader : fuzz::JsonReaders()) {
    for (const auto& file : fuzz::KeptInputs(std::string("tests/fuzz/regressions/") + reader.name)) {
      std::string broken;
      fuzz::CheckJsonBytes(reader, ReadFile(file.string()), &broken);
      EXPECT_EQ(broken, "") << reader.name << ": " << file;
    }
  }
}

TEST(JsonFuzzRegressions, EveryReaderHasSeedsOfItsSchemaAndReadsThem) {
  for (const fuzz::JsonReader& reader : fuzz::JsonReaders()) {
    const auto seeds = SeedsOf(reader);
    EXPECT_GE(seeds.size(), 1u) << reader.name;
    for (const auto& file : seeds) {
      std::string broken;
      EXPECT_TRUE(fuzz::CheckJsonBytes(reader, ReadFile(file.string()), &broken))
          << reader.name << ": " << file << " is refused";
      EXPECT_EQ(broken, "") << file;
    }
  }
}

}  // namespace
}  // namespace gmaw
