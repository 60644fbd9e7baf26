#pragma once
// The promise every JSON reader of gmaw is held to by its fuzzer and by
// the regression test, on any bytes at all: read from a file, they are
// either refused with an InputError that names the file, or read into a
// value the reader vouches for. Any other exception (a crash to the fuzzer,
// a failure to the test), and any sanitizer report, is a broken promise.

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <system_error>
#include <string_view>
#include <vector>

#include "gmaw/core/errors.h"
#include "gmaw/design/control_spec.h"
#include "gmaw/design/design_file.h"
#include "gmaw/design/pid_gains.h"
#include "gmaw/model/circuit_model.h"

namespace gmaw::fuzz {

// One reader: its name (the fuzz target's, its corpus and regressions
// folder's), the schema its seeds carry, and the call.
struct JsonReader {
  const char* name;
  const char* schema;
  void (*read)(const std::string& path);
};

inline const std::vector<JsonReader>& JsonReaders() {
  static const std::vector<JsonReader> kReaders = {
      {"model", "gmaw-model/1", [](const std::string& path) { ReadCircuitModel(path); }},
      {"spec", "gmaw-spec/1", [](const std::string& path) { ReadControlSpec(path); }},
      {"gains", "gmaw-gains/1", [](const std::string& path) { ReadGainsFile(path); }},
      {"design", "gmaw-design/1", [](const std::string& path) { ReadDesignFile(path); }},
  };
  return kReaders;
}

inline const JsonReader& JsonReaderNamed(std::string_view name) {
  for (const JsonReader& reader : JsonReaders()) {
    if (name == reader.name) return reader;
  }
  throw std::logic_error("no JSON reader named " + std::string(name));
}

// A file of this process's own, rewritten for each input; its folder goes
// when the process exits.
inline std::string ScratchJsonPath(const JsonReader& reader) {
  struct ScratchFolder {
    std::filesystem::path path = std::filesystem::temp_directory_path() /
                                 ("gmaw-json-fuzz-" + std::to_string(::getpid()));
    ScratchFolder() { std::filesystem::create_directories(path); }
    ~ScratchFolder() {
      std::error_code ignored;
      std::filesystem::remove_all(path, ignored);
    }
  };
  static const ScratchFolder folder;
  return (folder.path / (std::string(reader.name) + ".json")).string();
}

// Whether `bytes` were read (true) or refused (false); "" in *broken if the
// promise held, what broke otherwise.
inline bool CheckJsonBytes(const JsonReader& reader, std::string_view bytes,
                           std::string* broken) {
  const std::string path = ScratchJsonPath(reader);
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);  // no fsync: one per input
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    if (!out) throw std::runtime_error("cannot write " + path);
  }
  broken->clear();
  try {
    reader.read(path);
    return true;
  } catch (const InputError& error) {
    if (std::string_view(error.what()).substr(0, path.size() + 1) != path + ":") {
      *broken = std::string("an InputError that does not name the file: ") + error.what();
    }
    return false;
  }
}

}  // namespace gmaw::fuzz
