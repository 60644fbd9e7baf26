#include "gmaw/codegen/template_renderer.h"

#include <cctype>
#include <cstddef>

#include "gmaw/core/errors.h"

namespace gmaw {
namespace {

bool IsNameCharacter(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_';
}

}  // namespace

std::string RenderTemplate(std::string_view text, const TemplateValues& values,
                           const std::string& template_name) {
  std::string out;
  out.reserve(text.size());
  std::size_t line = 1;
  std::size_t line_start = 0;
  std::size_t pos = 0;
  while (pos < text.size()) {
    if (text.compare(pos, 2, "{{") != 0) {
      if (text[pos] == '\n') {
        ++line;
        line_start = pos + 1;
      }
      out += text[pos++];
      continue;
    }
    const std::size_t column = pos - line_start + 1;
    std::size_t end = pos + 2;
    while (end < text.size() && IsNameCharacter(text[end])) ++end;
    const std::string_view name = text.substr(pos + 2, end - pos - 2);
    if (name.empty() || text.compare(end, 2, "}}") != 0) {
      throw InputError(FileLocation(template_name, line, column) +
                       ": a placeholder is {{name}} with a name of letters, digits and '_'");
    }
    const auto value = values.find(name);
    if (value == values.end()) {
      throw InputError(FileLocation(template_name, line, column) + ": no value for {{" +
                       std::string(name) + "}}");
    }
    out += value->second;
    pos = end + 2;
  }
  return out;
}

}  // namespace gmaw
