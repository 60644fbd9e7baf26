// machine.json's optional "set_point_input": the operator's potentiometer
// on one of ADC1's regular channels, its default when absent, its ranges
// checked with JSON paths, and written back only when given.

#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "gmaw/core/json_file.h"
#include "gmaw/model/machine.h"
#include "testing/input_error.h"

namespace gmaw {
namespace {

using ::testing::HasSubstr;

const std::string kSetPointMachinePath = GMAW_SOURCE_DIR "/data/machine-paper.json";

nlohmann::json SetPointMachineJson() {
  nlohmann::json json = nlohmann::json::parse(
      MachineDescriptionJson(ReadMachineDescription(kSetPointMachinePath)));
  json["set_point_input"] = {{"adc_channel", 4},      {"pin", "PA4"},
                             {"per_count", 0.01},     {"offset_counts", 100},
                             {"sample_rate_Hz", 500}, {"time_constant_s", 0.05},
                             {"deadband", 0.1}};
  return json;
}

MachineDescription SetPointRead(const nlohmann::json& json) {
  const JsonDocument document = JsonDocument::Parse(json.dump(), "machine.json");
  return ReadMachineDescription(document.root());
}

std::string SetPointErrorReading(const nlohmann::json& json) {
  return testing::InputErrorOf([&] { SetPointRead(json); });
}

TEST(MachineSetPointInput, IsTheTemplatesPotentiometerOnPA3WhenAbsent) {
  const MachineDescription machine = ReadMachineDescription(kSetPointMachinePath);
  EXPECT_FALSE(machine.set_point_input_given);
  const SetPointInput& s = machine.set_point_input;
  EXPECT_EQ(s.adc_channel, 3);
  EXPECT_EQ(s.pin, "PA3");
  EXPECT_EQ(s.per_count, 0.0036630037);
  EXPECT_EQ(s.offset_counts, 0);
  EXPECT_EQ(s.sample_rate_Hz, 1000);
  EXPECT_EQ(s.time_constant_s, 0.02);
  EXPECT_EQ(s.deadband, 0.02);
  // Absent, it is not written back: machine.json and the designs that
  // embed it keep their bytes.
  EXPECT_EQ(MachineDescriptionJson(machine).find("set_point_input"), std::string::npos);
}

TEST(MachineSetPointInput, IsReadAndWrittenBackWhenGiven) {
  const MachineDescription machine = SetPointRead(SetPointMachineJson());
  EXPECT_TRUE(machine.set_point_input_given);
  EXPECT_EQ(machine.set_point_input.adc_channel, 4);
  EXPECT_EQ(machine.set_point_input.pin, "PA4");
  EXPECT_EQ(machine.set_point_input.offset_counts, 100);
  const std::string json = MachineDescriptionJson(machine);
  EXPECT_EQ(MachineDescriptionJson(SetPointRead(nlohmann::json::parse(json))), json);
  EXPECT_TRUE(SetPointRead(nlohmann::json::parse(ExampleMachineJson())).set_point_input_given);
}

TEST(MachineSetPointInput, GivesTheReadingPeriodAndTheFiltersCoefficient) {
  const SetPointInput input;  // 1 kHz at 100 kHz, tau 20 ms
  EXPECT_EQ(input.control_periods_per_reading(100e3), 100u);
  // a = T_s / (tau + T_s) = 1 ms / 21 ms.
  EXPECT_DOUBLE_EQ(input.filter_a(100e3), 1.0 / 21.0);
  SetPointInput unfiltered;
  unfiltered.time_constant_s = 0;
  EXPECT_EQ(unfiltered.filter_a(100e3), 1.0);
}

TEST(MachineSetPointInput, NamesEachChannelsPin) {
  EXPECT_EQ(AdcChannelPin(2), "PA2");
  EXPECT_EQ(AdcChannelPin(7), "PA7");
  EXPECT_EQ(AdcChannelPin(8), "PB0");
  EXPECT_EQ(AdcChannelPin(9), "PB1");
  EXPECT_EQ(AdcChannelPin(10), "PC0");
  EXPECT_EQ(AdcChannelPin(15), "PC5");
  EXPECT_EQ(AdcChannelPin(16), "");
}

TEST(MachineSetPointInput, RefusesOutOfRangeValuesWithTheirJsonPath) {
  const auto with = [](const char* key, const nlohmann::json& value) {
    nlohmann::json json = SetPointMachineJson();
    json["set_point_input"][key] = value;
    return SetPointErrorReading(json);
  };
  EXPECT_THAT(with("adc_channel", 0), HasSubstr("$.set_point_input.adc_channel"));  // I_W's
  EXPECT_THAT(with("adc_channel", 16), HasSubstr("$.set_point_input.adc_channel"));
  EXPECT_THAT(with("pin", "PA3"), HasSubstr("$.set_point_input.pin"));
  EXPECT_THAT(with("pin", "PA3"), HasSubstr("PA4"));
  EXPECT_THAT(with("per_count", 0), HasSubstr("$.set_point_input.per_count"));
  EXPECT_THAT(with("offset_counts", 5000), HasSubstr("$.set_point_input.offset_counts"));
  EXPECT_THAT(with("sample_rate_Hz", 0.5), HasSubstr("$.set_point_input.sample_rate_Hz"));
  EXPECT_THAT(with("sample_rate_Hz", 3000), HasSubstr("divide control_rate_Hz"));
  EXPECT_THAT(with("time_constant_s", -1), HasSubstr("$.set_point_input.time_constant_s"));
  EXPECT_THAT(with("deadband", 100), HasSubstr("full scale"));
  EXPECT_THAT(with("gain", 1), HasSubstr("$.set_point_input"));
  nlohmann::json missing = SetPointMachineJson();
  missing["set_point_input"].erase("per_count");
  EXPECT_THAT(SetPointErrorReading(missing), HasSubstr("per_count"));
}

}  // namespace
}  // namespace gmaw
