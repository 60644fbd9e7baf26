#pragma once
// What every gmaw tool's main() shares: --version, parsing, and the mapping
// of outcomes to the exit status of INTERFACES.md
//   0 done; 2 bad usage or bad input; 3 result not usable; 1 anything else.
//
// A tool is an options struct, a function that adds its options to a
// CLI::App (in the tool's *_cli.h, so tests can drive the parser without a
// process), and a run function that calls the libraries.

#include <exception>
#include <functional>
#include <new>
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>

#include "gmaw/codegen/version.h"
#include "gmaw/core/errors.h"

namespace gmaw {

// --example-NAME: prints a document to start from (its description says
// what each key means) and exits 0, whatever else the command line lacks.
inline void AddExampleFlag(CLI::App& app, const std::string& flag, const std::string& what,
                           std::string (*example)()) {
  app.add_flag_callback(
         flag,
         [example] {
           std::cout << example();
           throw CLI::Success();
         },
         "print an example " + what + " and exit")
      ->trigger_on_parse();
}

// Parses argv into `app` and runs `body`, which returns the exit status.
// Messages go to stderr prefixed with the tool's name.
inline int RunTool(CLI::App& app, int argc, char** argv,
                   const std::function<int()>& body) {
  const std::string tool = app.get_name();
  app.set_version_flag("--version", std::string(tool) + " " + ToolchainVersion());
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& success) {
    return app.exit(success);  // --help, --version
  } catch (const CLI::ParseError& error) {
    app.exit(error);
    return kExitBadInput;
  }
  try {
    return body();
  } catch (const InputError& error) {
    std::cerr << tool << ": error: " << error.what() << "\n";
    return kExitBadInput;
  } catch (const UnusableResult& error) {
    std::cerr << tool << ": result not usable: " << error.what() << "\n";
    return kExitUnusableResult;
  } catch (const OutOfMemory& error) {
    std::cerr << tool << ": error: " << error.what() << "\n";
    return kExitFailure;
  } catch (const std::bad_alloc&) {
    std::cerr << tool << ": error: out of memory (a weld log takes about 12 bytes a sample; "
                         "INTERFACES.md, \"Memory\")\n";
    return kExitFailure;
  } catch (const std::exception& error) {
    std::cerr << tool << ": internal error: " << error.what() << "\n";
    return kExitFailure;
  }
}

}  // namespace gmaw
