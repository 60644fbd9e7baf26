// The exact plant against the closed-form solutions of the paper's transfer
// functions (29) and (32), written out here by partial fractions, apart from
// the state-space form the plant is built on.

#include "gmaw/model/switched_plant.h"

#include <cmath>
#include <complex>
#include <stdexcept>

#include <gtest/gtest.h>

namespace gmaw {
namespace {

// The matrix exponential is accurate to a few ulps per step; over a few
// hundred steps the accumulated rounding stays some six orders of
// magnitude below the 1e-9 the plant is required to meet.
constexpr double kClosedFormRelativeTolerance = 1e-9;
// Splitting a step into two changes only the rounding.
constexpr double kSemigroupRelativeTolerance = 1e-12;

CircuitModel PaperModel() { return CircuitModel{}; }  // table Id_results

// Eq. (29) with the initial current i0 (v_c = 0 at onset): from
//   L (s I - i0) = E/s - (R_L + R_1) I - V,   C s V = I - V / R_2
//   I(s) = (E/s + L i0) (C R_2 s + 1) / (a s^2 + b s + c),
//   a = C L R_2, b = L + C R_L R_2 + C R_1 R_2, c = R_1 + R_2 + R_L,
// inverted by residues at s = 0 and at the two poles.
double ShortCircuitClosedForm(const CircuitModel& m, double e_w_V, double i0_A,
                              double t_s) {
  const double L = m.known.L_H, RL = m.known.RL_ohm;
  const double R1 = m.short_circuit.R1_ohm, R2 = m.short_circuit.R2_ohm;
  const double C = m.short_circuit.C_F;
  const double a = C * L * R2, b = L + C * RL * R2 + C * R1 * R2, c = R1 + R2 + RL;
  using Complex = std::complex<double>;
  const Complex root = std::sqrt(Complex(b * b - 4 * a * c, 0.0));
  const Complex poles[2] = {(-b + root) / (2 * a), (-b - root) / (2 * a)};
  Complex sum = e_w_V / c;  // the residue at s = 0
  for (int k = 0; k < 2; ++k) {
    const Complex p = poles[k], other = poles[1 - k];
    const Complex numerator = (e_w_V / p + L * i0_A) * (C * R2 * p + 1.0);
    sum += numerator / (a * (p - other)) * std::exp(p * t_s);
  }
  return sum.real();
}

// Eq. (32): I(s) = (E/s - E_ac/s + L i0) / (L s + R_L + R_arc).
double ArcClosedForm(const CircuitModel& m, double e_w_V, double i0_A,
                     double t_s) {
  const double R = m.known.RL_ohm + m.arc.R_arc_ohm;
  const double i_inf = (e_w_V - m.arc.E_ac_V) / R;
  return i_inf + (i0_A - i_inf) * std::exp(-R / m.known.L_H * t_s);
}

double Relative(double value, double reference) {
  return std::abs(value - reference) / std::abs(reference);
}

TEST(SwitchedPlant, ShortCircuitStepFromRestFollowsTransferFunction29) {
  const CircuitModel model = PaperModel();
  SwitchedPlant plant(model, Phase::kShortCircuit, 0.0);
  constexpr double kStep_s = 20e-6;
  for (int k = 1; k <= 500; ++k) {  // 10 ms, four times a mean short circuit
    plant.Advance(21.1, kStep_s);
    const double expected = ShortCircuitClosedForm(model, 21.1, 0.0, k * kStep_s);
    ASSERT_LT(Relative(plant.current_A(), expected), kClosedFormRelativeTolerance)
        << "at t = " << k * kStep_s << " s";
  }
}

TEST(SwitchedPlant, ShortCircuitFromTheOnsetCurrentFollowsTransferFunction29) {
  // A fast capacitor (C = 2 mF) makes the second state matter within the
  // phase, so the coupling through v_c is checked, not only the inductor.
  CircuitModel model = PaperModel();
  model.short_circuit.C_F = 2e-3;
  SwitchedPlant plant(model, Phase::kShortCircuit, 130.0);
  constexpr double kStep_s = 10e-6;
  for (int k = 1; k <= 300; ++k) {
    plant.Advance(35.0, kStep_s);
    const double expected = ShortCircuitClosedForm(model, 35.0, 130.0, k * kStep_s);
    ASSERT_LT(Relative(plant.current_A(), expected), kClosedFormRelativeTolerance)
        << "at t = " << k * kStep_s << " s";
  }
}

TEST(SwitchedPlant, ArcFromTheReignitionCurrentFollowsTransferFunction32) {
  const CircuitModel model = PaperModel();
  SwitchedPlant plant(model, Phase::kArc, 320.0);
  constexpr double kStep_s = 20e-6;
  for (int k = 1; k <= 1000; ++k) {
    plant.Advance(21.1, kStep_s);
    const double expected = ArcClosedForm(model, 21.1, 320.0, k * kStep_s);
    ASSERT_LT(Relative(plant.current_A(), expected), kClosedFormRelativeTolerance)
        << "at t = " << k * kStep_s << " s";
  }
}

TEST(SwitchedPlant, JointVoltageIsTheModelsOutputEquationInEachPhase) {
  const CircuitModel model = PaperModel();
  SwitchedPlant plant(model, Phase::kArc, 200.0);
  EXPECT_DOUBLE_EQ(plant.joint_voltage_V(),
                   model.arc.E_ac_V + model.arc.R_arc_ohm * 200.0);
  plant.SwitchTo(Phase::kShortCircuit);
  plant.Advance(21.1, 1e-3);
  EXPECT_DOUBLE_EQ(plant.joint_voltage_V(),
                   model.short_circuit.R1_ohm * plant.current_A() +
                       plant.capacitor_voltage_V());
  EXPECT_GT(plant.capacitor_voltage_V(), 0.0);
}

TEST(SwitchedPlant, CurrentIsContinuousAcrossASwitchAndTheCapacitorStartsDischarged) {
  SwitchedPlant plant(PaperModel(), Phase::kShortCircuit, 100.0);
  plant.Advance(21.1, 2.5e-3);
  const double at_reignition = plant.current_A();
  plant.SwitchTo(Phase::kArc);
  EXPECT_EQ(plant.current_A(), at_reignition);
  plant.Advance(21.1, 8.7e-3);
  const double at_onset = plant.current_A();
  plant.SwitchTo(Phase::kShortCircuit);
  EXPECT_EQ(plant.current_A(), at_onset);
  EXPECT_EQ(plant.capacitor_voltage_V(), 0.0);
}

TEST(SwitchedPlant, SplittingAStepAnywhereGivesTheSameState) {
  // A switching instant falls between samples: the plant must not care how
  // an interval is cut.
  SwitchedPlant whole(PaperModel(), Phase::kShortCircuit, 150.0);
  SwitchedPlant split = whole;
  whole.Advance(21.1, 20e-6);
  split.Advance(21.1, 7.3e-6);
  split.Advance(21.1, 20e-6 - 7.3e-6);
  EXPECT_LT(Relative(split.current_A(), whole.current_A()), kSemigroupRelativeTolerance);
  EXPECT_LT(Relative(split.capacitor_voltage_V(), whole.capacitor_voltage_V()),
            kSemigroupRelativeTolerance);
}

TEST(SwitchedPlant, RefusesANegativeOrNonFiniteStep) {
  SwitchedPlant plant(PaperModel());
  EXPECT_THROW(plant.Advance(21.1, -1e-6), std::invalid_argument);
  EXPECT_THROW(plant.Advance(21.1, std::nan("")), std::invalid_argument);
  EXPECT_THROW(DiscretisePhase(PaperModel(), Phase::kArc, 0.0), std::invalid_argument);
}

TEST(SwitchedPlant, RefusesANonPhysicalModel) {
  CircuitModel model = PaperModel();
  model.short_circuit.C_F = -2.0;
  EXPECT_THROW(SwitchedPlant plant(model), std::invalid_argument);
}

}  // namespace
}  // namespace gmaw
