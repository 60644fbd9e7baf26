// The scenarios the gains are verified against beyond the nominal model
// (design_scenarios.h), and the minimax design over them (--robust).

#include "gmaw/design/design_scenarios.h"

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "gmaw/core/errors.h"
#include "gmaw/design/controller_design.h"
#include "gmaw/design/plant_transfer_function.h"
#include "gmaw/design/robust_design.h"
#include "testing/paper_inputs.h"

namespace gmaw {
namespace {

using ::testing::HasSubstr;

// A folder of this process's own for the model files written here.
class ModelFolder {
 public:
  explicit ModelFolder(const std::string& name)
      : dir_(std::filesystem::temp_directory_path() /
             (name + "-" + std::to_string(::getpid()))) {
    std::filesystem::create_directories(dir_);
  }
  ~ModelFolder() { std::filesystem::remove_all(dir_); }
  std::string File(const std::string& name) const { return (dir_ / name).string(); }

 private:
  std::filesystem::path dir_;
};
using testing::PaperModel;
using testing::PaperSpec;

// Two exact discretisations of the same plant (a 2x2 and an n x n matrix
// exponential, the transfer function's coefficients from eigenvalues) agree
// to rounding: relative to the largest coefficient.
constexpr double kDiscretisationRounding = 1e-9;

double LargestMagnitude(const Polynomial& p) {
  double m = 0;
  for (double c : p.coefficients()) m = std::max(m, std::abs(c));
  return m;
}

// a / a.leading() against b / b.leading(), coefficient by coefficient.
void ExpectSamePolynomial(const Polynomial& a, const Polynomial& b, double scale_a,
                          double scale_b, const std::string& what) {
  ASSERT_EQ(a.degree(), b.degree()) << what;
  const double size = LargestMagnitude(a) / std::abs(scale_a);
  for (int k = 0; k <= a.degree(); ++k) {
    EXPECT_NEAR(a.coefficient(k) / scale_a, b.coefficient(k) / scale_b,
                kDiscretisationRounding * size)
        << what << ", coefficient of z^" << k;
  }
}

TEST(ZeroOrderHold, SamplesThePlantAsTheSwitchedPlantsExactDiscretisationDoes) {
  const CircuitModel model = PaperModel();
  const double T = 1e-5;
  for (Phase p : {Phase::kShortCircuit, Phase::kArc}) {
    const TransferFunction exact = SampledPlantTransferFunction(model, p, T);
    const TransferFunction zoh = ZeroOrderHold(PlantTransferFunction(model, p), T);
    EXPECT_EQ(zoh.sample_time_s, T);
    ExpectSamePolynomial(zoh.denominator, exact.denominator, zoh.denominator.leading(),
                         exact.denominator.leading(), std::string(PhaseName(p)) + " denominator");
    ExpectSamePolynomial(zoh.numerator, exact.numerator, zoh.denominator.leading(),
                         exact.denominator.leading(), std::string(PhaseName(p)) + " numerator");
  }
}

TEST(ZeroOrderHold, SamplesAFirstOrderLagAsTheTextbookDoes) {
  // Z{(1 - e^-sT)/s * 1/(tau s + 1)} = (1 - a) / (z - a), a = e^{-T/tau}.
  const double tau = 20e-6, T = 1e-5;
  const TransferFunction zoh =
      ZeroOrderHold({Polynomial::Constant(1.0), Polynomial({tau, 1.0}), 0.0}, T);
  const double a = std::exp(-T / tau);
  ASSERT_EQ(zoh.denominator.degree(), 1);
  ASSERT_EQ(zoh.numerator.degree(), 0);
  EXPECT_NEAR(zoh.denominator.coefficient(0) / zoh.denominator.leading(), -a,
              kDiscretisationRounding);
  EXPECT_NEAR(zoh.numerator.coefficient(0) / zoh.denominator.leading(), 1 - a,
              kDiscretisationRounding);
}

TEST(ZeroOrderHold, RefusesWhatItCannotSample) {
  EXPECT_THROW(ZeroOrderHold({Polynomial({1.0, 1.0}), Polynomial({1.0, 1.0}), 0.0}, 1e-5),
               std::invalid_argument);  // not strictly proper
  EXPECT_THROW(ZeroOrderHold({Polynomial::Constant(1.0), Polynomial({1.0, 1.0}), 1e-5}, 1e-5),
               std::invalid_argument);  // already discrete
  EXPECT_THROW(ZeroOrderHold({Polynomial::Constant(1.0), Polynomial({1.0, 1.0}), 0.0}, 0),
               std::invalid_argument);
}

// A model file as gmaw-ident writes one after a constant-E_W log: R1 and
// C determined, R2 at its bound with no usable interval, the arc exact.
std::string IdentifiedModelJson(const std::string& r2_std_error, const std::string& r2_ci95) {
  return R"({ "schema": "gmaw-model/1",
    "known": { "L_H": 1.8e-4, "RL_ohm": 0.016 },
    "short_circuit": {
      "parameters": { "R1_ohm": 0.0100512, "R2_ohm": 10, "C_F": 2.33503 },
      "std_error": { "R1_ohm": 0.0002, "R2_ohm": )" + r2_std_error + R"(, "C_F": 0.3 },
      "ci95": { "R1_ohm": [0.0096, 0.0104], "R2_ohm": )" + r2_ci95 + R"(, "C_F": [1.8, 3.0] } },
    "arc": {
      "parameters": { "R_arc_ohm": 0.0880143, "E_ac_V": 10.9969 },
      "std_error": { "R_arc_ohm": 0.0001, "E_ac_V": 0.01 },
      "ci95": { "R_arc_ohm": [0.0878, 0.0882], "E_ac_V": [10.977, 11.017] } } })";
}

