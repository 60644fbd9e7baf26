// The gain schedule over the set-point (schedule_design.h): designed on a
// model family built from the paper's model, verified at and between the
// grid points with the firmware's interpolated coefficients, and along a
// wire-feed ramp in the switched closed loop; a family whose dependence a
// coarse grid cannot follow is a miss; the grid's refusals; design.json's
// "schedule" keys.

#include "gmaw/design/schedule_design.h"

#include <cmath>
#include <cstring>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "gmaw/controller/gain_schedule.h"
#include "gmaw/core/errors.h"
#include "gmaw/design/controller_config.h"
#include "gmaw/design/design_file.h"
#include "gmaw/design/design_report.h"
#include "testing/paper_inputs.h"

namespace gmaw {
namespace {

using ::testing::HasSubstr;

// The figure the ramp is held to: dI/dt within 2 % of its target in every
// window along the ramp (the design's own closed loop reaches about 1 %
// on the paper's model; the paper reached 5 % on its machine).
constexpr double kScheduleRampDidtTolerance = 0.02;
// The set-point input's 1 kHz sampling over the 0.5 s ramp: one model
// update per sample after t = 0.
constexpr std::size_t kScheduleRampInputSamples = 499;
// What one gain change may do to E_W on this family: neighbouring set-
// points' Kp differ by some 1e-3 V/A, times an error step of a few
// amperes (the ADC's codes and the ramp): millivolts to a few tens of
// them (0.03 V measured). A change that reset the integrator or let the
// derivative kick would move E_W by volts.
constexpr double kScheduleGainChangeEffectMax_V = 0.1;

// The paper's model at `s` m/min of a procedure from 4 to 10 m/min whose
// arc rises by `e_ac_rise_V` and whose R_arc rises by the fraction
// `r_arc_rise`, linearly over the range; the short circuit constant.
CircuitModel ScheduleTestModelAt(double s, double e_ac_rise_V, double r_arc_rise) {
  CircuitModel model = testing::PaperModel();
  const double x = (s - 4.0) / 6.0;
  model.arc.E_ac_V += e_ac_rise_V * x;
  model.arc.R_arc_ohm *= 1.0 + r_arc_rise * x;
  return model;
}

// The family FitModelFamily makes of the models at `set_points`, each
// parameter's standard error 1 % of it (a well-identified procedure).
ModelFamily ScheduleTestFamily(const std::vector<double>& set_points, double e_ac_rise_V,
                               double r_arc_rise,
                               const std::vector<double>& r_arc_factor = {}) {
  std::vector<OperatingPoint> points;
  for (std::size_t k = 0; k < set_points.size(); ++k) {
    OperatingPoint point;
    point.set_point = set_points[k];
    point.model = ScheduleTestModelAt(set_points[k], e_ac_rise_V, r_arc_rise);
    if (!r_arc_factor.empty()) point.model.arc.R_arc_ohm *= r_arc_factor[k];
    for (int i = 0; i < kFamilyParameterCount; ++i) {
      const double value = FamilyParameterValue(point.model, i);
      PointEstimate& e = point.estimates[i];
      e.value = value;
      e.std_error = 0.01 * value;
      e.ci95_low = value - 1.96 * e.std_error;
      e.ci95_high = value + 1.96 * e.std_error;
    }
    points.push_back(point);
  }
  SharedParametersTest shared;
  shared.shared = true;
  SharedParametersTest separate;
  return FitModelFamily(SetPointVariable::kWireFeedSpeed, testing::PaperModel().known,
                        points, shared, separate);
}

// Under the sanitizers the grid's two ends only (one interval, the same
// paths); the release build designs the logged set-points.
#if defined(GMAW_SANITIZER_BUILD)
const std::vector<double> kScheduleTestGrid = {4, 10};
constexpr std::size_t kScheduleTestCentre = 0;  // 4 and 10 are as near 7: the first
#else
const std::vector<double> kScheduleTestGrid = {4, 7, 10};
constexpr std::size_t kScheduleTestCentre = 1;
#endif

// Short per-point runs (the ramp keeps its 0.5 s), no Monte Carlo.
ScheduleOptions ScheduleTestOptions() {
  ScheduleOptions options;
  options.design.assess_robustness = false;
  options.design.closed_loop.duration_s = 0.2;
  return options;
}

class ScheduleOnThePaperFamily : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    family_ = new ModelFamily(ScheduleTestFamily({4, 7, 10}, 3.0, 0.3));
    schedule_ = new ScheduleDesign(DesignSchedule(*family_, testing::PaperSpec(),
                                                  kScheduleTestGrid, ScheduleTestOptions()));
  }
  static void TearDownTestSuite() {
    delete schedule_;
    delete family_;
    schedule_ = nullptr;
    family_ = nullptr;
  }
  static const ModelFamily& family() { return *family_; }
  static const ScheduleDesign& schedule() { return *schedule_; }

