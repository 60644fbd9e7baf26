#include "gmaw/ident/identification_sensitivity.h"

#include <stdexcept>
#include <string>

#include <unsupported/Eigen/MatrixFunctions>

namespace gmaw {

int PhaseParameterCount(Phase phase) {
  return phase == Phase::kShortCircuit ? 3 : 2;
}

const char* PhaseParameterName(Phase phase, int j) {
  static const char* const kShortCircuit[] = {"R1_ohm", "R2_ohm", "C_F"};
  static const char* const kArc[] = {"R_arc_ohm", "E_ac_V"};
  if (j < 0 || j >= PhaseParameterCount(phase)) {
    throw std::invalid_argument("PhaseParameterName: index " +
                                std::to_string(j) + " out of range for the " +
                                PhaseName(phase));
  }
  return phase == Phase::kShortCircuit ? kShortCircuit[j] : kArc[j];
}

std::array<double, kMaxPhaseParameters> PhaseParameters(
    const CircuitModel& model, Phase phase) {
  if (phase == Phase::kShortCircuit) {
    const auto& sc = model.short_circuit;
    return {sc.R1_ohm, sc.R2_ohm, sc.C_F};
  }
  return {model.arc.R_arc_ohm, model.arc.E_ac_V, 0.0};
}

void SetPhaseParameters(Phase phase,
                        const std::array<double, kMaxPhaseParameters>& theta,
                        CircuitModel* model) {
  if (phase == Phase::kShortCircuit) {
    model->short_circuit = {theta[0], theta[1], theta[2]};
  } else {
    model->arc = {theta[0], theta[1]};
  }
}

namespace {

// d[A B]/d ln(theta_j) as a 2x4 block (A in columns 0-1, B in 2-3).
Eigen::Matrix<double, 2, 4> ParameterDerivative(const CircuitModel& model,
                                                Phase phase, int j) {
  const double L = model.known.L_H;
  Eigen::Matrix<double, 2, 4> d = Eigen::Matrix<double, 2, 4>::Zero();
  if (phase == Phase::kShortCircuit) {
    const auto& sc = model.short_circuit;
    const double inv_R2C = 1.0 / (sc.R2_ohm * sc.C_F);
    if (j == 0) d(0, 0) = -sc.R1_ohm / L;          // A00 = -(RL+R1)/L
    if (j == 1) d(1, 1) = inv_R2C;                  // A11 = -1/(R2 C)
    if (j == 2) {
      d(1, 0) = -1.0 / sc.C_F;                      // A10 = 1/C
      d(1, 1) = inv_R2C;
    }
  } else {
    if (j == 0) d(0, 0) = -model.arc.R_arc_ohm / L;  // A00 = -(RL+Rarc)/L
    if (j == 1) d(0, 3) = -model.arc.E_ac_V / L;     // B01 = -E_ac/L
  }
  return d;
}

}  // namespace

DiscretePhaseSensitivity DiscretisePhaseWithSensitivity(
    const CircuitModel& model, Phase phase, double step_s) {
  // DiscretisePhase checks the step; the model is checked here because the
  // derivative blocks divide by its parameters.
  ValidateCircuitModel(model);
  DiscretePhaseSensitivity result;
  result.plant = DiscretisePhase(model, phase, step_s);
  const int p = PhaseParameterCount(phase);
  result.parameter_count = p;

  Eigen::Matrix2d A, B;
  ContinuousPhaseMatrices(model, phase, &A, &B);
  Eigen::Matrix4d M = Eigen::Matrix4d::Zero();
  M.topLeftCorner<2, 2>() = A * step_s;
  M.topRightCorner<2, 2>() = B * step_s;

  const int n = 4 * (p + 1);
  Eigen::MatrixXd big = Eigen::MatrixXd::Zero(n, n);
  for (int k = 0; k <= p; ++k) big.block<4, 4>(4 * k, 4 * k) = M;
  for (int j = 0; j < p; ++j) {
    big.block<2, 4>(0, 4 * (j + 1)) = ParameterDerivative(model, phase, j) * step_s;
  }
  const Eigen::MatrixXd E = big.exp();
  for (int j = 0; j < p; ++j) {
    result.dPhi[j] = E.block<2, 2>(0, 4 * (j + 1));
    result.dGamma[j] = E.block<2, 2>(0, 4 * (j + 1) + 2);
  }
  for (int j = p; j < kMaxPhaseParameters; ++j) {
    result.dPhi[j].setZero();
    result.dGamma[j].setZero();
  }
  return result;
}

}  // namespace gmaw