std::string WriteFile(const ModelFolder& dir, const std::string& name,
                      const std::string& text) {
  const std::string path = dir.File(name);
  std::ofstream(path) << text;
  return path;
}

TEST(ModelUncertainty, TakesTheIntervalsOfDeterminedParametersAndSweepsTheOthers) {
  const ModelFolder dir("model-uncertainty");
  // R2 with a null standard error, and R2 with an interval over 380 decades.
  for (const auto& [se, ci] : {std::pair<std::string, std::string>{"null", "[null, null]"},
                               {"2232", "[8.87e-190, 1.13e191]"}}) {
    const ModelUncertainty u =
        ReadModelUncertainty(WriteFile(dir, "model.json", IdentifiedModelJson(se, ci)));
    ASSERT_EQ(u.short_circuit.size(), 3u);
    ASSERT_EQ(u.arc.size(), 2u);
    EXPECT_TRUE(u.short_circuit[0].determined);
    EXPECT_FALSE(u.short_circuit[1].determined) << "R2 with std_error " << se;
    EXPECT_TRUE(u.short_circuit[2].determined);
    EXPECT_DOUBLE_EQ(u.short_circuit[2].ci95_low, 1.8);
    EXPECT_DOUBLE_EQ(u.short_circuit[2].ci95_high, 3.0);
  }
  // The paper's hand-written table says nothing of its uncertainty.
  EXPECT_TRUE(ReadModelUncertainty(testing::kData + "model-paper.json").empty());
}

TEST(ModelUncertainty, RefusesAMalformedIntervalNamingItsPath) {
  const ModelFolder dir("model-uncertainty-bad");
  std::string text = IdentifiedModelJson("null", "null");
  text.replace(text.find("[0.0096, 0.0104]"), 16, "[0.0096]");
  try {
    ReadModelUncertainty(WriteFile(dir, "bad.json", text));
    FAIL() << "a one-element interval was read";
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr("$.short_circuit.ci95.R1_ohm"));
  }
  text = IdentifiedModelJson("null", "null");
  text.replace(text.find("[1.8, 3.0]"), 10, "[2.5, 3.0]");  // misses the estimate 2.335
  EXPECT_THROW(ReadModelUncertainty(WriteFile(dir, "bad2.json", text)), InputError);
}