 private:
  static ModelFamily* family_;
  static ScheduleDesign* schedule_;
};
ModelFamily* ScheduleOnThePaperFamily::family_ = nullptr;
ScheduleDesign* ScheduleOnThePaperFamily::schedule_ = nullptr;

TEST_F(ScheduleOnThePaperFamily, EveryGridPointMeetsTheSpecOnItsModel) {
  ASSERT_EQ(schedule().grid, kScheduleTestGrid);
  ASSERT_EQ(schedule().points.size(), kScheduleTestGrid.size());
  EXPECT_EQ(schedule().centre_index, kScheduleTestCentre);
  const ControlSpec spec = testing::PaperSpec();
  for (std::size_t j = 0; j < kScheduleTestGrid.size(); ++j) {
    const SchedulePoint& point = schedule().points[j];
    const ControllerDesign& d = point.design;
    EXPECT_TRUE(d.meets_spec) << point.set_point << ": " << d.message;
    EXPECT_TRUE(point.closed_loop_meets_spec) << point.set_point;
    EXPECT_DOUBLE_EQ(d.model.arc.E_ac_V, family().At(point.set_point).arc.E_ac_V);
    // The table is MakeControllerConfig's of the point's gains.
    const ControllerConfig made = MakeControllerConfig(d.gains(), spec);
    EXPECT_EQ(FirstControllerConfigDifference(d.controller, made), "") << point.set_point;
    const controller::ScheduledGains& g = schedule().table[j];
    EXPECT_EQ(std::memcmp(&g.arc.pid, &made.arc.pid, sizeof g.arc.pid), 0);
    EXPECT_EQ(std::memcmp(&g.short_circuit.pid, &made.short_circuit.pid,
                          sizeof g.short_circuit.pid),
              0);
  }
  // The arc's gains follow R_arc: a different Kp at either end.
  EXPECT_NE(schedule().points.front().design.arc.gains.Kp,
            schedule().points.back().design.arc.gains.Kp);
  EXPECT_TRUE(schedule().meets_spec) << schedule().message;
}

TEST_F(ScheduleOnThePaperFamily, BetweenChecksRunTheFirmwaresInterpolatedCoefficients) {
  // Three weights in each interval.
  ASSERT_EQ(schedule().between.size(), 3 * (kScheduleTestGrid.size() - 1));
  const ControlSpec spec = testing::PaperSpec();
  for (const BetweenCheck& check : schedule().between) {
    const controller::ScheduledGains expected = controller::InterpolateGains(
        schedule().table.data(), static_cast<std::uint32_t>(schedule().table.size()),
        static_cast<float>(check.set_point));
    EXPECT_EQ(std::memcmp(&expected.arc.pid, &check.coefficients.arc.pid,
                          sizeof expected.arc.pid),
              0)
        << check.set_point;
    EXPECT_EQ(std::memcmp(&expected.short_circuit.pid, &check.coefficients.short_circuit.pid,
                          sizeof expected.short_circuit.pid),
              0)
        << check.set_point;
    for (Phase p : {Phase::kShortCircuit, Phase::kArc}) {
      // The gains judged are the interpolated coefficients' exactly: the
      // core's own rounding gives the same floats back.
      const PidGains& g = check.phase(p).gains;
      const controller::PidCoefficients again =
          controller::MakePidCoefficients(g.Kp, g.Ti_s, g.Td_s, g.N, spec.sample_time_s());
      const controller::PidCoefficients& given =
          p == Phase::kArc ? check.coefficients.arc.pid : check.coefficients.short_circuit.pid;
      EXPECT_EQ(again.Kp, given.Kp);
      EXPECT_EQ(again.b_i, given.b_i);
      EXPECT_EQ(again.a_d, given.a_d);
      EXPECT_EQ(again.b_d, given.b_d);
      EXPECT_TRUE(check.phase(p).stable);
      EXPECT_LE(check.phase(p).settling_time_s, spec.phase(p).settling_time_s)
          << PhaseName(p) << " at " << check.set_point;
    }
    EXPECT_TRUE(check.meets_spec) << check.message;
  }
  const double first = kScheduleTestGrid[0] + 0.25 * (kScheduleTestGrid[1] - kScheduleTestGrid[0]);
  EXPECT_DOUBLE_EQ(schedule().between[0].set_point, first);
  const double last_from = kScheduleTestGrid[kScheduleTestGrid.size() - 2];
  EXPECT_DOUBLE_EQ(schedule().between.back().set_point,
                   last_from + 0.75 * (kScheduleTestGrid.back() - last_from));
}

