// The PID search: its zero parametrisation, and designs that meet their
// constraints at the least noise gain.

#include "gmaw/design/pid_design.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <string>
#include <tuple>

#include "gmaw/design/pid_transfer_function.h"
#include "gmaw/design/phase_onset.h"
#include "testing/paper_inputs.h"

namespace gmaw {
namespace {

// Zeros from a quadratic's roots: rounding.
constexpr double kZeroTolerance = 1e-9;
// A tenth less gain must break a design whose noise gain is least: well
// beyond the search's own resolution (xtol 1e-4 in ln Kp).
constexpr double kGainCut = 0.9;
// A discrete settling time is a sum of sample times: rounding.
constexpr double kSearchRounding = 1e-9;
// The search reads Ms on a grid of 50 points per decade, the verification
// on 200: the peak between grid points differs by well under 1 %.
constexpr double kCoarseGridMs = 1.01;

TEST(GainsFromZeros, GivesAStandardFormPidWithExactlyThoseZeros) {
  const double w_a = 800, w_b = 4e4, N = 5, Kp = 3;
  const PidGains g = GainsFromZeros(w_a, w_b, N, Kp);
  g.Validate();
  std::vector<std::complex<double>> zeros = PidTransferFunction(g).Zeros();
  ASSERT_EQ(zeros.size(), 2u);
  std::sort(zeros.begin(), zeros.end(),
            [](auto a, auto b) { return std::abs(a) < std::abs(b); });
  EXPECT_NEAR(zeros[0].real(), -w_a, kZeroTolerance * w_a);
  EXPECT_NEAR(zeros[1].real(), -w_b, kZeroTolerance * w_b);
  EXPECT_EQ(g.Kp, Kp);
  EXPECT_EQ(g.N, N);
  // The smaller root: the derivative filter's pole lies beyond both zeros.
  EXPECT_GT(N / g.Td_s, w_b);
  double back_a = 0, back_b = 0;
  ZerosOfGains(g, &back_a, &back_b);
  EXPECT_NEAR(back_a, w_a, kZeroTolerance * w_a);
  EXPECT_NEAR(back_b, w_b, kZeroTolerance * w_b);
}

TEST(GainsFromZeros, RefusesZerosThatAreNotInTheLeftHalfPlane) {
  EXPECT_THROW(GainsFromZeros(-1, 100, 10, 1), std::invalid_argument);
  EXPECT_THROW(GainsFromZeros(1, 100, 0, 1), std::invalid_argument);
}

using testing::PaperSpec;

// The search's constraints (pid_design.h), judged here from the loop's
// analysis against the spec with the design's margins in time and band.
std::string ConstraintsMissed(const CircuitModel& model, Phase phase, const PidGains& gains,
                              const ControlSpec& spec, DesignDomain domain,
                              const PidDesignOptions& options) {
  PhaseSpec narrowed = spec.phase(phase);
  narrowed.settling_band *= options.settling_band_fraction;
  const PhaseLoop loop = domain == DesignDomain::kDiscrete
                             ? DiscretePhaseLoop(model, phase, gains, spec.sample_time_s(),
                                                 spec.computation_delay_samples)
                             : ContinuousPhaseLoop(model, phase, gains);
  LoopAnalysisOptions verification;  // the fine grid, full margins
  verification.interpolate_settling = true;
  const LoopAnalysis a =
      AnalyseLoop(loop, narrowed, PhaseOnsetOf(model, spec, phase), verification);
  const double t_d = (1 - options.settling_margin) * spec.phase(phase).settling_time_s * (1 + kSearchRounding);
  std::string missed;
  if (!a.stable) missed += " unstable";
  if (a.settling_time_from_response_s > t_d) missed += " response";
  if (a.pole_settling.settling_time_s > t_d) missed += " poles";
  if (a.settling_time_after_switch_s > t_d) missed += " switch";
  if (!(std::abs(a.ramp_rate_error) <= options.max_ramp_rate_error * (1 + kSearchRounding))) missed += " ramp-rate";
  if (!(a.velocity_constant_per_s * spec.phase(phase).settling_time_s *
            options.max_ramp_lag_settling_times >= 1 - kSearchRounding)) {
    missed += " ramp-lag";
  }
  if (a.margins.peak_sensitivity > options.max_peak_sensitivity * kCoarseGridMs) missed += " Ms";
  return missed;
}

class PaperModelSearch
    : public ::testing::TestWithParam<std::tuple<Phase, DesignDomain>> {};

TEST_P(PaperModelSearch, MeetsEveryConstraint) {
  const auto [phase, domain] = GetParam();
  const ControlSpec spec = PaperSpec();
  const PidDesignOptions options;
  const PidDesignResult r = DesignPhasePid(CircuitModel{}, phase, spec, domain, options);
  EXPECT_TRUE(r.feasible) << r.message;
  EXPECT_EQ(ConstraintsMissed(CircuitModel{}, phase, r.gains, spec, domain, options), "")
      << r.message;
}

TEST_P(PaperModelSearch, FindsADesignThatLessGainWouldBreak) {
  const auto [phase, domain] = GetParam();
  const ControlSpec spec = PaperSpec();
  const PidDesignOptions options;
  const PidDesignResult r = DesignPhasePid(CircuitModel{}, phase, spec, domain, options);
  ASSERT_TRUE(r.feasible) << r.message;
  PidGains less = r.gains;
  less.Kp *= kGainCut;
  EXPECT_NE(ConstraintsMissed(CircuitModel{}, phase, less, spec, domain, options), "")
      << "Kp " << less.Kp << " meets every constraint too";
}

// Only the sampled, delayed loop bounds the speed.
class PaperModelSampledSpeed : public ::testing::TestWithParam<Phase> {};

TEST_P(PaperModelSampledSpeed, SettlesFasterWhenAskedForSpeedThanForLeastNoise) {
  const Phase phase = GetParam();
  const ControlSpec spec = PaperSpec();
  const PidDesignResult quiet =
      DesignPhasePid(CircuitModel{}, phase, spec, DesignDomain::kDiscrete);
  const PidDesignResult fast =
      FastestPhasePid(CircuitModel{}, phase, spec, DesignDomain::kDiscrete);
  EXPECT_LT(fast.analysis.settling_time_from_response_s,
            quiet.analysis.settling_time_from_response_s);
  EXPECT_GT(fast.high_frequency_gain_V_per_A, quiet.high_frequency_gain_V_per_A);
}

INSTANTIATE_TEST_SUITE_P(
    BothPhasesBothDomains, PaperModelSearch,
    ::testing::Combine(::testing::Values(Phase::kShortCircuit, Phase::kArc),
                       ::testing::Values(DesignDomain::kContinuous, DesignDomain::kDiscrete)),
    [](const auto& info) {
      return std::string(PhaseKey(std::get<0>(info.param))) + "_" +
             DesignDomainName(std::get<1>(info.param));
    });
INSTANTIATE_TEST_SUITE_P(BothPhases, PaperModelSampledSpeed,
                         ::testing::Values(Phase::kShortCircuit, Phase::kArc),
                         [](const auto& info) { return std::string(PhaseKey(info.param)); });

TEST(PidSearch, ReportsASpecNoPidCanMeetAsInfeasibleWithoutThrowing) {
  ControlSpec spec = PaperSpec();
  spec.short_circuit.settling_time_s = 20e-6;  // two samples, one of them the delay
  const PidDesignResult r =
      DesignPhasePid(CircuitModel{}, Phase::kShortCircuit, spec, DesignDomain::kDiscrete);
  EXPECT_FALSE(r.feasible);
  EXPECT_NE(r.message.find("no PID found"), std::string::npos) << r.message;
}

}  // namespace
}  // namespace gmaw