TEST(DesignScenarios, ListsTheUnmodelledDynamicsThenTheModelsUncertainty) {
  const ModelFolder dir("design-scenarios");
  const ModelUncertainty u = ReadModelUncertainty(
      WriteFile(dir, "model.json", IdentifiedModelJson("null", "[null, null]")));
  const CircuitModel model = ReadCircuitModel(dir.File("model.json"));
  const ScenarioSpec spec;
  // Without intervals: 1 delay + 3 converter lags + 2 sensor lags + 2 L.
  EXPECT_EQ(DesignScenarios(PaperModel(), Phase::kShortCircuit, spec, {}).size(), 8u);
  const std::vector<DesignScenario> sc = DesignScenarios(model, Phase::kShortCircuit, spec, u);
  // + R1 and C at both ends of their intervals + R2 over 5 points.
  ASSERT_EQ(sc.size(), 8u + 4u + 5u);
  EXPECT_EQ(sc[0].kind, ScenarioKind::kExtraDelay);
  EXPECT_EQ(sc[0].extra_delay_samples, 1);
  EXPECT_DOUBLE_EQ(sc[3].converter_lag_s, 30e-6);
  EXPECT_DOUBLE_EQ(sc[5].sensor_lag_s, 20e-6);
  EXPECT_DOUBLE_EQ(sc[6].model.known.L_H, model.known.L_H - 0.5 * spec.cable_L_H);
  EXPECT_DOUBLE_EQ(sc[7].model.known.L_H, model.known.L_H + 0.5 * spec.cable_L_H);
  EXPECT_EQ(sc[8].kind, ScenarioKind::kParameterInterval);
  EXPECT_DOUBLE_EQ(sc[8].model.short_circuit.R1_ohm, 0.0096);
  EXPECT_DOUBLE_EQ(sc[9].model.short_circuit.R1_ohm, 0.0104);
  // R2's sweep spans the model file's range, ends included, log-spaced.
  EXPECT_EQ(sc[10].kind, ScenarioKind::kUndeterminedParameter);
  EXPECT_DOUBLE_EQ(sc[10].model.short_circuit.R2_ohm, kCircuitModelRanges.resistance_min_ohm);
  EXPECT_NEAR(sc[14].model.short_circuit.R2_ohm, kCircuitModelRanges.resistance_max_ohm, 1e-12);
  EXPECT_NEAR(sc[12].model.short_circuit.R2_ohm,
              std::sqrt(kCircuitModelRanges.resistance_min_ohm *
                        kCircuitModelRanges.resistance_max_ohm),
              1e-12);
  // The others keep their estimates there.
  EXPECT_DOUBLE_EQ(sc[12].model.short_circuit.C_F, model.short_circuit.C_F);
  EXPECT_EQ(sc[15].kind, ScenarioKind::kParameterInterval);
  EXPECT_DOUBLE_EQ(sc[16].model.short_circuit.C_F, 3.0);
  EXPECT_EQ(DesignScenarios(model, Phase::kArc, spec, u).size(), 8u + 4u);
  // All of the dynamics at once, after the cable's L: the worst of each.
  ScenarioSpec together;
  together.combined = true;
  const std::vector<DesignScenario> with = DesignScenarios(model, Phase::kArc, together, u);
  ASSERT_EQ(with.size(), 8u + 1u + 4u);
  EXPECT_EQ(with[8].kind, ScenarioKind::kCombined);
  EXPECT_EQ(with[8].extra_delay_samples, 1);
  EXPECT_DOUBLE_EQ(with[8].converter_lag_s, 30e-6);
  EXPECT_DOUBLE_EQ(with[8].sensor_lag_s, 20e-6);
  EXPECT_DOUBLE_EQ(with[8].model.known.L_H, model.known.L_H - 0.5 * together.cable_L_H);
  ScenarioSpec none;
  none.extra_delay_samples = 0;
  none.converter_lag_s.clear();
  none.sensor_lag_s.clear();
  none.cable_L_fraction = 0;
  none.parameter_intervals = false;
  none.undetermined_points = 0;
  EXPECT_TRUE(DesignScenarios(model, Phase::kShortCircuit, none, u).empty());
}