TEST_F(ScheduleOnThePaperFamily, TheRampKeepsDidtWithinTwoPercentWithoutABump) {
  ASSERT_TRUE(schedule().ramp.has_value());
  const ScheduleRamp& ramp = *schedule().ramp;
  EXPECT_DOUBLE_EQ(ramp.from, 4);
  EXPECT_DOUBLE_EQ(ramp.to, 10);
  EXPECT_DOUBLE_EQ(ramp.duration_s, 0.5);
  EXPECT_EQ(ramp.plant_updates, kScheduleRampInputSamples);
  // The deadband of 0.02 m/min over a 12 m/min/s ramp: a change every
  // couple of input samples.
  EXPECT_GT(ramp.gain_changes, 100u);
  ASSERT_EQ(ramp.windows.size(), 5u);
  for (int p = 0; p < 2; ++p) {
    EXPECT_LE(ramp.didt_error_max[p], kScheduleRampDidtTolerance) << p;
    for (const RampWindow& w : ramp.windows) EXPECT_GT(w.phases[p], 0u);
  }
  EXPECT_LE(ramp.e_w_step_max_at_changes_V, ramp.e_w_step_max_V);
  EXPECT_LE(ramp.gain_change_effect_max_V, kScheduleGainChangeEffectMax_V);
  EXPECT_GT(ramp.gain_change_effect_max_V, 0);
  EXPECT_TRUE(ramp.meets_spec) << ramp.message;
}

