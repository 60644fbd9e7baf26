// A weld log's set-point, from its `# set_point:` metadata line.

#include "gmaw/log/log_set_point.h"

#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "gmaw/log/weld_log.h"
#include "testing/input_error.h"

namespace gmaw {
namespace {

using ::testing::HasSubstr;

WeldLog LogSetPointTestLog(const std::string& metadata) {
  return ParseWeldLog(metadata + "t_s,e_w_V,i_w_A,u_arc_V\n0,21,130,23\n2e-05,21,131,23\n",
                      "weld.csv");
}

TEST(LogSetPoint, ReadsTheMetadataLine) {
  const auto set_point =
      LogSetPoint(LogSetPointTestLog("# source: bench\n# set_point: 6.5 m/min\n"));
  ASSERT_TRUE(set_point.has_value());
  EXPECT_EQ(set_point->variable, SetPointVariable::kWireFeedSpeed);
  EXPECT_EQ(set_point->value, 6.5);
  const auto voltage = LogSetPoint(LogSetPointTestLog("# set_point: 21.5 V\n"));
  ASSERT_TRUE(voltage.has_value());
  EXPECT_EQ(voltage->variable, SetPointVariable::kVoltage);
}

TEST(LogSetPoint, IsAbsentWithoutTheLine) {
  EXPECT_EQ(LogSetPoint(LogSetPointTestLog("# source: bench\n")), std::nullopt);
}

TEST(LogSetPoint, RefusesAMalformedLineNamingTheLogAndTheLine) {
  const std::string error = testing::InputErrorOf(
      [] { LogSetPoint(LogSetPointTestLog("# set_point: 6,5 m/min\n")); });
  EXPECT_THAT(error, HasSubstr("weld.csv: metadata `# set_point: 6,5 m/min`"));
  EXPECT_THAT(error, HasSubstr("decimal separator"));
  EXPECT_THAT(testing::InputErrorOf([] { LogSetPoint(LogSetPointTestLog("# set_point:\n")); }),
              HasSubstr("expected a number"));
}

TEST(LogSetPoint, RefusesTwoLinesThatDisagree) {
  EXPECT_THAT(testing::InputErrorOf([] {
                LogSetPoint(LogSetPointTestLog("# set_point: 6.5 m/min\n# set_point: 7 m/min\n"));
              }),
              HasSubstr("two set-points"));
  EXPECT_NE(LogSetPoint(LogSetPointTestLog("# set_point: 7 m/min\n# set_point: 7.0 m/min\n")),
            std::nullopt);
}

}  // namespace
}  // namespace gmaw
