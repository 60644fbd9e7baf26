#pragma once
// A tool's command line parsed without starting a process.

#include <algorithm>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace gmaw::testing {

// The options `add_options(app, options)` declares for the tool `program`,
// parsed from `args` (without the program's name), as the tool would
// parse them. Throws CLI11's errors as the tool's parser would.
template <typename Options, typename AddOptions>
Options ParseToolOptions(const char* program, AddOptions add_options,
                         std::vector<std::string> args) {
  CLI::App app{"", program};
  Options options;
  add_options(app, options);
  std::reverse(args.begin(), args.end());  // CLI11 takes them last first
  app.parse(args);
  return options;
}

}  // namespace gmaw::testing
