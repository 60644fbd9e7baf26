#pragma once
// The files a fuzzer's corpus or regression folder keeps
// (tests/fuzz/corpus/NAME, tests/fuzz/regressions/NAME), in name order;
// none when the folder does not exist yet (no crash kept).

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

namespace gmaw::fuzz {

inline std::vector<std::filesystem::path> KeptInputs(const std::string& folder) {
  std::vector<std::filesystem::path> files;
  const std::filesystem::path path = std::filesystem::path(GMAW_SOURCE_DIR) / folder;
  if (!std::filesystem::exists(path)) return files;
  for (const auto& entry : std::filesystem::directory_iterator(path)) {
    if (entry.is_regular_file()) files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

}  // namespace gmaw::fuzz
