// gmaw-codegen writes the machine into the gain table: the design's
// $.machine, or the one named with --machine, which must then be the same;
// the header carries its ADC scaling, trip, converter limits and PWM
// periods per control step, and refuses a design the machine cannot run.

#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "gmaw/codegen/gain_table.h"
#include "gmaw/codegen/gain_table_codegen.h"
#include "gmaw/core/errors.h"
#include "gmaw/core/file_io.h"
#include "gmaw/core/output_files.h"
#include "gmaw/model/machine.h"
#include "testing/scratch_dir.h"

namespace gmaw {
namespace {

using ::testing::HasSubstr;

const std::string kMachineFixture =
    std::string(GMAW_SOURCE_DIR) + "/tests/golden/design-fixture-paper-5pct.json";
const std::string kPaperMachine = std::string(GMAW_SOURCE_DIR) + "/data/machine-paper.json";

class CodegenMachineTest : public testing::ScratchDirTest {
 protected:
  CodegenMachineTest() : ScratchDirTest("codegen_machine") {}

  void SetUp() override {
    ScratchDirTest::SetUp();
    std::filesystem::create_directories(Path("fw/templates"));
    WriteFileAtomically(Path("fw/templates/gain_table.hpp.in"),
                        ReadFile(DefaultFirmwareDir() + "/templates/gain_table.hpp.in"));
  }

  // The paper's machine with one value changed, written to machine.json.
  std::string MachineWith(const std::string& pointer, const nlohmann::json& value,
                          const std::string& name = "machine.json") {
    nlohmann::json machine = nlohmann::json::parse(ReadFile(kPaperMachine));
    machine[nlohmann::json::json_pointer(pointer)] = value;
    WriteFileAtomically(Path(name), machine.dump(2));
    return Path(name);
  }

  // The fixture design, recorded as made for the machine at `machine_path`.
  std::string DesignFor(const std::string& machine_path) {
    nlohmann::ordered_json design = nlohmann::ordered_json::parse(ReadFile(kMachineFixture));
    design["machine"]["path"] = machine_path;
    design["machine"]["sha256"] = Sha256OfFile(machine_path);
    design["machine"]["values"] = nlohmann::ordered_json::parse(
        MachineDescriptionJson(ReadMachineDescription(machine_path)));
    WriteFileAtomically(Path("design.json"), DumpJson(design));
    return Path("design.json");
  }

  CodegenSummary Generate(const std::string& design, const std::string& machine = "") {
    CodegenOptions options;
    options.design_path = design;
    options.firmware_dir = Path("fw");
    options.machine_path = machine;
    return GenerateGainTable(options);
  }

  std::string Header() { return ReadFile(Path("fw/generated/gain_table.hpp")); }
};

TEST_F(CodegenMachineTest, WritesTheDesignsMachineIntoTheHeader) {
  const std::string machine = MachineWith("/adc/i_w/A_per_count", 0.25);
  const CodegenSummary summary = Generate(DesignFor(machine));
  ASSERT_EQ(summary.status, CodegenStatus::kWritten) << summary.message;
  const std::string header = Header();
  EXPECT_THAT(header, HasSubstr("kCurrentA_per_count = 0x1p-2f"));  // 0.25
  EXPECT_THAT(header, HasSubstr("machine sha256 " + Sha256OfFile(machine)));
  EXPECT_THAT(header, HasSubstr("kPwmPeriodsPerControlStep = 1;"));
}

TEST_F(CodegenMachineTest, StepsTheControllerEverySoManyPwmPeriods) {
  const std::string machine = MachineWith("/converter/pwm_rate_Hz", 200000);
  ASSERT_EQ(Generate(DesignFor(machine)).status, CodegenStatus::kWritten);
  EXPECT_THAT(Header(), HasSubstr("kPwmRate_Hz = 200000;"));
  EXPECT_THAT(Header(), HasSubstr("kPwmPeriodsPerControlStep = 2;"));
  EXPECT_THAT(Header(), HasSubstr("kPwmHalfPeriodCounts = 420;"));  // 168 MHz / 400 kHz
}

TEST_F(CodegenMachineTest, WithNoMachineWritesTheTemplatesBoard) {
  ASSERT_EQ(Generate(kMachineFixture).status, CodegenStatus::kWritten);
  EXPECT_THAT(Header(), HasSubstr("machine sha256 none (the template's board)"));
  EXPECT_THAT(Header(), HasSubstr("kOvercurrentTrip_A = 0x1.13p+9f"));  // 550 A
}

TEST_F(CodegenMachineTest, AMachineNamedBesideTheDesignsOwnMustBeTheSame) {
  const std::string design = DesignFor(MachineWith("/trips/overcurrent_A", 500));
  const std::string other = MachineWith("/trips/overcurrent_A", 450, "other.json");
  EXPECT_THROW(Generate(design, other), InputError);
  EXPECT_FALSE(std::filesystem::exists(Path("fw/generated/gain_table.hpp")));
  EXPECT_EQ(Generate(design, Path("machine.json")).status, CodegenStatus::kWritten);
}

TEST_F(CodegenMachineTest, RefusesADesignWhoseLimitsTheNamedMachinesConverterCannotGive) {
  const std::string machine = MachineWith("/converter/full_duty_e_w_V", 150);  // 75 V at half duty
  const CodegenSummary summary = Generate(kMachineFixture, machine);
  EXPECT_EQ(summary.status, CodegenStatus::kRefused);
  EXPECT_THAT(summary.message, HasSubstr("outside the converter's"));
  EXPECT_FALSE(std::filesystem::exists(Path("fw/generated/gain_table.hpp")));
}

TEST_F(CodegenMachineTest, RefusesADesignForAnotherRateThanTheNamedMachines) {
  const std::string machine = MachineWith("/control_rate_Hz", 50000);
  const CodegenSummary summary = Generate(kMachineFixture, machine);
  EXPECT_EQ(summary.status, CodegenStatus::kRefused);
  EXPECT_THAT(summary.message, HasSubstr("not the machine's 50000 Hz"));
}

}  // namespace
}  // namespace gmaw
