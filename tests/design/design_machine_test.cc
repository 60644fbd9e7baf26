// gmaw-design --machine: the spec and the model are checked against the
// machine before anything is designed, and nothing is written when they
// contradict it.

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "gmaw/core/errors.h"
#include "gmaw/design/control_spec.h"
#include "gmaw/design/design_command.h"
#include "gmaw/model/circuit_model.h"
#include "gmaw/model/machine.h"
#include "testing/input_error.h"
#include "testing/data_dir.h"

namespace gmaw {
namespace {

using ::testing::HasSubstr;

using testing::kData;

std::string Contradiction(const MachineDescription& machine, const CircuitModel& model,
                          const ControlSpec& spec) {
  const std::string error = testing::InputErrorOf([&] {
    CheckDesignInputsAgainstMachine(machine, "machine.json", model, "model.json", spec,
                                    "spec.json");
  });
  return error == "(no error)" ? "" : error;
}

TEST(DesignForAMachine, ThePapersSpecAndModelFitThePapersMachine) {
  EXPECT_EQ(Contradiction(ReadMachineDescription(kData + "machine-paper.json"),
                          ReadCircuitModel(kData + "model-paper.json"),
                          ReadControlSpec(kData + "spec-paper.json")),
            "");
}

TEST(DesignForAMachine, AModelIdentifiedWithAnotherSourceIsRefusedNamingBothFiles) {
  MachineDescription machine = ReadMachineDescription(kData + "machine-paper.json");
  machine.source.L_H = 2.5e-4;
  const std::string message = Contradiction(machine, ReadCircuitModel(kData + "model-paper.json"),
                                            ReadControlSpec(kData + "spec-paper.json"));
  EXPECT_THAT(message, HasSubstr("model.json and machine.json"));
  EXPECT_THAT(message, HasSubstr("L_H = 0.00025 H"));
}

TEST(DesignForAMachine, ASpecAtAnotherRateOrBeyondTheConverterIsRefused) {
  const MachineDescription machine = ReadMachineDescription(kData + "machine-paper.json");
  const CircuitModel model = ReadCircuitModel(kData + "model-paper.json");
  ControlSpec spec = ReadControlSpec(kData + "spec-paper.json");
  spec.control_rate_Hz = 40e3;
  EXPECT_THAT(Contradiction(machine, model, spec), HasSubstr("control_rate_Hz = 40000"));
  spec = ReadControlSpec(kData + "spec-paper.json");
  spec.e_w_max_V = 150;
  EXPECT_THAT(Contradiction(machine, model, spec), HasSubstr("[0, 150] V"));
}

TEST(DesignForAMachine, TheCommandChecksBeforeDesigningAndWritesNothing) {
  const std::string output =
      (std::filesystem::temp_directory_path() / "gmaw-design-machine-test.json").string();
  std::filesystem::remove(output);
  DesignCommandOptions options;
  options.model_path = kData + "model-paper.json";
  options.spec_path = kData + "spec-paper.json";
  options.output_path = output;
  // The paper's machine at 50 kHz: the 100 kHz spec is for another firmware.
  const std::string machine_path =
      (std::filesystem::temp_directory_path() / "gmaw-design-machine-50k.json").string();
  {
    std::ostringstream text;
    text << R"({ "schema": "gmaw-machine/1", "name": "at 50 kHz",
      "source": { "L_H": 1.8e-4, "RL_ohm": 0.016 },
      "converter": { "full_duty_e_w_V": 200, "duty_limits": [0, 0.5], "pwm_rate_Hz": 50000 },
      "control_rate_Hz": 50000,
      "adc": { "i_w": { "A_per_count": 0.15 }, "u_arc": { "V_per_count": 0.02 } },
      "trips": { "overcurrent_A": 550 } })";
    std::ofstream(machine_path) << text.str();
  }
  options.machine_path = machine_path;
  std::ostringstream out;
  EXPECT_THROW(RunDesignCommand(options, out), InputError);
  EXPECT_FALSE(std::filesystem::exists(output));
  std::filesystem::remove(machine_path);
}

}  // namespace
}  // namespace gmaw