TEST(RobustPhasePid, NeverEndsWorseThanItsStartWithinItsBudget) {
  // A small budget: the search's bookkeeping, not how far it gets (the
  // designs below, in the release build, show that).
  const ControlSpec spec = PaperSpec();
  const PidGains start = DesignPhase(PaperModel(), Phase::kShortCircuit, spec).gains;
  RobustSearchOptions options;
  options.max_evaluations = 20;
  const RobustPhaseSearch search = RobustPhasePid(PaperModel(), Phase::kShortCircuit, spec, {},
                                                  start, PidDesignOptions{}, options);
  EXPECT_EQ(search.scenarios, 8);
  EXPECT_DOUBLE_EQ(search.start.Kp, start.Kp);
  EXPECT_LE(search.cost, search.start_cost);
  EXPECT_GT(search.evaluations, 0);
  // Two starts (the nominal gains and half their Kp), each within its budget.
  EXPECT_LE(search.evaluations, 2 * options.max_evaluations);
  EXPECT_NO_THROW(search.gains.Validate());
  // J of the result as RobustCost computes it is what the search reports.
  EXPECT_DOUBLE_EQ(RobustCost(PaperModel(), Phase::kShortCircuit, spec,
                              DesignScenarios(PaperModel(), Phase::kShortCircuit,
                                              spec.scenarios, {}),
                              search.gains, PidDesignOptions{}, options.analysis),
                   search.cost);
}

// Three designs and two minimax searches at full budget: the release
// build's (under the sanitizers every design of the other suites runs the
// scenarios, and the search above its code).
#if !defined(GMAW_SANITIZER_BUILD)
using ::testing::Not;

// The same fixture designs for the sample log's identified model (R2 at
// its bound), nominally and robustly.
class ScenarioDesigns : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new ModelFolder("scenario-designs");
    const std::string path =
        WriteFile(*dir_, "model.json", IdentifiedModelJson("null", "[null, null]"));
    bound_model_ = new CircuitModel(ReadCircuitModel(path));
    ControllerDesignOptions options;
    options.uncertainty = ReadModelUncertainty(path);
    options.assess_robustness = false;  // the Monte Carlo is not the subject here
    options.robust_fallback = false;
    nominal_ = new ControllerDesign(DesignController(*bound_model_, PaperSpec(), options));
    options.robust = true;
    robust_ = new ControllerDesign(DesignController(*bound_model_, PaperSpec(), options));
    ControllerDesignOptions paper;
    paper.assess_robustness = false;
    paper_ = new ControllerDesign(DesignController(PaperModel(), PaperSpec(), paper));
  }
  static void TearDownTestSuite() {
    for (ControllerDesign* d : {nominal_, robust_, paper_}) delete d;
    delete bound_model_;
    delete dir_;
  }
  static ModelFolder* dir_;
  static CircuitModel* bound_model_;
  static ControllerDesign* nominal_;
  static ControllerDesign* robust_;
  static ControllerDesign* paper_;
};
ModelFolder* ScenarioDesigns::dir_ = nullptr;
CircuitModel* ScenarioDesigns::bound_model_ = nullptr;
ControllerDesign* ScenarioDesigns::nominal_ = nullptr;
ControllerDesign* ScenarioDesigns::robust_ = nullptr;
ControllerDesign* ScenarioDesigns::paper_ = nullptr;

TEST_F(ScenarioDesigns, ThePapersDesignPassesEveryScenarioItsWorstTheLongestConverterLag) {
  EXPECT_TRUE(paper_->meets_spec) << paper_->message;
  for (Phase p : {Phase::kShortCircuit, Phase::kArc}) {
    const PhaseScenarios& s = paper_->phase(p).scenarios;
    ASSERT_EQ(s.results.size(), 8u) << PhaseName(p);
    EXPECT_TRUE(s.passes) << PhaseName(p) << ": " << DescribeScenario(s.results[s.worst]);
    EXPECT_EQ(s.results[s.worst].scenario.name, "converter lag 30 us") << PhaseName(p);
    // A longer lag takes phase margin away: Ms grows with it.
    EXPECT_LT(s.results[1].peak_sensitivity, s.results[2].peak_sensitivity) << PhaseName(p);
    EXPECT_LT(s.results[2].peak_sensitivity, s.results[3].peak_sensitivity) << PhaseName(p);
    // The lags take margin the nominal loop has.
    EXPECT_GT(s.results[3].peak_sensitivity,
              paper_->phase(p).discrete_loop.margins.peak_sensitivity)
        << PhaseName(p);
  }
}

