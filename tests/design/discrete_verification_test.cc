// The discrete loop analysis against the loop itself: the controller
// core's PID (float, as the firmware runs it) driving the exact switched
// plant with the computation delay, simulated sample by sample. The two
// share nothing but the plant's discretisation and the core's coefficient
// function.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <deque>
#include <vector>

#include "gmaw/controller/discrete_pid.h"
#include "gmaw/design/loop_analysis.h"
#include "gmaw/design/phase_onset.h"
#include "gmaw/design/time_response.h"
#include "gmaw/model/switched_plant.h"

namespace gmaw {
namespace {

// The core computes in float: relative rounding of a few 1e-7 per step,
// accumulated over a few hundred steps of a stable loop.
constexpr double kCoefficientFloatTolerance = 1e-4;
// Probes either side of the gain margin, well beyond the precision of its
// phase crossover.
constexpr double kGainMarginProbe = 0.02;
// A settling time summed sample by sample against one counted: rounding.
constexpr double kSettlingRounding = 1e-9;
// A delay leaves |L| and so the gain crossover as they are, and takes
// exactly w_c T per sample there; bisection finds w_c to 1e-12 of a decade.
constexpr double kDiscreteCrossoverTolerance = 1e-6;

// The sampled loop, step by step: E_W computed from sample k is applied
// from sample k + delay on.
class CoreLoop {
 public:
  CoreLoop(const CircuitModel& model, Phase phase, const PidGains& g,
           const ControlSpec& spec)
      : plant_(model, phase, 0.0), T_(spec.sample_time_s()) {
    pid_.Init(controller::MakePidCoefficients(g.Kp, g.Ti_s, g.Td_s, g.N, T_), -1e30f,
              1e30f);
    pid_.Reset(0.0f, 0.0f);
    pending_.assign(static_cast<std::size_t>(spec.computation_delay_samples), 0.0);
  }
  // Starts at `current_A` with E_W at `e_w_V` and the PID at rest there.
  void Start(double current_A, double e_w_V) {
    plant_.Reset(plant_.phase(), current_A, 0.0);
    pid_.Reset(static_cast<float>(e_w_V), 0.0f);
    for (double& e : pending_) e = e_w_V;
    applied_ = e_w_V;
  }
  // One period with reference `i_ref_A`; returns the current sampled at
  // its start.
  double Step(double i_ref_A) {
    const double i = plant_.current_A();
    const double command = pid_.Step(static_cast<float>(i_ref_A - i));
    pending_.push_back(command);
    applied_ = pending_.front();
    pending_.pop_front();
    plant_.Advance(applied_, T_);
    return i;
  }

