// libFuzzer target for one of gmaw's JSON readers, chosen at build time
// (GMAW_FUZZ_JSON_READER: model, spec, gains or design): any bytes must be
// refused with an InputError naming the file or be read
// (json_fuzz_check.h). A broken promise traps.

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>

#include "json_fuzz_check.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const gmaw::fuzz::JsonReader& kReader =
      gmaw::fuzz::JsonReaderNamed(GMAW_FUZZ_JSON_READER);
  std::string broken;
  gmaw::fuzz::CheckJsonBytes(
      kReader, std::string_view(reinterpret_cast<const char*>(data), size), &broken);
  if (!broken.empty()) {
    std::fprintf(stderr, "%s reader: %s\n", kReader.name, broken.c_str());
    __builtin_trap();
  }
  return 0;
}
