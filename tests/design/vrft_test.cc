// VRFT (vrft.h, vrft_design.h): the classic consistency test on the arc,
// whose first-order plant makes the ideal controller of the reference
// model a PI, and the design of both phases from simulated PRBS logs.

#include <cmath>
#include <numeric>

#include <gtest/gtest.h>

#include "gmaw/design/controller_design.h"
#include "gmaw/design/phase_onset.h"
#include "gmaw/design/vrft.h"
#include "gmaw/design/vrft_design.h"
#include "gmaw/controller/discrete_pid.h"
#include "gmaw/core/errors.h"
#include "gmaw/core/json_file.h"
#include "gmaw/design/time_response.h"
#include "gmaw/sim/process_simulator.h"
#include "testing/paper_inputs.h"

namespace gmaw {
namespace {

// The issue's experiment: 2 s at 100 kHz, E_W = 21.1 V +/- 3 V PRBS with
// a 3-sample clock (0.443 f_s / f_hi = 3.2), current noise 3 A.
ProcessSimulationOptions PrbsExperiment(std::uint64_t seed, double noise_A) {
  ProcessSimulationOptions o;
  o.duration_s = 2.0;
  o.seed = seed;
  o.excitation.kind = ExcitationKind::kPrbs;
  o.excitation.e_w_V = 21.1;
  o.excitation.amplitude_V = 3.0;
  o.excitation.band_high_Hz = 14000;
  o.excitation.band_low_Hz = 20;
  o.acquisition.rate_Hz = 100000;
  o.acquisition.current_noise_sd_A = noise_A;
  o.acquisition.voltage_noise_sd_V = noise_A > 0 ? 0.25 : 0.0;
  o.acquisition.adc_bits = noise_A > 0 ? 12 : 0;
  return o;
}

// The ideal controller of T_d for the arc's sampled plant
// P = b q / (1 - p q), p = exp(-R T / L), b = (1 - p) / R, R = R_L + R_arc:
// C* = T_d / (q^d P (1 - T_d)) = (b0 / b) (1 - p q) / (1 - q), that is
// Kp* = b0 p / b and b_i* = b0 (1 - p) / b.
Eigen::Vector2d IdealArcPi(const CircuitModel& model, double b0, double T) {
  const double R = model.known.RL_ohm + model.arc.R_arc_ohm;
  const double p = std::exp(-R * T / model.known.L_H);
  const double b = (1 - p) / R;
  return {b0 * p / b, b0 * (1 - p) / b};
}

VrftPhaseSegments SegmentsOf(const std::vector<WeldLog>& logs, const ControlSpec& spec) {
  return VrftSegmentsFromLogs(logs, spec);
}

TEST(VrftConsistency, NoiseFreeArcDataGiveTheIdealPiToOnePartInAMillion) {
  const CircuitModel model = testing::PaperModel();
  const ControlSpec spec = testing::PaperSpec();
  const ProcessSimulation sim = SimulateProcess(model, PrbsExperiment(3, 0.0));
  const VrftPhaseSegments segments = SegmentsOf({sim.log}, spec);
  VrftOptions options;
  options.derivative_poles = {0.0};
  options.reference_kind = "integrator";
  options.transient_tolerance = 1e-10;
  const VrftPhaseResult r = DesignPhaseVrft(Phase::kArc, segments.arc, spec, options);
  const Eigen::Vector2d ideal = IdealArcPi(model, r.reference_b0, spec.sample_time_s());
  // Noise-free data and the controller in the class: the criterion's
  // minimum is exact, up to the filters' transient left in the rows (below
  // 1e-10 of its start) and the float32 log.
  constexpr double kExact = 1e-6;
  EXPECT_EQ(r.estimator, VrftEstimator::kOutputError);
  EXPECT_NEAR(r.theta(0) / ideal(0), 1.0, kExact) << r.message;
  EXPECT_NEAR(r.theta(1) / ideal(1), 1.0, kExact) << r.message;
  EXPECT_NEAR(r.theta_instrumental(0) / ideal(0), 1.0, kExact) << r.message;
  EXPECT_NEAR(r.theta_instrumental(1) / ideal(1), 1.0, kExact) << r.message;
  EXPECT_NEAR(r.theta_least_squares(0) / ideal(0), 1.0, kExact);
  EXPECT_NEAR(r.theta_least_squares(1) / ideal(1), 1.0, kExact);
  // The refined (optimal) instrumental variables hold the same equation
  // without a filter transient: exact as well, and taken (they agree with
  // the basic estimate).
  options.estimator = VrftEstimator::kInstrumentalVariables;
  options.instrumental_refinement_iterations = 3;
  const VrftPhaseResult refined = DesignPhaseVrft(Phase::kArc, segments.arc, spec, options);
  EXPECT_EQ(refined.instrumental_refinement, "refined") << refined.message;
  EXPECT_NEAR(refined.theta_instrumental(0) / ideal(0), 1.0, kExact);
  EXPECT_NEAR(refined.theta_instrumental(1) / ideal(1), 1.0, kExact);
  EXPECT_NEAR(refined.theta_basic_instrumental(0) / ideal(0), 1.0, kExact);
}

}  // namespace
}  // namespace gmaw
namespace gmaw {
namespace {

#ifdef GMAW_SANITIZER_BUILD
constexpr int kNoisySeeds = 2;
#else
constexpr int kNoisySeeds = 6;
#endif

// The classic consistency test with the issue's noise: 3 A on the
// current (the regressor's signal-to-noise ratio some -10 dB in the arc),
// two independent 2 s logs per seed (other PRBS, other phases). The
// default estimate (output-error: the criterion on the current an
// output-error model of the logs simulates) lies within the issue's 2 %
// of the ideal PI on every seed and its mean within its 0.5 %: its
// standard error is some 0.3 % on these logs (the Cramer-Rao bound of the
// arc's b, docs/vrft.md), so 2 % is 7 standard errors and the mean's
// 0.5 % is 4 of the mean's. The instrumental-variables estimate is
// consistent too, with some ten times the spread: within 3 of its
// standard errors (about 2 %) on a seed, its mean within 3 %. Least
// squares shrinks Kp by orders of magnitude (errors in variables).
TEST(VrftConsistency, NoisyArcLogsGiveTheIdealPiToTwoPercentAndLeastSquaresShrinksIt) {
  const CircuitModel model = testing::PaperModel();
  const ControlSpec spec = testing::PaperSpec();
  constexpr double kSeedTolerance = 0.02;
  constexpr double kMeanTolerance = 0.005;
  constexpr double kInstrumentalSeedTolerance = 0.07;
  constexpr double kInstrumentalMeanTolerance = 0.03;
  double sum = 0, sum_iv = 0;
  for (int seed = 1; seed <= kNoisySeeds; ++seed) {
    std::vector<WeldLog> logs;
    for (int k = 0; k < 2; ++k)
      logs.push_back(SimulateProcess(model, PrbsExperiment(static_cast<std::uint64_t>(2 * seed - k), 3.0)).log);
    const VrftPhaseSegments segments = SegmentsOf(logs, spec);
    VrftOptions options;
    options.derivative_poles = {0.0};
    options.reference_kind = "integrator";
    const VrftPhaseResult r = DesignPhaseVrft(Phase::kArc, segments.arc, spec, options);
    const Eigen::Vector2d ideal = IdealArcPi(model, r.reference_b0, spec.sample_time_s());
    const double ratio = r.theta(0) / ideal(0);
    EXPECT_NEAR(ratio, 1.0, kSeedTolerance) << "seed " << seed << ": " << r.message;
    EXPECT_NEAR(r.theta(1) / ideal(1), 1.0, kSeedTolerance) << "seed " << seed;
    // Its standard error says what the spread is: some 0.3 %, not 2 %.
    EXPECT_LT(r.Kp_relative_error, 0.01) << "seed " << seed;
    const double ratio_iv = r.theta_instrumental(0) / ideal(0);
    EXPECT_NEAR(ratio_iv, 1.0, kInstrumentalSeedTolerance) << "seed " << seed;
    // The bias least squares shows: Kp 20 to several hundred times too small.
    EXPECT_LT(r.theta_least_squares(0), 0.05 * ideal(0)) << "seed " << seed;
    EXPECT_LT(r.least_squares_Kp_bias, -0.9);
    sum += ratio;
    sum_iv += ratio_iv;
  }
  EXPECT_NEAR(sum / kNoisySeeds, 1.0, kMeanTolerance);
  EXPECT_NEAR(sum_iv / kNoisySeeds, 1.0, kInstrumentalMeanTolerance);
}

// The arc's pole (0.994 at 100 kHz, 1.7 ms) would not die out within the
// 500 us asked: the default reference keeps it out of the disturbance
// response, and its ideal PI, Kp* = n0 z_c / b, b_i* = n0 (1 - z_c) / b,
// is found from noise-free data. The tolerance is the auxiliary model's
// pole, which T_d carries: from float32 samples it is off by about 1e-7,
// which moves the ideal gains by some 1e-4.
TEST(VrftConsistency, NoiseFreeArcDataGiveTheSlowPoleReferencesIdealPi) {
  const CircuitModel model = testing::PaperModel();
  const ControlSpec spec = testing::PaperSpec();
  const ProcessSimulation sim = SimulateProcess(model, PrbsExperiment(3, 0.0));
  const VrftPhaseSegments segments = SegmentsOf({sim.log}, spec);
  VrftOptions options;
  options.derivative_poles = {0.0};
  options.transient_tolerance = 1e-10;
  const VrftPhaseResult r = DesignPhaseVrft(Phase::kArc, segments.arc, spec, options);
  ASSERT_EQ(r.reference.kind, "slow pole") << r.message;
  const double T = spec.sample_time_s();
  const double R = model.known.RL_ohm + model.arc.R_arc_ohm;
  const double p = std::exp(-R * T / model.known.L_H);
  const double b = (1 - p) / R;
  EXPECT_NEAR(r.reference.slow_pole, p, 1e-6);
  constexpr double kPoleCarried = 2e-3;
  EXPECT_NEAR(r.theta(0) / (r.reference.n0 * r.reference.zero / b), 1.0,
              kPoleCarried);
  EXPECT_NEAR(r.theta(1) / (r.reference.n0 * (1 - r.reference.zero) / b), 1.0,
              kPoleCarried);
  // Its reference keeps the disturbance response within the settling time.
  EXPECT_LE(r.reference.disturbance_settling_time_s, spec.arc.settling_time_s);
  EXPECT_LE(r.predicted_disturbance_settling_s, spec.arc.settling_time_s) << r.message;
}

// The covariance --plan-experiment scales: the arc's Kp standard error on
// a log four times longer is about half (1 / sqrt(N)); the tolerance is
// the standard error's own spread from one log to the next (some 20 % on
// a 0.5 s log of some 40 arcs).
TEST(VrftCovariance, FallsAsOneOverTheRootOfTheLogsLength) {
  const CircuitModel model = testing::PaperModel();
  const ControlSpec spec = testing::PaperSpec();
  ProcessSimulationOptions shorter = PrbsExperiment(7, 3.0);
  shorter.duration_s = 0.5;
  const ProcessSimulationOptions longer = PrbsExperiment(7, 3.0);
  VrftOptions options;
  options.derivative_poles = {0.0};
  const VrftPhaseResult a = DesignPhaseVrft(
      Phase::kArc, SegmentsOf({SimulateProcess(model, shorter).log}, spec).arc, spec, options);
  const VrftPhaseResult b = DesignPhaseVrft(
      Phase::kArc, SegmentsOf({SimulateProcess(model, longer).log}, spec).arc, spec, options);
  constexpr double kStandardErrorSpread = 0.3;
  EXPECT_NEAR(a.Kp_relative_error / b.Kp_relative_error, 2.0, 2.0 * kStandardErrorSpread)
      << a.Kp_relative_error << " " << b.Kp_relative_error;
}

TEST(VrftSpec, TheSpecsVrftSectionChoosesTheReferenceAndItsB0AndRefusesBadValues) {
  const auto read = [](const std::string& vrft) {
    nlohmann::ordered_json json = ControlSpecToJson(testing::PaperSpec());
    json["vrft"] = nlohmann::ordered_json::parse(vrft);
    const JsonDocument document = JsonDocument::Parse(json.dump(), "spec.json");
    return ReadControlSpec(document.root());
  };
  const ControlSpec spec =
      read(R"({ "reference": "integrator", "arc_b0": 0.05, "settling_fraction": 0.7 })");
  ASSERT_TRUE(spec.vrft.has_value());
  EXPECT_EQ(spec.vrft->reference, "integrator");
  EXPECT_EQ(spec.vrft->arc_b0, 0.05);
  EXPECT_TRUE(std::isnan(spec.vrft->short_circuit_b0));
  // Written back as given (and not at all when absent: design.json's bytes
  // for a spec without it stay as they were).
  EXPECT_EQ(ControlSpecToJson(spec).at("vrft").at("arc_b0"), 0.05);
  EXPECT_FALSE(ControlSpecToJson(testing::PaperSpec()).contains("vrft"));
  for (const char* bad : {R"({ "reference": "fast" })", R"({ "arc_b0": 1.5 })",
                          R"({ "settling_fraction": 2 })", R"({ "max_delay_samples": 0 })",
                          R"({ "refrence": "auto" })"}) {
    EXPECT_THROW(read(bad), InputError) << bad;
  }
  // The design takes it: the arc's integrator reference with that b0.
  const CircuitModel model = testing::PaperModel();
  ControlSpec paper = testing::PaperSpec();
  paper.vrft = spec.vrft;
  ProcessSimulationOptions o = PrbsExperiment(9, 3.0);
  o.duration_s = 0.5;
  const VrftDesign design =
      DesignVrft(VrftSegmentsFromLogs({SimulateProcess(model, o).log}, paper), paper);
  EXPECT_EQ(design.arc.reference.kind, "integrator");
  EXPECT_EQ(design.arc.reference.b0, 0.05);
  EXPECT_EQ(design.short_circuit.reference.kind, "integrator");
}

TEST(VrftReference, TheReferenceModelSettlesWithinItsTargetAndHasUnitGain) {
  constexpr double T = 1e-5;
  for (int d : {0, 1, 2}) {
    for (double target : {100e-6, 400e-6, 2e-3}) {
      const double b0 = VrftReferenceB0(target, 0.05, T, d);
      const TransferFunction t_d = VrftReferenceModel(b0, T, d);
      EXPECT_NEAR(t_d.StaticGain(), 1.0, 1e-12);
      const TimeResponse step = StepResponse(t_d, 10 * target);
      const StepCharacteristics c = CharacteristicsOf(step, 0.05);
      EXPECT_LE(c.settling_time_s, target + 1e-12) << "d " << d << " target " << target;
      // The least b0 that meets it: 2 % less misses.
      const TimeResponse slower = StepResponse(VrftReferenceModel(0.98 * b0, T, d), 10 * target);
      EXPECT_GT(CharacteristicsOf(slower, 0.05).settling_time_s, target - T)
          << "d " << d << " target " << target;
    }
  }
}

// The equilibrium and ramp E_W of a first-order arc model written by hand,
// A = 1 - p q, B = b q, c = -b E_ac: E_eq = R i + E_ac with R = (1 - p) / b,
// and on a ramp E_eq + r / b = E_eq + L ramp (b = T / L in the limit).
TEST(VrftOnset, TheAuxiliaryModelsEquilibriumAndRampEwAreTheCircuits) {
  const double T = 1e-5, R = 0.104, L = 1.8e-4, E_ac = 11.0;
  const double p = std::exp(-R * T / L), b = (1 - p) / R;
  VrftAuxiliaryModel arc;
  arc.order = 1;
  arc.a = {1.0, -p};
  arc.b = {0.0, b};
  arc.constant = -b * E_ac;
  constexpr double kRounding = 1e-9;  // V, double arithmetic on ~30 V
  EXPECT_NEAR(VrftEquilibriumEw(arc, 200.0), E_ac + R * 200.0, kRounding);
  // r / b = ramp T R / (1 - p): L ramp to first order in R T / L.
  const double ramp = -20000;
  EXPECT_NEAR(VrftRampEw(arc, 200.0, ramp, T) - VrftEquilibriumEw(arc, 200.0),
              ramp * T * R / (1 - p), kRounding);
  EXPECT_NEAR(VrftRampEw(arc, 200.0, ramp, T) - VrftEquilibriumEw(arc, 200.0), L * ramp,
              0.01 * std::abs(L * ramp));
  arc.constant = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(std::isnan(VrftEquilibriumEw(arc, 200.0)));
}

// From the logs alone, what a phase change does (E_W's offset at each
// onset) is what phase_onset.h computes from the circuit: +21 V at a
// short-circuit onset, -22 V at a re-ignition after 2.5 ms on the paper's
// model. The tolerance is the short circuit's slow capacitor mode, which a
// first-order auxiliary model folds into its constant, and the noise.
// Two independent 2 s PRBS logs of the paper's model with 3 A of noise,
// simulated once for the suite.
class VrftOnPaperLogs : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const CircuitModel model = testing::PaperModel();
    segments_ = new VrftPhaseSegments(
        SegmentsOf({SimulateProcess(model, PrbsExperiment(1, 3.0)).log,
                    SimulateProcess(model, PrbsExperiment(2, 3.0)).log},
                   testing::PaperSpec()));
  }
  static void TearDownTestSuite() { delete segments_; }
  static VrftPhaseSegments* segments_;
};

