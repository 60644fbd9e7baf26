// The model family across the welding procedure: each parameter a
// polynomial of low degree in the set-point, its degree chosen by the
// points' own errors, and model.json's "operating_points" read back.

#include "gmaw/model/operating_points.h"

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "gmaw/core/chi_square.h"
#include "gmaw/core/json_file.h"
#include "testing/input_error.h"

namespace gmaw {
namespace {

using ::testing::HasSubstr;

// The fits are 2 x 2 or 3 x 3 normal equations on x in [-1, 1]: a few
// ulps of the values they recover.
constexpr double kFamilyFitTolerance = 1e-12;

constexpr int kOpR1 = 0, kOpC = 2, kOpRarc = 3, kOpEac = 4;

// A point whose every parameter is `value(i, s)` with error `sigma(i)`.
template <typename Value>
OperatingPoint OpPoint(double s, const Value& value, double relative_sigma) {
  OperatingPoint point;
  point.set_point = s;
  point.logs = {"weld-" + std::to_string(static_cast<int>(s)) + ".csv"};
  for (int i = 0; i < kFamilyParameterCount; ++i) {
    const double v = value(i, s);
    const double sigma = relative_sigma * v;
    point.estimates[i] = {v, sigma, v - 1.96 * sigma, v + 1.96 * sigma};
  }
  return point;
}

// The paper's model, E_ac rising on a line and R_arc on a parabola in s.
double OpLineAndParabola(int i, double s) {
  const CircuitModel paper;
  if (i == kOpEac) return 11.0 + 0.5 * (s - 7.0);
  if (i == kOpRarc) return 0.088 * (1 + 0.04 * (s - 7.0) + 0.01 * (s - 7.0) * (s - 7.0));
  return FamilyParameterValue(paper, i);
}

ModelFamily OpFit(std::vector<OperatingPoint> points, bool sc_shared = false,
                  bool arc_shared = false) {
  SharedParametersTest sc, arc;
  sc.shared = sc_shared;
  arc.shared = arc_shared;
  return FitModelFamily(SetPointVariable::kWireFeedSpeed, SourceParameters{},
                        std::move(points), sc, arc);
}

ModelFamily OpLineAndParabolaFamily() {
  std::vector<OperatingPoint> points;
  for (const double s : {4.0, 6.0, 8.0, 10.0}) {
    points.push_back(OpPoint(s, OpLineAndParabola, 1e-3));
  }
  return OpFit(points);
}

std::string OpJsonText(const ModelFamily& family) { return DumpJson(ModelFamilyToJson(family)); }

ModelFamily OpFromText(const std::string& text) {
  const JsonDocument document = JsonDocument::Parse(text, "model.json");
  return ModelFamilyFromJson(document.root().At("operating_points"), SourceParameters{});
}

std::string OpWrapped(const nlohmann::json& operating_points) {
  return nlohmann::json{{"operating_points", operating_points}}.dump();
}

TEST(ModelFamily, NamesItsParametersInTheModelFilesOrder) {
  const char* names[] = {"R1_ohm", "R2_ohm", "C_F", "R_arc_ohm", "E_ac_V"};
  CircuitModel model;
  for (int i = 0; i < kFamilyParameterCount; ++i) {
    EXPECT_STREQ(FamilyParameterName(i), names[i]);
    EXPECT_EQ(FamilyParameterPhase(i), i < 3 ? Phase::kShortCircuit : Phase::kArc);
    SetFamilyParameterValue(model, i, 100.0 + i);
    EXPECT_EQ(FamilyParameterValue(model, i), 100.0 + i);
  }
  EXPECT_EQ(model.short_circuit.C_F, 102.0);
  EXPECT_EQ(model.arc.E_ac_V, 104.0);
  EXPECT_THROW(FamilyParameterName(5), std::invalid_argument);
}

TEST(ModelFamily, RecoversALineThroughThePoints) {
  const ModelFamily family = OpLineAndParabolaFamily();
  EXPECT_EQ(family.centre(), 7.0);
  EXPECT_EQ(family.half_width(), 3.0);
  const ParameterFamily& e_ac = family.parameters[kOpEac];
  ASSERT_EQ(e_ac.degree, 1);
  EXPECT_NEAR(e_ac.coefficients[0], 11.0, kFamilyFitTolerance * 11);
  EXPECT_NEAR(e_ac.coefficients[1], 1.5, kFamilyFitTolerance * 11);  // 0.5 V/(m/min) x s_h
  EXPECT_NEAR(e_ac.chi2, 0.0, 1e-12);
  EXPECT_EQ(e_ac.dof, 2);
  EXPECT_NEAR(family.At(5.5).arc.E_ac_V, 10.25, kFamilyFitTolerance * 11);
}

TEST(ModelFamily, RecoversAParabolaAndKeepsTheConstantsConstant) {
  const ModelFamily family = OpLineAndParabolaFamily();
  const ParameterFamily& r_arc = family.parameters[kOpRarc];
  ASSERT_EQ(r_arc.degree, 2);
  for (const double s : {4.0, 5.0, 7.0, 9.5, 10.0}) {
    EXPECT_NEAR(family.At(s).arc.R_arc_ohm, OpLineAndParabola(kOpRarc, s),
                kFamilyFitTolerance * 0.1)
        << s;
  }
  for (const int i : {kOpR1, 1, kOpC}) {
    EXPECT_EQ(family.parameters[i].degree, 0) << FamilyParameterName(i);
    EXPECT_NEAR(family.parameters[i].coefficients[0], FamilyParameterValue(CircuitModel{}, i),
                kFamilyFitTolerance * FamilyParameterValue(CircuitModel{}, i));
  }
  EXPECT_EQ(family.At(6.0).known.L_H, SourceParameters{}.L_H);
}

TEST(ModelFamily, TakesTheLowestDegreeTheErrorsAllow) {
  // Three points 1 V apart with errors of sigma: a constant leaves a
  // chi^2 on 2 degrees of freedom that decides between degree 0 and 1.
  const auto with_sigma = [](double sigma) {
    std::vector<OperatingPoint> points;
    for (const double s : {4.0, 7.0, 10.0}) {
      points.push_back(OpPoint(s, [](int, double v) { return 10.0 + (v - 7.0) / 3.0; }, 1.0));
      for (auto& e : points.back().estimates) e.std_error = sigma;
    }
    return OpFit(points).parameters[kOpEac];
  };
  // chi^2 = 2 / sigma^2: p = exp(-1 / sigma^2), >= 0.05 for sigma >= 0.578.
  EXPECT_EQ(with_sigma(0.6).degree, 0);
  EXPECT_GE(ChiSquareSurvival(with_sigma(0.6).chi2, 2), kFamilyDegreePValue);
  EXPECT_EQ(with_sigma(0.55).degree, 1);
  // A line through three collinear points fits exactly: degree 1, not 2.
  EXPECT_EQ(with_sigma(0.01).degree, 1);
  // Two points: at most a line.
  std::vector<OperatingPoint> two = {OpPoint(4, OpLineAndParabola, 1e-4),
                                     OpPoint(10, OpLineAndParabola, 1e-4)};
  EXPECT_EQ(OpFit(two).parameters[kOpRarc].degree, 1);
}

TEST(ModelFamily, TakesALowerDegreeWhereTheChosenOneLeavesTheModelsRanges) {
  // R2 at its bound at one point, tiny at the two others, each "precise":
  // the parabola through them and the line both go below zero on the range.
  std::vector<OperatingPoint> points;
  for (const double s : {4.0, 7.0, 10.0}) {
    points.push_back(OpPoint(s, OpLineAndParabola, 1e-3));
    points.back().estimates[1].value = s == 4.0 ? 10.0 : 0.001;
    points.back().estimates[1].std_error = 1e-4;
  }
  const ModelFamily family = OpFit(points);
  EXPECT_EQ(family.parameters[1].degree, 0);
  for (const double s : {4.0, 5.0, 8.0, 10.0}) EXPECT_GT(family.At(s).short_circuit.R2_ohm, 0);
  // And it reads back.
  EXPECT_EQ(OpFromText(OpWrapped(nlohmann::json::parse(OpJsonText(family)))).parameters[1].degree,
            0);
}

TEST(ModelFamily, GivesIntervalsFromThePointsErrorsScaledByTheirScatter) {
  // A constant from three equal errors: sigma / sqrt(3) when the points
  // agree, sqrt(chi^2 / dof) times that when they scatter more.
  const auto constant = [](double spread) {
    std::vector<OperatingPoint> points;
    int k = 0;
    for (const double s : {4.0, 7.0, 10.0}) {
      const double value = 10.0 + spread * (k++ == 1 ? 1.0 : -0.5);
      points.push_back(OpPoint(s, [value](int, double) { return value; }, 0.01));
    }
    for (auto& point : points) {
      for (auto& e : point.estimates) e.std_error = 0.1;
    }
    return OpFit(points, true, true);
  };
  const ModelFamily agreeing = constant(0.05);
  const PointEstimate e = agreeing.Estimate(kOpEac, 5.5);
  EXPECT_NEAR(e.std_error, 0.1 / std::sqrt(3.0), 1e-12);
  EXPECT_NEAR(e.ci95_high - e.value, 1.959963984540054 * e.std_error, 1e-12);
  EXPECT_NEAR(e.value - e.ci95_low, 1.959963984540054 * e.std_error, 1e-12);
  const ModelFamily scattered = constant(1.0);
  const ParameterFamily& p = scattered.parameters[kOpEac];
  ASSERT_EQ(p.degree, 0);  // shared: degree 0 whatever the scatter
  EXPECT_GT(p.chi2 / p.dof, 1.0);
  EXPECT_NEAR(scattered.Estimate(kOpEac, 7).std_error,
              0.1 / std::sqrt(3.0) * std::sqrt(p.chi2 / p.dof), 1e-12);
  // A line's interval is narrowest at the centre, where only c_0 counts.
  const ModelFamily line = OpLineAndParabolaFamily();
  EXPECT_LT(line.Estimate(kOpEac, 7).std_error, line.Estimate(kOpEac, 10).std_error);
}

TEST(ModelFamily, TakesASharedPhaseFromTheJointFitWhenGiven) {
  std::vector<OperatingPoint> points;
  for (const double s : {4.0, 7.0, 10.0}) points.push_back(OpPoint(s, OpLineAndParabola, 1e-3));
  std::array<PointEstimate, kFamilyParameterCount> joint{};
  joint[kOpR1] = {0.0101, 2e-6, 0, 0};
  joint[1] = {0.0099, 2e-6, 0, 0};
  joint[kOpC] = {2.01, 1e-3, 0, 0};
  SharedParametersTest shared, separate;
  shared.shared = true;
  const ModelFamily family = FitModelFamily(SetPointVariable::kWireFeedSpeed, SourceParameters{},
                                            points, shared, separate, &joint);
  EXPECT_EQ(family.parameters[kOpR1].degree, 0);
  EXPECT_EQ(family.parameters[kOpR1].coefficients[0], 0.0101);
  EXPECT_EQ(family.parameters[kOpC].covariance[0][0], 1e-6);
  EXPECT_EQ(family.At(9).short_circuit.C_F, 2.01);
  // The arc is not shared: its entries of `joint` are not read.
  EXPECT_EQ(family.parameters[kOpEac].degree, 1);
}

TEST(ModelFamily, RefusesASetPointOutsideItsRange) {
  const ModelFamily family = OpLineAndParabolaFamily();
  EXPECT_TRUE(family.Covers(4.0));
  EXPECT_TRUE(family.Covers(10.0 + 1e-12));
  EXPECT_FALSE(family.Covers(10.01));
  try {
    family.At(12);
    FAIL() << "no exception";
  } catch (const std::out_of_range& error) {
    EXPECT_THAT(error.what(), HasSubstr("set-point 12 m/min"));
    EXPECT_THAT(error.what(), HasSubstr("[4, 10] m/min"));
  }
  EXPECT_THROW(family.Estimate(kOpEac, 3.9), std::out_of_range);
}

TEST(ModelFamily, RefusesPointsItCannotFit) {
  const auto point = [](double s) { return OpPoint(s, OpLineAndParabola, 1e-3); };
  EXPECT_THROW(OpFit({point(4)}), std::invalid_argument);
  EXPECT_THROW(OpFit({point(7), point(4)}), std::invalid_argument);
  EXPECT_THROW(OpFit({point(4), point(4)}), std::invalid_argument);
  std::vector<OperatingPoint> zero_error = {point(4), point(7)};
  zero_error[1].estimates[kOpC].std_error = 0;
  EXPECT_THROW(OpFit(zero_error), std::invalid_argument);
}

TEST(ModelFamilyJson, ReadsBackWhatItWritesByteForByte) {
  ModelFamily family = OpLineAndParabolaFamily();
  family.arc_shared.samples = 123456;
  family.arc_shared.p_value = 0.25;
  family.arc_shared.lr_statistic = std::nan("");  // written as null
  const std::string text = OpJsonText(family);
  const ModelFamily back = OpFromText(OpWrapped(nlohmann::json::parse(text)));
  EXPECT_EQ(OpJsonText(back), text);
  EXPECT_EQ(back.points[2].logs, family.points[2].logs);
  EXPECT_EQ(back.At(5.5).arc.R_arc_ohm, family.At(5.5).arc.R_arc_ohm);
  EXPECT_EQ(back.arc_shared.samples, 123456u);
  const nlohmann::json json = nlohmann::json::parse(text);
  EXPECT_EQ(json["range"], nlohmann::json::array({4.0, 10.0}));
  EXPECT_EQ(json["family"]["E_ac_V"]["degree"], 1);
  EXPECT_EQ(json["points"][0]["arc"]["ci95"]["E_ac_V"].size(), 2u);
  EXPECT_EQ(json["shared"]["short_circuit"]["test"], "likelihood ratio");
}

TEST(ModelFamilyJson, RefusesNamingTheJsonPath) {
  const nlohmann::json good = nlohmann::json::parse(OpJsonText(OpLineAndParabolaFamily()));
  const auto error_with = [&](const auto& edit) {
    nlohmann::json json = good;
    edit(json);
    return testing::InputErrorOf([&] { OpFromText(OpWrapped(json)); });
  };
  EXPECT_EQ(error_with([](nlohmann::json&) {}), "(no error)");
  EXPECT_THAT(error_with([](nlohmann::json& j) { j["points"][1]["arc"]["colour"] = 1; }),
              HasSubstr("$.operating_points.points[1].arc.colour: unknown key"));
  EXPECT_THAT(error_with([](nlohmann::json& j) {
                j["points"][0]["short_circuit"]["parameters"]["R1_ohm"] = 20;
              }),
              HasSubstr("$.operating_points.points[0].short_circuit.parameters.R1_ohm"));
  EXPECT_THAT(error_with([](nlohmann::json& j) { j["points"][2]["set_point"] = 5; }),
              HasSubstr("$.operating_points.points[2].set_point: the points' set-points must "
                        "ascend"));
  EXPECT_THAT(error_with([](nlohmann::json& j) { j["range"] = {4, 11}; }),
              HasSubstr("$.operating_points.range: expected [4, 10]"));
  EXPECT_THAT(error_with([](nlohmann::json& j) { j["variable"] = "current"; }),
              HasSubstr("$.operating_points.variable"));
  EXPECT_THAT(error_with([](nlohmann::json& j) { j["unit"] = "V"; }),
              HasSubstr("$.operating_points.unit: expected \"m/min\""));
  EXPECT_THAT(error_with([](nlohmann::json& j) { j["family"]["E_ac_V"]["degree"] = 3; }),
              HasSubstr("$.operating_points.family.E_ac_V.degree"));
  EXPECT_THAT(error_with([](nlohmann::json& j) {
                j["family"]["E_ac_V"]["coefficients"].push_back(0);
              }),
              HasSubstr("$.operating_points.family.E_ac_V.coefficients: expected 2"));
  EXPECT_THAT(error_with([](nlohmann::json& j) { j["family"]["C_F"]["coefficients"][0] = -1; }),
              HasSubstr("$.operating_points.family.C_F: the family's C_F spans"));
  EXPECT_THAT(error_with([](nlohmann::json& j) { j["family"]["centre"] = 6.5; }),
              HasSubstr("$.operating_points.family.centre: expected 7"));
  EXPECT_THAT(error_with([](nlohmann::json& j) { j["shared"]["arc"]["p_value"] = 2; }),
              HasSubstr("$.operating_points.shared.arc.p_value"));
  EXPECT_THAT(error_with([](nlohmann::json& j) { j["family"]["R1_ohm"]["dof"] = 1; }),
              HasSubstr("$.operating_points.family.R1_ohm.dof: expected 3"));
  EXPECT_THAT(error_with([](nlohmann::json& j) { j["points"].erase(1); j["points"].erase(1);
                                                 j["points"].erase(1); }),
              HasSubstr("$.operating_points.points: expected at least 2"));
}

TEST(ModelFamilyJson, ReadsTheSampleProcedureWithThePapersModelAtItsCentre) {
  const std::optional<ModelFamily> family =
      ReadModelFamily(GMAW_SOURCE_DIR "/data/procedure-family.json");
  ASSERT_TRUE(family.has_value());
  EXPECT_EQ(family->min_set_point(), 4.0);
  EXPECT_EQ(family->max_set_point(), 10.0);
  const CircuitModel centre = family->At(7);
  EXPECT_EQ(centre.known.L_H, 1.8e-4);
  EXPECT_EQ(centre.short_circuit.C_F, 2.0);
  EXPECT_EQ(centre.arc.R_arc_ohm, 0.088);
  EXPECT_EQ(centre.arc.E_ac_V, 11.0);
  // E_ac rises by 3 V and R_arc by 30 % of its centre value over the range.
  constexpr double kHornerRounding = 1e-14;
  EXPECT_NEAR(family->At(10).arc.E_ac_V - family->At(4).arc.E_ac_V, 3.0, kHornerRounding * 12);
  EXPECT_NEAR(family->At(10).arc.R_arc_ohm - family->At(4).arc.R_arc_ohm, 0.3 * 0.088,
              kHornerRounding);
  EXPECT_EQ(family->parameters[kOpRarc].degree, 2);
  EXPECT_TRUE(family->short_circuit_shared.shared);
  EXPECT_FALSE(family->arc_shared.shared);
}

TEST(ModelFamilyJson, ReadsNoFamilyFromAModelWithout) {
  EXPECT_EQ(ReadModelFamily(GMAW_SOURCE_DIR "/data/model-paper.json"), std::nullopt);
}

}  // namespace
}  // namespace gmaw
