// Filling a template: placeholders replaced, everything else copied, and
// a placeholder without a value named by file, line and column.

#include "gmaw/codegen/template_renderer.h"

#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "gmaw/core/errors.h"

namespace gmaw {
namespace {

using ::testing::HasSubstr;

std::string ErrorOf(const std::string& text, const TemplateValues& values) {
  try {
    RenderTemplate(text, values, "gain_table.hpp.in");
  } catch (const InputError& error) {
    return error.what();
  }
  return "(no error)";
}

TEST(RenderTemplate, ReplacesEachPlaceholderWithItsValue) {
  EXPECT_EQ(RenderTemplate("Kp = {{Kp}}; Ti = {{Ti_s}}; Kp again {{Kp}}\n",
                           {{"Kp", "0x1.1p+2f"}, {"Ti_s", "6e-3"}}, "t"),
            "Kp = 0x1.1p+2f; Ti = 6e-3; Kp again 0x1.1p+2f\n");
}

TEST(RenderTemplate, CopiesCxxBracesThatAreNotPlaceholders) {
  const std::string text = "struct S { int a; };\nS s = { {1} };\nint b[1] = {2};}}\n";
  EXPECT_EQ(RenderTemplate(text, {}, "t"), text);
}

TEST(RenderTemplate, NamesTheLineAndColumnOfAPlaceholderWithoutAValue) {
  const std::string error = ErrorOf("// header\nx = {{Kp}} + {{Kd}};\n", {{"Kp", "1"}});
  EXPECT_THAT(error, HasSubstr("gain_table.hpp.in:2:14"));
  EXPECT_THAT(error, HasSubstr("{{Kd}}"));
}

TEST(RenderTemplate, RefusesAPlaceholderThatIsNotClosedOrHasNoName) {
  EXPECT_THAT(ErrorOf("x = {{Kp;\n", {{"Kp", "1"}}), HasSubstr("gain_table.hpp.in:1:5"));
  EXPECT_THAT(ErrorOf("x = {{1, 2}, {3, 4}};\n", {}), HasSubstr("gain_table.hpp.in:1:5"));
}

}  // namespace
}  // namespace gmaw
