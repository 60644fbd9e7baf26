#include "gmaw/report/html_report.h"

#include <string>
#include <string_view>

#include "gmaw/core/file_io.h"
#include "gmaw/core/output_files.h"

namespace gmaw {
namespace {

constexpr const char* kStyle = R"(
body { font-family: -apple-system, "Segoe UI", Helvetica, Arial, sans-serif;
       max-width: 960px; margin: 2em auto; padding: 0 1em; color: #222;
       line-height: 1.45; }
h1 { border-bottom: 2px solid #1565c0; padding-bottom: .2em; }
h2 { margin-top: 2em; border-bottom: 1px solid #ccc; }
table { border-collapse: collapse; margin: 1em 0; font-size: 0.92em; }
caption { caption-side: top; text-align: left; font-weight: 600; padding: .3em 0; }
th, td { border: 1px solid #ccc; padding: .25em .6em; text-align: right; }
th { background: #f0f4f8; }
td:first-child, th:first-child, td.text { text-align: left; }
figure { margin: 1.2em 0; }
figure img { max-width: 100%; border: 1px solid #e0e0e0; }
figcaption { font-size: 0.9em; color: #555; }
.warning { background: #fff4e5; border-left: 4px solid #ef6c00; padding: .5em .8em; margin: .6em 0; }
pre { background: #f6f8fa; padding: .6em; overflow-x: auto; font-size: 0.85em; white-space: pre-wrap; }
)";

// Whether a table cell holds figures (numbers, intervals, percentages),
// which line up on the right, rather than words, which read from the left.
bool IsNumericCell(const std::string& cell) {
  bool digit = false;
  for (char c : cell) {
    if (c >= '0' && c <= '9') {
      digit = true;
    } else if (std::string_view("+-.eE %[](),;x/").find(c) == std::string_view::npos) {
      return false;
    }
  }
  return digit;
}

// A cell's text with its line breaks kept.
std::string CellHtml(const std::string& cell) {
  std::string html;
  std::size_t begin = 0;
  for (std::size_t end; (end = cell.find('\n', begin)) != std::string::npos; begin = end + 1) {
    html += HtmlEscape(cell.substr(begin, end - begin)) + "<br>";
  }
  return html + HtmlEscape(cell.substr(begin));
}

}  // namespace

std::string HtmlEscape(const std::string& text) {
  std::string escaped;
  escaped.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&': escaped += "&amp;"; break;
      case '<': escaped += "&lt;"; break;
      case '>': escaped += "&gt;"; break;
      case '"': escaped += "&quot;"; break;
      default: escaped += c;
    }
  }
  return escaped;
}

std::string Base64Encode(const std::string& bytes) {
  static constexpr char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string encoded;
  encoded.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t k = 0;
  for (; k + 2 < bytes.size(); k += 3) {
    const unsigned v = (static_cast<unsigned char>(bytes[k]) << 16) |
                       (static_cast<unsigned char>(bytes[k + 1]) << 8) |
                       static_cast<unsigned char>(bytes[k + 2]);
    encoded += kAlphabet[(v >> 18) & 63];
    encoded += kAlphabet[(v >> 12) & 63];
    encoded += kAlphabet[(v >> 6) & 63];
    encoded += kAlphabet[v & 63];
  }
  if (k < bytes.size()) {
    unsigned v = static_cast<unsigned char>(bytes[k]) << 16;
    if (k + 1 < bytes.size()) v |= static_cast<unsigned char>(bytes[k + 1]) << 8;
    encoded += kAlphabet[(v >> 18) & 63];
    encoded += kAlphabet[(v >> 12) & 63];
    encoded += k + 1 < bytes.size() ? kAlphabet[(v >> 6) & 63] : '=';
    encoded += '=';
  }
  return encoded;
}

HtmlReport::HtmlReport(std::string title) : title_(std::move(title)) {}

void HtmlReport::AddHeading(const std::string& text, int level) {
  const std::string tag = "h" + std::to_string(level < 1 ? 1 : level > 4 ? 4 : level);
  body_ += "<" + tag + ">" + HtmlEscape(text) + "</" + tag + ">\n";
}

void HtmlReport::AddParagraph(const std::string& text) {
  body_ += "<p>" + HtmlEscape(text) + "</p>\n";
}

void HtmlReport::AddWarning(const std::string& text) {
  body_ += "<div class=\"warning\">" + HtmlEscape(text) + "</div>\n";
}

void HtmlReport::AddTable(const std::vector<std::string>& header,
                          const std::vector<std::vector<std::string>>& rows,
                          const std::string& caption) {
  body_ += "<table>\n";
  if (!caption.empty()) body_ += "<caption>" + HtmlEscape(caption) + "</caption>\n";
  body_ += "<tr>";
  for (const auto& cell : header) body_ += "<th>" + HtmlEscape(cell) + "</th>";
  body_ += "</tr>\n";
  for (const auto& row : rows) {
    body_ += "<tr>";
    for (const auto& cell : row) {
      body_ += (IsNumericCell(cell) ? "<td>" : "<td class=\"text\">") + CellHtml(cell) + "</td>";
    }
    body_ += "</tr>\n";
  }
  body_ += "</table>\n";
}

void HtmlReport::AddFigure(const Figure& figure, const std::string& caption) {
  AddSvg(RenderSvg(figure), caption);
}

void HtmlReport::AddSvg(const std::string& svg, const std::string& caption) {
  body_ += "<figure><img class=\"plot\" alt=\"" + HtmlEscape(caption) +
           "\" src=\"data:image/svg+xml;base64," + Base64Encode(svg) +
           "\"><figcaption>" + HtmlEscape(caption) + "</figcaption></figure>\n";
}

void HtmlReport::AddCode(const std::string& text) {
  body_ += "<pre>" + HtmlEscape(text) + "</pre>\n";
}

void HtmlReport::Append(const HtmlReport& other) { body_ += other.body_; }

std::string HtmlReport::Render() const {
  return "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
         "<title>" + HtmlEscape(title_) + "</title>\n<style>" + kStyle +
         "</style>\n</head>\n<body>\n<h1>" + HtmlEscape(title_) + "</h1>\n" +
         body_ + "</body>\n</html>\n";
}

void HtmlReport::Write(const std::string& path) const {
  WriteFileAtomically(path, Render());
}

}  // namespace gmaw
