#pragma once
// Filling a generated file's template (acados-style: the file's text lives
// in the firmware tree, the tool only fills it). A placeholder is
// {{name}}, name made of letters, digits and '_'; everything else is
// copied as it is. "{{" always opens a placeholder, so a template writes
// nested C++ braces with a space ("{ {"); a single "{" or a "}}" outside a
// placeholder is plain text.

#include <map>
#include <string>
#include <string_view>

namespace gmaw {

using TemplateValues = std::map<std::string, std::string, std::less<>>;

// `text` with every {{name}} replaced by values[name]. Throws InputError
// naming `template_name`, line and column of a placeholder that has no
// value or is not closed by "}}".
std::string RenderTemplate(std::string_view text, const TemplateValues& values,
                           const std::string& template_name);

}  // namespace gmaw
