#include "gmaw/report/html_report.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace gmaw {
namespace {

Figure SineFigure() {
  FigureSeries sine;
  sine.title = "current";
  for (int k = 0; k < 200; ++k) {
    sine.x.push_back(k * 0.01);
    sine.y.push_back(std::sin(k * 0.1));
  }
  FigurePanel panel;
  panel.title = "a trace";
  panel.x_label = "time (ms)";
  panel.y_label = "I_W (A)";
  panel.series.push_back(sine);
  Figure figure;
  figure.panels = {panel, panel};
  return figure;
}

TEST(Base64, EncodesTheRfc4648TestVectors) {
  EXPECT_EQ(Base64Encode(""), "");
  EXPECT_EQ(Base64Encode("f"), "Zg==");
  EXPECT_EQ(Base64Encode("fo"), "Zm8=");
  EXPECT_EQ(Base64Encode("foo"), "Zm9v");
  EXPECT_EQ(Base64Encode("foob"), "Zm9vYg==");
  EXPECT_EQ(Base64Encode("foobar"), "Zm9vYmFy");
}

TEST(HtmlReport, EscapesTextSoMarkupInDataCannotBreakThePage) {
  HtmlReport report("R1 < R2 & \"C\"");
  report.AddParagraph("<script>");
  const std::string page = report.Render();
  EXPECT_EQ(page.find("<script>"), std::string::npos);
  EXPECT_NE(page.find("&lt;script&gt;"), std::string::npos);
  EXPECT_NE(page.find("R1 &lt; R2 &amp; &quot;C&quot;"), std::string::npos);
}

TEST(HtmlReport, AlignsFiguresRightAndWordsLeftAndKeepsLineBreaks) {
  HtmlReport report("table");
  report.AddTable({"step", "time (ms)", "result"},
                  {{"design", "702", "short circuit: 100 us\narc: 320 us"},
                   {"fit", "[0.0098, 0.0102]", "-1.5 %"}});
  const std::string page = report.Render();
  EXPECT_NE(page.find("<td>702</td>"), std::string::npos);
  EXPECT_NE(page.find("<td>[0.0098, 0.0102]</td>"), std::string::npos);
  EXPECT_NE(page.find("<td>-1.5 %</td>"), std::string::npos);
  EXPECT_NE(page.find("<td class=\"text\">short circuit: 100 us<br>arc: 320 us</td>"),
            std::string::npos);
}

TEST(GnuplotFigure, RendersEveryPanelAsSvgWithItsLabels) {
  const std::string svg = RenderSvg(SineFigure());
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_NE(svg.find("time (ms)"), std::string::npos);
  EXPECT_NE(svg.find("current"), std::string::npos);
}

TEST(GnuplotFigure, GivesTheSameBytesForTheSameFigure) {
  EXPECT_EQ(RenderSvg(SineFigure()), RenderSvg(SineFigure()));
}

TEST(GnuplotFigure, RefusesASeriesWhoseAxesDifferInLength) {
  Figure figure = SineFigure();
  figure.panels[0].series[0].y.pop_back();
  EXPECT_THROW(GnuplotScript(figure), std::invalid_argument);
}

TEST(DecimateMinMax, KeepsThePeaksOfALongTrace) {
  std::vector<double> x, y;
  for (int k = 0; k < 100000; ++k) {
    x.push_back(k);
    y.push_back(k == 53211 ? 500.0 : (k == 7777 ? -300.0 : 0.0));
  }
  std::vector<double> xd, yd;
  DecimateMinMax(x, y, 1000, &xd, &yd);
  EXPECT_LE(xd.size(), 1000u);
  EXPECT_EQ(*std::max_element(yd.begin(), yd.end()), 500.0);
  EXPECT_EQ(*std::min_element(yd.begin(), yd.end()), -300.0);
}

}  // namespace
}  // namespace gmaw
