// The welding procedure's set-point, as a log's metadata line and the
// command line write it: "6.5 m/min" or "21.5 V".

#include "gmaw/model/set_point.h"

#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "testing/input_error.h"

namespace gmaw {
namespace {

using ::testing::HasSubstr;

std::string SetPointErrorOf(const std::string& text) {
  return testing::InputErrorOf([&] { ParseSetPoint(text, "--set-point"); });
}

TEST(SetPoint, ReadsAWireFeedWithOrWithoutTheSpace) {
  for (const char* text : {"6.5 m/min", "6.5m/min", "  6.5   m/min ", "6.5e0 m/min"}) {
    const SetPoint set_point = ParseSetPoint(text, "test");
    EXPECT_EQ(set_point.variable, SetPointVariable::kWireFeedSpeed) << text;
    EXPECT_EQ(set_point.value, 6.5) << text;
  }
}

TEST(SetPoint, ReadsAVoltage) {
  const SetPoint set_point = ParseSetPoint("21.5 V", "test");
  EXPECT_EQ(set_point.variable, SetPointVariable::kVoltage);
  EXPECT_EQ(set_point.value, 21.5);
}

TEST(SetPoint, RefusesNamingWhereAndWhy) {
  EXPECT_THAT(SetPointErrorOf("6,5 m/min"), HasSubstr("--set-point: set-point \"6,5 m/min\""));
  EXPECT_THAT(SetPointErrorOf("6,5 m/min"), HasSubstr("decimal separator is a point"));
  EXPECT_THAT(SetPointErrorOf("6.5"), HasSubstr("unit is missing"));
  EXPECT_THAT(SetPointErrorOf("6.5 m/s"), HasSubstr("unknown unit \"m/s\""));
  EXPECT_THAT(SetPointErrorOf("m/min"), HasSubstr("expected a number"));
  EXPECT_THAT(SetPointErrorOf(""), HasSubstr("expected a number"));
  EXPECT_THAT(SetPointErrorOf("+6.5 m/min"), HasSubstr("expected a number"));
  EXPECT_THAT(SetPointErrorOf("nan m/min"), HasSubstr("not a finite number"));
  EXPECT_THAT(SetPointErrorOf("inf V"), HasSubstr("not a finite number"));
  EXPECT_THAT(SetPointErrorOf("0 m/min"), HasSubstr("(0, 30] m/min"));
  EXPECT_THAT(SetPointErrorOf("-3 m/min"), HasSubstr("(0, 30] m/min"));
  EXPECT_THAT(SetPointErrorOf("31 m/min"), HasSubstr("(0, 30] m/min"));
  EXPECT_THAT(SetPointErrorOf("101 V"), HasSubstr("(0, 100] V"));
  EXPECT_EQ(SetPointErrorOf("30 m/min"), "(no error)");
  EXPECT_EQ(SetPointErrorOf("100 V"), "(no error)");
}

TEST(SetPoint, FormatsTheShortestTextThatReadsBackTheSameValue) {
  EXPECT_EQ(FormatSetPoint({SetPointVariable::kWireFeedSpeed, 6.5}), "6.5 m/min");
  EXPECT_EQ(FormatSetPoint({SetPointVariable::kWireFeedSpeed, 10}), "10 m/min");
  EXPECT_EQ(FormatSetPoint({SetPointVariable::kVoltage, 21.5}), "21.5 V");
  for (const double value : {0.1, 1.0 / 3.0, 7.000000000000001, 29.999999999999996}) {
    const SetPoint set_point{SetPointVariable::kWireFeedSpeed, value};
    EXPECT_EQ(ParseSetPoint(FormatSetPoint(set_point), "test").value, value);
  }
}

TEST(SetPoint, NamesItsVariablesInJsonAndByUnit) {
  EXPECT_STREQ(SetPointVariableKey(SetPointVariable::kWireFeedSpeed), "wire_feed_speed");
  EXPECT_STREQ(SetPointVariableKey(SetPointVariable::kVoltage), "voltage_set_point");
  EXPECT_EQ(SetPointVariableFromName("wire_feed_speed"), SetPointVariable::kWireFeedSpeed);
  EXPECT_EQ(SetPointVariableFromName("m/min"), SetPointVariable::kWireFeedSpeed);
  EXPECT_EQ(SetPointVariableFromName("voltage_set_point"), SetPointVariable::kVoltage);
  EXPECT_EQ(SetPointVariableFromName("V"), SetPointVariable::kVoltage);
  EXPECT_EQ(SetPointVariableFromName("voltage"), std::nullopt);
}

}  // namespace
}  // namespace gmaw
