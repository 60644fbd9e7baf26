// The Monte Carlo over perturbed models: which models, and a summary that
// is the worst case of what each model showed.

#include "gmaw/design/robustness.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

namespace gmaw {
namespace {

// A factor of 1 +/- 0.3 applied to a parameter, and read back: rounding.
constexpr double kRobustnessRounding = 1e-12;

std::array<double, 5> Factors(const CircuitModel& m, const CircuitModel& nominal) {
  return {m.short_circuit.R1_ohm / nominal.short_circuit.R1_ohm,
          m.short_circuit.R2_ohm / nominal.short_circuit.R2_ohm,
          m.short_circuit.C_F / nominal.short_circuit.C_F,
          m.arc.R_arc_ohm / nominal.arc.R_arc_ohm, m.arc.E_ac_V / nominal.arc.E_ac_V};
}

TEST(PerturbedModels, StartWithEveryCornerOfTheBoxThenDrawInsideIt) {
  const CircuitModel nominal;
  const RobustnessOptions options;
  const std::vector<CircuitModel> models = PerturbedModels(nominal, options);
  ASSERT_EQ(models.size(), 200u);
  std::set<std::array<int, 5>> corners;
  for (std::size_t k = 0; k < models.size(); ++k) {
    EXPECT_EQ(models[k].known.L_H, nominal.known.L_H);  // known a priori: never perturbed
    EXPECT_EQ(models[k].known.RL_ohm, nominal.known.RL_ohm);
    std::array<int, 5> signs{};
    const std::array<double, 5> f = Factors(models[k], nominal);
    for (std::size_t j = 0; j < f.size(); ++j) {
      EXPECT_GE(f[j], 1 - options.perturbation - kRobustnessRounding);
      EXPECT_LE(f[j], 1 + options.perturbation + kRobustnessRounding);
      if (k < 32) {
        EXPECT_NEAR(std::abs(f[j] - 1), options.perturbation, kRobustnessRounding);
        signs[j] = f[j] > 1 ? 1 : -1;
      }
    }
    if (k < 32) corners.insert(signs);
  }
  EXPECT_EQ(corners.size(), 32u);
}

TEST(PerturbedModels, DrawTheSameModelsForTheSameSeedAndOthersForAnother) {
  const CircuitModel nominal;
  RobustnessOptions options;
  const std::vector<CircuitModel> a = PerturbedModels(nominal, options);
  const std::vector<CircuitModel> b = PerturbedModels(nominal, options);
  options.seed += 1;
  const std::vector<CircuitModel> c = PerturbedModels(nominal, options);
  EXPECT_EQ(Factors(a[100], nominal), Factors(b[100], nominal));
  EXPECT_NE(Factors(a[100], nominal), Factors(c[100], nominal));
  EXPECT_EQ(Factors(a[5], nominal), Factors(c[5], nominal));  // a corner
}

TEST(RobustnessOptions, RefuseFewerModelsThanTheBoxHasCorners) {
  RobustnessOptions options;
  options.models = 31;
  EXPECT_THROW(options.Validate(), std::invalid_argument);
}

TEST(AssessRobustness, SummarisesTheWorstCaseOfEveryModel) {
  RobustnessOptions options;
  options.simulate_closed_loop = false;  // the loop analyses alone
  options.models = 64;
  const ControlSpec spec = ReadControlSpec(GMAW_SOURCE_DIR "/data/spec-paper.json");
  // A short-circuit gain high enough for some models (not all) to ring
  // beyond the settling time.
  const SwitchedPidGains gains{{10.0, 10e-3, 0.0, 10}, {3.7, 106e-6, 0.0, 10}};
  const RobustnessResult r = AssessRobustness(CircuitModel{}, spec, gains, options);
  ASSERT_EQ(r.samples.size(), 64u);
  for (Phase p : {Phase::kShortCircuit, Phase::kArc}) {
    std::size_t unstable = 0, meeting = 0;
    double worst_ms = 0;
    for (const RobustnessSample& s : r.samples) {
      unstable += s.phase(p).stable ? 0 : 1;
      meeting += s.phase(p).stable &&
                 s.phase(p).settling_time_s <= spec.phase(p).settling_time_s;
      worst_ms = std::max(worst_ms, s.phase(p).peak_sensitivity);
    }
    const RobustnessPhaseSummary& summary = r.phase(p);
    EXPECT_EQ(summary.unstable, unstable) << PhaseName(p);
    EXPECT_EQ(summary.meeting_settling, meeting) << PhaseName(p);
    EXPECT_EQ(summary.worst_peak_sensitivity, worst_ms) << PhaseName(p);
    EXPECT_EQ(r.samples[summary.worst_peak_sensitivity_model].phase(p).peak_sensitivity, worst_ms);
    if (unstable > 0) {
      EXPECT_TRUE(std::isinf(summary.worst_settling_time_s));
    }
  }
  EXPECT_GT(r.short_circuit.meeting_settling, 0u);
  EXPECT_LT(r.short_circuit.meeting_settling, 64u);
  EXPECT_EQ(r.all_stable, r.short_circuit.unstable == 0 && r.arc.unstable == 0);
}

}  // namespace
}  // namespace gmaw
