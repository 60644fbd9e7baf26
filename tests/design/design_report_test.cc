// The design report's figures carry the design's own data, so that the
// end-to-end report can draw them again, and the page embeds them all.

#include "gmaw/design/design_report.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "gmaw/design/loop_analysis.h"
#include "gmaw/design/time_response.h"

namespace gmaw {
namespace {

const std::string kData = std::string(GMAW_SOURCE_DIR) + "/data/";

class DesignReportTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    ControllerDesignOptions options;
    options.robustness.models = 32;  // the corners: enough for a histogram
    design_ = new ControllerDesign(DesignController(
        ReadCircuitModel(kData + "model-paper.json"), ReadControlSpec(kData + "spec-paper.json"),
        options));
  }
  static void TearDownTestSuite() {
    delete design_;
    design_ = nullptr;
  }
  static ControllerDesign* design_;
};
ControllerDesign* DesignReportTest::design_ = nullptr;

const FigureSeries& SeriesTitled(const FigurePanel& panel, const std::string& prefix) {
  for (const FigureSeries& s : panel.series) {
    if (s.title.rfind(prefix, 0) == 0) return s;
  }
  ADD_FAILURE() << "no series " << prefix << " in " << panel.title;
  return panel.series.front();
}

TEST_F(DesignReportTest, DrawsTheChosenPolesOfTheLoopTheFirmwareRuns) {
  for (Phase p : {Phase::kShortCircuit, Phase::kArc}) {
    const Figure f = RootLocusFigure(*design_, p, DesignDomain::kDiscrete);
    const FigureSeries& chosen = SeriesTitled(f.panels.at(0), "chosen poles");
    const auto& poles = design_->phase(p).discrete_loop.closed_loop_poles;
    ASSERT_EQ(chosen.x.size(), poles.size());
    for (std::size_t k = 0; k < poles.size(); ++k) {
      EXPECT_EQ(chosen.x[k], poles[k].real());
      EXPECT_EQ(chosen.y[k], poles[k].imag());
    }
  }
}

TEST_F(DesignReportTest, DrawsTheDiscreteStepResponseSampleBySample) {
  const Figure f = ResponseFigure(*design_, Phase::kShortCircuit);
  ASSERT_EQ(f.panels.size(), 3u);  // step, ramp, slope after a phase change
  const FigureSeries& drawn = SeriesTitled(f.panels[0], "discrete");
  const TimeResponse step =
      StepResponse(ClosedLoop(design_->short_circuit.discrete_loop.open_loop),
                   4 * design_->spec.short_circuit.settling_time_s);
  ASSERT_EQ(drawn.y.size(), step.output.size());
  for (std::size_t k = 0; k < step.output.size(); ++k) EXPECT_EQ(drawn.y[k], step.output[k]);
}

TEST_F(DesignReportTest, TracesAFewWholeCyclesOfTheSwitchedLoop) {
  const Figure f = ClosedLoopTraceFigure(*design_);
  ASSERT_EQ(f.panels.size(), 3u);  // E_W, I_W, U_arc
  // Short circuits begin where U_arc falls through the 14.4 V threshold.
  const FigureSeries& u = f.panels[2].series.at(0);
  int onsets = 0;
  for (std::size_t k = 1; k < u.y.size(); ++k) onsets += u.y[k - 1] >= 14.4 && u.y[k] < 14.4;
  EXPECT_GE(onsets, 3);
}

TEST_F(DesignReportTest, CountsEveryModelOnceInTheRobustnessHistograms) {
  const Figure f = RobustnessHistogramFigure(*design_);
  for (const FigurePanel& panel : f.panels) {
    for (const FigureSeries& s : panel.series) {
      double models = 0;
      for (double count : s.y) models += count;
      EXPECT_EQ(models, 32) << panel.title << ", " << s.title;
    }
  }
}

TEST_F(DesignReportTest, EmbedsEveryFigureInOnePage) {
  const std::string page = DesignReport(*design_, DesignSources{}).Render();
  std::size_t figures = 0;
  for (std::size_t at = page.find("data:image/svg+xml"); at != std::string::npos;
       at = page.find("data:image/svg+xml", at + 1)) {
    ++figures;
  }
  // Per phase: two root loci and the responses; then the trace and the
  // histograms.
  EXPECT_EQ(figures, 2u * 3u + 2u);
  EXPECT_NE(page.find("Robustness"), std::string::npos);
}

TEST(DesignReport, RefusesATraceOfADesignThatWasNotRunInClosedLoop) {
  ControllerDesign empty;
  EXPECT_THROW(ClosedLoopTraceFigure(empty), std::invalid_argument);
  EXPECT_THROW(RobustnessHistogramFigure(empty), std::invalid_argument);
}

}  // namespace
}  // namespace gmaw
