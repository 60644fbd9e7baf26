// machine.json: the welding machine's one file, read with its ranges and
// its facts checked against each other, and against a spec.

#include "gmaw/model/machine.h"

#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "gmaw/core/errors.h"
#include "gmaw/core/json_file.h"
#include "testing/input_error.h"

namespace gmaw {
namespace {

using ::testing::HasSubstr;

const std::string kMachinePath = GMAW_SOURCE_DIR "/data/machine-paper.json";

nlohmann::json PaperMachineJson() {
  return nlohmann::json::parse(MachineDescriptionJson(ReadMachineDescription(kMachinePath)));
}

MachineDescription Read(const nlohmann::json& json) {
  const JsonDocument document = JsonDocument::Parse(json.dump(), "machine.json");
  return ReadMachineDescription(document.root());
}

std::string ErrorReading(const nlohmann::json& json) {
  return testing::InputErrorOf([&] { Read(json); });
}

TEST(MachineDescription, ReadsThePapersMachineWithTheTemplatesBoard) {
  const MachineDescription machine = ReadMachineDescription(kMachinePath);
  const MachineDescription board = TemplateMachine();
  EXPECT_EQ(machine.source.L_H, 1.8e-4);
  EXPECT_EQ(machine.source.RL_ohm, 0.016);
  EXPECT_EQ(machine.e_w_max_V(), 100.0);
  EXPECT_EQ(machine.i_w.per_count, board.i_w.per_count);
  EXPECT_EQ(machine.u_arc.per_count, board.u_arc.per_count);
  EXPECT_EQ(machine.overcurrent_trip_A, board.overcurrent_trip_A);
  EXPECT_EQ(machine.control_rate_Hz, board.control_rate_Hz);
  EXPECT_EQ(machine.pwm_periods_per_control_step(), 1u);
}

TEST(MachineDescription, ReadsBackWhatItWritesAndItsExample) {
  MachineDescription machine = ReadMachineDescription(kMachinePath);
  machine.pwm_rate_Hz = 3 * machine.control_rate_Hz;
  machine.i_w.offset_counts = 2048;
  machine.overcurrent_trip_A = 300;
  const std::string json = MachineDescriptionJson(machine);
  EXPECT_EQ(MachineDescriptionJson(Read(nlohmann::json::parse(json))), json);
  EXPECT_EQ(Read(nlohmann::json::parse(ExampleMachineJson())).name, TemplateMachine().name);
}

TEST(MachineDescription, StepsTheControllerOnceEveryWholeNumberOfPwmPeriods) {
  nlohmann::json json = PaperMachineJson();
  json["control_rate_Hz"] = 40000;
  json["converter"]["pwm_rate_Hz"] = 120000;
  EXPECT_EQ(Read(json).pwm_periods_per_control_step(), 3u);
  json["converter"]["pwm_rate_Hz"] = 100000;  // 2.5 periods per step
  EXPECT_THAT(ErrorReading(json), HasSubstr("$.converter.pwm_rate_Hz"));
  EXPECT_THAT(ErrorReading(json), HasSubstr("whole multiple"));
}

TEST(MachineDescription, TimesAnyPwmRateByTheNearestWholeHalfPeriod) {
  nlohmann::json json = PaperMachineJson();
  json["control_rate_Hz"] = 45000;
  json["converter"]["pwm_rate_Hz"] = 45000;  // 168 MHz / 90 kHz = 1866.67 clocks
  const MachineDescription at_45kHz = Read(json);
  EXPECT_EQ(at_45kHz.pwm_half_period_counts(), 1867u);
  EXPECT_DOUBLE_EQ(at_45kHz.timed_pwm_rate_Hz(), 168e6 / (2 * 1867.0));  // 44 991.97 Hz
  EXPECT_DOUBLE_EQ(at_45kHz.timed_control_rate_Hz(), at_45kHz.timed_pwm_rate_Hz());
  // Every rate the reader accepts is timed within its 0.5 %: the worst
  // rounding, half a clock in the shortest half period (500 kHz, 168).
  for (double rate_Hz = 10e3; rate_Hz <= 500e3; rate_Hz += 997) {
    json["control_rate_Hz"] = std::min(rate_Hz, 200e3);
    json["converter"]["pwm_rate_Hz"] = rate_Hz <= 200e3 ? rate_Hz : 2 * std::min(rate_Hz, 200e3);
    if (json["converter"]["pwm_rate_Hz"].get<double>() > 500e3) continue;
    const MachineDescription m = Read(json);
    EXPECT_LE(std::abs(m.timed_pwm_rate_Hz() / m.pwm_rate_Hz - 1), 0.5 / 168 + 1e-12) << rate_Hz;
  }
  json["control_rate_Hz"] = 30000.5;
  json["converter"]["pwm_rate_Hz"] = 30000.5;
  EXPECT_THAT(ErrorReading(json), HasSubstr("whole hertz"));
}

TEST(MachineDescription, RefusesATripTheCurrentAdcCannotMeasure) {
  nlohmann::json json = PaperMachineJson();
  json["trips"]["overcurrent_A"] = 700;  // 4095 x 0.15 A = 614 A
  EXPECT_THAT(ErrorReading(json), HasSubstr("$.trips.overcurrent_A"));
  EXPECT_THAT(ErrorReading(json), HasSubstr("614.25 A"));
  json["trips"]["overcurrent_A"] = 500;
  json["adc"]["i_w"]["offset_counts"] = 2048;  // a bipolar sensor: 307 A full scale
  EXPECT_THAT(ErrorReading(json), HasSubstr("full scale"));
}

TEST(MachineDescription, RefusesDutyLimitsOutOfOrderOrRange) {
  nlohmann::json json = PaperMachineJson();
  json["converter"]["duty_limits"] = {0.5, 0.2};
  EXPECT_THAT(ErrorReading(json), HasSubstr("$.converter.duty_limits"));
  json["converter"]["duty_limits"] = {0, 1.5};
  EXPECT_THAT(ErrorReading(json), HasSubstr("[0, 1]"));
  json["converter"]["duty_limits"] = {0.5};
  EXPECT_THAT(ErrorReading(json), HasSubstr("[duty_min, duty_max]"));
}

TEST(MachineDescription, RefusesAnUnknownKeyNamingTheNearestKnownOne) {
  nlohmann::json json = PaperMachineJson();
  json["adc"]["i_w"]["A_per_cnt"] = 0.15;
  EXPECT_THAT(ErrorReading(json), HasSubstr("$.adc.i_w.A_per_cnt"));
  EXPECT_THAT(ErrorReading(json), HasSubstr("A_per_count"));
}

TEST(MachineDescription, RefusesASourceOutsideTheModelsRanges) {
  nlohmann::json json = PaperMachineJson();
  json["source"]["L_H"] = 180;  // 180 uH typed as henries
  EXPECT_THAT(ErrorReading(json), HasSubstr("$.source.L_H"));
  json = PaperMachineJson();
  json["source"].erase("RL_ohm");
  EXPECT_THAT(ErrorReading(json), HasSubstr("RL_ohm"));
}

TEST(MachineContradiction, NamesASpecRateThatIsNotTheMachines) {
  const MachineDescription machine = ReadMachineDescription(kMachinePath);
  EXPECT_EQ(MachineContradiction(machine, 100e3, 0, 100), "");
  EXPECT_THAT(MachineContradiction(machine, 50e3, 0, 100), HasSubstr("control_rate_Hz = 50000"));
}

TEST(MachineContradiction, NamesE_WLimitsTheConverterCannotGive) {
  const MachineDescription machine = ReadMachineDescription(kMachinePath);
  EXPECT_THAT(MachineContradiction(machine, 100e3, 0, 150), HasSubstr("[0, 150] V"));
  EXPECT_THAT(MachineContradiction(machine, 100e3, 0, 150), HasSubstr("[0, 100] V"));
  EXPECT_THAT(MachineContradiction(machine, 100e3, -5, 100), HasSubstr("outside"));
}

}  // namespace
}  // namespace gmaw