 private:
  SwitchedPlant plant_;
  controller::DiscretePid pid_;
  double T_;
  std::deque<double> pending_;
  double applied_ = 0;
};

const PidGains kPaperShortCircuit{4.25, 6.296e-3, 1.176e-3, 10};
const PidGains kShortCircuitPid{3.5, 1.4e-3, 5e-6, 2};
const PidGains kArcPid{1.3, 1.7e-3, 4e-6, 2};

TEST(DiscreteLoop, CallsThePapersShortCircuitGainsUnstableAndTheCoreLoopDiverges) {
  const CircuitModel model;
  const ControlSpec spec;
  EXPECT_FALSE(AnalyseDiscreteLoop(model, Phase::kShortCircuit, kPaperShortCircuit, spec).stable);
  CoreLoop loop(model, Phase::kShortCircuit, kPaperShortCircuit, spec);
  double largest = 0;
  for (int k = 0; k < 300; ++k) largest = std::max(largest, std::abs(loop.Step(1.0)));
  EXPECT_GT(largest, 1e6);  // a 1 A step, a megaampere response
}

TEST(DiscreteLoop, PredictsTheCoreLoopsStepResponseSampleBySample) {
  const CircuitModel model;
  const ControlSpec spec;
  const LoopAnalysis a = AnalyseDiscreteLoop(model, Phase::kShortCircuit, kShortCircuitPid, spec);
  ASSERT_TRUE(a.stable);
  const TimeResponse predicted = StepResponse(ClosedLoop(a.open_loop), 40 * spec.sample_time_s());
  CoreLoop loop(model, Phase::kShortCircuit, kShortCircuitPid, spec);
  const double step_A = 10;
  for (std::size_t k = 0; k < predicted.output.size(); ++k) {
    EXPECT_NEAR(loop.Step(step_A) / step_A, predicted.output[k], kCoefficientFloatTolerance) << "sample " << k;
  }
}

TEST(DiscreteLoop, ReportsTheSettlingTimeTheCoreLoopShows) {
  const CircuitModel model;
  const ControlSpec spec;
  const LoopAnalysis a = AnalyseDiscreteLoop(model, Phase::kShortCircuit, kShortCircuitPid, spec);
  CoreLoop loop(model, Phase::kShortCircuit, kShortCircuitPid, spec);
  const double band = spec.short_circuit.settling_band;
  int last_outside = -1;
  for (int k = 0; k < 5000; ++k) {
    if (std::abs(loop.Step(1.0) - 1.0) > band) last_outside = k;
  }
  EXPECT_NEAR(a.settling_time_from_response_s, (last_outside + 1) * spec.sample_time_s(),
              kSettlingRounding * spec.sample_time_s());
}

TEST(DiscreteLoop, TracksTheArcsRampWithTheErrorAlphaOverKvDespiteTheArcVoltage) {
  const CircuitModel model;
  const ControlSpec spec;
  const LoopAnalysis a = AnalyseDiscreteLoop(model, Phase::kArc, kArcPid, spec);
  ASSERT_TRUE(a.stable);
  CoreLoop loop(model, Phase::kArc, kArcPid, spec);
  // At rest at 300 A: E_W = E_ac + (R_L + R_arc) i.
  const double i0 = 300;
  loop.Start(i0, model.arc.E_ac_V + (model.known.RL_ohm + model.arc.R_arc_ohm) * i0);
  const double alpha_T = spec.arc.ramp_A_per_s * spec.sample_time_s();
  double error = 0;
  for (int k = 0; k < 600; ++k) {  // 6 ms, over ten settling times
    const double reference = i0 + alpha_T * k;
    error = reference - loop.Step(reference);
  }
  EXPECT_NEAR(error, a.ramp_tracking_error_A, kCoefficientFloatTolerance * i0);
}

TEST(DiscreteLoop, HasAGainMarginThatIsTheFactorToInstability) {
  const CircuitModel model;
  const ControlSpec spec;
  const double gm = AnalyseDiscreteLoop(model, Phase::kShortCircuit, kShortCircuitPid, spec)
                        .margins.gain_margin;
  ASSERT_TRUE(std::isfinite(gm));
  // Every gain of the PID times a factor scales C(z) by it.
  PidGains below = kShortCircuitPid, above = kShortCircuitPid;
  below.Kp *= gm * (1 - kGainMarginProbe);
  above.Kp *= gm * (1 + kGainMarginProbe);
  EXPECT_TRUE(AnalyseDiscreteLoop(model, Phase::kShortCircuit, below, spec).stable);
  EXPECT_FALSE(AnalyseDiscreteLoop(model, Phase::kShortCircuit, above, spec).stable);
}

// A re-ignition: the arc's loop starts at the short circuit's end current
// with the short circuit's E_W carried over and the reference ramping
// down from the current. The PID's zero cancels the arc's pole at
// -(R_L + R_arc)/L, so the reference alone never shows that slow mode; the
// carried-over E_W does.
struct Reignition {
  CircuitModel model;
  ControlSpec spec = ReadControlSpec(GMAW_SOURCE_DIR "/data/spec-paper.json");
  PidGains gains{1.35, 180e-6 / 0.104, 0.0, 10};
  PhaseOnset onset = PhaseOnsetOf(model, spec, Phase::kArc);
  std::vector<double> current_A;  // sampled, from the switch on

