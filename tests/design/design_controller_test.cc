// The whole design on the paper's model and spec, and the paths it takes
// when sampling breaks the continuous design or no gain meets the spec.

#include "gmaw/design/controller_design.h"

#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "gmaw/design/controller_config.h"
#include "gmaw/design/robustness.h"
#include "gmaw/core/json_file.h"
#include "testing/paper_inputs.h"

namespace gmaw {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

// The figures the design is held to: the switched closed loop's dI/dt
// within 2 % of its target (the paper reached about 5 % on its machine),
// and the Monte Carlo's worst case within 5 %.
constexpr double kClosedLoopDidtTolerance = 0.02;
constexpr double kMonteCarloDidtTolerance = 0.05;
// The controller's ramp is alpha T rounded to float.
constexpr double kFloatRounding = 1e-6;

using testing::PaperSpec;
using testing::PaperModel;

class PaperDesign : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    design_ = new ControllerDesign(DesignController(PaperModel(), PaperSpec()));
  }
  static void TearDownTestSuite() {
    delete design_;
    design_ = nullptr;
  }
  static const ControllerDesign& design() { return *design_; }

 private:
  static ControllerDesign* design_;
};
ControllerDesign* PaperDesign::design_ = nullptr;

TEST_F(PaperDesign, MeetsBothSettlingTimesInTheDiscreteLoopTheFirmwareRuns) {
  EXPECT_TRUE(design().meets_spec) << design().message;
  for (Phase p : {Phase::kShortCircuit, Phase::kArc}) {
    const LoopAnalysis& z = design().phase(p).discrete_loop;
    const double asked = PaperSpec().phase(p).settling_time_s;
    EXPECT_TRUE(z.stable) << PhaseName(p);
    EXPECT_LE(z.settling_time_from_response_s, asked) << PhaseName(p);
    EXPECT_LE(z.settling_time_after_switch_s, asked) << PhaseName(p);
    EXPECT_GT(design().phase(p).settling_margin_s, 0) << PhaseName(p);
  }
}

TEST_F(PaperDesign, RampsWithinTwoPercentOfSixtyAndTwentyAmperesPerMillisecondInClosedLoop) {
  ASSERT_TRUE(design().closed_loop.has_value());
  for (Phase p : {Phase::kShortCircuit, Phase::kArc}) {
    const ClosedLoopPhaseResult& r = design().closed_loop->results.phase(p);
    EXPECT_GT(r.phases, 10u) << PhaseName(p);
    const double alpha = PaperSpec().phase(p).ramp_A_per_s;
    EXPECT_NEAR(r.target_didt_A_per_s, alpha, kFloatRounding * std::abs(alpha));
    EXPECT_LE(std::abs(r.didt_error), kClosedLoopDidtTolerance)
        << PhaseName(p) << ": " << r.didt_A_per_s << " A/s";
  }
}

TEST_F(PaperDesign, StaysStableAndWithinFivePercentOverTheMonteCarlo) {
  ASSERT_TRUE(design().robustness.has_value());
  const RobustnessResult& r = *design().robustness;
  EXPECT_GE(r.samples.size(), 200u);
  EXPECT_TRUE(r.all_stable);
  for (Phase p : {Phase::kShortCircuit, Phase::kArc}) {
    const RobustnessPhaseSummary& s = r.phase(p);
    EXPECT_EQ(s.unstable, 0u) << PhaseName(p);
    EXPECT_EQ(s.meeting_settling, r.samples.size()) << PhaseName(p);
    EXPECT_EQ(s.models_missing_detections, 0u) << PhaseName(p);
    EXPECT_LE(std::abs(s.worst_didt_error), kMonteCarloDidtTolerance)
        << PhaseName(p) << ": model " << s.worst_didt_model;
  }
}

