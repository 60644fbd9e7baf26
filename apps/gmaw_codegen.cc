#include "gmaw_codegen_cli.h"
#include "tool_main.h"
#include "gmaw/model/machine.h"

int main(int argc, char** argv) {
  CLI::App app{"", "gmaw-codegen"};
  gmaw::CodegenOptions options;
  gmaw::AddCodegenOptions(app, options);
  gmaw::AddExampleFlag(app, "--example-machine", "machine.json (gmaw-machine/1)", gmaw::ExampleMachineJson);
  return gmaw::RunTool(app, argc, argv, [&] { return gmaw::RunCodegen(options); });
}
