#include "gmaw_design_cli.h"
#include "tool_main.h"
#include "gmaw/model/machine.h"
#include "gmaw/design/control_spec.h"

int main(int argc, char** argv) {
  CLI::App app{"", "gmaw-design"};
  gmaw::DesignToolOptions options;
  gmaw::AddDesignOptions(app, options);
  gmaw::AddExampleFlag(app, "--example-spec", "spec.json (gmaw-spec/1)", gmaw::ExampleControlSpecJson);
  gmaw::AddExampleFlag(app, "--example-machine", "machine.json (gmaw-machine/1)", gmaw::ExampleMachineJson);
  return gmaw::RunTool(app, argc, argv, [&] { return gmaw::RunDesign(options); });
}