TEST(ControllerDesign, AGradientThresholdAtHalfTheRampMissesOnsetsOfLowArcVoltageModels) {
#if defined(GMAW_SANITIZER_BUILD)
  GTEST_SKIP() << "two designs with the Monte Carlo: under the sanitizers the missed-onset path runs in DesignSpecEdges";
#endif
  // Why the detector's default is a quarter of the short circuit's ramp:
  // at half of it (30 A/ms) a model whose arc voltage is low lets the
  // arc's PID cut E_W before the filtered gradient gets there, and the
  // short circuit runs on the arc's gains and ramp, off by far more than
  // 5 %, when the gradient rule is alone (the paper's); the voltage rule
  // (N_S samples below the threshold) sees those onsets.
  ControlSpec spec = PaperSpec();
  spec.switching.short_circuit_gradient_A_per_s = 0.5 * spec.short_circuit.ramp_A_per_s;
  ControllerDesignOptions options;
  options.simulate_closed_loop = false;  // the Monte Carlo's own runs suffice
  const ControllerDesign guarded = DesignController(PaperModel(), spec, options);
  ASSERT_TRUE(guarded.robustness.has_value());
  EXPECT_EQ(guarded.robustness->short_circuit.models_missing_detections, 0u);
  EXPECT_LE(std::abs(guarded.robustness->arc.worst_didt_error), kMonteCarloDidtTolerance);
  spec.switching.short_circuit_voltage_samples = 0;
  const ControllerDesign d = DesignController(PaperModel(), spec, options);
  ASSERT_TRUE(d.robustness.has_value());
  EXPECT_GT(d.robustness->short_circuit.models_missing_detections, 0u);
  EXPECT_GT(std::abs(d.robustness->arc.worst_didt_error), kMonteCarloDidtTolerance);
  // Every model that went off by more than 5 % is one with a missed onset.
  for (const RobustnessSample& s : d.robustness->samples) {
    const bool missed = s.short_circuit.missed_detections + s.arc.missed_detections > 0;
    if (missed) continue;
    for (Phase p : {Phase::kShortCircuit, Phase::kArc}) {
      EXPECT_LE(std::abs(s.phase(p).didt_error), kMonteCarloDidtTolerance);
    }
  }
}

TEST_F(PaperDesign, CarriesTheTableTheFirmwareBuildsFromItsGains) {
  EXPECT_EQ(ControllerConfigToJson(design().controller),
            ControllerConfigToJson(MakeControllerConfig(design().gains(), PaperSpec())));
}

TEST_F(PaperDesign, JudgesTheSwitchedLoopsHealthAgainstTheSpecsBounds) {
  ASSERT_TRUE(design().closed_loop && design().noise_free_closed_loop);
  for (Phase p : {Phase::kShortCircuit, Phase::kArc}) {
    const ClosedLoopPhaseResult& clean = design().noise_free_closed_loop->results.phase(p);
    // A loop that settles on its ramp leaves, noise-free, a residual far
    // under the 2 A of the current's noise.
    EXPECT_LT(clean.oscillation_rms_A, 0.1) << PhaseName(p);
    EXPECT_LT(design().closed_loop->results.phase(p).ramp_error_sd, 0.05) << PhaseName(p);
  }
  EXPECT_THAT(design().message, HasSubstr("loop health, short circuit: ramp error spread"));
  // The same gains judged against a detector latency no loop can give and
  // a converter it may never lean on.
  ControlSpec strict = PaperSpec();
  strict.loop_health.detection_latency_max_s = 1e-6;
  strict.loop_health.e_w_limit_fraction_max = 0;
  ControllerDesignOptions options;
  options.assess_robustness = false;
  const ControllerDesign late = EvaluateController(PaperModel(), strict, design().gains(), options);
  ASSERT_GT(late.closed_loop->results.fraction_at_limits, 0);
  EXPECT_FALSE(late.meets_spec);
  EXPECT_THAT(late.message, HasSubstr("(beyond 1 us): the detector enters the short circuit late"));
  EXPECT_THAT(late.message, HasSubstr("the loop leans on the converter's limits"));
}

TEST_F(PaperDesign, JudgesItsOwnGainsAsTheDesignDidWhenEvaluated) {
  for (Phase p : {Phase::kShortCircuit, Phase::kArc}) {
    const PhaseDesign evaluated =
        EvaluatePhase(PaperModel(), p, PaperSpec(), design().phase(p).gains);
    EXPECT_TRUE(evaluated.meets_spec);
    EXPECT_EQ(evaluated.settling_margin_s, design().phase(p).settling_margin_s);
    EXPECT_EQ(evaluated.discrete_loop.margins.peak_sensitivity,
              design().phase(p).discrete_loop.margins.peak_sensitivity);
  }
}

TEST(ControllerDesign, RetunesInTheZPlaneWhenSamplingBreaksTheContinuousDesign) {
  ControlSpec spec = PaperSpec();
  spec.control_rate_Hz = 50000;  // 2.5 samples of delay and hold per 50 us
  const ControllerDesignOptions options;
  const PhaseDesign d = DesignPhase(PaperModel(), Phase::kShortCircuit, spec, options);
  ASSERT_TRUE(d.continuous_design.has_value());
  const LoopAnalysis sampled = AnalyseDiscreteLoop(
      PaperModel(), Phase::kShortCircuit, d.continuous_design->gains, spec);
  EXPECT_TRUE(!sampled.meets_settling ||
              sampled.margins.peak_sensitivity > options.pid.max_peak_sensitivity)
      << "the continuous design survives sampling at 50 kHz";
  EXPECT_TRUE(d.retuned_in_z_plane);
  EXPECT_TRUE(d.meets_spec) << d.message;
}

