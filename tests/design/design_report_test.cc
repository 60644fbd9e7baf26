// The design report's figures carry the design's own data, so that the
// end-to-end report can draw them again, and the page embeds them all.

#include "gmaw/design/design_report.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "gmaw/design/loop_analysis.h"
#include "gmaw/design/polynomial.h"
#include "gmaw/design/time_response.h"
#include "gmaw/design/transfer_function.h"
#include "testing/data_dir.h"

namespace gmaw {
namespace {

using testing::kData;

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
  // Per phase: two root loci, the Bode plot and the responses; then the
  // trace and the histograms.
  EXPECT_EQ(figures, 2u * 4u + 2u);
  EXPECT_NE(page.find("Robustness"), std::string::npos);
}

TEST_F(DesignReportTest, MarksBothCrossoversOnTheBodePlotWithTheDesignsMargins) {
  const Figure f = BodeFigure(*design_, Phase::kShortCircuit);
  ASSERT_EQ(f.panels.size(), 2u);  // |L| and its phase
  const StabilityMargins& m = design_->short_circuit.discrete_loop.margins;
  const FigureSeries& gain = SeriesTitled(f.panels[0], "discrete");
  // |L| crosses 0 dB where the margins say, to the plot's grid (400
  // points over four decades: a factor 10^(4/400) between neighbours).
  constexpr double kGridRatio = 1.0233;
  const double f_c = m.gain_crossover_rad_per_s / (2 * std::numbers::pi);
  for (std::size_t k = 1; k < gain.x.size(); ++k) {
    if (gain.y[k - 1] >= 0 && gain.y[k] < 0) {
      EXPECT_GT(gain.x[k] * kGridRatio, f_c);
      EXPECT_LT(gain.x[k - 1] / kGridRatio, f_c);
    }
  }
  EXPECT_NE(f.panels[1].title.find("phase margin"), std::string::npos);
  // A mark per crossover the loop has, and the legend's place.
  const std::size_t crossovers = std::isfinite(m.gain_crossover_rad_per_s) +
                                 std::isfinite(m.phase_crossover_rad_per_s);
  EXPECT_EQ(f.panels[0].commands.size(), crossovers + 1);
  EXPECT_GE(crossovers, 1u) << "a loop that meets its settling spec crosses 0 dB";
}

TEST(StepCharacteristics, AreThoseOfAKnownSecondOrderStep) {
  // y(t) = 1 - e^{-t/tau}: rise 10-90 % = tau ln 9, no overshoot, 5 % band
  // after tau ln 20.
  constexpr double kTau_s = 1e-4;
  TimeResponse step;
  for (int k = 0; k <= 4000; ++k) {
    const double t = k * 1e-7;
    step.time_s.push_back(t);
    step.output.push_back(1 - std::exp(-t / kTau_s));
  }
  step.output.back() = 1.0;  // the final value the loop's static gain gives
  const StepCharacteristics c = CharacteristicsOf(step, 0.05);
  constexpr double kGrid_s = 2e-7;  // a sample either side
  EXPECT_NEAR(c.rise_time_s, kTau_s * std::log(9.0), kGrid_s);
  EXPECT_EQ(c.overshoot, 0.0);
  EXPECT_NEAR(c.settling_time_s, kTau_s * std::log(20.0), kGrid_s);
}

TEST(StepCharacteristics, MeasureTheOvershootAboveTheFinalValue) {
  TimeResponse step;
  step.time_s = {0, 1, 2, 3, 4};
  step.output = {0, 0.5, 1.3, 0.98, 1.0};
  const StepCharacteristics c = CharacteristicsOf(step, 0.05);
  EXPECT_NEAR(c.overshoot, 0.3, 1e-12);
  EXPECT_EQ(c.settling_time_s, 3.0);
}

TEST(RampErrorAtEnd, IsTheFiniteTimeErrorNotItsInfiniteTimeLimit) {
  // T(s) = 1 / (1 + tau s) on r = alpha t: e(t) = alpha tau (1 - e^{-t/tau}),
  // whose limit alpha tau = alpha / Kv is reached only for t >> tau.
  constexpr double kTau_s = 1e-4;
  constexpr double kAlpha_A_per_s = 60e3;
  const TransferFunction loop{Polynomial::Constant(1.0), Polynomial({kTau_s, 1.0}), 0.0};
  // The response is computed on a 400-point grid: a relative error of
  // about 1e-3 at the first time constant.
  constexpr double kGridTolerance = 2e-3;
  const double at_tau = RampErrorAtEnd_A(loop, kAlpha_A_per_s, kTau_s);
  EXPECT_NEAR(at_tau, kAlpha_A_per_s * kTau_s * (1 - std::exp(-1.0)),
              kGridTolerance * kAlpha_A_per_s * kTau_s);
  EXPECT_NEAR(RampErrorAtEnd_A(loop, kAlpha_A_per_s, 20 * kTau_s), kAlpha_A_per_s * kTau_s,
              kGridTolerance * kAlpha_A_per_s * kTau_s);
}

TEST_F(DesignReportTest, OpensWithTheGainsAndTheirSettlingAgainstTheSpec) {
  HtmlReport report("t");
  AddDesignSummary(report, *design_);
  const std::string html = report.Render();
  for (const char* column : {"Kp (V/A)", "b_i", "rise (10-90 %)", "overshoot", "PM (deg)", "Ms"}) {
    EXPECT_NE(html.find(column), std::string::npos) << column;
  }
  EXPECT_NE(html.find("Verdict"), std::string::npos);
  // The paper's spec bounds neither the rise nor the overshoot: the table
  // says so beside each; a bound asked is shown beside its value.
  EXPECT_NE(html.find("(not asked)"), std::string::npos);
  ControllerDesign bounded = *design_;
  bounded.spec.short_circuit.overshoot_max = 0.25;
  bounded.spec.arc.rise_time_max_s = 300e-6;
  HtmlReport with_bounds("t");
  AddDesignSummary(with_bounds, bounded);
  const std::string bounded_html = with_bounds.Render();
  EXPECT_NE(bounded_html.find("(at most 25 %)"), std::string::npos);
  EXPECT_NE(bounded_html.find("(at most 300"), std::string::npos);
}

TEST(DesignReport, RefusesATraceOfADesignThatWasNotRunInClosedLoop) {
  ControllerDesign empty;
  EXPECT_THROW(ClosedLoopTraceFigure(empty), std::invalid_argument);
  EXPECT_THROW(RobustnessHistogramFigure(empty), std::invalid_argument);
}

}  // namespace
}  // namespace gmaw