TEST_F(ScenarioDesigns, ADesignWithR2AtItsBoundFailsTheConverterLagAndIsAMiss) {
  const PhaseDesign& sc = nominal_->short_circuit;
  EXPECT_TRUE(sc.discrete_loop.meets_settling);  // nominally it settles in time
  EXPECT_FALSE(sc.scenarios.passes);
  EXPECT_FALSE(sc.meets_spec);
  EXPECT_FALSE(nominal_->meets_spec);
  const ScenarioResult& worst = sc.scenarios.results[sc.scenarios.worst];
  EXPECT_EQ(worst.scenario.kind, ScenarioKind::kConverterLag);
  EXPECT_FALSE(worst.stable);
  EXPECT_THAT(sc.message, HasSubstr("scenarios: "));
  EXPECT_THAT(sc.message, HasSubstr("--robust"));
  EXPECT_FALSE(nominal_->nominal.has_value());  // not asked
}

TEST_F(ScenarioDesigns, TheRobustDesignPassesEveryScenarioWithTheNominalBesideIt) {
  EXPECT_TRUE(robust_->meets_spec) << robust_->message;
  ASSERT_TRUE(robust_->nominal.has_value());
  EXPECT_FALSE(robust_->nominal->meets_spec);
  for (Phase p : {Phase::kShortCircuit, Phase::kArc}) {
    const PhaseDesign& d = robust_->phase(p);
    const RobustPhaseSearch& search = robust_->nominal->search(p);
    EXPECT_TRUE(d.scenarios.passes) << PhaseName(p) << ": "
                                    << DescribeScenario(d.scenarios.results[d.scenarios.worst]);
    EXPECT_LE(search.cost, 1.0) << PhaseName(p);
    EXPECT_LE(search.cost, search.start_cost) << PhaseName(p);
    EXPECT_GT(search.evaluations, 0) << PhaseName(p);
    EXPECT_THAT(d.method, HasSubstr("robust minimax")) << PhaseName(p);
    // The nominal design's own gains are what the search started from.
    EXPECT_DOUBLE_EQ(search.start.Kp, robust_->nominal->phase(p).gains.Kp) << PhaseName(p);
  }
  // The short circuit, which failed, now has the margins of the paper's
  // design on its own model (Ms under 2, a phase margin over 45 deg).
  const LoopAnalysis& z = robust_->short_circuit.discrete_loop;
  EXPECT_LT(z.margins.peak_sensitivity, 2.0);
  EXPECT_GT(z.margins.phase_margin_deg, 45.0);
}

TEST_F(ScenarioDesigns, TheFallbackTakesTheRobustGainsOnlyForThePhaseThatMisses) {
  ControllerDesignOptions options;
  options.uncertainty =
      ReadModelUncertainty(dir_->File("model.json"));
  options.assess_robustness = false;
  options.robust_fallback = true;
  const ControllerDesign d = DesignController(*bound_model_, PaperSpec(), options);
  ASSERT_TRUE(d.nominal.has_value());
  EXPECT_TRUE(d.meets_spec) << d.message;
  EXPECT_THAT(d.short_circuit.method, HasSubstr("robust minimax"));
  EXPECT_THAT(d.arc.method, Not(HasSubstr("robust")));  // it met its spec nominally
  EXPECT_DOUBLE_EQ(d.arc.gains.Kp, nominal_->arc.gains.Kp);
  EXPECT_THAT(d.message, HasSubstr("the robust design is taken because"));
}
#endif  // !GMAW_SANITIZER_BUILD

}  // namespace
}  // namespace gmaw