VrftPhaseSegments* VrftOnPaperLogs::segments_ = nullptr;

TEST_F(VrftOnPaperLogs, TheOffsetsAtThePhaseChangesFromTheLogsAreTheCircuits) {
  const CircuitModel model = testing::PaperModel();
  const ControlSpec spec = testing::PaperSpec();
  const VrftAuxiliaryModel sc = FitVrftAuxiliaryModel(segments_->short_circuit, {});
  const VrftAuxiliaryModel arc = FitVrftAuxiliaryModel(segments_->arc, {});
  constexpr double kOffsetTolerance_V = 1.0;
  for (Phase phase : {Phase::kShortCircuit, Phase::kArc}) {
    const std::optional<PhaseOnset> from_data = VrftPhaseOnset(phase, sc, arc, spec, 2.5e-3);
    ASSERT_TRUE(from_data.has_value());
    const PhaseOnset circuit = PhaseOnsetOf(model, spec, phase, 2.5e-3);
    EXPECT_NEAR(from_data->current_A, circuit.current_A, 1e-9) << PhaseName(phase);
    EXPECT_NEAR(from_data->e_w_offset_V, circuit.e_w_offset_V, kOffsetTolerance_V)
        << PhaseName(phase);
  }
}

// The design judges the arc's references by the loop predicted after a
// phase change, from the data: the one taken settles there within the
// spec, and on the circuit the gains then meet the spec, every scenario
// included, as the model-based design does.
TEST_F(VrftOnPaperLogs, TheArcsGainsSettleAfterAPhaseChangeOnTheCircuitAsPredicted) {
  const CircuitModel model = testing::PaperModel();
  const ControlSpec spec = testing::PaperSpec();
  VrftOptions options;
  options.derivative_poles = {0.0};
  const VrftDesign vrft = DesignVrft(*segments_, spec, options);
  ASSERT_TRUE(vrft.arc.onset.has_value());
  EXPECT_LE(vrft.arc.predicted_settling_after_switch_s, spec.arc.settling_time_s) << vrft.message;
  ControllerDesignOptions design_options;
  design_options.simulate_closed_loop = false;  // the discrete loop and the scenarios
  design_options.assess_robustness = false;
  const ControllerDesign judged = EvaluateController(model, spec, vrft.gains(), design_options);
  EXPECT_TRUE(judged.arc.meets_spec) << judged.arc.message;
  EXPECT_LE(judged.arc.discrete_loop.settling_time_after_switch_s, spec.arc.settling_time_s);
}

