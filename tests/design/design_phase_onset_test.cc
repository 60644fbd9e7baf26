// The disturbance a phase change puts on the loop, against the circuit's
// equations integrated independently.

#include "gmaw/design/phase_onset.h"
#include "testing/paper_inputs.h"

#include <gtest/gtest.h>

#include <cmath>

namespace gmaw {
namespace {

// The closed form of v_c against a fine explicit integration (1e-7 s
// steps of Heun's method over 2.5 ms).
constexpr double kIntegrationTolerance_V = 1e-6;
// Sums of a few products.
constexpr double kRounding_V = 1e-12;

using testing::PaperSpec;

TEST(PhaseOnset, AtAShortCircuitCarriesTheArcsFloorVoltageOntoTheBridge) {
  const CircuitModel m;
  const ControlSpec spec = PaperSpec();
  const PhaseOnset onset = PhaseOnsetOf(m, spec, Phase::kShortCircuit);
  EXPECT_EQ(onset.current_A, spec.floor_current_A);
  // E_ac + (R_L + R_arc) I held by the arc, against (R_L + R_1) I that
  // holds the bridge's current.
  const double I = spec.floor_current_A;
  EXPECT_NEAR(onset.e_w_offset_V,
              m.arc.E_ac_V + (m.arc.R_arc_ohm - m.short_circuit.R1_ohm) * I, kRounding_V);
}

TEST(PhaseOnset, AtAReignitionCarriesTheShortCircuitsRampVoltageIncludingTheCapacitor) {
  const CircuitModel m;
  const ControlSpec spec = PaperSpec();
  const double t_sc = 2.5e-3;
  const PhaseOnset onset = PhaseOnsetOf(m, spec, Phase::kArc, t_sc);
  const double alpha = spec.short_circuit.ramp_A_per_s;
  EXPECT_DOUBLE_EQ(onset.current_A, spec.floor_current_A + alpha * t_sc);
  // C dv/dt = i - v/R_2 along i = I_floor + alpha t, by Heun's method.
  const double C = m.short_circuit.C_F, R2 = m.short_circuit.R2_ohm;
  auto dv = [&](double t, double v) { return (spec.floor_current_A + alpha * t - v / R2) / C; };
  double v = 0;
  const int steps = 25000;
  const double h = t_sc / steps;
  for (int k = 0; k < steps; ++k) {
    const double t = k * h;
    const double predictor = v + h * dv(t, v);
    v += 0.5 * h * (dv(t, v) + dv(t + h, predictor));
  }
  const double i = onset.current_A;
  const double carried = (m.known.RL_ohm + m.short_circuit.R1_ohm) * i + v + m.known.L_H * alpha;
  const double arc_equilibrium = m.arc.E_ac_V + (m.known.RL_ohm + m.arc.R_arc_ohm) * i;
  EXPECT_NEAR(onset.e_w_offset_V, carried - arc_equilibrium, kIntegrationTolerance_V);
}

TEST(PhaseOnset, RefusesAShortCircuitWithoutDuration) {
  EXPECT_THROW(PhaseOnsetOf(CircuitModel{}, PaperSpec(), Phase::kArc, 0.0),
               std::invalid_argument);
}

}  // namespace
}  // namespace gmaw