TEST(ControllerDesign, SaysTheFastestSettlingAndARateThatMeetsWhenNoGainDoes) {
#if defined(GMAW_SANITIZER_BUILD)
  GTEST_SKIP() << "a rate search of many designs: under the sanitizers the fastest-at-this-rate path runs in DesignControlRates' 20 kHz miss";
#endif
  ControlSpec spec = PaperSpec();
  spec.control_rate_Hz = 20000;  // 125 us is two and a half periods
  // The rate named is the nominal spec's (the scenarios' own test is
  // design_scenarios_test.cc).
  ControllerDesignOptions options;
  options.assess_scenarios = false;
  const PhaseDesign d = DesignPhase(PaperModel(), Phase::kShortCircuit, spec, options);
  EXPECT_FALSE(d.meets_spec);
  EXPECT_GT(d.fastest_settling_time_s, spec.short_circuit.settling_time_s);
  EXPECT_NE(d.message.find("would meet the spec"), std::string::npos) << d.message;
  ASSERT_GT(d.control_rate_that_meets_Hz, spec.control_rate_Hz);
  EXPECT_EQ(d.control_rate_that_meets_Hz, std::round(d.control_rate_that_meets_Hz));
  spec.control_rate_Hz = d.control_rate_that_meets_Hz;
  EXPECT_TRUE(DesignPhase(PaperModel(), Phase::kShortCircuit, spec, options).meets_spec)
      << "at the rate it names";
}

TEST(ControllerDesign, JudgesTheStepsOvershootAndRiseWhenTheSpecBoundsThem) {
#if defined(GMAW_SANITIZER_BUILD)
  GTEST_SKIP() << "four designs of the same phase for the verdict's bounds: a release-build check (every design runs the step bounds' code)";
#endif
  // The same search with bounds the design meets, and with bounds it
  // cannot: the gains are the same, the verdict follows the bounds, and
  // the message says which bound was missed.
  const ControllerDesignOptions options;
  const PhaseDesign free = DesignPhase(PaperModel(), Phase::kShortCircuit, PaperSpec(), options);
  ASSERT_TRUE(free.meets_spec) << free.message;
  ASSERT_TRUE(std::isfinite(free.step.rise_time_s));
  ASSERT_GT(free.step.overshoot, 0.0) << "a loop with integral action overshoots a little";
  EXPECT_TRUE(free.meets_step);

  ControlSpec loose = PaperSpec();
  loose.short_circuit.overshoot_max = 2 * free.step.overshoot;
  loose.short_circuit.rise_time_max_s = 2 * free.step.rise_time_s;
  const PhaseDesign met = DesignPhase(PaperModel(), Phase::kShortCircuit, loose, options);
  EXPECT_TRUE(met.meets_spec) << met.message;
  EXPECT_EQ(met.gains.Kp, free.gains.Kp);
  EXPECT_THAT(met.message, HasSubstr("step overshoot"));

  ControlSpec tight_overshoot = PaperSpec();
  tight_overshoot.short_circuit.overshoot_max = free.step.overshoot / 2;
  const PhaseDesign over = DesignPhase(PaperModel(), Phase::kShortCircuit, tight_overshoot, options);
  EXPECT_FALSE(over.meets_spec);
  EXPECT_FALSE(over.meets_step);
  EXPECT_TRUE(over.discrete_loop.meets_settling) << "the settling is met; only the bound is not";
  EXPECT_THAT(over.message, HasSubstr("misses: a slower settling time asked"));

  ControlSpec tight_rise = PaperSpec();
  tight_rise.short_circuit.rise_time_max_s = free.step.rise_time_s / 2;
  const PhaseDesign slow = DesignPhase(PaperModel(), Phase::kShortCircuit, tight_rise, options);
  EXPECT_FALSE(slow.meets_spec);
  EXPECT_THAT(slow.message, HasSubstr("step rise (10-90 %)"));
}