TEST_F(ScheduleOnThePaperFamily, ScheduleJsonHasTheContractsKeys) {
  const nlohmann::ordered_json j = ScheduleToJson(schedule(), 2.0);
  for (const char* key : {"variable", "unit", "interpolation", "grid", "points", "between",
                          "ramp", "meets_spec", "message"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["unit"], "m/min");
  EXPECT_EQ(j["variable"], "wire_feed_speed");
  const auto& point = j["points"][0];
  for (const char* key : {"set_point", "model", "short_circuit", "arc", "controller",
                          "closed_loop", "meets_spec", "message"}) {
    EXPECT_TRUE(point.contains(key)) << key;
  }
  EXPECT_TRUE(point["model"]["arc"]["parameters"].contains("R_arc_ohm"));
  EXPECT_TRUE(point["closed_loop"]["didt_error"].contains("short_circuit"));
  // The point's controller is exact: it reads back to the point's table.
  const JsonDocument document = JsonDocument::Parse(point["controller"].dump(), "point");
  EXPECT_EQ(FirstControllerConfigDifference(ControllerConfigFromJson(document.root()),
                                            schedule().points[0].design.controller),
            "");
  const auto& between = j["between"][0];
  for (const char* key : {"set_point", "from", "to", "weight", "coefficients", "short_circuit",
                          "arc", "meets_spec"}) {
    EXPECT_TRUE(between.contains(key)) << key;
  }
  for (const char* key : {"Kp", "b_i", "a_d", "b_d", "ramp_A_per_sample"}) {
    EXPECT_TRUE(between["coefficients"]["arc"].contains(key)) << key;
  }
  EXPECT_TRUE(between["coefficients"].contains("arc_floor_current_A"));
  for (const char* key : {"settling_time_s", "peak_sensitivity", "stable", "meets_spec"}) {
    EXPECT_TRUE(between["arc"].contains(key)) << key;
  }
  const auto& ramp = j["ramp"];
  for (const char* key : {"from", "to", "duration_s", "didt_error_max", "e_w_step_max_V",
                          "e_w_step_max_at_changes_V", "gain_changes", "meets_spec"}) {
    EXPECT_TRUE(ramp.contains(key)) << key;
  }
  EXPECT_TRUE(ramp["didt_error_max"].contains("arc"));
}

TEST_F(ScheduleOnThePaperFamily, DesignJsonPutsTheCentrePointOnTopAndTheScheduleBeforeTheVerdict) {
  DesignSources sources;
  const nlohmann::ordered_json j = ScheduleDesignToJson(schedule(), sources, 2.0);
  EXPECT_EQ(j["controller"],
            ControllerConfigToJson(schedule().points[kScheduleTestCentre].design.controller));
  auto it = j.end();
  --it;
  EXPECT_EQ(it.key(), "message");
  --it;
  EXPECT_EQ(it.key(), "meets_spec");
  --it;
  EXPECT_EQ(it.key(), "schedule");
  EXPECT_EQ(j["meets_spec"], schedule().meets_spec);
  // design.json's reader takes the schedule's key.
  const JsonDocument document = JsonDocument::Parse(j.dump(), "design.json");
  EXPECT_NO_THROW(RejectUnknownDesignKeys(document.root()));
}

// R_arc six times the paper's at mid-range and the paper's at both ends:
// the grid 4, 10 interpolates the two ends' gains, the same, over a middle
// they do not fit.
TEST(ScheduleBetween, ACoarseGridOverAStrongDependenceIsAMiss) {
#if defined(GMAW_SANITIZER_BUILD)
  GTEST_SKIP() << "the between-checks' paths run in ScheduleOnThePaperFamily";
#endif
  const ModelFamily family = ScheduleTestFamily({4, 7, 10}, 3.0, 0.0, {1, 6, 1});
  ScheduleOptions options = ScheduleTestOptions();
  options.simulate_ramp = false;
  options.design.simulate_closed_loop = false;
  options.design.assess_scenarios = false;
  const ScheduleDesign schedule = DesignSchedule(family, testing::PaperSpec(), {4, 10}, options);
  ASSERT_EQ(schedule.between.size(), 3u);
  for (const SchedulePoint& point : schedule.points) {
    EXPECT_TRUE(point.design.meets_spec) << point.set_point << ": " << point.design.message;
  }
  const BetweenCheck& middle = schedule.between[1];
  EXPECT_DOUBLE_EQ(middle.set_point, 7);
  EXPECT_FALSE(middle.arc.meets_spec);
  EXPECT_GT(middle.arc.settling_time_s, testing::PaperSpec().arc.settling_time_s);
  EXPECT_FALSE(schedule.meets_spec);
  EXPECT_THAT(schedule.message, HasSubstr("between 4 and 10 at 7: "));
  EXPECT_THAT(schedule.message, HasSubstr("(misses)"));
  EXPECT_FALSE(ScheduleTopLevelDesign(schedule).meets_spec);
}

TEST_F(ScheduleOnThePaperFamily, FiguresDrawTheGainsAgainstTheSetPointAndTheRampsDidt) {
  const Figure gains = ScheduleGainsFigure(schedule(), Phase::kArc);
  ASSERT_EQ(gains.panels.size(), 3u);  // Kp, Ti, Td
  // The grid points and the checks between (all passing here).
  ASSERT_EQ(gains.panels[0].series.size(), 2u);
  EXPECT_EQ(gains.panels[0].series[0].x, kScheduleTestGrid);
  EXPECT_EQ(gains.panels[0].series[1].x.size(), schedule().between.size());
  EXPECT_DOUBLE_EQ(gains.panels[0].series[1].y[0], schedule().between[0].arc.gains.Kp);
  const Figure ramp = ScheduleRampFigure(schedule());
  ASSERT_EQ(ramp.panels.size(), 1u);
  // Both phases' windows and the two tolerance lines.
  ASSERT_EQ(ramp.panels[0].series.size(), 4u);
  EXPECT_EQ(ramp.panels[0].series[0].x.size(), schedule().ramp->windows.size());
}

TEST(ScheduleInput, ReadsTheSetPointAsTheFirmwaresInputDoes) {
  const SetPointInputOptions input;  // machine.h's defaults
  // 15 m/min over 4095 counts: 7 m/min is 1911 counts, read back in float.
  EXPECT_EQ(input.Counts(7.0), 1911u);
  EXPECT_FLOAT_EQ(input.SetPointOf(1911), 1911.0f * 0.0036630037f);
  EXPECT_EQ(input.Counts(-1.0), 0u);
  EXPECT_EQ(input.Counts(100.0), 4095u);
  // 100 control periods per reading at 100 kHz; a = 1 ms / 21 ms.
  EXPECT_EQ(input.control_periods_per_reading(100e3), 100u);
  EXPECT_FLOAT_EQ(input.FilterConfig(100e3).a, static_cast<float>(1e-3 / 21e-3));
  EXPECT_FLOAT_EQ(input.FilterConfig(100e3).deadband, 0.02f);
  SetPointInput machine;
  machine.sample_rate_Hz = 500;
  machine.time_constant_s = 0.05;
  const SetPointInputOptions from_machine = SetPointInputOptions::FromMachine(machine);
  EXPECT_EQ(from_machine.control_periods_per_reading(100e3), 200u);
  EXPECT_FLOAT_EQ(from_machine.FilterConfig(100e3).a,
                  static_cast<float>(machine.filter_a(100e3)));
}

TEST(ScheduleGrid, RefusesGridsTheFamilyDoesNotCover) {
  const ModelFamily family = ScheduleTestFamily({4, 7, 10}, 3.0, 0.3);
  EXPECT_EQ(ScheduleGrid(family, {}, "--grid"), (std::vector<double>{4, 7, 10}));
  EXPECT_EQ(ScheduleGrid(family, {4, 5.5, 7, 10}, "--grid"),
            (std::vector<double>{4, 5.5, 7, 10}));
  try {
    ScheduleGrid(family, {3, 7, 10}, "--grid");
    ADD_FAILURE() << "a set-point below the range passed";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("outside the model family's range [4, 10] m/min"));
  }
  EXPECT_THROW(ScheduleGrid(family, {4, 10.5}, "--grid"), InputError);
  try {
    ScheduleGrid(family, {4, 7, 5.5}, "--grid");
    ADD_FAILURE() << "a descending grid passed";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("strictly ascending"));
  }
  EXPECT_THROW(ScheduleGrid(family, {4, 4, 10}, "--grid"), InputError);
  // Each point the float the firmware's table holds, inside the range.
  const std::vector<double> rounded = ScheduleGrid(family, {4, 6.1, 10}, "--grid");
  EXPECT_EQ(rounded[1], static_cast<double>(6.1f));
  const ModelFamily odd = ScheduleTestFamily({4.1, 7, 10.1}, 3.0, 0.3);
  for (const double s : ScheduleGrid(odd, {}, "--grid")) {
    EXPECT_EQ(s, static_cast<double>(static_cast<float>(s)));
    EXPECT_TRUE(odd.Covers(s)) << s;
  }
  EXPECT_THROW(ScheduleGrid(family, {7}, "--grid"), InputError);
  EXPECT_THROW(ScheduleGrid(family, {4, std::nan(""), 10}, "--grid"), InputError);
}

TEST(ScheduleCoefficients, MapBackToTheGainsThatMadeThem) {
  const double T = 1e-5;
  for (const PidGains& g : {PidGains{0.9, 4e-4, 2e-5, 8}, PidGains{0.5, 1e-3, 0, 10}}) {
    const controller::PidCoefficients c =
        controller::MakePidCoefficients(g.Kp, g.Ti_s, g.Td_s, g.N, T);
    const PidGains back = GainsFromCoefficients(c, T);
    const controller::PidCoefficients again =
        controller::MakePidCoefficients(back.Kp, back.Ti_s, back.Td_s, back.N, T);
    EXPECT_EQ(std::memcmp(&c, &again, sizeof c), 0) << g.Kp;
    // float's rounding of each coefficient, relative.
    constexpr double kFloatRounding = 1e-6;
    EXPECT_NEAR(back.Ti_s, g.Ti_s, kFloatRounding * 10 * g.Ti_s);
    EXPECT_NEAR(back.Td_s, g.Td_s, kFloatRounding * 10 * g.Td_s + 1e-30);
  }
}

}  // namespace
}  // namespace gmaw
