// The transfer functions the design works with: polynomial algebra and
// roots, the plant's equations (29) and (32) and their zero-order-hold
// sampling, the PID in s and exactly as the controller core computes it.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <vector>

#include "gmaw/controller/discrete_pid.h"
#include "gmaw/design/pid_transfer_function.h"
#include "gmaw/design/plant_transfer_function.h"
#include "gmaw/design/polynomial.h"
#include "gmaw/design/time_response.h"
#include "gmaw/design/transfer_function.h"
#include "gmaw/model/switched_plant.h"

namespace gmaw {
namespace {

using Complex = std::complex<double>;

// Roots from a companion matrix are exact to a few hundred ulps of the
// largest root.
constexpr double kPolynomialRootTolerance = 1e-9;
// Two exact discretisations of the same plant agree to rounding.
constexpr double kArithmeticExactTolerance = 1e-9;
// The controller core runs in float: 24-bit mantissas, a few operations.
constexpr double kFloatCoefficientTolerance = 1e-5;
// A rational function evaluated two ways: a few products' rounding.
constexpr double kAlgebraTolerance = 1e-12;
// The reference quotes the poles to two digits.
constexpr double kQuotedPoleTolerance_rad_per_s = 1.0;
// At 1e7 rad/s the resistances add (R_L + R_1) / (L w) ~ 1e-5 to 1/(L s).
constexpr double kInductiveTolerance = 1e-3;

std::vector<Complex> SortedByReal(std::vector<Complex> roots) {
  std::sort(roots.begin(), roots.end(), [](Complex a, Complex b) {
    return a.real() != b.real() ? a.real() < b.real() : a.imag() < b.imag();
  });
  return roots;
}

TEST(Polynomial, MultipliesAddsAndDifferentiatesAsAlgebraSays) {
  const Polynomial x_plus_1({1, 1}), x_minus_1({1, -1});
  EXPECT_EQ((x_plus_1 * x_minus_1).coefficients(), (std::vector<double>{1, 0, -1}));
  EXPECT_EQ((x_plus_1 + x_minus_1).coefficients(), (std::vector<double>{2, 0}));
  EXPECT_EQ((x_plus_1 - x_plus_1).degree(), -1);
  EXPECT_EQ(Polynomial({3, 2, 1}).Derivative().coefficients(), (std::vector<double>{6, 2}));
  EXPECT_EQ(x_plus_1.ShiftedUp(2).coefficients(), (std::vector<double>{1, 1, 0, 0}));
  EXPECT_DOUBLE_EQ(Polynomial({2, -3, 1})(2.0), 3.0);
}

TEST(Polynomial, FindsRootsSpanningFourDecadesToFullRelativePrecision) {
  // A short-circuit loop's poles: 50 rad/s next to a plant zero, up to the
  // derivative filter at 1e5 rad/s.
  const std::vector<Complex> roots{{-50, 0}, {-1e3, 0}, {-3e4, 2e4}, {-3e4, -2e4},
                                   {-1e5, 0}};
  const std::vector<Complex> found = SortedByReal(Polynomial::FromRoots(roots, 3.6e-6).Roots());
  const std::vector<Complex> expected = SortedByReal(roots);
  ASSERT_EQ(found.size(), expected.size());
  for (std::size_t k = 0; k < found.size(); ++k) {
    EXPECT_LT(std::abs(found[k] - expected[k]), kPolynomialRootTolerance * std::abs(expected[k]))
        << "root " << expected[k];
  }
}

TEST(Polynomial, ReturnsRootsAtTheOriginExactly) {
  const std::vector<Complex> roots = Polynomial({1, 2, 0, 0}).Roots();
  EXPECT_EQ(std::count(roots.begin(), roots.end(), Complex(0, 0)), 2);
}

TEST(Polynomial, RefusesCoefficientsThatAreNotFinite) {
  EXPECT_THROW(Polynomial({1, std::nan("")}), std::invalid_argument);
  EXPECT_THROW(Polynomial().Roots(), std::invalid_argument);
}

TEST(PlantTransferFunction, GivesTheShortCircuitPolesTheReferenceQuotesForTwoFarads) {
  // README.md ("Where the paper is ambiguous"): C = 2000 mF read literally puts the poles of (29)
  // near -97 +/- 23j rad/s.
  const std::vector<Complex> poles =
      SortedByReal(PlantTransferFunction(CircuitModel{}, Phase::kShortCircuit).Poles());
  ASSERT_EQ(poles.size(), 2u);
  EXPECT_NEAR(poles[0].real(), -97, kQuotedPoleTolerance_rad_per_s);
  EXPECT_NEAR(std::abs(poles[0].imag()), 23, kQuotedPoleTolerance_rad_per_s);
}

TEST(PlantTransferFunction, HasTheCircuitsStaticGainAndInductiveHighFrequencyGain) {
  const CircuitModel m;
  const TransferFunction sc = PlantTransferFunction(m, Phase::kShortCircuit);
  EXPECT_DOUBLE_EQ(sc.StaticGain(),
                   1 / (m.short_circuit.R1_ohm + m.short_circuit.R2_ohm + m.known.RL_ohm));
  const double w = 1e7;  // far above every pole: C is a short, the source's L remains
  EXPECT_NEAR(std::abs(sc.FrequencyResponse(w)) * m.known.L_H * w, 1.0, kInductiveTolerance);
  const TransferFunction arc = PlantTransferFunction(m, Phase::kArc);
  EXPECT_DOUBLE_EQ(arc.StaticGain(), 1 / (m.known.RL_ohm + m.arc.R_arc_ohm));
}

// The sampled plant's step response, read from the transfer function,
// against the switched plant advanced step by step with E_W held.
void ExpectSampledPlantMatchesSwitchedPlant(Phase phase) {
  const CircuitModel m;
  const double T = 1e-5;
  const TransferFunction P = SampledPlantTransferFunction(m, phase, T);
  const TimeResponse step = StepResponse(P, 300 * T);
  SwitchedPlant plant(m, phase, 0.0);
  plant.Reset(phase, 0.0, 0.0);
  // The constant E_ac of the arc is not part of the E_W -> i transfer
  // function; subtracting the response to E_ac alone leaves it.
  SwitchedPlant disturbance(m, phase, 0.0);
  disturbance.Reset(phase, 0.0, 0.0);
  for (std::size_t k = 0; k < step.time_s.size(); ++k) {
    const double i = plant.current_A() - disturbance.current_A();
    EXPECT_NEAR(step.output[k], i, kArithmeticExactTolerance * (1 + std::abs(i))) << "sample " << k;
    plant.Advance(1.0, T);
    disturbance.Advance(0.0, T);
  }
}

TEST(SampledPlantTransferFunction, MatchesTheSwitchedPlantInTheShortCircuit) {
  ExpectSampledPlantMatchesSwitchedPlant(Phase::kShortCircuit);
}

TEST(SampledPlantTransferFunction, MatchesTheSwitchedPlantInTheArc) {
  ExpectSampledPlantMatchesSwitchedPlant(Phase::kArc);
}

TEST(SampledPlantTransferFunction, AgreesWithTheContinuousPlantAtTheSampleInstants) {
  // A step is held exactly by a zero-order hold, so the sampled plant's
  // step response is the continuous one's, sampled.
  const CircuitModel m;
  const double T = 1e-5;
  const TimeResponse discrete =
      StepResponse(SampledPlantTransferFunction(m, Phase::kShortCircuit, T), 100 * T);
  const TimeResponse continuous =
      StepResponse(PlantTransferFunction(m, Phase::kShortCircuit), 100 * T, 100);
  ASSERT_EQ(discrete.output.size(), continuous.output.size());
  for (std::size_t k = 0; k < discrete.output.size(); ++k) {
    EXPECT_NEAR(discrete.output[k], continuous.output[k],
                kArithmeticExactTolerance * (1 + std::abs(discrete.output[k])));
  }
}

TEST(PidTransferFunction, IsTheStandardFormWithFilteredDerivative) {
  const PidGains g{4.25, 6.296e-3, 1.176e-3, 10};
  const TransferFunction C = PidTransferFunction(g);
  for (double w : {10.0, 1e3, 1e5}) {
    const Complex s(0, w);
    const Complex expected =
        g.Kp * (1.0 + 1.0 / (g.Ti_s * s) + g.Td_s * s / (1.0 + g.Td_s / g.N * s));
    EXPECT_LT(std::abs(C(s) - expected), kAlgebraTolerance * std::abs(expected)) << w << " rad/s";
  }
}

TEST(DiscretePidTransferFunction, PredictsTheControllerCoreOutputSampleBySample) {
  const PidGains g{2.0, 1e-3, 2e-4, 8};
  const double T = 1e-5;
  const TransferFunction C = DiscretePidTransferFunction(g, T);
  controller::DiscretePid pid;
  pid.Init(controller::MakePidCoefficients(g.Kp, g.Ti_s, g.Td_s, g.N, T), -1e6f, 1e6f);
  pid.Reset(0.0f, 0.0f);
  // The difference equation of C(z) = B(z)/A(z), run on an error sequence
  // with a step, a ramp and a sign change.
  const std::vector<double>& b = C.numerator.coefficients();
  const std::vector<double>& a = C.denominator.coefficients();
  ASSERT_EQ(a.size(), b.size());
  std::vector<double> e, u;
  for (int k = 0; k < 200; ++k) {
    e.push_back(k < 50 ? 1.0 : 1.0 - 0.02 * (k - 50));
    double y = 0;
    for (std::size_t j = 0; j < b.size(); ++j) {
      if (k >= static_cast<int>(j)) y += b[j] * e[static_cast<std::size_t>(k) - j];
    }
    for (std::size_t j = 1; j < a.size(); ++j) {
      if (k >= static_cast<int>(j)) y -= a[j] * u[static_cast<std::size_t>(k) - j];
    }
    u.push_back(y / a[0]);
    const double core = pid.Step(static_cast<float>(e.back()));
    EXPECT_NEAR(u.back(), core, kFloatCoefficientTolerance * (1 + std::abs(core))) << "sample " << k;
  }
}

TEST(TransferFunction, RefusesToConnectLoopsOfDifferentDomains) {
  const TransferFunction s_domain = PlantTransferFunction(CircuitModel{}, Phase::kArc);
  const TransferFunction z_domain = SampleDelay(1, 1e-5);
  EXPECT_THROW(Series(s_domain, z_domain), std::invalid_argument);
}

}  // namespace
}  // namespace gmaw