  explicit Reignition(int samples) {
    CoreLoop loop(model, Phase::kArc, gains, spec);
    const double equilibrium =
        model.arc.E_ac_V + (model.known.RL_ohm + model.arc.R_arc_ohm) * onset.current_A;
    loop.Start(onset.current_A, equilibrium + onset.e_w_offset_V);
    const double alpha_T = spec.arc.ramp_A_per_s * spec.sample_time_s();
    for (int k = 0; k < samples; ++k) current_A.push_back(loop.Step(onset.current_A + alpha_T * k));
  }
};

TEST(DiscreteLoop, PredictsTheSlowSlopeErrorAfterAReignitionThatTheStepResponseHides) {
  const Reignition r(2000);
  const LoopAnalysis a = AnalyseDiscreteLoop(r.model, Phase::kArc, r.gains, r.spec);
  const double T = r.spec.sample_time_s(), alpha = r.spec.arc.ramp_A_per_s;
  int last_outside = -1;
  for (std::size_t k = 0; k + 1 < r.current_A.size(); ++k) {
    const double slope = (r.current_A[k + 1] - r.current_A[k]) / T;
    if (std::abs(slope - alpha) > r.spec.arc.settling_band * std::abs(alpha)) {
      last_outside = static_cast<int>(k);
    }
  }
  // Beyond its window (4 t_s) the analysis follows the response with
  // strides that double every 32 steps: it resolves the instant to one
  // stride, (t - window) / 32 at most.
  const double measured = (last_outside + 1) * T;
  const double stride = (measured - 4 * r.spec.arc.settling_time_s) / 32;
  EXPECT_NEAR(a.settling_time_after_switch_s, measured, std::max(stride, kSettlingRounding * T));
  // Milliseconds after the switch, while the step response is long settled.
  EXPECT_GT(a.settling_time_after_switch_s, 5 * a.settling_time_from_response_s);
}

TEST(DiscreteLoop, PredictsTheLeastSquaresRampRateOfThePhase) {
  const LoopAnalysis a = AnalyseDiscreteLoop(CircuitModel{}, Phase::kArc, Reignition(1).gains,
                                             Reignition(1).spec);
  const double T = Reignition(1).spec.sample_time_s();
  const Reignition r(static_cast<int>(std::floor(a.ramp_duration_s / T + 1e-9)) + 1);
  double t_mean = 0, i_mean = 0;
  const double n = static_cast<double>(r.current_A.size());
  for (std::size_t k = 0; k < r.current_A.size(); ++k) {
    t_mean += k * T / n;
    i_mean += r.current_A[k] / n;
  }
  double covariance = 0, variance = 0;
  for (std::size_t k = 0; k < r.current_A.size(); ++k) {
    covariance += (k * T - t_mean) * (r.current_A[k] - i_mean);
    variance += (k * T - t_mean) * (k * T - t_mean);
  }
  const double alpha = r.spec.arc.ramp_A_per_s;
  EXPECT_NEAR(a.ramp_rate_error, (covariance / variance - alpha) / std::abs(alpha),
              kCoefficientFloatTolerance);
}

TEST(DiscreteLoop, LosesMarginWithEachSampleOfComputationDelay) {
  const CircuitModel model;
  ControlSpec spec;
  spec.computation_delay_samples = 0;
  const double none =
      AnalyseDiscreteLoop(model, Phase::kArc, kArcPid, spec).margins.phase_margin_deg;
  spec.computation_delay_samples = 2;
  const LoopAnalysis two = AnalyseDiscreteLoop(model, Phase::kArc, kArcPid, spec);
  // Two samples at the crossover w_c cost 2 w_c T radians.
  EXPECT_NEAR(none - two.margins.phase_margin_deg,
              2 * two.margins.gain_crossover_rad_per_s * spec.sample_time_s() * 180 / std::numbers::pi,
              kDiscreteCrossoverTolerance * none);
}

}  // namespace
}  // namespace gmaw
