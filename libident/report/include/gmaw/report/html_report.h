#pragma once
// A self-contained HTML page an engineer can read and forward: inline CSS,
// figures embedded as SVG data URIs (no file beside it, nothing fetched).
// Text is escaped; the page is the same bytes for the same content.

#include <string>
#include <vector>

#include "gmaw/report/gnuplot_figure.h"

namespace gmaw {

class HtmlReport {
 public:
  explicit HtmlReport(std::string title);

  void AddHeading(const std::string& text, int level = 2);
  void AddParagraph(const std::string& text);
  // A highlighted line for something the reader must not miss.
  void AddWarning(const std::string& text);
  void AddTable(const std::vector<std::string>& header,
                const std::vector<std::vector<std::string>>& rows,
                const std::string& caption = "");
  // Renders the figure with gnuplot and embeds it.
  void AddFigure(const Figure& figure, const std::string& caption);
  void AddSvg(const std::string& svg, const std::string& caption);
  // Preformatted text (a command line, a solver summary).
  void AddCode(const std::string& text);
  // The body of another report, e.g. one tool's section inside the
  // end-to-end report.
  void Append(const HtmlReport& other);

  std::string Render() const;
  // Writes the page atomically.
  void Write(const std::string& path) const;

 private:
  std::string title_;
  std::string body_;
};

std::string HtmlEscape(const std::string& text);
std::string Base64Encode(const std::string& bytes);

}  // namespace gmaw