TEST(ControllerDesign, RetunesAPhaseThatSettlesLateOnlyInTheSwitchedLoop) {
#if defined(GMAW_SANITIZER_BUILD)
  GTEST_SKIP() << "three designs at 45 kHz: under the sanitizers the retunes run in DesignControlRates' 20 kHz miss";
#endif
  // At 45 kHz the short circuit's first design settles in the discrete
  // loop within 125 us but, counted from the true switch with the
  // detector's latency, 0.8 us late in the switched loop: it is designed
  // again for a shorter time and judged against the 125 us asked.
  ControlSpec spec = PaperSpec();
  spec.control_rate_Hz = 45000;
  ControllerDesignOptions options;
  options.assess_robustness = false;
  // The retune's subject is the switched loop; at 45 kHz the arc's first
  // design fails the 30 us converter lag, and the robust fallback would
  // redesign it (design_scenarios_test.cc).
  options.assess_scenarios = false;
  const PhaseDesign first = DesignPhase(PaperModel(), Phase::kShortCircuit, spec, options);
  ASSERT_TRUE(first.meets_spec) << first.message;
  const ControllerDesign d = DesignController(PaperModel(), spec, options);
  EXPECT_TRUE(d.meets_spec) << d.message;
  EXPECT_THAT(d.short_circuit.method, HasSubstr("detection latency"));
  EXPECT_NE(d.short_circuit.gains.Kp, first.gains.Kp);
  EXPECT_EQ(d.short_circuit.discrete_loop.spec.settling_time_s, spec.short_circuit.settling_time_s);
  ASSERT_TRUE(d.noise_free_closed_loop);
  EXPECT_LE(d.noise_free_closed_loop->results.short_circuit.settling_time_max_s,
            spec.short_circuit.settling_time_s);
  // The arc met the spec the first time: its design is the first one.
  EXPECT_EQ(d.arc.gains.Kp, DesignPhase(PaperModel(), Phase::kArc, spec, options).gains.Kp);
}

TEST(ControllerDesign, SaysTheFastestSwitchedLoopSettlingItFoundWhenTheRetunesMiss) {
  // At 40 kHz the short circuit settles in 100 us in the discrete loop and
  // some 34 us later after a true switch; its retunes settle no sooner.
  // (Under the sanitizers the same note's code runs in DesignControlRates'
  // 20 kHz miss; this figure is the release build's to check.)
#if defined(GMAW_SANITIZER_BUILD)
  GTEST_SKIP() << "three designs at 40 kHz: a release-build figure";
#endif
  ControlSpec spec = PaperSpec();
  spec.control_rate_Hz = 40000;
  ControllerDesignOptions options;
  options.assess_robustness = false;
  const ControllerDesign d = DesignController(PaperModel(), spec, options);
  ASSERT_FALSE(d.meets_spec);
  ASSERT_TRUE(d.noise_free_closed_loop);
  const double returned_s = d.noise_free_closed_loop->results.short_circuit.settling_time_max_s;
  ASSERT_GT(returned_s, spec.short_circuit.settling_time_s);
  const std::string note = "at 40000 Hz the fastest switched-loop settling of ";
  const std::size_t at = d.message.find(note);
  ASSERT_NE(at, std::string::npos) << d.message;
  // The figure named is the returned design's or a retune's, never above it.
  const std::string rest = d.message.substr(at);
  const std::size_t is = rest.find(") is ");
  ASSERT_NE(is, std::string::npos);
  const double named_us = std::stod(rest.substr(is + 5));
  EXPECT_LE(named_us * 1e-6, returned_s * (1 + 1e-3));
  EXPECT_GT(named_us * 1e-6, spec.short_circuit.settling_time_s);
  EXPECT_THAT(rest, HasSubstr("in the short circuit (46 of 46 settle; the spec asks 125 us)"));
  // The arc meets after its switches: it is not named.
  EXPECT_THAT(rest, Not(HasSubstr("in the arc")));
}

TEST(ControllerDesign, NamesTheOscillationOfALoopWithoutMargin) {
  // The paper's own short-circuit gains are unstable at 100 kHz with the
  // computation delay: the switched loop rings against E_W's limits.
  const SwitchedPidGains gains = ReadGainsFile(GMAW_SOURCE_DIR "/data/gains-paper-5pct.json");
  ControllerDesignOptions options;
  options.assess_robustness = false;
  const ControllerDesign d = EvaluateController(PaperModel(), PaperSpec(), gains, options);
  ASSERT_TRUE(d.noise_free_closed_loop);
  EXPECT_GT(d.noise_free_closed_loop->results.short_circuit.oscillation_rms_A,
            PaperSpec().loop_health.oscillation_rms_max_A);
  EXPECT_FALSE(d.meets_spec);
  EXPECT_THAT(d.message, HasSubstr("the short circuit loop oscillates"));
}

TEST(ControllerDesign, JudgesThePapersShortCircuitGainsUnstableWithoutThrowing) {
  const SwitchedPidGains paper = ReadGainsFile(GMAW_SOURCE_DIR "/data/gains-paper-5pct.json");
  const PhaseDesign d =
      EvaluatePhase(PaperModel(), Phase::kShortCircuit, PaperSpec(), paper.short_circuit);
  EXPECT_FALSE(d.discrete_loop.stable);
  EXPECT_FALSE(d.meets_spec);
  EXPECT_TRUE(std::isinf(d.settling_margin_s) && d.settling_margin_s < 0);
  EXPECT_NE(d.message.find("unstable"), std::string::npos) << d.message;
}

}  // namespace
}  // namespace gmaw
