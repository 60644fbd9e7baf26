// The JSON helpers every reader goes through: a number the parser cannot
// hold and an integer out of its range are bad input that names the file,
// the line and the JSON path, and says what would be accepted.

#include "gmaw/core/json_file.h"
#include "testing/input_error.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "gmaw/core/errors.h"

namespace gmaw {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::StartsWith;

TEST(JsonDocument, NamesFileLineAndPathOfANumberBeyondTheRangeOfADouble) {
  const std::string text =
      "{ \"schema\": \"gmaw-model/1\",\n  \"arc\": { \"parameters\": [1, 2,\n 1e400 ] } }\n";
  EXPECT_THAT(testing::InputErrorOf([&] { JsonDocument::Parse(text, "model.json"); }),
              AllOf(StartsWith("model.json:3:"), HasSubstr("$.arc.parameters[2]: "),
                    HasSubstr("beyond the range of a double"), HasSubstr("1.7976931348623157e308")));
  EXPECT_THAT(testing::InputErrorOf([] { JsonDocument::Parse("{\"a\": -1e999}", "spec.json"); }),
              StartsWith("spec.json:1:"));
  EXPECT_THAT(testing::InputErrorOf([] { JsonDocument::Parse("{\"a\": -1e999}", "spec.json"); }),
              HasSubstr("$.a: "));
  // An integer too long for 64 bits is read as a double, and so is fine
  // up to the same range.
  EXPECT_NO_THROW(JsonDocument::Parse("[123456789012345678901234567890]", "x.json"));
}

TEST(JsonDocument, NamesThePathWhereTheSyntaxBreaks) {
  EXPECT_THAT(testing::InputErrorOf([] { JsonDocument::Parse("{\"a\": {\"b\": [1, 2,, 3]}}", "d.json"); }),
              AllOf(StartsWith("d.json:1:"), HasSubstr("$.a.b[2]: not valid JSON")));
}

TEST(JsonNode, ReadsAnIntegerOnlyInsideItsRangeAndSaysTheRange) {
  const JsonDocument document = JsonDocument::Parse(
      R"({ "big": 4294967296, "huge": 18446744073709551615, "low": -9223372036854775808,
           "half": 2.5, "whole_float": 2.0, "ok": 4294967295 })",
      "design.json");
  const JsonNode root = document.root();
  EXPECT_EQ(root.At("ok").IntegerIn(0, 0xFFFFFFFFll), 0xFFFFFFFFll);
  EXPECT_THAT(testing::InputErrorOf([&] { root.At("big").IntegerIn(0, 0xFFFFFFFFll); }),
              AllOf(StartsWith("design.json: $.big: "),
                    HasSubstr("expected an integer in [0, 4294967295], found 4294967296")));
  // Beyond long long: refused, not wrapped to a negative number.
  EXPECT_THAT(testing::InputErrorOf([&] { root.At("huge").Integer(); }),
              HasSubstr("$.huge: expected an integer in [-9223372036854775808, "
                        "9223372036854775807], found 18446744073709551615"));
  EXPECT_EQ(root.At("low").Integer(), -9223372036854775807ll - 1);
  EXPECT_THAT(testing::InputErrorOf([&] { root.At("low").IntegerIn(0, 10); }), HasSubstr("in [0, 10]"));
  // Never truncated.
  EXPECT_THAT(testing::InputErrorOf([&] { root.At("half").IntegerIn(0, 10); }),
              HasSubstr("$.half: expected an integer in [0, 10], found 2.5"));
  EXPECT_THAT(testing::InputErrorOf([&] { root.At("whole_float").Integer(); }), HasSubstr("found 2.0"));
  // A non-negative value (the parser keeps it unsigned) below a positive
  // minimum: refused too.
  EXPECT_THAT(testing::InputErrorOf([&] { root.At("ok").IntegerIn(4294967296ll, 5000000000ll); }),
              HasSubstr("expected an integer in [4294967296, 5000000000], found 4294967295"));
}

}  // namespace
}  // namespace gmaw