TEST(VrftGains, ThetaMapsToTheFirmwaresCoefficients) {
  constexpr double T = 1e-5;
  Eigen::Vector3d theta(2.0, 0.01, 0.5);
  const auto gains = VrftGains(theta, 0.6, T);
  ASSERT_TRUE(gains.has_value());
  const controller::PidCoefficients c =
      controller::MakePidCoefficients(gains->Kp, gains->Ti_s, gains->Td_s, gains->N, T);
  EXPECT_FLOAT_EQ(c.Kp, 2.0f);
  EXPECT_FLOAT_EQ(c.b_i, 0.01f);
  EXPECT_FLOAT_EQ(c.a_d, 0.6f);
  EXPECT_FLOAT_EQ(c.b_d, 0.5f);
  EXPECT_FALSE(VrftGains(Eigen::Vector2d(2.0, -0.01), 0.0, T).has_value());
  EXPECT_FALSE(VrftGains(Eigen::Vector3d(2.0, 0.01, -0.5), 0.6, T).has_value());
}

TEST(VrftLogs, RefusesAClosedLoopLogAndARateThatIsNotAMultipleOfTheControlRate) {
  const CircuitModel model = testing::PaperModel();
  const ControlSpec spec = testing::PaperSpec();
  ProcessSimulationOptions o = PrbsExperiment(1, 3.0);
  o.duration_s = 0.05;
  ProcessSimulation sim = SimulateProcess(model, o);
  sim.log.path = "closed.csv";
  sim.log.metadata.emplace_back("design_sha256", "0123");
  try {
    VrftSegmentsFromLogs({sim.log}, spec);
    ADD_FAILURE() << "a closed-loop log was taken";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("closed.csv: a closed-loop log"), std::string::npos)
        << e.what();
  }
  o.acquisition.rate_Hz = 150000;
  ProcessSimulation fast = SimulateProcess(model, o);
  fast.log.path = "fast.csv";
  try {
    VrftSegmentsFromLogs({fast.log}, spec);
    ADD_FAILURE() << "a 150 kHz log was taken for a 100 kHz loop";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("not a whole multiple"), std::string::npos) << e.what();
  }
}

TEST(VrftLogs, AConstantEwIsRefusedAsNotExcited) {
  const CircuitModel model = testing::PaperModel();
  const ControlSpec spec = testing::PaperSpec();
  ProcessSimulationOptions o = PrbsExperiment(1, 3.0);
  o.excitation.kind = ExcitationKind::kConstant;
  o.duration_s = 0.3;
  const ProcessSimulation sim = SimulateProcess(model, o);
  const VrftPhaseSegments segments = VrftSegmentsFromLogs({sim.log}, spec);
  try {
    DesignVrft(segments, spec);
    ADD_FAILURE() << "a constant E_W was taken";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("excited"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("E_W does not vary"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace gmaw
